"""Trajectory optimisation: refine a solved plan into a smooth, minimum-effort motion.

``ffplanner.refine(plan, scenario=None, objective="effort", duration=None, ...)`` (this
package is callable: it is :func:`ffplanner.refine.api.refine`) returns a certified
:class:`~ffplanner.planner.result.PlanResult` or raises :class:`RefinementFailed`.

Modules: :mod:`.clearance` (signed distances and their gradients), :mod:`.kernels` (the
compiled step and running cost), :mod:`.problem` (the Crocoddyl problem), :mod:`.solver`
(warm start, coarse-to-fine solves, tightening), :mod:`.certify` (the certificate),
:mod:`.stats` (effort, duration, torque jumps), :mod:`.api` (:func:`refine`),
:mod:`.figure` (the before / after figure), :mod:`.plans` (the plan before refinement),
:mod:`.cli` (``ffplanner refine``).
Crocoddyl and the compiled kernels load on first use (the command line stays quick).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

__all__ = ["refine", "RefinementFailed", "RefineOptions", "original_plan", "refinement_figure"]

_LAZY = {"refine": "api", "RefinementFailed": "api", "original_plan": "plans",
         "RefineOptions": "solver", "refinement_figure": "figure"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class _CallableModule(types.ModuleType):
    """``ffplanner.refine(...)`` calls :func:`ffplanner.refine.api.refine`."""

    def __call__(self, *args: Any, **kwargs: Any):
        from .api import refine

        return refine(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
