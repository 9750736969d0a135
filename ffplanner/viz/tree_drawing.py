"""What the figures, the viewer and the video draw of a tree (two arms on one base).

A chain is drawn through its DEM (a polyline from the CoM through the DEM joints to the
end-effector); a tree's DEM couples its arms and is no polyline, so a tree is drawn by its
**arms**: for each leaf, the polyline from the base CoM through the SM joints of the bodies
on its path to its end-effector.  Its goal is one disc per named leaf; a path constraint
``path: {base_attitude: [lo, hi]}`` is a band in the base-attitude panel.
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.treekin import tree_absolute_rates, tree_body_frames, tree_end_effectors
from ffplanner.model.treedem import TreeDEM
from ffplanner.problem.scenario import Scenario

__all__ = ["is_tree_scenario", "goal_discs", "arm_polylines", "leaf_traces",
           "tree_momentum_scale"]


def is_tree_scenario(sc: Scenario) -> bool:
    """The scenario's model is a tree (its DEM a :class:`~ffplanner.model.treedem.TreeDEM`)."""
    return isinstance(sc.dem, TreeDEM)


def goal_discs(sc: Scenario) -> list[tuple[str, np.ndarray, float]]:
    """(leaf name, centre [m], radius [m]) of each named leaf's goal disc."""
    g = sc.goal
    if g.points is None:
        return []
    return [(k, np.asarray(p, dtype=float), float(g.tolerance))
            for k, p in zip(g.leaves, g.points)]


def arm_polylines(sc: Scenario, Q: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """For each leaf: (its name, the points (..., m, 2) [m] from the base CoM through the
    SM joints on its path to its end-effector) at configurations ``Q`` (..., n+1)."""
    dem: TreeDEM = sc.dem
    org, _ = tree_body_frames(dem, Q)
    ee = tree_end_effectors(dem, Q)
    out = []
    for e, k in enumerate(dem.leaves):
        path = [int(j) for j in np.flatnonzero(dem.anc[k])]  # the base .. the leaf
        pts = np.concatenate([org[..., path, :], ee[..., e:e + 1, :]], axis=-2)
        out.append((dem.names[k], pts))
    return out


def leaf_traces(sc: Scenario, Q: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """(leaf name, its end-effector (..., 2) [m]) for every leaf at ``Q``."""
    ee = tree_end_effectors(sc.dem, Q)
    return [(sc.dem.names[k], ee[..., e, :]) for e, k in enumerate(sc.dem.leaves)]


def tree_momentum_scale(dem: TreeDEM, X: np.ndarray) -> float:
    """Typical size [kg m^2/s] of the momenta that make up the conserved total: the max
    over time of ``sum_i H_ii |w_i|`` (``w`` the absolute rates)."""
    n1 = len(dem.parent)
    w = np.abs(tree_absolute_rates(dem, X[:, n1:]))
    return float((w * dem.K).sum(axis=-1).max())
