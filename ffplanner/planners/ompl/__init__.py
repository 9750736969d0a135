"""OMPL's control planners (RRT, KPIECE1, EST) on our propagator and validity checker
(:mod:`.control`) and the state spaces they plan in (:mod:`.spaces`)."""

from __future__ import annotations

__all__ = ["OMPL_PLANNERS", "solve_ompl"]

from ffplanner.planners.ompl.control import OMPL_PLANNERS, solve_ompl
