"""What a refinement starts from: a solved plan, read and checked against its scenario.

Bad input raises :class:`ffplanner.errors.InputError` (one line naming the file and the
field): a corrupt or malformed plan file, a plan that is not ``solved``, a scenario for
another model or another start state than the plan's.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.plans.plan import Control, Plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.problem.scenario import Scenario, load_scenario

__all__ = ["RefineInput", "read_plan", "PlanLike"]

#: the refinement's objectives (:class:`~.solver.RefineOptions`; here, away from Crocoddyl,
#: for the command line)
OBJECTIVES = ("effort", "time", "robust")

PlanLike = Plan | Mapping[str, Any] | str | os.PathLike


@dataclass
class RefineInput:
    """A solved plan and the scenario to refine it for (SI units)."""

    data: dict[str, Any]  # the plan as a dict (the JSON document)
    source: str  # the file (or "<plan>")
    scenario: Scenario  # goal, obstacles and model the refined plan must satisfy
    dt: float  # s, the plan's integration step (kept by the refined plan)
    integrator: str  # the plan's integrator (kept)
    start_state: np.ndarray  # [q, dq]
    controls: list[Control]  # the plan's controls (steps > 0)
    trajectory: np.ndarray  # (steps + 1, 2(n+1)): the re-simulated states at every dt
    clearance: float  # m: the planner's clearance option (kept by the refined plan)
    max_speed: float  # rad/s: the planner's joint-rate bound (kept)
    limit_margin: float = 0.0  # rad: the planner's limit_margin (0 in plans made before it)

    @property
    def duration(self) -> float:
        return float(sum(c.steps for c in self.controls) * self.dt)


def _plan_dict(plan: PlanLike) -> tuple[dict[str, Any], str]:
    from ffplanner.plans.plan import read_json

    if isinstance(plan, Plan):
        return plan.to_dict(), plan.source
    if isinstance(plan, (str, os.PathLike)):
        return read_json(plan), str(plan)
    if isinstance(plan, Mapping):
        return dict(plan), "<plan>"
    raise InputError(f"a plan must be a Plan, a mapping or a file (got {type(plan)})")


def _option(options: Mapping[str, Any], key: str, src: str, positive: bool) -> float:
    value = options.get(key, getattr(PlannerOptions, key))
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and \
        math.isfinite(value) and (value > 0 if positive else value >= 0)
    if not ok:
        raise InputError(f"must be a finite number {'> 0' if positive else '>= 0'} "
                         f"(got {value!r})", source=src, field=f"options.{key}")
    return float(value)


def _same_model(a: Scenario, b: Scenario) -> bool:
    da, db = a.model.to_dict(), b.model.to_dict()
    if da["name"] != db["name"] or len(da["bodies"]) != len(db["bodies"]):
        return False
    for x, y in zip(da["bodies"], db["bodies"]):
        if set(x) != set(y) or x["name"] != y["name"]:
            return False
        for key in x:
            if key == "name":
                continue
            u = np.asarray(x[key]["polygon"] if key == "shape" else x[key], dtype=float)
            v = np.asarray(y[key]["polygon"] if key == "shape" else y[key], dtype=float)
            if u.shape != v.shape or not np.allclose(u, v, rtol=1e-12, atol=1e-12):
                return False
    return True


def read_plan(plan: PlanLike, scenario: Scenario | str | Path | None = None) -> RefineInput:
    """Read and check a solved plan; ``scenario`` (default: the plan's own) must be for
    the plan's model and start state."""
    from ffplanner.plans.plan import as_rollout

    data, src = _plan_dict(plan)
    view = as_rollout(data, source=src)  # validates every field the motion needs
    status = data.get("status", "solved")
    if status != "solved":
        raise InputError(f"is {status!r}: only a solved plan can be refined", source=src,
                         field="status")
    if scenario is None:
        sc = view.scenario
    else:
        sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        if not _same_model(sc, view.scenario):
            raise InputError(f"the plan is for model {view.model.name!r}, the scenario "
                             f"{sc.source} for {sc.model.name!r} with other parameters"
                             if view.model.name == sc.model.name else
                             f"the plan is for model {view.model.name!r}, the scenario "
                             f"{sc.source} for model {sc.model.name!r}",
                             source=src, field="scenario.model")
    x0 = np.asarray(data["start_state"], dtype=float)
    if not np.allclose(x0, sc.start_state, rtol=0.0, atol=1e-9):
        raise InputError(f"the plan starts at {np.round(x0, 6).tolist()}, the scenario "
                         f"{sc.source} at {np.round(sc.start_state, 6).tolist()}",
                         source=src, field="start_state")
    controls = [Control(np.asarray(c["tau"], dtype=float), int(c["steps"]))
                for c in data["controls"] if int(c["steps"]) > 0]
    if not controls:
        raise InputError("no controls to refine", source=src, field="controls")
    options = data.get("options") or {}
    if not isinstance(options, Mapping):
        raise InputError("must be a mapping of planner options", source=src, field="options")
    return RefineInput(data=data, source=src, scenario=sc, dt=view.dt,
                       integrator=view.integrator, start_state=x0, controls=controls,
                       trajectory=view.states,
                       clearance=_option(options, "clearance", src, positive=False),
                       limit_margin=_option({"limit_margin": 0.0, **options}, "limit_margin",
                                            src, positive=False),
                       max_speed=_option(options, "max_speed", src, positive=True))
