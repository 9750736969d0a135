"""Closed-loop execution of plans under model error (the paper's "path-following feedback
controller", measured).

A plan is flown on a *perturbed* robot — every mass and inertia scaled by its own factor
from U[1 - E, 1 + E], the start state off, the motors noisy — by a controller that knows
only the nominal plan and model and measures the state:

* :mod:`.reference` — the plan on the simulation grid (:func:`make_reference`), and
  rest-to-rest plans from a smooth joint path (:func:`rest_to_rest_plan`);
* :mod:`.perturbation` — :class:`Perturbation`, :func:`sample_perturbation`, the real
  robot's scenario (:func:`true_scenario`);
* :mod:`.controllers` — ``open-loop``, ``pd`` (computed torque through the nominal DEM),
  and :mod:`.ddp` — ``ddp`` (Crocoddyl's DDP feedback gains around the plan);
* :mod:`.simulate` — :func:`track` / :func:`simulate_trial`, the :class:`Trial` and its
  ``ffplanner.plan/1`` trial file;
* :mod:`.trials` — seeded campaigns and their summary; :mod:`.cli` — ``ffplanner track``;
* :mod:`.robustness` — ``plan --robust E``: a few executions recorded in the plan's
  ``checks.robustness``; :mod:`.funnel` — how far executions stray from the plan.

Names are imported lazily (this package loads numba kernels, Crocoddyl only for ``ddp``).
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Reference": "reference", "make_reference": "reference", "HarmonicPath": "reference",
    "rest_to_rest_plan": "reference", "min_jerk": "reference",
    "Perturbation": "perturbation", "sample_perturbation": "perturbation",
    "perturbed_model": "perturbation", "true_scenario": "perturbation",
    "Controller": "controllers", "OpenLoop": "controllers", "ComputedTorquePD": "controllers",
    "make_controller": "make", "CONTROLLERS": "controllers",
    "DDPController": "ddp", "DDPWeights": "ddp",
    "Trial": "simulate", "track": "simulate", "simulate_trial": "simulate",
    "run_trials": "trials", "summarize": "trials", "format_table": "trials",
    "trial_perturbation": "trials",
    "check_robustness": "robustness", "with_robustness": "robustness",
    "body_deviation": "funnel", "clearance_loss": "funnel",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    """Lazy access to the package's names (PEP 562)."""
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
