"""Chains of loops: several shorter loops at different places, for turns no single loop
makes clear of the obstacles.

As the base turns, the obstacles move round it in the base frame, so a loop whose arm
sweeps clear at the start may hit one later.  :func:`chain_loops` builds the turn greedily
from rest (attitude ``theta`` [rad], joints ``a`` [rad]): each link goes on a straight
joint line to the nearest point of one of the :meth:`~.reorient.ReorientSteer.hot_loops`
(either sense) and runs as many whole turns as stay valid in the planner's world (every
pose with the base attitude it has there) without passing the angle still needed; the link
kept is the one that turns the base most per estimated second.  When what is left is
within reach of a single loop (:meth:`~.reorient.ReorientSteer.choose_loop` with its
poses valid), that loop, sized exactly, ends the chain.  Predicted attitudes are path
integrals of the connection, as in :mod:`.reorient`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.core.angles import wrap_angle
from ffplanner.core.curvature import circle_loop
from ffplanner.core.momentum import attitude_along

__all__ = ["LoopSpec", "chain_loops", "chain_options"]

_TURN = np.linspace(0.0, 2.0 * np.pi, 97)  # one turn's samples
_LINE = np.linspace(0.0, 1.0, 33)[:, None]
_MAX_TURNS_PER_LINK = 16


@dataclass(frozen=True)
class LoopSpec:
    """A joint-space loop: entry ``base`` [rad] on the circle of ``radius`` [rad] in the
    plane of ``u``, ``v`` (centre ``base - radius u``), run ``turns`` times (the sign
    gives the direction); ``rotation`` [rad] is the base's net turn per turn, predicted."""

    base: np.ndarray
    u: np.ndarray
    v: np.ndarray
    radius: float
    turns: int
    rotation: float


def _entry(c: np.ndarray, u: np.ndarray, v: np.ndarray, r: float, a: np.ndarray):
    """The circle's point nearest ``a`` and the in-plane frame (u', v') that starts the
    circle there (same sense as (u, v))."""
    d = a - c
    du = np.array([dm.dot(d, u), dm.dot(d, v)])
    nd = float(np.hypot(*du))
    e = du / nd if nd > 1e-9 else np.array([1.0, 0.0])
    uu, vv = e[0] * u + e[1] * v, -e[1] * u + e[0] * v
    return c + r * uu, uu, vv


def _link(reo, theta: float, a: np.ndarray, need: float, loop):
    """One link from rest at (theta, a) on ``loop`` (centre, u, v, r): the LoopSpec with
    the most valid whole turns that do not pass ``need`` [rad], its end attitude, or
    None."""
    c, u, v, r = loop
    entry, uu, vv = _entry(c, u, v, r, a)
    path = circle_loop(entry, uu, vv, r, _TURN)
    rel = attitude_along(reo.dem, 0.0, path)
    rho = float(rel[-1])
    if rho * need <= 0 or abs(rho) < 1e-3:
        return None
    m_max = min(_MAX_TURNS_PER_LINK, int(abs(need) // abs(rho)))
    if m_max < 1 or np.any(path < reo.lo + 0.02) or np.any(path > reo.hi - 0.02):
        return None
    line = a + _LINE * (entry - a)
    th_line = attitude_along(reo.dem, theta, line)
    if not np.all(reo.world.valid(np.column_stack([th_line, line]))):
        return None
    th0 = float(th_line[-1])
    th = (th0 + rho * np.arange(m_max)[:, None] + rel[None, :]).reshape(-1)
    ok = reo.world.valid(np.column_stack([th, np.tile(path, (m_max, 1))])).reshape(m_max, -1)
    bad = np.flatnonzero(~ok.all(axis=1))
    m = int(bad[0]) if bad.size else m_max
    if m < 1:
        return None
    spec = LoopSpec(base=entry, u=uu, v=vv, radius=float(r), turns=m, rotation=rho)
    return spec, th0 + m * rho


def chain_loops(reo, theta: float, a: np.ndarray, target: float, a_goal: np.ndarray,
                accept_last, max_links: int = 4):
    """Loop specs (executed one after the other, each entered on a line from the last)
    that take the base from ``theta`` at rest at joints ``a`` to ``target`` [rad, not
    wrapped] at joints ``a_goal``, or None.  ``accept_last(theta, a, spec, a_goal)`` says
    whether the closing loop's poses (and the line on to ``a_goal``) are valid from rest
    at (theta, a)."""
    links = []
    for _ in range(max_links):
        root = np.concatenate(([target], a_goal))
        last = reo.choose_loop(theta, a, root,
                               lambda s, g, t=theta, p=a: accept_last(t, p, s, g))
        if last:
            return links + [last[0]]
        line_goal = float(reo._line_rotation(a, a_goal))
        need = target - theta - line_goal
        best, score = None, 0.0
        for loop in reo.hot_loops():
            for sense in (1.0, -1.0):
                found = _link(reo, theta, a, need, (loop[0], loop[1], sense * loop[2], loop[3]))
                if found is None:
                    continue
                spec, th_end = found
                t = float(reo.time_estimate(a, spec.base, spec.base, np.array(spec.radius),
                                            np.array(spec.turns)))
                gain = abs(th_end - theta) / t
                if gain > score:
                    best, score = found, gain
        if best is None:
            return None
        links.append(best[0])
        theta, a = best[1], best[0].base
    return None


def chain_options(reo, x0: np.ndarray, theta_s: float, a_s: np.ndarray, roots: np.ndarray
                  ) -> list[tuple[list[LoopSpec], np.ndarray]]:
    """Chains of loops (:func:`chain_loops`) to each root both ways round
    whose whole motion from ``x0`` is valid, the straight line on to the root's joints
    included (tracked too: the arrival then only corrects the tracking's small error);
    (links, goal joints), at most one chain per root."""
    n1 = reo.n1

    def accept_last(theta: float, a: np.ndarray, spec: LoopSpec, a_goal) -> bool:
        rest = np.concatenate(([theta], a, np.zeros(n1)))
        return reo.poses_valid(theta, reo.segments(rest, spec), a_goal)

    out = []
    for root in roots:
        need = float(wrap_angle(root[0] - theta_s))
        for target in (theta_s + need, theta_s + need - 2.0 * np.pi * np.sign(need)):
            links = chain_loops(reo, theta_s, a_s, target, root[1:n1], accept_last)
            if links is not None and reo.poses_valid(
                    float(x0[0]), reo._segments_timed(x0, links, root[1:n1])):
                out.append((links, root[1:n1]))
                break
    return out
