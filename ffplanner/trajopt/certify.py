"""The certificate a refined plan must hold, exactly as a planned one.

A torque sequence is valid when its forward re-simulation at the plan's ``dt`` with the
plan's integrator

* meets every goal condition at the final state (:func:`~ffplanner.plans.checks.goal_report`),
* stays within the joint limits and the joint-rate bound and is collision-free at every step
  against the obstacles grown by the planner's ``clearance`` (self-collision included),
* keeps every torque within its limit,
* passes the DOP853 re-simulation in the true world with a continuous-time clearance
  certificate of at least the planner's ``clearance`` (and > 0)
  (:func:`~ffplanner.plans.checks.continuous_check`, which runs
  :func:`ffplanner.collision.certificate.certify_clearance`: ``certified_clearance_m``),

the very checks a solved plan of the planner passes: :func:`certify` runs
:func:`ffplanner.plans.verify.verify_plan`, as the planner and the OMPL baselines do.

``kinds`` says what failed, so the driver knows what to tighten: ``goal``, ``collision``
(including a non-positive clearance certificate), ``margin`` (a certificate below the
``clearance``), ``limits`` (joint limits or rate bound),
``torque``, ``continuous``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ffplanner.collision.world import SATWorld
from ffplanner.planners.parts import planning_worlds
from ffplanner.plans.plan import Control
from ffplanner.plans.verify import verify_plan
from ffplanner.problem.scenario import Scenario

__all__ = ["Certificate", "certify"]


@dataclass
class Certificate:
    """Outcome of :func:`certify`: ``ok`` only if every condition holds."""

    ok: bool
    checks: dict
    reasons: list[str] = field(default_factory=list)  # one line per failed condition
    kinds: set[str] = field(default_factory=set)
    states: np.ndarray | None = None  # state after each control
    trajectory: np.ndarray | None = None  # every step, the start included


def _step_failure(scenario: Scenario, world: SATWorld, x: np.ndarray, max_speed: float
                  ) -> tuple[str, str]:
    n1 = scenario.model.n_bodies
    if not world.within_limits(x[:n1]):
        return "limits", "joint limit exceeded"
    if hasattr(world, "in_band") and not world.in_band(x[:n1]):
        return "limits", f"base attitude {x[0]:.4f} rad outside the path band"
    if np.abs(x[n1:]).max() > max_speed:
        return "limits", f"joint rate {np.abs(x[n1:]).max():.3g} rad/s > {max_speed:g}"
    return "collision", "collision"


def certify(scenario: Scenario, controls: list[Control], dt: float, integrator: str,
            clearance: float, max_speed: float, start_state: np.ndarray | None = None,
            continuous: bool = True, limit_margin: float = 0.0) -> Certificate:
    """Check ``controls`` as the planner checks a solved plan (see the module);
    ``limit_margin`` [rad]: the joints kept that far inside their limits."""
    world, true_world = planning_worlds(scenario, clearance, limit_margin=limit_margin)
    # the verification of every solved plan (ffplanner.plans.verify), torques included
    v = verify_plan(scenario, controls, world, true_world, dt, integrator, max_speed,
                    start_state=start_state, torque_limits=scenario.model.torque_limits,
                    continuous=continuous, margin=clearance)
    sim = v.sim
    checks = sim.checks(true_world)
    checks.update(sim.report.checks())
    checks["torque_within_limits"] = "torque" not in v.kinds
    kinds, reasons = set(v.kinds) - {"step"}, list(v.reasons)
    if "step" in v.kinds:  # say what failed at the step, and when
        step = sim.first_invalid_step
        kind, why = _step_failure(scenario, world, sim.trajectory[step], max_speed)
        kinds.add(kind)
        reasons[0] = f"{why} at t = {step * dt:.3f} s"
    if v.continuous is not None:
        checks["continuous"] = v.continuous
        if "certified_clearance_m" in v.continuous:
            checks["certified_clearance_m"] = v.continuous["certified_clearance_m"]
        if "base_attitude_range" in v.continuous:  # the path band, proven between samples
            checks["base_attitude_range"] = v.continuous["base_attitude_range"]
            lo, hi = v.continuous["base_attitude_range"]
            if lo < scenario.path_attitude[0] or hi > scenario.path_attitude[1]:
                kinds.add("limits")  # tightened as a state bound (the band on theta_1)
    return Certificate(ok=not kinds, checks=checks, reasons=reasons, kinds=kinds,
                       states=sim.states, trajectory=sim.trajectory)
