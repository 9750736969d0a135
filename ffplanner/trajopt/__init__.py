"""Trajectory optimisation: refine a solved plan into a smooth, minimum-effort motion.

``ffplanner.refine(plan, scenario=None, objective="effort", duration=None, ...)`` (the
public API's name for :func:`ffplanner.trajopt.api.refine`) returns a certified
:class:`~ffplanner.plans.plan.Plan` or raises :class:`RefinementFailed`.

Modules: :mod:`.clearance` (signed distances and their gradients), :mod:`.kernels` (the
compiled step and running cost), :mod:`.problem` (the Crocoddyl problem), :mod:`.solver`
(warm start, coarse-to-fine solves, tightening), :mod:`.certify` (the certificate),
:mod:`.stats` (effort, duration, torque jumps), :mod:`.api` (:func:`refine`),
:mod:`.plans` (the plan before refinement).  The before / after figure is
:mod:`ffplanner.viz.refine_figure`, the command line :mod:`ffplanner.cli.refine`.
Crocoddyl and the compiled kernels load on first use (the command line stays quick).
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["refine", "RefinementFailed", "RefineOptions", "original_plan"]

_LAZY = {"refine": "api", "RefinementFailed": "api", "original_plan": "plans",
         "RefineOptions": "solver"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
