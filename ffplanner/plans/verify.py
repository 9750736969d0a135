"""The verification every plan passes to be ``solved``, whoever made it (our planner, OMPL's
planners, the refinement): one function, one verdict.

1. the forward re-simulation with the planner's integrator from the start
   (:func:`~.checks.resimulate`), every step valid in ``world`` (the obstacles grown by the
   planning margin; joint limits; the joint-rate bound) and every goal condition met at
   the end;
2. optionally, every torque within ``torque_limits`` [N m];
3. then (``continuous``) the independent DOP853 re-simulation in ``true_world`` (the true
   obstacles) with its continuous-time clearance certificate
   (:func:`~.checks.continuous_check`), which must be collision-free, meet every goal
   condition and certify a clearance > 0 and >= ``margin`` (the planner's ``clearance``
   option: obstacles and the arm's own bodies alike).

The second stage runs only when the first passes (it costs far more).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ffplanner.plans.checks import Resimulation, continuous_check, resimulate
from ffplanner.plans.result import Control
from ffplanner.problem.scenario import Scenario

__all__ = ["Verdict", "verify_plan"]


@dataclass
class Verdict:
    """Outcome of :func:`verify_plan`: ``ok`` only if every condition holds.

    ``kinds`` names what failed: ``step`` (a re-simulated step: collision, joint limit or
    rate bound), ``goal``, ``torque``, ``continuous`` (the DOP853 stage; with
    ``collision``, ``margin`` (a positive certificate below the margin) and/or ``goal``
    saying what it found); ``reasons`` one line each."""

    ok: bool
    sim: Resimulation
    continuous: dict | None = None
    kinds: set[str] = field(default_factory=set)
    reasons: list[str] = field(default_factory=list)


def verify_plan(scenario: Scenario, controls: list[Control], world, true_world, dt: float,
                integrator: str, max_speed: float = math.inf, *, propagator=None, goal=None,
                start_state: np.ndarray | None = None, torque_limits: np.ndarray | None = None,
                continuous: bool = True, margin: float = 0.0) -> Verdict:
    """Verify ``controls`` (see the module): ``world`` / ``true_world`` validity checkers,
    ``dt`` [s] and ``integrator`` of the re-simulation, ``max_speed`` [rad/s] the rate
    bound; ``propagator`` and ``goal`` the planner's parts (default the DEM's integrator
    and the scenario's goal); ``margin`` [m] the clearance the certificate must prove."""
    sim = resimulate(scenario, world, controls, dt, integrator, max_speed,
                     start_state=start_state, propagator=propagator, goal=goal)
    v = Verdict(ok=False, sim=sim)
    if not sim.valid:
        v.kinds.add("step")
        v.reasons.append(f"invalid at step {sim.first_invalid_step}")
    if not sim.reached:
        v.kinds.add("goal")
        v.reasons += sim.report.missed()
    if torque_limits is not None:
        over = sum(bool(np.any(np.abs(c.tau) > torque_limits * (1 + 1e-12))) for c in controls)
        if over:
            v.kinds.add("torque")
            v.reasons.append(f"{over} controls beyond the torque limits")
    if continuous and not v.kinds:
        cont = v.continuous = continuous_check(scenario, true_world, controls, dt,
                                                        margin=margin)
        if not cont["ok"]:
            v.kinds.add("continuous")
            if not cont["collision_free"] or cont.get("certified_clearance_m", 1.0) <= 0:
                v.kinds.add("collision")
            elif cont.get("certified_clearance_m", margin) < margin:
                v.kinds.add("margin")
            if not cont["reached_goal"]:
                v.kinds.add("goal")
            v.reasons.append("the DOP853 re-simulation: " + "; ".join(cont.get("missed", [])))
    v.ok = not v.kinds
    return v
