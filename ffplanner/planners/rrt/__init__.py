"""The kinodynamic RRT planner (the paper's Fig. 5) and its public entry point :func:`plan`."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.planners.parts import PlannerParts, default_parts
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
from ffplanner.planners.rrt.parallel import plan_jobs
from ffplanner.plans.plan import Control, Plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.problem.scenario import Scenario, load_scenario

__all__ = ["plan", "PlannerOptions", "Plan", "Control", "KinodynamicRRT", "PlannerParts",
           "default_parts"]


def plan(scenario: Scenario | str | Path | None = None, seed: int = 0,
         options: PlannerOptions | dict[str, Any] | None = None,
         progress: Callable[[dict], None] | None = None,
         parts: PlannerParts | Callable[[Scenario, PlannerOptions], PlannerParts] | None = None,
         jobs: int = 1) -> Plan:
    """Plan a torque sequence for ``scenario`` (a Scenario, a file, a built-in name or None
    for the paper task).

    Options: a :class:`PlannerOptions` is used as it is (the scenario's ``planner:`` block
    is ignored); a mapping overrides the scenario's ``planner:`` block key by key.
    The same scenario, options and seed give the same plan.  A ``solved`` plan has passed
    the forward re-simulation (every goal condition, limits, collisions at every step), the
    independent DOP853 re-simulation (``checks["continuous"]``) and the continuous-time
    clearance certificate (``checks["certified_clearance_m"] > 0``).

    ``parts`` swaps the planner's parts (:mod:`ffplanner.planners.parts`): a
    :class:`PlannerParts` (e.g. ``dataclasses.replace(default_parts(sc, opts),
    validity=...)``) or a function ``(scenario, options) -> PlannerParts``; None builds
    the defaults of the options.

    ``jobs`` > 1 runs that many independent searches in processes, from the streams of
    ``np.random.SeedSequence(seed).spawn(jobs)``, and returns the plan of the lowest-index
    one that solves (:mod:`ffplanner.planners.rrt.parallel`; ``progress`` is not called);
    the same seed and ``jobs`` give the same plan under a node budget.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if isinstance(options, PlannerOptions):
        opts = options
    else:
        opts = PlannerOptions.from_dict({**scenario.planner, **(options or {})},
                                        source=scenario.source)
    if callable(parts):
        parts = parts(scenario, opts)
    if not isinstance(jobs, int) or isinstance(jobs, bool) or jobs < 1:
        raise InputError(f"must be an integer >= 1 (got {jobs!r})", field="jobs")
    if jobs > 1:
        result = plan_jobs(scenario, seed, opts, jobs, parts)
        result.seed = seed
        return result
    planner = KinodynamicRRT(scenario, opts, np.random.default_rng(seed), parts=parts)
    result = planner.solve(progress)
    result.seed = seed
    return result
