"""A tree of rest-to-rest joint motions in (base attitude, joints): the reorientation's
search among obstacles (issue 20).

At rest with zero angular momentum the arm is driftless: a joint path ``a(s)`` moves the
base by ``d theta = A(a) da`` (:mod:`ffplanner.core.momentum`), whatever its timing.  So
the reachable (theta, a) are those of joint paths, and a path is valid when every pose
on it is.  Where a box near the centre of mass blocks the base's turn at some joints and
not at others, no single loop (:mod:`.reorient`) nor greedy chain (:mod:`.loop_chain`)
may be clear, but a sequence of short moves can be: :func:`grow` grows a tree from rest
at ``(theta_s, a_s)`` by **pieces** of two kinds,

* a straight joint line of at most ``_STEP`` rad (the base turning along it), and
* one turn of a small joint-space circle through the node's joints (radius
  ``_RADII``, either sense, a random plane): the joints come back, the base turns by the
  circle's rotation,

towards targets drawn over (theta, joints), half of them on the goal's surface (a goal
configuration's attitude less the turn of the straight line from the target joints to its
joints).  Each extension keeps the valid piece (every pose, with its attitude, valid in
the planner's world) that ends nearest its target.  A node whose end-effector is within
``_NEAR`` m of the goal point that meets the goal at rest, or from which a direct swing
onto the goal is valid (``direct_swing``), ends the search: the pieces from the root to
it; so does a node from which the straight line to a goal configuration's joints is
valid and ends within ``_ATT_NEAR`` rad of its attitude, with a valid direct swing there
(the line last).  A quarter of the targets are the goal configurations themselves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.core.angles import wrap_angle
from ffplanner.core.curvature import circle_loop
from ffplanner.core.kinematics import end_effector
from ffplanner.core.momentum import attitude_along
from ffplanner.planners.rrt.loop_chain import LoopSpec

__all__ = ["Piece", "grow", "loop_closer"]

_STEP = 0.5  # rad: longest straight piece (max norm)
_RADII = (0.3, 0.6, 0.9, 1.2)  # rad: radii of the one-turn loop pieces
_LINE = np.linspace(0.0, 1.0, 17)[:, None]
_PHI = np.linspace(0.0, 2.0 * np.pi, 65)
_W_ATT = 3.0  # joint rad per attitude rad in the nearest-node distance
_NEAR = 0.06  # m: nodes this close to the goal point try the direct swing
_ATT_NEAR = 0.25  # rad: nodes whose line on to a root's joints ends this near its attitude
_CLOSE, _CLOSES = 0.8, 8  # rad, count: closing loops tried (exactly sized) per tree
_LINES, _LOOPS = 4, 8  # random pieces per extension (besides the line to the target)


@dataclass(frozen=True)
class Piece:
    """One piece of a tree path: a straight joint line to ``end`` [rad] (``loop`` None),
    or one turn of ``loop`` (entered and left at ``end``)."""

    end: np.ndarray
    loop: LoopSpec | None = None


def _line_piece(reo, theta: float, a: np.ndarray, b: np.ndarray):
    """The line a -> b: its end attitude [rad] if every pose is valid, else None."""
    P = a + _LINE * (b - a)
    th = attitude_along(reo.dem, theta, P)
    if not np.all(reo.world.valid(np.column_stack([th, P]))):
        return None
    return float(th[-1])


def _loop_piece(reo, theta: float, a: np.ndarray, u: np.ndarray, v: np.ndarray, r: float):
    """One turn of the circle through ``a`` (centre a - r u): (LoopSpec, end attitude)
    if inside the limits and every pose valid, else None."""
    P = circle_loop(a, u, v, r, _PHI)
    if np.any(P < reo.lo + 0.02) or np.any(P > reo.hi - 0.02):
        return None
    th = attitude_along(reo.dem, theta, P)
    if not np.all(reo.world.valid(np.column_stack([th, P]))):
        return None
    rot = float(th[-1] - theta)
    return LoopSpec(base=a.copy(), u=u, v=v, radius=r, turns=1, rotation=rot), float(th[-1])


def _plane(rng: np.random.Generator, n: int):
    """A random orthonormal (u, v) pair in joint space."""
    u = rng.normal(size=n)
    u /= math.sqrt(float(dm.dot(u, u)))
    v = rng.normal(size=n)
    v -= float(dm.dot(v, u)) * u
    v /= math.sqrt(float(dm.dot(v, v)))
    return u, v


def _target(reo, rng: np.random.Generator, roots: np.ndarray):
    """(theta, joints) to grow towards: uniform, or (half the time) on the goal surface of
    a root (its attitude less the line turn from random joints to its joints)."""
    a = rng.uniform(reo.lo + 0.05, reo.hi - 0.05)
    u = rng.random()
    if u < 0.75:
        root = roots[int(rng.integers(len(roots)))]
        a_goal = root[1:reo.n1]
        if u < 0.25:
            return float(root[0]), a_goal.copy()
        return float(root[0]) - float(reo._line_rotation(a, a_goal)), a
    return float(rng.uniform(-np.pi, np.pi)), a


def grow(reo, theta_s: float, a_s: np.ndarray, roots: np.ndarray, swing_ok,
         rng: np.random.Generator, max_nodes: int = 300, closer=None
         ) -> list[Piece] | None:
    """Pieces from rest at ``(theta_s, a_s)`` [rad] to a node from which
    ``swing_ok(state)`` (a rest state: a direct swing onto the goal is valid) holds, or
    None after ``max_nodes`` nodes.  ``closer(theta, a, root)``: a LoopSpec (entered
    on a line from ``a``, its turns, then the line on to the root's joints, all valid)
    ending at the root's attitude, or None; tried (at most ``_CLOSES`` times) from nodes
    whose line to a root's joints (within 1 rad) misses its attitude by less than
    ``_CLOSE``.  ``reo`` is the :class:`~.reorient.ReorientSteer`
    (model, limits, world), ``roots`` goal states at rest (rows) the targets lean to."""
    n, n1 = reo.n, reo.n1
    goal_point = reo.arrival.goal.point
    TH, A = [theta_s], [np.asarray(a_s, dtype=float).copy()]
    parent, pieces = [-1], [None]

    def swing_from(th: float, a: np.ndarray) -> bool:
        q = np.concatenate(([th], a))
        if goal_point is not None:
            d = end_effector(reo.dem, q) - goal_point
            if math.hypot(float(d[0]), float(d[1])) > _NEAR:
                return False
        x = np.concatenate((q, np.zeros(n1)))
        return bool(reo.arrival.goal.report(x).met or swing_ok(x))

    def add(k: int, th: float, piece: Piece) -> int:
        TH.append(th)
        A.append(piece.end.copy())
        parent.append(k)
        pieces.append(piece)
        return len(TH) - 1

    closes = [0]

    def close(k: int, root: np.ndarray) -> bool:
        """A loop sized exactly (``closer``) from node k onto the root, then the line on."""
        if closer is None or closes[0] >= _CLOSES:
            return False
        closes[0] += 1
        spec = closer(TH[k], A[k], root)
        if spec is None:
            return False
        a_goal = root[1:n1]
        th0 = TH[k] + float(reo._line_rotation(A[k], spec.base))
        j = add(k, th0, Piece(end=spec.base))
        j = add(j, th0 + spec.turns * spec.rotation, Piece(end=spec.base, loop=spec))
        add(j, float(root[0]), Piece(end=a_goal))
        return True

    def reached(k: int) -> bool:
        """Node k has a valid direct swing, or the line from it to a root's joints ends
        within _ATT_NEAR of the root's attitude, is valid and has one (then that line is
        the last piece), or (within _CLOSE rad) a closing loop is found."""
        if swing_from(TH[k], A[k]):
            return True
        for root in roots:
            a_goal = root[1:n1]
            th_end = TH[k] + float(reo._line_rotation(A[k], a_goal))
            miss = abs(float(wrap_angle(th_end - root[0])))
            if _ATT_NEAR < miss < _CLOSE and float(np.abs(A[k] - a_goal).max()) < 1.0:
                if close(k, root):
                    return True
                continue
            if miss > _ATT_NEAR:
                continue
            th_line = _line_piece(reo, TH[k], A[k], a_goal)
            if th_line is not None and swing_from(th_line, a_goal):
                add(k, th_line, Piece(end=a_goal.copy()))
                return True
        return False

    def path(k: int) -> list[Piece]:
        out = []
        while parent[k] >= 0:
            out.append(pieces[k])
            k = parent[k]
        return out[::-1]

    if reached(0):
        return []
    for _ in range(max_nodes):
        th_t, a_t = _target(reo, rng, roots)
        An, THn = np.array(A), np.array(TH)
        dist = np.abs(An - a_t).max(-1) + _W_ATT * np.abs(wrap_angle(THn - th_t))
        k = int(np.argmin(dist))
        a, th = A[k], TH[k]
        ends = []
        step = a_t - a
        big = float(np.abs(step).max())
        if big > _STEP:
            step = step * (_STEP / big)
        ends.append(("line", a + step))
        for _ in range(_LINES):
            d = rng.uniform(-1.0, 1.0, n)
            ends.append(("line", np.clip(a + _STEP * d, reo.lo + 0.05, reo.hi - 0.05)))
        for i in range(_LOOPS):
            u, v = _plane(rng, n)
            ends.append(("loop", (u, v * (1.0 if i % 2 == 0 else -1.0),
                                 _RADII[(i // 2) % len(_RADII)])))
        best = None
        for kind, arg in ends:
            if kind == "line":
                th_end = _line_piece(reo, th, a, arg)
                piece = None if th_end is None else Piece(end=arg)
            else:
                found = _loop_piece(reo, th, a, *arg)
                piece, th_end = (None, None) if found is None else (
                    Piece(end=a.copy(), loop=found[0]), found[1])
            if piece is None:
                continue
            d = float(np.abs(piece.end - a_t).max()) + _W_ATT * abs(
                float(wrap_angle(th_end - th_t)))
            if best is None or d < best[0]:
                best = (d, piece, th_end)
        if best is None:
            continue
        k = add(k, best[2], best[1])
        if reached(k):
            return path(len(TH) - 1)  # (with the closing pieces appended last)
    return None


def loop_closer(reo):
    """``closer(theta, a, root)`` for :func:`grow`: the best loop of ``reo.choose_loop``
    from rest at ``(theta, a)`` onto the root whose poses (and the line on to the root's
    joints) are valid in the planner's world, or None."""
    def closer(theta: float, a: np.ndarray, root: np.ndarray) -> LoopSpec | None:
        rest = np.concatenate(([theta], a, np.zeros(reo.n1)))
        found = reo.choose_loop(theta, a, root[:reo.n1], lambda s, g: reo.poses_valid(
            theta, reo.segments(rest, s), g))
        return found[0] if found else None
    return closer
