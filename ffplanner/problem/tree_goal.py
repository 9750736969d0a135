"""The end-effector goal of a tree: one or several named leaves, each on its point.

A tree's goal (:attr:`ffplanner.problem.scenario.Goal.points`) names leaves by body name; a leaf
not named is free in position.  Its position error is the largest of the named leaves'
distances to their points [m]; scaled residuals stack every named leaf's (x, y) error.
The lead end-effector (the first leaf named, ``scenario.dem.lead``) is the planner's
end-effector point for its search heuristics; the goal conditions use them all.
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.tree_ik import solve_tree_ik
from ffplanner.core.treekin import tree_end_effectors
from ffplanner.problem.scenario import Scenario

__all__ = ["leaf_rows", "leaf_errors", "leaf_distance", "leaf_goal_map", "tree_goal_roots"]


def leaf_rows(scenario: Scenario) -> np.ndarray:
    """Indices into the model's leaves (end-effectors) of the goal's named leaves."""
    names = scenario.model.leaf_names
    return np.array([names.index(k) for k in scenario.goal.leaves], dtype=np.int64)


def leaf_errors(scenario: Scenario, Q: np.ndarray) -> np.ndarray:
    """End-effector minus goal point [m] of every named leaf, (..., k, 2), for
    configurations ``Q`` (..., n+1)."""
    ee = tree_end_effectors(scenario.dem, Q)
    return ee[..., leaf_rows(scenario), :] - scenario.goal.points


def leaf_distance(scenario: Scenario, Q: np.ndarray) -> np.ndarray:
    """The goal's position error [m]: the largest named-leaf distance, (...)."""
    e = leaf_errors(scenario, Q)
    return np.hypot(e[..., 0], e[..., 1]).max(axis=-1)


def leaf_goal_map(scenario: Scenario) -> dict[str, np.ndarray]:
    """``{leaf name: goal point}`` of the goal."""
    return dict(zip(scenario.goal.leaves, scenario.goal.points))


def tree_goal_roots(scenario: Scenario, rng: np.random.Generator, count: int, accept,
                    base_attitude: tuple[float, float] | None) -> np.ndarray:
    """``count`` goal configurations (count, n+1) [rad]
    (:func:`ffplanner.core.tree_ik.solve_tree_ik` on every named leaf; the other leaves
    free, ``accept`` a validity checker)."""
    return solve_tree_ik(scenario.model, scenario.dem, leaf_goal_map(scenario), rng,
                         count=count, accept=accept.is_valid, base_attitude=base_attitude)
