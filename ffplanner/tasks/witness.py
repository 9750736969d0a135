"""The witness of a random task: a smooth rest-to-rest motion, replayed open-loop.

The actuated joints follow, in normalised time ``s = t / T`` in [0, 1],

    q_a(s) = q_0 + (q_f - q_0) p(s) + (q_via - (q_0 + q_f) / 2) b(s)

with ``p(s) = 10 s^3 - 15 s^4 + 6 s^5`` (the minimum-jerk quintic) and the bump
``b(s) = 64 s^3 (1 - s)^3`` (that of :mod:`ffplanner.planners.rrt.arrive`): zero rates and
accelerations at both ends, and ``q_a(1/2) = q_via``, so the path bends away from the
straight joint-space line through a via point.
The base attitude follows from zero angular momentum (:mod:`ffplanner.core.momentum`).  The
actuated torques come from the DEM inverse dynamics with the passive first joint free
(:func:`ffplanner.core.dynamics.passive_inverse_dynamics`); they scale exactly as ``1 / T^2``
(the path's shape fixed), so ``T`` is chosen for the largest torque to be a given share
of its limit.

The smooth torques are averaged over controls of ``control_s`` seconds (3-point
Gauss-Legendre), the controls replayed with the planner's integrator (RK4 at ``dt``,
:class:`~ffplanner.core.integrators.BatchPropagator`), and the last few of them corrected by
bounded least squares so that the replay ends at rest on the final joint angles: what is
replayed is what is written, and the goal is defined from where the replay ends.

Units: angles [rad] (relative joint angles, base attitude first), rates [rad/s],
torques [N m], times [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.collision.world import SATWorld
from ffplanner.model.dem import DEMParameters
from ffplanner.core.dynamics import passive_inverse_dynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector
from ffplanner.model.loading import ArmModel
from ffplanner.core.momentum import attitude_along, base_rate
from ffplanner.planners.rrt.arrive import bend_profile  # b(s) = 64 s^3 (1 - s)^3, b', b''
from ffplanner.planners.rrt.lsq import least_squares_batched
from ffplanner.problem.options import DEFAULTS
from ffplanner.plans.controls import Control, as_arrays, propagate_controls

__all__ = ["JointPath", "Witness", "WitnessOptions", "sample_path", "duration_for",
           "smooth_motion", "smooth_configurations", "discretise", "replay", "settle",
           "build_witness"]

_GAUSS_NODES = np.array([0.5 - math.sqrt(15) / 10, 0.5, 0.5 + math.sqrt(15) / 10])
_GAUSS_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 18.0


@dataclass(frozen=True)
class WitnessOptions:
    """How witnesses are made (SI units)."""

    dt: float = DEFAULTS.dt  # s, integration step of the replay (the planner's default)
    control_s: float = 0.05  # s, duration of one piecewise-constant control
    torque_share: float = 0.5  # largest smooth torque as a share of its limit
    rest_share: float = 0.5  # the replay must end with every rate <= this x max_rate
    max_rate: float = 0.01  # rad/s, the goal's rest bound
    settle_controls: int = 6  # how many last controls the rest correction may change
    settle_iterations: int = 30  # Jacobian evaluations of that least squares
    limit_margin: float = 0.05  # share of each joint's range kept free at both limits
    min_travel: float = 0.8  # rad: the largest joint moves at least this far
    min_detour: float = 0.6  # rad: the via point is this far (max norm) from the midpoint
    min_ee_travel: float = 0.10  # m: the end-effector moves at least this far
    max_speed: float = 2.0  # rad/s, the planner's joint-rate bound
    speed_share: float = 0.75  # the smooth motion's largest rate as a share of max_speed
    path_samples: int = 401  # samples of s for the path checks and the duration
    max_tries: int = 2000  # random draws before giving up


@dataclass(frozen=True)
class JointPath:
    """The actuated joints' path q_a(s) [rad], s in [0, 1] (see the module docstring)."""

    start: np.ndarray  # (n,) rad
    end: np.ndarray  # (n,) rad
    via: np.ndarray  # (n,) rad, reached at s = 1/2

    def evaluate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``q_a``, ``dq_a/ds``, ``d^2q_a/ds^2`` at normalised times ``s``, each (len(s), n)."""
        s = np.asarray(s, dtype=float)
        b, db, ddb = (v[:, None] for v in bend_profile(s))
        s = s[:, None]
        p = s**3 * (10 - 15 * s + 6 * s**2)
        dp = 30 * s**2 * (1 - s) ** 2
        ddp = 60 * s * (1 - s) * (1 - 2 * s)
        D = self.end - self.start
        d = self.via - 0.5 * (self.start + self.end)
        return self.start + D * p + d * b, D * dp + d * db, D * ddp + d * ddb


def smooth_motion(dem: DEMParameters, path: JointPath, duration: float, t: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Torques (len(t), n) [N m] and DEM rates (len(t), n+1) [rad/s] of the smooth motion
    at times ``t`` [s], the base reacting with zero angular momentum.

    The base attitude itself is not needed: the DEM's M and h do not depend on theta_1.
    """
    qa, dqa, ddqa = path.evaluate(np.asarray(t, dtype=float) / duration)
    dqa, ddqa = dqa / duration, ddqa / duration**2
    q = np.concatenate([np.zeros((len(qa), 1)), qa], axis=1)
    dq = np.concatenate([base_rate(dem, q, dqa)[:, None], dqa], axis=1)
    tau, _ = passive_inverse_dynamics(dem, q, dq, ddqa)
    return tau, dq


def duration_for(dem: DEMParameters, path: JointPath, limits: np.ndarray,
                 opts: WitnessOptions) -> float:
    """The shortest duration [s], a whole number of controls, with every smooth torque at
    most ``torque_share`` of its limit and every rate at most ``speed_share`` of
    ``max_speed`` (along a fixed path torques scale as 1 / T^2, rates as 1 / T)."""
    s = np.linspace(0.0, 1.0, opts.path_samples)
    tau1, rate1 = smooth_motion(dem, path, 1.0, s)
    T = max(math.sqrt(float(np.max(np.abs(tau1) / limits)) / opts.torque_share),
            float(np.max(np.abs(rate1))) / (opts.speed_share * opts.max_speed))
    return round(max(1, math.ceil(T / opts.control_s - 1e-9)) * opts.control_s, 9)


def discretise(dem: DEMParameters, path: JointPath, duration: float, opts: WitnessOptions
               ) -> list[Control]:
    """Piecewise-constant controls: the smooth torque averaged over each control."""
    N = int(round(duration / opts.control_s))
    steps = int(round(opts.control_s / opts.dt))
    t = ((np.arange(N)[:, None] + _GAUSS_NODES[None]) * opts.control_s).ravel()
    tau, _ = smooth_motion(dem, path, duration, t)
    avg = np.einsum("kgj,g->kj", tau.reshape(N, 3, -1), _GAUSS_WEIGHTS)
    return [Control(tau=avg[k], steps=steps) for k in range(N)]


def replay(prop: BatchPropagator, x0: np.ndarray, controls: list[Control]
           ) -> tuple[np.ndarray, np.ndarray]:
    """Every integration step from ``x0`` (the start included) and the state after each
    control: shapes (steps + 1, 2(n+1)) and (len(controls), 2(n+1))."""
    taus, steps = as_arrays(controls, prop.dem.n_joints - 1)
    trajectory = propagate_controls(prop, x0, taus, steps)
    return trajectory, trajectory[np.cumsum(steps)]


def settle(prop: BatchPropagator, x0: np.ndarray, controls: list[Control], end_q: np.ndarray,
           limits: np.ndarray, opts: WitnessOptions) -> list[Control]:
    """Correct the last ``settle_controls`` torques (within the limits) so that the replay
    from ``x0`` ends at rest (every DEM rate zero) on the actuated angles ``end_q``."""
    K = min(opts.settle_controls, len(controls))
    head, tail = controls[:-K], controls[-K:]
    _, states = replay(prop, x0, head) if head else (None, np.asarray(x0)[None])
    xs = states[-1]
    n = len(limits)
    n1 = n + 1
    steps = [c.steps for c in tail]

    def residual(U: np.ndarray) -> np.ndarray:  # (B, K n) -> (B, 2 n + 1)
        X = np.broadcast_to(xs, (U.shape[0], len(xs))).copy()
        for k in range(K):
            X = prop.propagate(X, U[:, k * n:(k + 1) * n], steps[k])[:, -1]
        return np.concatenate([X[:, n1:], X[:, 1:n1] - end_q], axis=1)

    u0 = np.concatenate([c.tau for c in tail])
    u, _ = least_squares_batched(residual, u0, np.tile(limits, K), opts.settle_iterations)
    return head + [Control(tau=u[k * n:(k + 1) * n].copy(), steps=steps[k]) for k in range(K)]


def _path_ok(model: ArmModel, dem: DEMParameters, free: SATWorld, theta1: float,
             path: JointPath, opts: WitnessOptions) -> bool:
    """Inside the shrunk joint limits and free of self-collision all along."""
    lo, hi = model.joint_lower, model.joint_upper
    pad = opts.limit_margin * (hi - lo) * 0.5
    qa, _, _ = path.evaluate(np.linspace(0.0, 1.0, opts.path_samples))
    if np.any(qa < lo + pad) or np.any(qa > hi - pad):
        return False
    q = smooth_configurations(dem, theta1, path, opts.path_samples)
    if not np.all(free.valid(q)):
        return False
    ee = end_effector(dem, q[[0, -1]])
    return bool(np.hypot(*(ee[1] - ee[0])) >= opts.min_ee_travel)


def sample_path(rng: np.random.Generator, model: ArmModel, dem: DEMParameters,
                opts: WitnessOptions, decimals: int = 4) -> tuple[float, JointPath]:
    """A random start base attitude [rad] and joint path: start, end and via point drawn
    uniformly inside the joint limits (``limit_margin`` kept free), rounded to ``decimals``,
    with enough travel and detour, within the limits and free of self-collision all along."""
    lo, hi = model.joint_lower, model.joint_upper
    pad = opts.limit_margin * (hi - lo) * 0.5
    free = make_sat_world(model, dem, [])
    for _ in range(opts.max_tries):
        theta1 = round(float(rng.uniform(-math.pi, math.pi)), decimals)
        a, b, v = (np.round(rng.uniform(lo + pad, hi - pad), decimals) for _ in range(3))
        path = JointPath(start=a, end=b, via=v)
        if np.abs(b - a).max() < opts.min_travel:
            continue
        if np.abs(v - 0.5 * (a + b)).max() < opts.min_detour:
            continue
        if _path_ok(model, dem, free, theta1, path, opts):
            return theta1, path
    raise RuntimeError(f"no valid witness path in {opts.max_tries} draws")


@dataclass
class Witness:
    """A rest-to-rest motion replayed open-loop, and its smooth origin."""

    start_state: np.ndarray  # (2(n+1),) at rest
    controls: list[Control]
    trajectory: np.ndarray  # (steps + 1, 2(n+1)) the RK4 replay, every step
    states: np.ndarray  # (len(controls), 2(n+1)) state after each control
    path: JointPath
    duration: float  # s
    dt: float  # s
    torque_limits: np.ndarray  # (n,) N m

    @property
    def final_state(self) -> np.ndarray:
        return self.trajectory[-1]

    @property
    def taus(self) -> np.ndarray:
        """Torque of every integration step (steps, n) [N m]."""
        return np.repeat(np.array([c.tau for c in self.controls]),
                         [c.steps for c in self.controls], axis=0)

    @property
    def torque_share(self) -> float:
        """Largest control torque as a share of its limit."""
        return float(np.max(np.abs([c.tau for c in self.controls]) / self.torque_limits))


def smooth_configurations(dem: DEMParameters, theta1: float, path: JointPath, samples: int
                          ) -> np.ndarray:
    """Configurations (samples, n+1) [rad] along the smooth path, the base reacting."""
    qa, _, _ = path.evaluate(np.linspace(0.0, 1.0, samples))
    return np.concatenate([attitude_along(dem, theta1, qa)[:, None], qa], axis=1)


def build_witness(model: ArmModel, dem: DEMParameters, theta1: float, path: JointPath,
                  opts: WitnessOptions | None = None) -> Witness | None:
    """Time the path, discretise it and settle the replay at rest; None when the replay
    leaves the joint limits, collides with itself, exceeds ``max_speed`` or does not end
    with every rate at most ``rest_share * max_rate``."""
    opts = opts or WitnessOptions()
    prop = BatchPropagator(dem, dt=opts.dt, method="rk4")
    limits = model.torque_limits
    n1 = model.n_bodies
    T = duration_for(dem, path, limits, opts)
    x0 = np.concatenate([[theta1], path.start, np.zeros(n1)])
    controls = settle(prop, x0, discretise(dem, path, T, opts), path.end, limits, opts)
    traj, states = replay(prop, x0, controls)
    rest = np.abs(traj[-1, n1:]).max() <= opts.rest_share * opts.max_rate
    fast = np.abs(traj[:, n1:]).max() > opts.max_speed
    if not rest or fast or not np.all(make_sat_world(model, dem, []).valid(traj[:, :n1])):
        return None
    return Witness(start_state=x0, controls=controls, trajectory=traj, states=states,
                   path=path, duration=T, dt=opts.dt, torque_limits=limits)
