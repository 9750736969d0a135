"""Arrive and stop: a steering function from a moving state to rest on the goal.

The RRT's edges are 0.4 s of constant torque; a node near the goal is usually moving at
about 1 rad/s, and from there no short torque sequence lands *at rest* on the goal.  This
module builds the last part of a plan on purpose instead:

1. **A joint path to rest.**  The actuated joints follow a quintic in the path parameter
   s in [0, 1] from the node's angles a0 and rates (zero acceleration there) to final
   angles a* with zero rate and acceleration, plus a bump ``w b(s)``,
   ``b(s) = 64 s^3 (1 - s)^3`` (value, slope and curvature zero at both ends), that
   bends the path without changing its ends.
2. **The base follows by zero momentum.**  Starting from rest with no external torque
   the angular momentum stays zero, so the base attitude at the end is the path integral
   of ``-(M_1a / M_11) da`` (:func:`ffplanner.core.momentum.attitude_along`): it depends on the
   path's shape only.  a* and w are solved (least squares) so that the end-effector (or
   the joint goal) and, when asked, the base attitude land on the goal, with the bump kept
   small (close to a prior ``w0``: a random prior gives another path, e.g. around an
   obstacle).  The base attitude is changed by bending the joint path: a closed loop in
   joint space turns the base by a net amount.
3. **Timing.**  The duration T is the shortest of a few that keeps the computed torques
   (the DEM's inverse dynamics with the passive first joint) within ``arrive_torque_share``
   of the limits and the rates within the rate bound.
4. **Execution.**  The plan's controls track that motion with computed-torque feedback
   through the DEM (zero-order hold, ``arrive_period`` s per control), then hold the final
   angles until every rate is well under ``max_rate`` (at most ``arrive_settle`` s).

The result is a list of ordinary controls; the caller re-simulates the whole plan and
certifies it like any other.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

import numpy as np

from ffplanner.collision.world import SATWorld
from ffplanner.core.dynamics import passive_inverse_dynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import ik_last_two
from ffplanner.core.momentum import attitude_along, attitude_gradient
from ffplanner.core.tree_ik import tree_ik_from
from ffplanner.planners.rrt.arrive_kernels import compiled_tracking, track_chain
from ffplanner.planners.rrt.lsq import levenberg_marquardt_batched
from ffplanner.plans.controls import Control
from ffplanner.problem.goal import ScenarioGoal
from ffplanner.problem.scenario import Scenario
from ffplanner.problem.tree_goal import leaf_goal_map

__all__ = ["ArrivalSteer", "Arrival", "bend_profile", "track_reference"]

_S = np.linspace(0.0, 1.0, 97)  # path samples (quadrature of the attitude integral)


def bend_profile(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """b(s) = 64 s^3 (1-s)^3 and its first two derivatives (b(1/2) = 1)."""
    u = 1.0 - s
    s2, u2 = s * s, u * u  # (products, not np.power: its loop depends on the CPU)
    b = 64.0 * (s2 * s) * (u2 * u)
    db = 192.0 * s2 * u2 * (u - s)
    ddb = 384.0 * s * u * (u * u - 3.0 * s * u + s * s)
    return b, db, ddb


_B = bend_profile(_S)
#: Gauss-Legendre nodes and weights on [-1, 1] (16 points; the positive half, as
#: ``numpy.polynomial.legendre.leggauss(16)`` gives them), written out: leggauss solves an
#: eigenproblem through LAPACK, whose last bits depend on the CPU
_GL_X_POS = (0.09501250983763744, 0.2816035507792589, 0.45801677765722737, 0.6178762444026438,
             0.755404408355003, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499)
_GL_W_POS = (0.18945061045506864, 0.18260341504492364, 0.16915651939500265,
             0.1495959888165767, 0.12462897125553407, 0.0951585116824926,
             0.062253523938647456, 0.027152459411754176)
_GL_X = np.concatenate([-np.array(_GL_X_POS[::-1]), _GL_X_POS])
_GL_W = np.concatenate([_GL_W_POS[::-1], _GL_W_POS])
#: ... on [0, 1] for the attitude integral of the shape solve
_GS, _GW = 0.5 * (_GL_X + 1.0), 0.5 * _GL_W
_GB = bend_profile(_GS)
#: path samples of the base-attitude band's residual (path constraints only)
_BAND_S = np.linspace(0.0, 1.0, 25)
_BAND_B = bend_profile(_BAND_S)
#: inverse of the quintic's end conditions a(1), a'(1), a''(1) in c3, c4, c5 (exact)
_QUINTIC_INV = np.array([[10.0, -4.0, 0.5], [-15.0, 7.0, -1.0], [6.0, -3.0, 0.5]])


def track_reference(dem, prop, x0: np.ndarray, reference, n_track: int, n_hold: int,
                    steps: int, h: float, limits: np.ndarray, gain: float, settled,
                    references=None, rate_settled: float | None = None
                    ) -> tuple[list[Control], np.ndarray, np.ndarray]:
    """Computed-torque tracking of a joint reference through the DEM dynamics.

    ``reference(t)`` gives the actuated joints' angles [rad], rates [rad/s] and
    accelerations [rad/s^2] at time t [s]; every ``h = steps * dt`` s the torque of the
    DEM's inverse dynamics (passive base) for the reference acceleration plus PD feedback
    (natural frequency ``gain`` [rad/s], critically damped), clipped to ``limits`` [N m],
    is held through ``prop``; ``n_track`` controls follow the reference, then up to
    ``n_hold`` more hold its end until ``settled(x)``.  Returns the controls, the
    trajectory (every step, ``x0`` first) and the final state.

    ``references(ts)`` (the same values at times ``ts`` (K,) [s], each (K, n)) and
    ``rate_settled`` (``settled(x)`` implies every rate <= it [rad/s]) let a chain with
    the built-in propagator run the loop compiled (:mod:`.arrive_kernels`, the same
    states to rounding)."""
    if references is not None and rate_settled is not None and compiled_tracking(prop, dem):
        return _track_compiled(prop, x0, references, n_track, n_hold, steps, h, limits,
                               gain, settled, rate_settled)
    n1 = len(limits) + 1
    kp, kd = gain * gain, 2.0 * gain
    x = np.asarray(x0, dtype=float)
    controls, pieces = [], [x[None]]
    for k in range(n_track + n_hold):
        a_d, da_d, dda_d = reference(k * h)
        acc = dda_d + kd * (da_d - x[n1 + 1:]) + kp * (a_d - x[1:n1])
        tau, _ = passive_inverse_dynamics(dem, x[:n1], x[n1:], acc)
        tau = np.clip(tau, -limits, limits)
        traj = prop.propagate(x, tau[None], steps)[0]
        controls.append(Control(tau=tau, steps=steps))
        pieces.append(traj)
        x = traj[-1]
        if k >= n_track and settled(x):
            break
    return controls, np.concatenate(pieces), x


def _track_compiled(prop, x0, references, n_track, n_hold, steps, h, limits, gain, settled,
                    rate_settled) -> tuple[list[Control], np.ndarray, np.ndarray]:
    """:func:`track_reference` through :func:`.arrive_kernels.track_chain`."""
    K = n_track + n_hold
    a, da, dda = references(np.arange(K) * h)
    ref = np.ascontiguousarray(np.stack([a, da, dda], axis=1), dtype=np.float64)
    x = np.array(x0, dtype=np.float64)
    n = len(limits)
    taus = np.empty((K, n))
    traj = np.empty((1 + K * steps, len(x)))
    traj[0] = x
    k = 0
    while k < K:
        k = track_chain(x, ref, k, n_track, steps, float(prop.dt), prop._code,
                        np.ascontiguousarray(limits, dtype=np.float64), gain * gain,
                        2.0 * gain, float(rate_settled), prop._W, prop._lc, prop._m, prop._I,
                        taus, traj)
        if k > n_track and settled(x):
            break
    prop.steps_propagated += k * steps
    controls = [Control(tau=taus[i].copy(), steps=steps) for i in range(k)]
    return controls, traj[: 1 + k * steps], traj[k * steps].copy()


@dataclass(frozen=True)
class Arrival:
    """A steered arrival: its controls, the motion's duration T [s] and bump w [rad]."""

    controls: list[Control]
    duration: float
    bump: np.ndarray
    final_state: np.ndarray


class ArrivalSteer:
    """The steering function for one scenario (goal, world, limits) and planner options."""

    def __init__(self, scenario: Scenario, world: SATWorld, opts, max_speed: float,
                 propagator=None, goal=None):
        self.sc = scenario
        #: the goal part (a :class:`~.parts.GoalRegion`; default the scenario's)
        self.goal = ScenarioGoal(scenario) if goal is None else goal
        self.dem = scenario.dem
        self.world = world
        self.opts = opts
        self.n1 = scenario.model.n_bodies
        self.n = self.n1 - 1
        self.limits = scenario.model.torque_limits * (1.0 - opts.torque_headroom)
        self.lo = scenario.model.joint_lower
        self.hi = scenario.model.joint_upper
        self.max_speed = max_speed
        self.steps = max(1, int(round(opts.arrive_period / opts.dt)))
        self.h = self.steps * opts.dt
        #: the state propagator (a :class:`~.parts.StatePropagator`; default the DEM's)
        self.prop = (BatchPropagator(self.dem, dt=opts.dt, method=opts.integrator)
                     if propagator is None else propagator)
        #: why tries failed: shape, collision, joint limits, torque, tracking
        self.failures: Counter[str] = Counter()

    # ------------------------------------------------------------------ the path
    @staticmethod
    def _coeffs(a0: np.ndarray, v0: np.ndarray, a1: np.ndarray) -> np.ndarray:
        """c3, c4, c5 (3, ..., n) of a(s) = a0 + v0 s + c3 s^3 + c4 s^4 + c5 s^5 with
        a(1) = a1 and a'(1) = a''(1) = 0 (a''(0) = 0); ``a1`` may be batched (..., n)."""
        D = a1 - a0 - v0
        zero = np.zeros_like(D)
        rhs = np.stack([D, np.broadcast_to(-v0, D.shape), zero])
        return np.einsum("ij,j...->i...", _QUINTIC_INV, rhs)

    def path(self, a0: np.ndarray, v0: np.ndarray, a1: np.ndarray, w: np.ndarray,
             s: np.ndarray = _S, bump=None):
        """Joint angles and their first two s-derivatives along the path, (..., len(s), n)
        for final angles ``a1`` and bumps ``w`` of shape (..., n)."""
        c3, c4, c5 = (c[..., None, :] for c in self._coeffs(a0, v0, a1))
        w = np.asarray(w)[..., None, :]
        b, db, ddb = (x[:, None] for x in (bend_profile(s) if bump is None else bump))
        S = s[:, None]
        S2 = S * S  # powers as products (np.power's loop depends on the CPU)
        S3 = S2 * S
        S4 = S3 * S
        a = a0 + v0 * S + c3 * S3 + c4 * S4 + c5 * (S4 * S) + w * b
        da = v0 + 3 * c3 * S2 + 4 * c4 * S3 + 5 * c5 * S4 + w * db
        dda = 6 * c3 * S + 12 * c4 * S2 + 20 * c5 * S3 + w * ddb
        return a, da, dda

    def _residual(self, Z: np.ndarray, th0: float, a0: np.ndarray, v0: np.ndarray,
                  w0: np.ndarray) -> np.ndarray:
        """Goal residuals (scaled by their tolerances) and the bend prior, rows of Z =
        [a1, w] (B, 2n) -> (B, M)."""
        n = self.n
        a1, w = Z[:, :n], Z[:, n:]
        a, da, _ = self.path(a0, v0, a1, w, s=_GS, bump=_GB)
        # the zero-momentum attitude change, integral of (d theta_1 / d q_a) . a'(s) ds
        th1 = th0 + np.einsum("k,bkj,bkj->b", _GW, attitude_gradient(self.dem, a), da)
        # the injected goal's residual: end-effector(s) or q, and the attitude when asked
        parts = [self.goal.configuration_residual(np.column_stack([th1, a1]))]
        if self.sc.path_attitude is not None:  # path: {base_attitude: [lo, hi]}
            parts.append(self._band_residual(th0, a0, v0, a1, w))
        parts.append(self.opts.arrive_bump_weight * (w - w0))
        return np.hstack(parts)

    def _band_residual(self, th0: float, a0: np.ndarray, v0: np.ndarray, a1: np.ndarray,
                       w: np.ndarray) -> np.ndarray:
        """How far the zero-momentum base attitude leaves the band (shrunk by a fifth of
        its half-width on each side) along the path, at ``_BAND_S``, over a twentieth of
        the half-width: (B, len(_BAND_S)), zero inside."""
        lo, hi = self.sc.path_attitude
        half = 0.5 * (hi - lo)
        a, da, _ = self.path(a0, v0, a1, w, s=_BAND_S, bump=_BAND_B)
        f = np.einsum("bkj,bkj->bk", attitude_gradient(self.dem, a), da)
        inc = 0.5 * (f[:, 1:] + f[:, :-1]) * np.diff(_BAND_S)
        th = th0 + np.concatenate([np.zeros((len(f), 1)), np.cumsum(inc, axis=1)], axis=1)
        out = np.maximum(th - (hi - 0.2 * half), 0.0) + np.maximum((lo + 0.2 * half) - th, 0.0)
        return out / (0.05 * half)

    def _initial_ends(self, q0: np.ndarray) -> list[np.ndarray]:
        """Candidate final angles: the goal angles, or both elbows of the closed-form IK
        with the present first joints and base attitude (the asked one, if any)."""
        g = self.goal.spec
        if g.q is not None:
            return [g.q[1:].copy()]
        if g.points is not None:  # a tree: Newton from here, the base as it is (or asked)
            th = q0[0] if g.base_attitude is None else g.base_attitude
            start = np.concatenate([[th], q0[1:self.n1]])[None]
            q = tree_ik_from(self.sc.model, self.dem, leaf_goal_map(self.sc), start)
            return [q[0, 1:]]
        free = np.tile(q0[: self.n1 - 2], (2, 1))
        if g.base_attitude is not None:
            free[:, 0] = g.base_attitude
        qs, _ = ik_last_two(self.dem, free, g.end_effector, np.array([1.0, -1.0]))
        return [q[1:] for q in qs]

    def shape(self, x0: np.ndarray, T: float, w0: np.ndarray, a1_guess: np.ndarray):
        """Solve the final angles (within the joint limits) and the bend for duration T;
        (a1, w) or None when the goal residual stays above a quarter of its tolerance."""
        n, n1 = self.n, self.n1
        a0, v0 = x0[1:n1], x0[n1 + 1:] * T
        bend = np.full(n, 4.0 * self.opts.arrive_bump + 1.0)
        z, r = levenberg_marquardt_batched(
            lambda Z: self._residual(Z, x0[0], a0, v0, w0), np.concatenate([a1_guess, w0]),
            np.concatenate([self.lo, -bend]), np.concatenate([self.hi, bend]),
            self.opts.arrive_iterations, done=lambda r: np.abs(r[:-n]).max() <= 0.05)
        if not np.all(np.isfinite(z)) or np.abs(r[:-n]).max() > 0.25:
            return None
        return z[:n], z[n:]

    # ------------------------------------------------------------------ timing
    def _torque_ratio(self, x0: np.ndarray, T: float, a1: np.ndarray, w: np.ndarray
                      ) -> tuple[float, float]:
        """Largest |tau| / limit and |rate| along the timed path (zero-momentum base)."""
        n1 = self.n1
        a0, v0 = x0[1:n1], x0[n1 + 1:] * T
        a, da, dda = self.path(a0, v0, a1, w, bump=_B)
        th = attitude_along(self.dem, x0[0], a)
        q = np.column_stack([th, a])
        dqa, ddqa = da / T, dda / T**2
        # base rate from zero momentum, then the inverse dynamics (base acceleration free)
        from ffplanner.core.momentum import base_rate

        dq = np.column_stack([base_rate(self.dem, q, dqa), dqa])
        tau, _ = passive_inverse_dynamics(self.dem, q, dq, ddqa)
        within = np.all((a >= self.lo) & (a <= self.hi))
        ratio = float(np.abs(tau / self.limits).max()) if within else math.inf
        return ratio, float(np.abs(dq).max())

    # ------------------------------------------------------------------ execution
    def _track(self, x0: np.ndarray, T: float, a1: np.ndarray, w: np.ndarray
               ) -> tuple[list[Control], np.ndarray, np.ndarray]:
        """Computed-torque tracking of the timed path, then the hold; controls, the
        trajectory (every step, start included) and the final state."""
        n1, opts = self.n1, self.opts
        a0, v0 = x0[1:n1], x0[n1 + 1:] * T
        g = self.goal.spec
        rate_goal = 0.3 * g.max_rate if g.max_rate is not None else math.inf

        def references(ts: np.ndarray):
            a_d, da_d, dda_d = self.path(a0, v0, a1, w, s=np.minimum(ts / T, 1.0))
            return a_d, da_d / T, dda_d / T**2

        def reference(t: float):
            a_d, da_d, dda_d = references(np.array([t]))
            return a_d[0], da_d[0], dda_d[0]

        def settled(x: np.ndarray) -> bool:
            return bool(np.abs(x[n1:]).max() <= rate_goal and self.goal.report(x).met)

        return track_reference(self.dem, self.prop, x0, reference, int(math.ceil(T / self.h)),
                               int(math.ceil(opts.arrive_settle / self.h)), self.steps,
                               self.h, self.limits, opts.arrive_gain, settled,
                               references=references, rate_settled=rate_goal)

    def steer(self, x0: np.ndarray, rng: np.random.Generator | None = None,
              tries: int = 1) -> Arrival | None:
        """An arrival at rest on the goal from state ``x0``, collision-free in the
        planner's world and within the joint limits and the rate bound, or None.

        The first try bends the path as little as possible; later tries (``rng``)
        start from a random bump prior of up to ``arrive_bump`` rad."""
        opts = self.opts
        for t in range(tries):
            w0 = (np.zeros(self.n) if t == 0 or rng is None
                  else rng.uniform(-opts.arrive_bump, opts.arrive_bump, self.n))
            for a1_guess in self._initial_ends(x0):
                found = self._try(x0, w0, a1_guess)
                if found is not None:
                    return found
        return None

    def _try(self, x0: np.ndarray, w0: np.ndarray, a1_guess: np.ndarray) -> Arrival | None:
        """One path shape: solve it, check its poses, time it, execute it."""
        opts = self.opts
        n1 = self.n1
        T = opts.arrive_min_time
        for attempt in range(6):
            shaped = self.shape(x0, T, w0, a1_guess)
            if shaped is None:
                return self._fail("shape")
            a1, w = shaped
            if attempt == 0 and not self._poses_valid(x0, T, a1, w):
                return self._fail("collision")  # (the cheap check before any timing)
            ratio, speed = self._torque_ratio(x0, T, a1, w)
            if not math.isfinite(ratio):
                return self._fail("joint limits")
            scale = max(ratio / opts.arrive_torque_share, speed / (0.9 * self.max_speed))
            if scale <= 1.0:
                break
            T *= 1.1 * math.sqrt(scale)
            a1_guess = a1
        else:
            return self._fail("torque")
        if not self._poses_valid(x0, T, a1, w):
            return self._fail("collision")
        controls, traj, x = self._track(x0, T, a1, w)
        if not self.goal.report(x).met:
            return self._fail("tracking")
        if not np.all(self.world.valid(traj[:, :n1])) or np.abs(traj[:, n1:]).max() > \
                self.max_speed:
            return self._fail("collision")
        return Arrival(controls=controls, duration=T, bump=w, final_state=x)

    def _poses_valid(self, x0: np.ndarray, T: float, a1: np.ndarray, w: np.ndarray) -> bool:
        """The geometric path's poses (zero-momentum base) are valid: limits, collisions."""
        n1 = self.n1
        a, _, _ = self.path(x0[1:n1], x0[n1 + 1:] * T, a1, w, bump=_B)
        Q = np.column_stack([attitude_along(self.dem, x0[0], a), a])
        return bool(np.all(self.world.valid(Q)))

    def _fail(self, why: str) -> None:
        self.failures[why] += 1
        return None
