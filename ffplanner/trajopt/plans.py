"""A refined plan's link to the plan it came from (light: no Crocoddyl imported).

A refined plan file carries ``refined_from`` = the input plan's ``dt``, ``integrator``,
``controls``, ``checks`` and ``stats``; with the refined plan's scenario and start state that
is enough to replay (view, plot) the plan before refinement.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ffplanner.plans.plan import Plan, read_json

__all__ = ["original_plan", "refined_plan"]


def original_plan(refined: Mapping[str, Any]) -> dict[str, Any]:
    """The plan a refined plan was made from, as a plan dict (the viewer and the plots take
    it as it is)."""
    src = refined.get("refined_from")
    if not isinstance(src, Mapping):
        raise ValueError("not a refined plan (no 'refined_from')")
    out = {k: v for k, v in refined.items() if k not in ("refined_from", "states")}
    out.update(dt=src["dt"], integrator=src["integrator"], controls=src["controls"],
               checks=src.get("checks", {}), stats=src.get("stats", {}),
               message="the plan before refinement", states=[])
    return out


def refined_plan(plan: Any, source: str | None = None) -> dict[str, Any] | None:
    """The plan dict of ``plan`` (a mapping, a Plan, a file; else the file
    ``source``) if it is a refined plan (``stats.refine`` and ``refined_from``), else None."""
    if isinstance(plan, Plan):
        data: Any = plan.to_dict()
    elif isinstance(plan, Mapping):
        data = plan
    elif isinstance(plan, (str, os.PathLike)):
        data = read_json(plan)
    elif source and Path(source).is_file():
        data = read_json(source)
    else:
        return None
    ok = isinstance(data.get("refined_from"), Mapping) and (data.get("stats") or {}).get("refine")
    return dict(data) if ok else None
