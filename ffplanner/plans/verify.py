"""The verification every plan passes to be ``solved``, whoever made it (our planner, OMPL's
planners, the refinement, a plan file read back): one function, one verdict.

The checks, in order, each named in the :class:`Verdict`:

* ``start`` (plans: :meth:`ffplanner.plans.plan.Plan.verify`) — the plan starts at the
  scenario's start state, its joint angles within the joint limits;
* ``steps`` — the forward re-simulation with the planner's integrator from the start
  (:func:`~.checks.resimulate`), every step valid in ``world`` (the obstacles grown by the
  planning margin; joint limits; the joint-rate bound);
* ``goal`` — every goal condition met at the end of that re-simulation;
* ``torque`` — every torque within ``torque_limits`` [N m] (when given);
* ``continuous`` — then the independent DOP853 re-simulation in ``true_world`` (the true
  obstacles) with its continuous-time clearance certificate
  (:func:`~.checks.continuous_check`), which must be collision-free, meet every goal
  condition and certify a clearance > 0 and >= ``margin`` (the planner's ``clearance``
  option: obstacles and the arm's own bodies alike).

The DOP853 stage runs only when the others pass (it costs far more).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ffplanner.plans.checks import Resimulation, cert_failed, continuous_check, resimulate
from ffplanner.plans.controls import Control
from ffplanner.problem.scenario import Scenario

__all__ = ["Verdict", "verify_plan", "start_failures", "outside_joint_limits", "CHECKS"]

#: the checks of a verdict, in the order they run
CHECKS = ("start", "steps", "goal", "torque", "continuous")


@dataclass
class Verdict:
    """Outcome of a verification: ``ok`` only if every check holds.

    ``checks`` maps each check that ran (:data:`CHECKS`) to whether it passed, ``failed``
    each failed one to its failed conditions (one line each).  ``kinds`` names what failed
    in the planner's terms: ``step`` (a re-simulated step: collision, joint limit or rate
    bound), ``goal``, ``torque``, ``start``, ``continuous`` (the DOP853 stage; with
    ``collision``, ``margin`` (a positive certificate below the margin) and/or ``goal``
    saying what it found); ``reasons`` one line each."""

    ok: bool
    sim: Resimulation | None
    continuous: dict | None = None
    kinds: set[str] = field(default_factory=set)
    reasons: list[str] = field(default_factory=list)
    checks: dict[str, bool] = field(default_factory=dict)
    failed: dict[str, list[str]] = field(default_factory=dict)

    def fail(self, check: str, kind: str, why: list[str]) -> None:
        self.checks[check] = False
        self.failed.setdefault(check, []).extend(why)
        self.kinds.add(kind)
        self.reasons.extend(why)

    def summary(self) -> str:
        """``"valid"`` or ``"INVALID: <check>: <condition>; ..."``."""
        if self.ok:
            return "valid"
        return "INVALID: " + "; ".join(f"{name}: {', '.join(why)}"
                                       for name, why in self.failed.items())


def verify_plan(scenario: Scenario, controls: list[Control], world, true_world, dt: float,
                integrator: str, max_speed: float = math.inf, *, propagator=None, goal=None,
                start_state: np.ndarray | None = None, torque_limits: np.ndarray | None = None,
                continuous: bool = True, margin: float = 0.0) -> Verdict:
    """Verify ``controls`` (see the module): ``world`` / ``true_world`` validity checkers,
    ``dt`` [s] and ``integrator`` of the re-simulation, ``max_speed`` [rad/s] the rate
    bound; ``propagator`` and ``goal`` the planner's parts (default the DEM's integrator
    and the scenario's goal; the goal judges both re-simulations); ``margin`` [m] the
    clearance the certificate must prove."""
    sim = resimulate(scenario, world, controls, dt, integrator, max_speed,
                     start_state=start_state, propagator=propagator, goal=goal)
    v = Verdict(ok=False, sim=sim)
    v.checks["steps"] = sim.valid
    if not sim.valid:
        v.fail("steps", "step", [f"invalid at step {sim.first_invalid_step}"])
    v.checks["goal"] = sim.reached
    if not sim.reached:
        v.fail("goal", "goal", sim.report.missed())
    if torque_limits is not None:
        over = sum(bool(np.any(np.abs(c.tau) > torque_limits * (1 + 1e-12))) for c in controls)
        v.checks["torque"] = not over
        if over:
            v.fail("torque", "torque", [f"{over} controls beyond the torque limits"])
    if continuous and not v.kinds:
        cont = v.continuous = continuous_check(scenario, true_world, controls, dt,
                                               margin=margin, goal=goal,
                                               start_state=start_state)
        v.checks["continuous"] = bool(cont["ok"])
        if not cont["ok"]:
            v.fail("continuous", "continuous",
                   ["the DOP853 re-simulation: " + "; ".join(cont.get("missed", []))])
            cert = cont.get("certified_clearance_m")
            if not cont["collision_free"] or cert_failed(cont):
                v.kinds.add("collision")
            elif cert is not None and cert < margin:
                v.kinds.add("margin")
            if not cont["reached_goal"]:
                v.kinds.add("goal")
    v.ok = not v.kinds
    return v


def start_failures(start_state: np.ndarray, scenario: Scenario) -> list[str]:
    """What is wrong with a plan's start state for ``scenario`` (empty: nothing): its
    size, joint angles outside the joint limits, another start than the scenario's."""
    model = scenario.model
    x0 = np.asarray(start_state, dtype=float)
    if x0.shape != scenario.start_state.shape:
        return [f"start_state has {x0.size} numbers, the scenario's {scenario.start_state.size}"]
    out = [why for _, why in outside_joint_limits(x0, model)]
    if not np.allclose(x0, scenario.start_state, rtol=0.0, atol=1e-9):
        out.append("start_state is not the scenario's start")
    return out


def outside_joint_limits(state: np.ndarray, model) -> list[tuple[int, str]]:
    """The actuated joints of a state [q, dq] outside their limits: (index in the state,
    one line) each."""
    q = np.asarray(state, dtype=float)[1:model.n_bodies]
    return [(j + 1, f"joint {j + 2} starts at {v:g} rad, outside [{lo:g}, {hi:g}] rad")
            for j, (v, lo, hi) in enumerate(zip(q, model.joint_lower, model.joint_upper))
            if not lo <= v <= hi]
