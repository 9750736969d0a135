"""The kinodynamic RRT planner (the paper's Fig. 5) and its public entry point :func:`plan`."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..scenario import Scenario, load_scenario
from .options import PlannerOptions
from .result import Control, PlanResult
from .rrt import KinodynamicRRT

__all__ = ["plan", "PlannerOptions", "PlanResult", "Control", "KinodynamicRRT"]


def plan(scenario: Scenario | str | Path | None = None, seed: int = 0,
         options: PlannerOptions | dict[str, Any] | None = None,
         progress: Callable[[dict], None] | None = None,
         verify_continuous: bool = False) -> PlanResult:
    """Plan a torque sequence for ``scenario`` (a Scenario, a file, a built-in name or None
    for the paper task).  Options: the scenario's ``planner:`` block, then ``options``.

    The same scenario, options and seed give the same plan.  With ``verify_continuous``
    the solved plan is also re-simulated with DOP853 (``checks["continuous"]``).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    merged = dict(scenario.planner)
    if isinstance(options, PlannerOptions):
        opts = PlannerOptions.from_dict({**merged, **{k: v for k, v in options.to_dict().items()
                                                      if v != getattr(PlannerOptions, k)}},
                                        source=scenario.source)
    else:
        opts = PlannerOptions.from_dict({**merged, **(options or {})}, source=scenario.source)
    planner = KinodynamicRRT(scenario, opts, np.random.default_rng(seed))
    result = planner.solve(progress)
    result.seed = seed
    if verify_continuous and result.solved:
        from .checks import continuous_check

        result.checks["continuous"] = continuous_check(scenario, planner.true_world,
                                                       result.controls, opts.dt)
    return result
