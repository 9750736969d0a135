"""The plan result: one type whether the search succeeds or not, and its JSON form."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Control", "PlanResult", "PLAN_FORMAT", "load_plan_json"]

PLAN_FORMAT = "ffplanner.plan/1"

#: fields of ``stats`` that are timings (they differ run to run; all else is reproducible)
TIMING_FIELDS = ("time_s",)


@dataclass(frozen=True)
class Control:
    """Piecewise-constant actuated torques ``tau`` [N m] held for ``steps`` steps of dt."""

    tau: np.ndarray
    steps: int

    def to_dict(self) -> dict[str, Any]:
        return {"tau": [float(t) for t in self.tau], "steps": int(self.steps)}


@dataclass
class PlanResult:
    """What a search returns: ``status`` is ``"solved"`` or ``"failed"``.

    ``controls`` are in forward time from ``start_state``; ``states`` is the DEM state
    after each control (the planner's own integration); ``checks`` come from
    re-simulating ``controls`` forward, never from the trees.
    """

    status: str
    scenario: dict[str, Any]
    integrator: str
    dt: float
    start_state: np.ndarray
    controls: list[Control] = field(default_factory=list)
    states: np.ndarray | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    checks: dict[str, Any] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)
    seed: int | None = None
    message: str = ""
    trees: dict[str, np.ndarray] = field(default_factory=dict)  # end-effector points
    #: a refined plan: the plan it was refined from (dt, integrator, controls, checks)
    refined_from: dict[str, Any] | None = None

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    @property
    def duration(self) -> float:
        """Seconds of motion."""
        return float(sum(c.steps for c in self.controls) * self.dt)

    def to_dict(self, include_trees: bool = True) -> dict[str, Any]:
        d: dict[str, Any] = {
            "format": PLAN_FORMAT,
            "status": self.status,
            "message": self.message,
            "seed": self.seed,
            "scenario": self.scenario,
            "integrator": self.integrator,
            "dt": self.dt,
            "start_state": [float(v) for v in self.start_state],
            "controls": [c.to_dict() for c in self.controls],
            "states": [] if self.states is None else [[float(v) for v in s]
                                                      for s in self.states],
            "stats": self.stats,
            "checks": self.checks,
            "options": self.options,
        }
        if self.refined_from is not None:
            d["refined_from"] = self.refined_from
        if include_trees:
            d["trees"] = {k: [[float(x), float(y)] for x, y in v] for k, v in self.trees.items()}
        return d

    def to_json(self, include_trees: bool = True, indent: int | None = 1) -> str:
        from ffplanner.output import dumps  # valid JSON: a non-finite number is null

        return dumps(self.to_dict(include_trees), indent=indent)


def load_plan_json(path: str | Path) -> dict[str, Any]:
    """Read a plan file written by ``ffplanner plan --out`` (checks its format tag)."""
    from ffplanner.errors import InputError
    from ffplanner.model.loading import read_text

    path = Path(path)
    try:
        data = json.loads(read_text(path))
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg} at line {exc.lineno}", source=str(path)) from None
    if not isinstance(data, dict) or data.get("format") != PLAN_FORMAT:
        raise InputError(f"not a plan file (format must be {PLAN_FORMAT!r})", source=str(path),
                         field="format")
    return data
