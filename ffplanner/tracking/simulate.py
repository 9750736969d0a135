"""One trial: a controller flying a plan on a perturbed robot, and its trial file.

The real robot is the DEM of the perturbed model (:mod:`.perturbation`), integrated with
RK4 at the reference's step (1 ms by default) under piecewise-constant torques: at each
controller tick the controller reads the true state (perfect sensing) and returns its
correction; the command ``u_ff + correction + noise`` is saturated at the torque limits
and held over the tick (split where the plan's feed-forward changes inside a tick).

A trial **succeeds** when the motion is collision-free (obstacles, self-collision, joint
limits; theta_1 inside the path band when the scenario has one) at every simulation step up
to the judgement time and every goal condition holds
then (:func:`ffplanner.plans.checks.goal_report`): the end-effector within the
tolerance, and for goals at rest every DEM rate within ``max_rate`` (and the base attitude
if asked).  Goals at rest are judged at the end of the settle window, fly-through goals
(no ``max_rate``) on the position only when the plan ends.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.collision.world import min_clearance
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector
from ffplanner.output import finite_or_none
from ffplanner.plans.band import BandWorld
from ffplanner.plans.checks import GoalReport, goal_report
from ffplanner.plans.plan import Control, Plan, PlanLike
from ffplanner.problem.scenario import Scenario
from ffplanner.tracking.controllers import Controller
from ffplanner.tracking.make import make_controller
from ffplanner.tracking.perturbation import Perturbation, true_scenario
from ffplanner.tracking.reference import DEFAULT_PERIOD, Reference, make_reference

__all__ = ["Trial", "simulate_trial", "track", "trial_outcome"]

log = logging.getLogger(__name__)

#: a torque this close to its limit counts as saturated [N m]
SATURATION_TOL = 1e-12


@dataclass
class Trial:
    """The outcome of one trial (the real robot's frame: origin at its true CoM)."""

    controller: dict[str, Any]
    perturbation: Perturbation
    scenario: Scenario  # the real robot's scenario (perturbed model, shifted world)
    offset: np.ndarray  # m: world point p of the plan is at p + offset here
    dt: float
    trajectory: np.ndarray  # (J + 1, 2(n+1)) true state at every simulation step
    controls: list[Control]  # the torques actually applied
    judged_step: int  # the step whose state the goal is judged on
    report: GoalReport
    collision_free: bool
    first_collision_s: float | None
    min_clearance: float  # m, 0 if it collided
    peak_torque_share: float  # largest |applied torque| / limit
    saturated_share: float  # share of the applied controls with a joint at its limit
    settle: float

    @property
    def success(self) -> bool:
        return self.collision_free and self.report.met

    @property
    def final_error(self) -> float:
        """Goal error at the judgement time [m] (end-effector goals) or [rad]."""
        return self.report.goal_error

    def end_effector_world(self, stride: int = 1) -> np.ndarray:
        """End-effector path (K, 2) [m] in the plan's (world) frame, every ``stride`` steps."""
        n1 = self.scenario.model.n_bodies
        return end_effector(self.scenario.dem, self.trajectory[::stride, :n1]) - self.offset

    def to_plan(self, source: str = "") -> dict[str, Any]:
        """The trial as an ``ffplanner.plan/1`` dict: the real robot's scenario, the true
        start, the applied torques; ``status`` solved iff the trial succeeded."""
        ends = np.cumsum([c.steps for c in self.controls])
        checks = {**self.report.checks(), "reached_goal": self.report.met,
                  "collision_free": self.collision_free,
                  "min_clearance_m": finite_or_none(self.min_clearance), "resimulated": True,
                  "judged_at_s": self.judged_step * self.dt}
        result = Plan(
            status="solved" if self.success else "failed", scenario=self.scenario,
            integrator="rk4", dt=self.dt, start_state=self.trajectory[0],
            controls=self.controls, states=self.trajectory[ends], checks=checks,
            message="" if self.success else "; ".join(self._missed()))
        d = result.to_dict(include_trees=False)
        d["tracking"] = {
            "plan": source, "controller": self.controller,
            "perturbation": self.perturbation.to_dict(),
            "world_offset_m": [float(v) for v in self.offset], "settle_s": self.settle,
            "success": self.success, "peak_torque_share": self.peak_torque_share,
            "saturated_share": self.saturated_share,
            "first_collision_s": self.first_collision_s,
        }
        return d

    def _missed(self) -> list[str]:
        out = [] if self.collision_free else [f"{self._what_failed()} at "
                                              f"{self.first_collision_s:.3f} s"]
        return out + self.report.missed()

    def _what_failed(self) -> str:
        """"collision", or the path band left (theta_1 outside it at the first bad step)."""
        band = self.scenario.path_attitude
        if band is not None:
            th = self.trajectory[round(self.first_collision_s / self.dt), 0]
            if not band[0] <= th <= band[1]:
                return f"base attitude {th:.4f} rad outside the band [{band[0]:g}, {band[1]:g}]"
        return "collision"


def trial_outcome(scenario: Scenario, trajectory: np.ndarray, judged_step: int, dt: float
                  ) -> tuple[GoalReport, bool, float | None, float]:
    """Goal report at ``judged_step``, collision-freedom and clearance [m] up to it, with
    every simulation step checked (obstacles, self-collision, joint limits)."""
    n1 = scenario.model.n_bodies
    world = make_sat_world(scenario.model, scenario.dem, scenario.obstacle_polygons)
    if scenario.path_attitude is not None:  # path: {base_attitude: [lo, hi]} at every step
        world = BandWorld(world, scenario.path_attitude, margin=0.0)
    Q = trajectory[: judged_step + 1, :n1]
    ok = world.valid(Q)
    bad = np.flatnonzero(~ok)
    first = float(bad[0] * dt) if bad.size else None
    clearance = min_clearance(world, Q) if not bad.size else 0.0
    return goal_report(scenario, trajectory[judged_step]), not bad.size, first, clearance


def simulate_trial(controller: Controller, perturbation: Perturbation | None = None) -> Trial:
    """Fly ``controller``'s reference on the robot of ``perturbation`` (None: nominal)."""
    ref: Reference = controller.reference
    nominal = ref.scenario
    n1 = nominal.model.n_bodies
    p = Perturbation.none(n1) if perturbation is None else perturbation
    sc, offset = true_scenario(nominal, ref.x[0], p)
    prop = BatchPropagator(sc.dem, dt=ref.dt, method="rk4")
    limits = sc.model.torque_limits
    noise_rng = np.random.default_rng(p.noise_seed)
    traj = np.empty((ref.steps + 1, 2 * n1))
    x = sc.start_state
    traj[0] = x
    controls: list[Control] = []
    tick = -1
    delta = noise = 0.0
    saturated = 0
    for a, b, k in ref.segments:
        if k != tick:
            tick = k
            delta = controller.correction(k, x)
            if p.torque_noise > 0:
                noise = p.torque_noise * noise_rng.standard_normal(n1 - 1)
        u = np.clip(ref.u[a] + delta + noise, -limits, limits)
        saturated += bool(np.any(np.abs(u) >= limits - SATURATION_TOL))
        seg = prop.propagate(x, u[None], b - a)[0]
        traj[a + 1: b + 1] = seg
        x = seg[-1]
        controls.append(Control(tau=u, steps=b - a))
    judged = ref.steps if ref.at_rest else ref.plan_steps
    report, free, first, clearance = trial_outcome(sc, traj, judged, ref.dt)
    peak = max(float(np.max(np.abs(c.tau) / limits)) for c in controls)
    return Trial(controller=controller.describe(), perturbation=p, scenario=sc, offset=offset,
                 dt=ref.dt, trajectory=traj, controls=controls, judged_step=judged,
                 report=report, collision_free=free, first_collision_s=first,
                 min_clearance=clearance, peak_torque_share=peak,
                 saturated_share=saturated / len(controls), settle=ref.settle)


def track(plan: PlanLike,
          perturbation: Perturbation | None = None,
          controller: str | Controller = "open-loop", *, settle: float | None = None,
          period: float = DEFAULT_PERIOD, dt: float | None = None,
          **controller_options: Any) -> Trial:
    """Fly ``plan`` with ``controller`` on the robot of ``perturbation`` (one trial of
    ``ffplanner track``).

    ``plan`` is a plan file, a :class:`Plan` or a plan dict (solved); ``controller``
    a name (``open-loop``, ``pd``, ``ddp``, built with ``controller_options``) or a
    :class:`Controller` already built for this plan (then ``settle``, ``period`` and ``dt``
    are its reference's).  ``perturbation`` None runs the nominal robot.
    """
    if isinstance(controller, Controller):
        return simulate_trial(controller, perturbation)
    ref = make_reference(plan, settle=settle, period=period, dt=dt)
    return simulate_trial(make_controller(controller, ref, **controller_options), perturbation)
