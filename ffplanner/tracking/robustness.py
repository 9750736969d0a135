"""A plan's robustness check: a few seeded closed-loop executions under model error.

``ffplanner plan --robust E`` (and :func:`check_robustness` / :func:`with_robustness`)
flies a verified plan ``trials`` times with the default controller (``ddp``) on robots
whose every mass and inertia is scaled by its own factor from U[1 - E, 1 + E] and whose
start angles are off by U[-s, s] rad (trial ``i`` draws its robot from
``numpy.random.default_rng([seed, i])``, as ``ffplanner track`` does, so the same seed
meets the same robots), and records in the plan's ``checks.robustness``:

* ``model_error``, ``state_error_rad``, ``controller``, ``trials``, ``seed``;
* ``succeeded`` / ``success_share``: executions that are collision-free throughout and
  meet every goal condition after the settle window (:mod:`.simulate`);
* ``collisions``; ``min_clearance_m``: the smallest body-obstacle distance over every
  execution [m] (0 when one collides); ``max_final_error_m``: the largest goal error (m,
  or rad for joint goals);
* ``cpu_s``: the check's CPU time (controller set-up included).

It is a sample, not a proof: ``ffplanner track`` is the full tool (more trials, several
controllers, trial files).
"""

from __future__ import annotations

import time
from typing import Any

from ffplanner.plans.plan import Plan, PlanLike
from ffplanner.tracking.controllers import Controller
from ffplanner.tracking.make import make_controller
from ffplanner.tracking.perturbation import check_levels
from ffplanner.tracking.reference import make_reference
from ffplanner.tracking.simulate import simulate_trial
from ffplanner.tracking.trials import trial_perturbation

__all__ = ["DEFAULT_CONTROLLER", "DEFAULT_TRIALS", "DEFAULT_STATE_ERROR",
           "check_robustness", "with_robustness"]

#: the controller of the check (the one that tracks best, BENCHMARKS.md: *Robust by default*)
DEFAULT_CONTROLLER = "ddp"
#: executions per check (a few seconds of CPU)
DEFAULT_TRIALS = 10
#: start-angle error of the check's robots [rad]
DEFAULT_STATE_ERROR = 0.01


def check_robustness(plan: PlanLike, model_error: float, trials: int = DEFAULT_TRIALS, *,
                     state_error: float = DEFAULT_STATE_ERROR,
                     controller: str | Controller = DEFAULT_CONTROLLER, seed: int = 0
                     ) -> dict[str, Any]:
    """Fly ``plan`` (solved; a file, a :class:`Plan` or a plan dict) ``trials`` times
    at mass-and-inertia error ``model_error`` and start error ``state_error`` [rad] with
    ``controller`` (a name, or a :class:`Controller` built for this plan); the
    ``checks.robustness`` record (see the module)."""
    if trials < 1:
        raise ValueError(f"trials must be >= 1 (got {trials})")
    check_levels(model_error, state_error)
    c0 = time.process_time()
    if isinstance(controller, Controller):
        ctrl = controller
    else:
        ctrl = make_controller(controller, make_reference(plan))
    ref = ctrl.reference
    n1 = ref.scenario.model.n_bodies
    ok = collisions = 0
    clearance, worst = float("inf"), 0.0
    for i in range(trials):
        t = simulate_trial(ctrl, trial_perturbation(seed, i, n1, model_error, state_error))
        ok += t.success
        collisions += not t.collision_free
        clearance = min(clearance, t.min_clearance)
        worst = max(worst, t.final_error)
    return {"model_error": float(model_error), "state_error_rad": float(state_error),
            "controller": ctrl.describe()["name"], "trials": int(trials), "seed": int(seed),
            "succeeded": int(ok), "success_share": ok / trials, "collisions": int(collisions),
            "min_clearance_m": None if clearance == float("inf") else float(clearance),
            "max_final_error_m": float(worst), "cpu_s": time.process_time() - c0}


def with_robustness(result: Plan, model_error: float, trials: int = DEFAULT_TRIALS,
                    **options: Any) -> Plan:
    """``result`` (solved) with ``checks["robustness"]`` set by :func:`check_robustness`
    (``options`` passed on); the same object, returned for chaining."""
    if not result.solved:
        raise ValueError("only a solved plan can be flown (status: " + result.status + ")")
    result.checks["robustness"] = check_robustness(result, model_error, trials, **options)
    return result
