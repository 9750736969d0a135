"""Baseline planners from other libraries, run on our problems for comparison."""

from __future__ import annotations

__all__ = ["OMPL_PLANNERS", "solve_ompl", "solve_fixed_base"]

from .fixed_base import solve_fixed_base
from .ompl_control import OMPL_PLANNERS, solve_ompl
