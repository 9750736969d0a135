"""The nominal reference a controller follows, and rest-to-rest plans from a smooth path.

* :class:`Reference` — a solved ``ffplanner.plan/1`` plan re-simulated on the NOMINAL model
  on the simulation grid (RK4, step ``dt``, 1 ms by default), cut into controller ticks
  (``period``, 10 ms by default), then extended by a settle window in which the reference is
  the plan's final configuration held at rest with zero feed-forward torque;
* :class:`HarmonicPath` and :func:`rest_to_rest_plan` — a plan built without the planner:
  a smooth actuated-joint path timed by a minimum-jerk profile (zero rate and acceleration
  at both ends), its torques from the nominal DEM's inverse dynamics with the base free
  (zero angular momentum), sampled at the middle of each control period.

States are DEM states ``[q, dq]``: relative angles [rad] with the base attitude first, and
their rates [rad/s]; torques are the actuated joints' [N m]; times in seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ffplanner.core.dynamics import passive_inverse_dynamics
from ffplanner.core.momentum import base_rate
from ffplanner.errors import InputError
from ffplanner.plans.plan import Control, Plan, PlanLike
from ffplanner.plans.rollout import rollout
from ffplanner.problem.scenario import Scenario

__all__ = ["Reference", "make_reference", "HarmonicPath", "min_jerk",
           "rest_to_rest_plan", "DEFAULT_PERIOD", "DEFAULT_DT", "DEFAULT_SETTLE"]

DEFAULT_PERIOD = 0.01  # s, controller period
DEFAULT_DT = 0.001  # s, simulation step (RK4)
DEFAULT_SETTLE = 2.0  # s, settle window after the plan (goals at rest)


def _multiple(value: float, unit: float, what: str, field_name: str) -> int:
    """``value / unit`` as an integer >= 1, or an InputError naming ``field_name``."""
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"must be finite and > 0 (got {value!r})", field=field_name)
    k = round(value / unit)
    if k < 1 or abs(k * unit - value) > 1e-9 * max(1.0, value):
        raise InputError(f"{what} {value:g} s is not a whole multiple of {unit:g} s",
                         field=field_name)
    return int(k)


@dataclass
class Reference:
    """A plan on the simulation grid, nominal model, with the settle window appended.

    ``x[j]`` is the nominal state after ``j`` simulation steps (``x[0]`` the start), ``u[j]``
    the feed-forward torque over step ``j``; ``tick_starts[k]`` the first step of
    controller tick ``k``.  After ``plan_steps`` steps the reference is the plan's final
    configuration at rest, ``u = 0``.  ``segments`` are the pieces of constant feed-forward
    inside a tick: ``(first step, end step, tick)``.
    """

    scenario: Scenario = field(repr=False)  # the nominal scenario of the plan
    plan: Plan = field(repr=False)
    dt: float  # s, simulation step
    period: float  # s, controller period
    settle: float  # s, settle window (0 for fly-through goals)
    plan_steps: int
    x: np.ndarray = field(repr=False)  # (J + 1, 2(n+1))
    u: np.ndarray = field(repr=False)  # (J, n)
    tick_starts: np.ndarray = field(repr=False)  # (ticks,)
    segments: list[tuple[int, int, int]] = field(repr=False)

    @property
    def steps(self) -> int:
        """Simulation steps in all, settle window included."""
        return len(self.u)

    @property
    def duration(self) -> float:
        """Seconds of the plan (without the settle window)."""
        return self.plan_steps * self.dt

    @property
    def ticks(self) -> int:
        return len(self.tick_starts)

    @property
    def at_rest(self) -> bool:
        """The goal asks to arrive at rest (success is judged after the settle window)."""
        return self.scenario.goal.at_rest

    @property
    def torque_limits(self) -> np.ndarray:
        return self.scenario.model.torque_limits

    @property
    def plan_torque_share(self) -> float:
        """Largest share of a torque limit the plan's feed-forward uses (1 - headroom)."""
        if self.plan_steps == 0:
            return 0.0
        return float(np.max(np.abs(self.u[: self.plan_steps]) / self.torque_limits))


def make_reference(plan: PlanLike, settle: float | None = None,
                   period: float = DEFAULT_PERIOD, dt: float | None = None) -> Reference:
    """The :class:`Reference` of a solved plan (a plan file, its parsed JSON, a Plan).

    ``dt`` is the simulation step (default: 1 ms, or the plan's step if shorter); the plan's
    step and ``period`` must be whole multiples of it.  ``settle`` [s] (default
    :data:`DEFAULT_SETTLE`) is the window after the plan in which the controller holds the
    final configuration; goals without ``max_rate`` (fly-through) have none.  Malformed or
    failed plans raise InputError naming the file and the field.
    """
    pf = Plan.coerce(plan)
    if pf.status != "solved":
        raise InputError(f"the plan is {pf.status!r}, not 'solved': nothing to execute",
                         source=pf.source, field="status")
    if pf.total_steps == 0:
        raise InputError("the plan has no motion", source=pf.source, field="controls")
    scenario = pf.scenario
    n1 = scenario.model.n_bodies
    sim_dt = min(DEFAULT_DT, pf.dt) if dt is None else float(dt)
    ratio = _multiple(pf.dt, sim_dt, "the plan's step", "dt")
    per_tick = _multiple(period, sim_dt, "the controller period", "period")
    if settle is None:
        settle = DEFAULT_SETTLE
    if not math.isfinite(settle) or settle < 0:
        raise InputError(f"must be finite and >= 0 (got {settle!r})", field="settle")
    if not scenario.goal.at_rest:
        settle = 0.0  # a fly-through goal is judged when the plan ends
    settle_steps = round(settle / sim_dt)

    steps = pf.steps * ratio
    X = rollout(scenario.dem, pf.start_state, pf.taus, steps, sim_dt, "rk4")
    plan_steps = len(X) - 1
    rest = np.concatenate([X[-1, :n1], np.zeros(n1)])
    X = np.concatenate([X, np.broadcast_to(rest, (settle_steps, 2 * n1))], axis=0)
    U = np.concatenate([np.repeat(pf.taus.reshape(-1, n1 - 1), steps, axis=0),
                        np.zeros((settle_steps, n1 - 1))], axis=0)
    J = len(U)
    starts = np.arange(0, J, per_tick)
    segments = []
    for k, a in enumerate(starts):
        b = min(a + per_tick, J)
        cut = a
        for j in range(a + 1, b + 1):  # split where the feed-forward changes
            if j == b or np.any(U[j] != U[j - 1]):
                segments.append((int(cut), int(j), k))
                cut = j
    return Reference(scenario=scenario, plan=pf, dt=sim_dt, period=per_tick * sim_dt,
                     settle=settle_steps * sim_dt, plan_steps=plan_steps, x=X,
                     u=np.ascontiguousarray(U), tick_starts=starts, segments=segments)


# ----------------------------------------------------------------------------- plans from paths


def min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] and its first
    two derivatives in tau (zero rate and acceleration at both ends)."""
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    s = t**3 * (10 - 15 * t + 6 * t * t)
    ds = 30 * t * t * (1 - t) ** 2
    dds = 60 * t * (1 - t) * (1 - 2 * t)
    return s, ds, dds


@dataclass(frozen=True)
class HarmonicPath:
    """An actuated-joint path ``q_a(s) = start + s (end - start) + sum_k c_k sin(k pi s)``,
    ``s`` in [0, 1]: relative joint angles [rad], ``coeffs`` of shape (K, n)."""

    start: np.ndarray
    end: np.ndarray
    coeffs: np.ndarray

    def evaluate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``q_a``, ``dq_a/ds`` and ``d^2 q_a/ds^2`` at ``s`` (S,), each (S, n)."""
        s = np.asarray(s, dtype=float)[:, None]
        c = np.atleast_2d(np.asarray(self.coeffs, dtype=float))
        k = np.pi * np.arange(1, len(c) + 1)
        d = np.asarray(self.end, dtype=float) - np.asarray(self.start, dtype=float)
        q = self.start + s * d + np.sin(s * k) @ c
        dq = d + (np.cos(s * k) * k) @ c
        ddq = -(np.sin(s * k) * k * k) @ c
        return q, dq, ddq


def rest_to_rest_plan(scenario: Scenario, path: HarmonicPath, duration: float,
                      dt: float = DEFAULT_DT, period: float = DEFAULT_PERIOD) -> Plan:
    """A rest-to-rest plan along ``path`` in ``duration`` seconds, without the planner.

    The path must start at the scenario's start joint angles (the start at rest).  Each
    control holds, for ``period`` seconds, the torque the nominal DEM needs at the middle
    of the period (computed torque, base free); the plan is then re-simulated with RK4 at
    ``dt`` and checked like a planner's (collision at every step, goal, rest); ``status``
    is ``solved`` only if it passes.  Raises InputError if a torque exceeds its limit.
    """
    from ffplanner.collision.world import SATWorld
    from ffplanner.plans.checks import goal_report, resimulate

    if not np.allclose(path.start, scenario.start_q[1:], atol=1e-12):
        raise InputError("the path must start at the scenario's start joint angles",
                         field="path.start")
    if scenario.start_dq is not None and np.any(scenario.start_dq != 0):
        raise InputError("the scenario must start at rest", field="start.dq")
    per = _multiple(period, dt, "the control period", "period")
    count = _multiple(duration, per * dt, "the duration", "duration")
    t = (np.arange(count) + 0.5) * per * dt
    s, ds, dds = min_jerk(t / duration)
    qa, dqa_s, ddqa_s = path.evaluate(s)
    dqa = dqa_s * (ds / duration)[:, None]
    ddqa = ddqa_s * (ds / duration)[:, None] ** 2 + dqa_s * (dds / duration**2)[:, None]
    q = np.concatenate([np.zeros((count, 1)), qa], axis=1)
    dq = np.concatenate([base_rate(scenario.dem, q, dqa)[:, None], dqa], axis=1)
    tau, _ = passive_inverse_dynamics(scenario.dem, q, dq, ddqa)
    share = np.abs(tau) / scenario.model.torque_limits
    if share.max() > 1.0:
        raise InputError(f"peak torque {share.max():.2f} x its limit: make the duration "
                         f"longer than {duration:g} s", field="duration")
    controls = [Control(tau=row.copy(), steps=per) for row in tau]
    world = SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons)
    sim = resimulate(scenario, world, controls, dt, "rk4")
    report = goal_report(scenario, sim.trajectory[-1])
    checks = {**sim.checks(world), **report.checks(), "reached_goal": report.met,
              "peak_torque_share": float(share.max())}
    solved = sim.valid and report.met
    return Plan(
        status="solved" if solved else "failed", scenario=scenario, integrator="rk4",
        dt=dt, start_state=scenario.start_state, controls=controls, states=sim.states,
        stats={"source": "rest_to_rest_plan"}, checks=checks,
        options={"duration": duration, "period": per * dt,
                 "path": {"start": [float(v) for v in path.start],
                          "end": [float(v) for v in path.end],
                          "coeffs": np.atleast_2d(path.coeffs).tolist()}},
        message="" if solved else "; ".join(report.missed() or ["collision"]))
