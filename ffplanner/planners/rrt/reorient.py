"""Reorient the base: joint-space loops that turn it, then the arrival onto the goal.

The base counter-rotates as the arm moves (zero angular momentum), so where the base
points after a motion depends on the joint path's shape (:mod:`ffplanner.core.momentum`).  A
closed joint loop turns the base by the area integral of the curvature of the momentum
form over the area it encloses and brings the joints back (:mod:`ffplanner.curvature`).
This steering part uses that on purpose, for goals whose base attitude (asked, or
needed to point the arm at the goal within its joint limits) a direct swing does not
reach.  From a state ``x0`` and a goal configuration ``(theta*, a*)`` at rest (a goal root):

1. **Stop** (if ``x0`` moves): a quintic from the node's angles and rates to rest.
2. **Go to the loop** on a straight joint line (minimum-jerk timing, rest to rest).
3. **Loop** ``k`` times around a joint-space circle of radius ``r`` (minimum-jerk timing
   of the circle angle over all ``k`` turns: smooth, rest to rest, joints back at the
   entry).  Candidate circles start at the node's joints, end at the goal's joints or
   are centred where ``|F|`` is largest; ``k`` and ``r`` are chosen so that the predicted
   final attitude (stop + line + loops + the straight line to ``a*``, all by the path
   integral of the connection) is ``theta*``: k is the fewest turns that can, then r is
   solved (secant) for the exact angle.  Candidates are ranked by joint path length and
   checked in that order: joint limits, and every pose (with the base attitude it has
   there) valid in the planner's world.
4. **Timing**: each segment's duration is the shortest (grown by 10 % steps) whose
   computed torques (the DEM's inverse dynamics with the passive base) stay within
   ``arrive_torque_share`` of the limits and whose rates stay under the rate bound.
5. **Execution** through the dynamics: computed-torque tracking
   (:func:`ffplanner.planner.arrive.track_reference`, ``arrive_period`` s per control),
   then the ordinary arrival (:class:`~.arrive.ArrivalSteer`) from the rest state it
   reaches onto the goal, which also takes up the small attitude error of the tracking.

The caller re-simulates and verifies the joined plan like any other.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.core import detmath as dm
from ffplanner.core.dynamics import mass_matrix, passive_inverse_dynamics
from ffplanner.core.kinematics import dem_joint_positions
from ffplanner.core.momentum import attitude_along, base_rate
from ffplanner.planners.rrt.arrive import ArrivalSteer, track_reference
from ffplanner.planners.rrt.loop_chain import LoopSpec, chain_loops
from ffplanner.planners.rrt.loop_kernels import SIZE_OK, model_tuple, screen_loops, size_loop
from ffplanner.plans.checks import wrap_angle
from ffplanner.plans.controls import Control

log = logging.getLogger(__name__)

__all__ = ["ReorientSteer", "Reorientation", "LoopSpec", "min_jerk"]

_RADII = np.array([0.3, 0.55, 0.8, 1.05, 1.3, 1.6, 2.0])  # rad: candidate loop radii
_PHI = np.linspace(0.0, 2.0 * np.pi, 129)  # circle samples (one turn) for the path integral
#: cos and sin of _PHI (the C library's: numpy's loops depend on the CPU, docs/determinism.md)
_COS_PHI, _SIN_PHI = dm.cos(_PHI), dm.sin(_PHI)
_LINE = np.linspace(0.0, 1.0, 33)[:, None]
_LINE1 = np.ascontiguousarray(_LINE[:, 0])
_MAX_TURNS = 40
_PER_ROOT = 4  # loops kept per goal root (half each way round)
_SIZED = 24  # sized candidates at most per goal root and way round


def _f64(a) -> np.ndarray:
    """``a`` as a contiguous float64 array (the compiled kernels' argument)."""
    return np.ascontiguousarray(a, dtype=np.float64)


def min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sigma(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its first two derivatives
    (rest to rest on [0, 1])."""
    t2 = tau * tau
    return (t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - tau) ** 2,
            60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau))


@dataclass(frozen=True)
class Reorientation:
    """A steered reorientation: its controls (loops and arrival), the loop, the predicted
    and reached base attitude change of the loop part [rad] and the durations [s]."""

    controls: list[Control]
    loop: LoopSpec
    loop_duration: float
    arrival_duration: float
    final_state: np.ndarray
    #: the loops run, in order (one, or a chain: :mod:`.loop_chain`)
    links: tuple[LoopSpec, ...] = ()

    @property
    def turns(self) -> int:
        """Loop turns over all links."""
        return sum(abs(s.turns) for s in self.links) or abs(self.loop.turns)


class _Segment:
    """A rest-to-rest joint path ``a(s)`` (s in [0, 1], minimum-jerk in its geometry),
    or the stop quintic from a moving state (``v0`` set)."""

    def __init__(self, geom, length: float, arrival: ArrivalSteer | None = None,
                 a0=None, v0=None, a1=None):
        self.geom, self.length = geom, length
        self.arrival, self.a0, self.v0, self.a1 = arrival, a0, v0, a1
        self.T = 1.0

    def eval(self, s: np.ndarray):
        """a, da/ds, d2a/ds2 at ``s`` (K,) -> (K, n) each (for the present duration T)."""
        if self.v0 is not None:
            a, da, dda = self.arrival.path(self.a0, self.v0 * self.T, self.a1,
                                           np.zeros_like(self.a0), s=s)
            return a, da, dda
        sg, dsg, ddsg = min_jerk(s)
        G, dG, ddG = self.geom(sg)
        return G, dG * dsg[:, None], ddG * dsg[:, None] ** 2 + dG * ddsg[:, None]

    def samples(self) -> int:
        return int(max(33, min(1200, 40 * self.length)))


def _line(a: np.ndarray, b: np.ndarray):
    d = b - a

    def geom(sig):
        k = len(sig)
        return a + sig[:, None] * d, np.tile(d, (k, 1)), np.zeros((k, len(a)))
    return geom


def _loop_geom(spec: LoopSpec):
    total = 2.0 * math.pi * spec.turns
    r, u, v = spec.radius, spec.u, spec.v

    def geom(sig):
        ph = (total * sig)[:, None]
        c, s = dm.cos(ph), dm.sin(ph)
        G = spec.base + r * ((c - 1.0) * u + s * v)
        dG = r * total * (-s * u + c * v)
        ddG = -r * total * total * (c * u + s * v)
        return G, dG, ddG
    return geom


class ReorientSteer:
    """The reorientation steering of one scenario (see the module docstring): the
    planner's world, options, rate bound and its :class:`~.arrive.ArrivalSteer` (whose
    propagator, limits and goal it shares)."""

    def __init__(self, arrival: ArrivalSteer):
        self.arrival = arrival
        self.sc, self.dem, self.world = arrival.sc, arrival.dem, arrival.world
        self.opts = arrival.opts
        self.n, self.n1 = arrival.n, arrival.n1
        self.limits, self.lo, self.hi = arrival.limits, arrival.lo, arrival.hi
        self.max_speed = arrival.max_speed
        #: why tries failed: no loop, collision, torque, tracking, arrival
        self.failures: Counter[str] = Counter()
        self._hot: list | None = None
        #: the arm alone (no obstacles): which loops are free of self-collision at any
        #: base attitude (the candidates' screen; the planner's world checks the motion)
        self.self_world = make_sat_world(self.sc.model, self.dem, [])
        #: the compiled loop search's model (:mod:`.loop_kernels`) and joint box [rad]
        self._model = model_tuple(self.dem)
        self._lo64, self._hi64 = _f64(self.lo), _f64(self.hi)

    # ------------------------------------------------------------------ candidates
    def planes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Orthonormal (u, v) pairs: 8 directions of u in each coordinate plane."""
        out = []
        E = np.eye(self.n)
        for i in range(self.n):
            for j in range(i + 1, self.n):
                for ang in np.arange(8) * (np.pi / 4):
                    u = math.cos(ang) * E[i] + math.sin(ang) * E[j]
                    v = -math.sin(ang) * E[i] + math.cos(ang) * E[j]
                    out.append((u, v))
        return out

    def hot_loops(self, per_radius: int = 2) -> list[tuple[np.ndarray, np.ndarray,
                                                              np.ndarray, float]]:
        """The loops that turn the base fastest: for each candidate radius and coordinate
        plane, the ``per_radius`` circle centres (a grid over the joint box, random for
        more than three joints; at least one radius apart) whose one-turn rotation per
        estimated turn time (``|rho| / sqrt(r)``) is largest among circles inside the
        joint limits and free of self-collision, and as many whose arm stays closest to
        the CoM (largest DEM joint distance [m] over the loop) among those at least a
        third as fast.  (centre, u, v, radius), once."""
        if self._hot is None:
            rng = np.random.default_rng(0)
            best = []
            for i, j in ((a, b) for a in range(self.n) for b in range(a + 1, self.n)):
                u, v = np.eye(self.n)[i], np.eye(self.n)[j]
                for r in _RADII:
                    lo, hi = self.lo + r + 0.03, self.hi - r - 0.03
                    if np.any(lo[[i, j]] > hi[[i, j]]):
                        continue
                    if self.n <= 3:
                        axes = [np.linspace(lo[k], hi[k], 13 if k in (i, j) else 5)
                                for k in range(self.n)]
                        C = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, self.n)
                    else:
                        C = rng.uniform(np.minimum(lo, hi), np.maximum(lo, hi), (300, self.n))
                    L = (C[:, None, :] + r * (_COS_PHI[None, :, None] * u
                                              + _SIN_PHI[None, :, None] * v))
                    rho = np.abs(attitude_along(self.dem, 0.0, L)[:, -1])
                    ok = self.self_world.valid_paths(
                        np.concatenate([np.zeros(L.shape[:2] + (1,)), L], axis=-1))
                    score = np.where(ok, rho, 0.0) / math.sqrt(r)
                    # the fastest, then the most compact among those at least a third
                    # as fast (a folded arm sweeps past obstacles as the base turns)
                    # (squared distances [m^2]: the same order, no CPU-dependent sqrt)
                    P = dem_joint_positions(self.dem, np.concatenate(
                        [np.zeros(L.shape[:2] + (1,)), L], axis=-1))
                    reach = (P[..., 0] * P[..., 0] + P[..., 1] * P[..., 1]).max(axis=(1, 2))
                    compact = np.where(score >= score.max() / 3.0, reach, np.inf)
                    chosen: list[np.ndarray] = []
                    for order in (np.argsort(-score, kind="stable"),
                                  np.argsort(compact, kind="stable")):
                        taken = 0
                        for k in order:
                            if score[k] <= 0 or taken == per_radius:
                                break
                            if all(np.abs(C[k] - c).max() >= r for c in chosen):
                                chosen.append(C[k])
                                best.append((C[k], u, v, float(r)))
                                taken += 1
            self._hot = best
        return self._hot

    def _candidates(self, a_s: np.ndarray, a_goal: np.ndarray) -> list[tuple]:
        """(entry, u, v, radius) candidates (centre ``entry - radius u``): circles
        entered at the stop point or at the goal joints in every direction, and the
        :meth:`hot_loops`, entered where they are nearest the stop point."""
        out = []
        for u, v in self.planes():
            for r in _RADII:
                out.append((a_s, u, v, r))
                out.append((a_goal, u, v, r))
        for c, u, v, r in self.hot_loops():
            d = a_s - c
            du = np.array([dm.dot(d, u), dm.dot(d, v)])
            nd = float(np.hypot(*du))
            e = (du / nd) if nd > 1e-9 else np.array([1.0, 0.0])
            uu = e[0] * u + e[1] * v
            vv = -e[1] * u + e[0] * v
            out.append((c + r * uu, uu, vv, r))
        return out

    def time_estimate(self, a_s, entry, a_goal, radius, turns) -> np.ndarray:
        """A duration estimate [s] for ranking: rest-to-rest lines in ``sqrt(5.8 d / acc)``
        (minimum jerk), loops in ``2 pi turns sqrt(r / acc)`` (the centripetal
        acceleration bound), with ``acc`` [rad/s^2] the torque share over the arm's
        largest joint inertia at the stop point."""
        q = np.concatenate(([0.0], a_s))
        M = mass_matrix(self.dem, q)
        acc = self.opts.arrive_torque_share * float(self.limits.min()) / float(
            np.diag(M)[1:].max())
        d1 = np.abs(entry - a_s).max(-1)
        d2 = np.abs(a_goal - entry).max(-1)
        return (np.sqrt(5.8 * d1 / acc) + np.sqrt(5.8 * d2 / acc)
                + 2 * np.pi * turns * np.sqrt(radius / acc))

    def _line_rotation(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Base turn [rad] along straight joint lines a -> b (batched over leading axes)."""
        P = a[..., None, :] + _LINE * (b - a)[..., None, :]
        return attitude_along(self.dem, 0.0, P)[..., -1]

    def choose_loop(self, theta_s: float, a_s: np.ndarray, root: np.ndarray,
                    accept: Callable[[LoopSpec, np.ndarray], bool] | None = None
                    ) -> list[LoopSpec]:
        """Loops, best first, that take the base from ``theta_s`` at rest at joints
        ``a_s`` to the root's attitude at the root's joints: candidates ranked by the
        estimated duration, each sized (turns, radius) for the predicted attitude, both
        ways round (``_PER_ROOT / 2`` each); with ``accept(spec, a_goal)`` (e.g. the poses,
        and those of the straight line on to the goal joints, valid in the
        planner's world) only accepted loops count, down the ranking for up to
        ``_SIZED`` sized candidates each way (small slow loops whose arm sweeps clear
        of the obstacles come after the fast wide ones)."""
        th_goal, a_goal = float(root[0]), root[1:self.n1]
        cands = self._candidates(a_s, a_goal)
        E = np.array([c[0] for c in cands])
        U = np.array([c[1] for c in cands])
        V = np.array([c[2] for c in cands])
        R = np.array([c[3] for c in cands])
        loops = (E[:, None, :] + R[:, None, None] * ((_COS_PHI[None, :, None] - 1.0)
                 * U[:, None, :] + _SIN_PHI[None, :, None] * V[:, None, :]))
        raw = (th_goal - theta_s - self._line_rotation(a_s, E)
               - self._line_rotation(E, np.broadcast_to(a_goal, E.shape)))
        need = wrap_angle(raw)
        # each candidate both ways round: the short turn, and the long one (2 pi - |need|
        # the other way) whose arm sweeps the complementary directions, past other obstacles
        need = np.concatenate([need, need - 2.0 * np.pi * np.sign(need)])
        rho, inside = self._screen(loops, need)
        raw = np.tile(raw, 2)
        cands, rho, inside = cands + cands, np.tile(rho, 2), np.tile(inside, 2)
        E, R = np.tile(E, (2, 1)), np.tile(R, 2)
        ok = inside & (np.abs(rho) > 1e-4)
        turns = np.where(ok, np.ceil(np.abs(need) / np.maximum(np.abs(rho), 1e-12)), np.inf)
        turns = np.maximum(turns, 1)
        length = self.time_estimate(a_s, E, a_goal, R, turns)
        length = np.where(ok & (turns <= _MAX_TURNS), length, np.inf)
        out = []
        for way in (slice(0, len(U)), slice(len(U), 2 * len(U))):  # short, then long way
            seen, kept = set(), 0
            for i in way.start + np.argsort(length[way], kind="stable"):
                if (not np.isfinite(length[i]) or kept >= _PER_ROOT // 2
                        or len(seen) >= _SIZED):
                    break
                key = (tuple(np.round(E[i], 3)), tuple(np.round(cands[i][1], 3)),
                       round(float(R[i]), 3))
                if key in seen:
                    continue
                seen.add(key)
                spec = self._size(theta_s, a_s, th_goal + (need[i] - raw[i]), a_goal,
                                  cands[i], int(turns[i]),
                                  float(np.sign(need[i] * rho[i]) or 1.0))
                if spec is not None and (accept is None or accept(spec, a_goal)):
                    out.append(spec)
                    kept += 1
        return out

    def _screen(self, loops: np.ndarray, need: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:func:`.loop_kernels.screen_loops` of the candidate circles ``loops``."""
        return screen_loops(self.dem, self.self_world, self.lo, self.hi, loops, need,
                            _MAX_TURNS)

    def _size(self, theta_s, a_s, th_goal, a_goal, cand, turns: int, sign: float
              ) -> LoopSpec | None:
        """Solve the radius (secant, in (0, 1.1 r]) for the exact predicted attitude
        ``th_goal`` [rad, not wrapped: which way round] with ``turns`` turns; entry points
        of centred candidates move with the radius.  One compiled call
        (:func:`.loop_kernels.size_loop`: the path integrals and the secant)."""
        entry, u, v, r0 = cand
        anchored_at_entry = bool(np.allclose(entry, a_s) or np.allclose(entry, a_goal))
        vs = v * sign
        out, r_b, rot, base = size_loop(
            self._model, float(theta_s), _f64(a_s), float(th_goal), _f64(a_goal),
            _f64(entry), _f64(u), _f64(vs), float(r0), int(turns), anchored_at_entry,
            self._lo64, self._hi64, _COS_PHI, _SIN_PHI, _LINE1)
        if out != SIZE_OK:
            return None
        return LoopSpec(base=entry if anchored_at_entry else base, u=u, v=vs, radius=r_b,
                        turns=turns, rotation=rot)

    # ------------------------------------------------------------------ the motion
    def segments(self, x0: np.ndarray, spec: LoopSpec | list[LoopSpec], a_end=None
                 ) -> list[_Segment]:
        """The joint paths of the loop part: stop (moving ``x0``), then for each loop (one,
        or a chain) the line to its entry and its turns; then the line on to ``a_end``
        (the goal joints) if given."""
        n1 = self.n1
        a0, v0 = x0[1:n1], x0[n1 + 1:]
        segs = []
        a_s = a0
        if np.abs(v0).max() > 1e-9:
            stop = _Segment(None, float(np.abs(v0).sum()), self.arrival, a0=a0, v0=v0,
                            a1=self.stop_point(x0))
            segs.append(stop)
            a_s = stop.a1
        for sp in (spec if isinstance(spec, list) else [spec]):
            d = float(np.abs(sp.base - a_s).sum())
            if d > 1e-9:
                segs.append(_Segment(_line(a_s, sp.base), d))
            segs.append(_Segment(_loop_geom(sp), 2 * np.pi * sp.radius * abs(sp.turns)))
            a_s = sp.base
        if a_end is not None and float(np.abs(a_end - a_s).sum()) > 1e-9:
            segs.append(_Segment(_line(a_s, a_end), float(np.abs(a_end - a_s).sum())))
        return segs

    def stop_point(self, x0: np.ndarray) -> np.ndarray:
        """Where a moving state comes to rest: half a second of its present rates on,
        within the joint limits [rad]."""
        n1 = self.n1
        return np.clip(x0[1:n1] + 0.5 * x0[n1 + 1:], self.lo + 0.05, self.hi - 0.05)

    def _time(self, seg: _Segment) -> bool:
        """The shortest duration (from 1 s, 10 % steps by the torque / rate excess)
        within the torque share and the rate bound; False if none within 60 s."""
        s = np.linspace(0.0, 1.0, seg.samples())
        seg.T = max(1.0, seg.length / (0.6 * self.max_speed))
        for _ in range(30):
            a, da, dda = seg.eval(s)
            q = np.column_stack([np.zeros(len(s)), a])  # M and h do not depend on theta_1
            dqa, ddqa = da / seg.T, dda / seg.T**2
            dq = np.column_stack([base_rate(self.dem, q, dqa), dqa])
            tau, _ = passive_inverse_dynamics(self.dem, q, dq, ddqa)
            ratio = float(np.abs(tau / self.limits).max())
            speed = float(np.abs(dq).max())
            scale = max(ratio / self.opts.arrive_torque_share, speed / (0.9 * self.max_speed))
            if scale <= 1.0:
                return True
            seg.T *= 1.05 * max(math.sqrt(ratio / self.opts.arrive_torque_share),
                                speed / (0.9 * self.max_speed))
            if seg.T > 60.0 * max(1.0, abs(seg.length) / 6.0):
                return False
        return False

    def poses_valid(self, theta0: float, segs: list[_Segment], a_end=None) -> bool:
        """Every pose of the joint paths (base attitude by zero momentum), and of the
        straight line on to joints ``a_end`` if given, valid."""
        A = np.concatenate([seg.eval(np.linspace(0.0, 1.0, seg.samples()))[0]
                            for seg in segs])
        if a_end is not None:
            A = np.concatenate([A, A[-1] + _LINE * (a_end - A[-1])])
        Q = np.column_stack([attitude_along(self.dem, theta0, A), A])
        return bool(np.all(self.world.valid(Q)))

    def execute(self, x0: np.ndarray, segs: list[_Segment]):
        """Track the timed segments one after the other (each from the state the last
        reached), holding at the end until the rates settle; controls and final state."""
        n1, opts = self.n1, self.opts
        steps = max(1, int(round(opts.arrive_period / opts.dt)))
        h = steps * opts.dt
        starts = np.cumsum([0.0] + [seg.T for seg in segs])

        def references(ts: np.ndarray):
            """The reference at times ``ts`` (K,): each segment evaluated at its own."""
            idx = np.minimum(np.searchsorted(starts, ts, side="right") - 1, len(segs) - 1)
            out = [np.empty((len(ts), self.n)) for _ in range(3)]
            for i in np.unique(idx):
                seg, sel = segs[i], idx == i
                s = np.minimum(np.maximum((ts[sel] - starts[i]) / seg.T, 0.0), 1.0)
                for o, v, p in zip(out, seg.eval(s), (0, 1, 2)):
                    o[sel] = v if p == 0 else v / (seg.T if p == 1 else seg.T * seg.T)
            return tuple(out)

        def reference(t: float):
            a, da, dda = references(np.array([t]))
            return a[0], da[0], dda[0]

        rest = 0.05 * (self.sc.goal.max_rate or 0.2) + 0.01

        def settled(x: np.ndarray) -> bool:
            return bool(np.abs(x[n1:]).max() <= rest)

        controls, traj, x = track_reference(
            self.dem, self.arrival.prop, x0, reference, int(math.ceil(starts[-1] / h)),
            int(math.ceil(opts.arrive_settle / h)), steps, h, self.limits, opts.arrive_gain,
            settled, references=references, rate_settled=rest)
        return controls, traj, x

    # ------------------------------------------------------------------ steering
    def steer(self, x0: np.ndarray, roots: np.ndarray, rng: np.random.Generator | None = None
              ) -> Reorientation | None:
        """Loops from state ``x0`` (zero angular momentum) that turn the base for a goal
        root (rows of ``roots``, states at rest), then the arrival onto the goal; the
        first loop (best first over the roots) whose motion is valid, or None."""
        n1 = self.n1
        a_s = self.stop_point(x0) if np.abs(x0[n1 + 1:]).max() > 1e-9 else x0[1:n1]
        theta_s = float(x0[0])
        if np.abs(x0[n1 + 1:]).max() > 1e-9:
            theta_s += float(self._stop_rotation(x0))
        def accept(spec: LoopSpec, a_goal: np.ndarray) -> bool:
            if self.poses_valid(float(x0[0]), self._segments_timed(x0, spec), a_goal):
                return True
            self._fail("collision")
            return False

        options: list = []
        for root in roots:
            options += self.choose_loop(theta_s, a_s, root[:n1], accept)
        options.sort(key=lambda s: float(self.time_estimate(
            a_s, s.base, s.base, np.array(s.radius), np.array(abs(s.turns)))))
        if not options:
            options = self._chains(x0, theta_s, a_s, roots)
        if not options:
            return self._fail("no loop")
        tried = 0
        for spec in options:
            spec, a_end = spec if isinstance(spec, tuple) else (spec, None)
            found = self._try(x0, self._segments_timed(x0, spec, a_end), spec, rng)
            if found is not None:
                return found
            tried += 1
            if tried >= 4:
                break
        return None

    def _chains(self, x0: np.ndarray, theta_s: float, a_s: np.ndarray, roots: np.ndarray
                ) -> list[list[LoopSpec]]:
        """Chains of loops (:func:`.loop_chain.chain_loops`) to each root both ways round
        whose whole motion from ``x0`` is valid, the straight line on to the root's joints
        included (tracked too: the arrival then only corrects the tracking's small error);
        (links, goal joints), at most one chain per root."""
        n1 = self.n1

        def accept_last(theta: float, a: np.ndarray, spec: LoopSpec, a_goal) -> bool:
            rest = np.concatenate(([theta], a, np.zeros(n1)))
            return self.poses_valid(theta, self.segments(rest, spec), a_goal)

        out = []
        for root in roots:
            need = float(wrap_angle(root[0] - theta_s))
            for target in (theta_s + need, theta_s + need - 2.0 * np.pi * np.sign(need)):
                links = chain_loops(self, theta_s, a_s, target, root[1:n1], accept_last)
                if links is not None and self.poses_valid(
                        float(x0[0]), self._segments_timed(x0, links, root[1:n1])):
                    out.append((links, root[1:n1]))
                    break
        return out

    def _segments_timed(self, x0: np.ndarray, spec, a_end=None) -> list[_Segment]:
        """:meth:`segments` with the stop (if any) timed: its path depends on its time."""
        segs = self.segments(x0, spec, a_end)
        if segs[0].v0 is not None:
            self._time(segs[0])
        return segs

    def _stop_rotation(self, x0: np.ndarray) -> float:
        """Base turn [rad] of the stop segment (at its timed duration)."""
        seg = _Segment(None, 1.0, self.arrival, a0=x0[1:self.n1], v0=x0[self.n1 + 1:],
                       a1=self.stop_point(x0))
        self._time(seg)
        a = seg.eval(np.linspace(0.0, 1.0, 97))[0]
        return float(attitude_along(self.dem, 0.0, a)[-1])

    def _try(self, x0: np.ndarray, segs: list[_Segment], spec: LoopSpec | list[LoopSpec],
             rng) -> Reorientation | None:
        """Time, execute and arrive for one loop (or chain) whose poses are valid."""
        links = tuple(spec) if isinstance(spec, list) else (spec,)
        spec = links[-1]
        if not all(self._time(seg) for seg in segs):
            return self._fail("torque")
        controls, traj, x = self.execute(x0, segs)
        if (not np.all(self.world.valid(traj[:, :self.n1]))
                or np.abs(traj[:, self.n1:]).max() > self.max_speed):
            return self._fail("tracking")
        arrival = self.arrival.steer(x, rng, tries=self.opts.arrive_tries)
        if arrival is None:
            return self._fail("arrival")
        log.debug("reorientation: %d turns of radius %.2f rad, %.3f rad each", spec.turns,
                  spec.radius, spec.rotation)
        return Reorientation(controls=controls + arrival.controls, loop=spec,
                             loop_duration=float(sum(seg.T for seg in segs)),
                             arrival_duration=arrival.duration,
                             final_state=arrival.final_state, links=links)

    def _fail(self, why: str) -> None:
        self.failures[why] += 1
        return None


def direct_swing(arrival: ArrivalSteer, x0: np.ndarray) -> str:
    """Whether a direct (bent) swing from rest state ``x0`` meets the goal's position and
    attitude conditions within the joint limits: the arrival's shape solve
    (:meth:`~.arrive.ArrivalSteer.shape`, smallest bend, shortest time) from each of its
    initial final angles.  ``"valid"`` when one such path's poses are valid in the
    planner's world, ``"collides"`` when all collide, ``"no shape"`` when none meets the
    goal.  Reads nothing random and changes no counter."""
    w0 = np.zeros(arrival.n)
    T = arrival.opts.arrive_min_time
    shaped = [z for z in (arrival.shape(x0, T, w0, guess) for guess in
                          arrival._initial_ends(x0)) if z is not None]
    if not shaped:
        return "no shape"
    if any(arrival._poses_valid(x0, T, a1, w) for a1, w in shaped):
        return "valid"
    return "collides"
