"""ffplanner: motion planning for free-floating planar space manipulators.

The public API (docs/api.md), named as on the command line::

    import ffplanner
    scenario = ffplanner.load_scenario("paper_task")
    plan = ffplanner.plan(scenario, planner="birrt", seed=1,
                          budget=ffplanner.Budget(max_nodes=3000))
    verdict = ffplanner.verify(plan)               # every check, named
    plan.save("plan.json"); plan = ffplanner.Plan.load("plan.json")
    refined = ffplanner.refine(plan)               # Crocoddyl (ffplanner refine)
    trial = ffplanner.track(plan, None, "pd")      # a controller flies it (ffplanner track)

Every name is imported on first use (PEP 562), so ``import ffplanner`` imports nothing
heavy (not even numpy) and the command line can install its signal handlers first.
The layers below (docs/architecture.md): :mod:`ffplanner.model`,
:mod:`ffplanner.core`, :mod:`ffplanner.collision`, :mod:`ffplanner.problem`,
:mod:`ffplanner.plans`, :mod:`ffplanner.planners`, :mod:`ffplanner.trajopt`,
:mod:`ffplanner.tracking`, :mod:`ffplanner.tasks`, :mod:`ffplanner.viz`,
:mod:`ffplanner.bench`, :mod:`ffplanner.cli`.
"""

from __future__ import annotations

import importlib
from typing import Any

from ffplanner._version import __version__
from ffplanner.errors import InputError

#: name -> the module that defines it (imported on first use)
_LAZY = {
    "ArmModel": "ffplanner.model.loading",
    "Body": "ffplanner.model.loading",
    "load_model": "ffplanner.model.loading",
    "DEMParameters": "ffplanner.model.dem",
    "compute_dem": "ffplanner.model.dem",
    "load_scenario": "ffplanner.problem.scenario",
    "Scenario": "ffplanner.problem.scenario",
    "PlannerOptions": "ffplanner.problem.options",
    "Plan": "ffplanner.plans.plan",
    "Verdict": "ffplanner.plans.verify",
    "Budget": "ffplanner.planners.registry",
    "planner_names": "ffplanner.planners.registry",
    "register_planner": "ffplanner.planners.registry",
    "PlannerEntry": "ffplanner.planners.registry",
    "default_parts": "ffplanner.planners.parts",
    "PlannerParts": "ffplanner.planners.parts",
    "RefinementFailed": "ffplanner.trajopt.api",
}

__all__ = ["ArmModel", "Body", "Budget", "DEMParameters", "InputError", "Plan", "PlannerEntry",
           "PlannerOptions", "PlannerParts", "RefinementFailed", "Scenario", "Verdict",
           "__version__", "compute_dem", "default_parts", "load_model", "load_scenario",
           "plan", "planner_names", "refine", "register_planner", "track", "verify"]


def __getattr__(name: str) -> Any:
    """The lazily imported names of :data:`__all__` (PEP 562)."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    """The module's names with the lazy ones (tab completion in notebooks)."""
    return sorted(set(globals()) | set(__all__))


def plan(scenario: Any = None, planner: str = "birrt", seed: int = 0, budget: Any = None,
         options: Any = None, parts: Any = None, progress: Any = None) -> Any:
    """Plan ``scenario`` (a Scenario, a file, a built-in name; None: the paper task) with
    the registered ``planner`` (``ffplanner plan --planner``; ``ffplanner.planner_names()``)
    within ``budget`` (a :class:`Budget`; None: the default) and return a :class:`Plan`.

    ``options`` (a mapping or :class:`PlannerOptions`; our planners only) override the
    entry's settings; ``parts`` (a :class:`PlannerParts` or a function ``(scenario,
    options) -> PlannerParts``; our planners only) swaps the planner's parts.  The same
    scenario, planner, budget, options and seed give the same plan.  A ``solved`` plan has
    passed :func:`verify`'s checks."""
    from ffplanner.planners.registry import Budget, solve

    return solve(scenario, planner=planner, seed=seed,
                 budget=Budget() if budget is None else budget, options=options,
                 progress=progress, parts=parts)


def verify(plan: Any, scenario: Any = None, *, continuous: bool = True) -> Any:
    """Every check of ``plan`` (a :class:`Plan` or a plan file's path), named, against
    ``scenario`` (default the plan's own): a :class:`Verdict` (``ok``, ``checks``: each
    check and whether it held, ``failed``: the failed conditions, ``summary()``)."""
    from ffplanner.plans.plan import Plan

    return Plan.coerce(plan).verify(scenario, continuous=continuous)


def refine(plan: Any, scenario: Any = None, objective: str = "effort",
           duration: float | None = None, **options: Any) -> Any:
    """Refine a solved plan with Crocoddyl (``ffplanner refine``;
    :func:`ffplanner.trajopt.api.refine`): a certified :class:`Plan`, or
    :class:`RefinementFailed`."""
    from ffplanner.trajopt.api import refine as _refine

    return _refine(plan, scenario, objective=objective, duration=duration, **options)


def track(plan: Any, perturbation: Any = None, controller: Any = "open-loop",
          **kwargs: Any) -> Any:
    """Fly a solved plan with ``controller`` (``open-loop``, ``pd``, ``ddp``) on the robot
    of ``perturbation`` (None: the nominal one) — one trial of ``ffplanner track``
    (:func:`ffplanner.tracking.simulate.track`)."""
    from ffplanner.tracking.simulate import track as _track

    return _track(plan, perturbation, controller, **kwargs)
