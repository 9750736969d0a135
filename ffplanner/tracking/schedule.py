"""Where along a plan the ``ddp`` controller must hold the bodies on the plan's path.

The DDP's running end-effector path cost keeps the bodies where the plan put them; near an
obstacle that is what keeps an execution clear.  Far from every obstacle it only stops the
feedback from using the joints to take back what model error does to the base attitude
(through the momentum's curvature a joint deviation held along the motion turns the base;
a path cost of a few millimetres forbids it), and near the arm's own bodies it is the wrong
cost: a base attitude error makes it fold the joints to keep the end-effector in place in
the world, into the base (two_obstacles seed 0: the base and link 3 met where the plan
passed 13 mm apart; what keeps two bodies apart is their relative angle, which the joint
cost holds).  So the path cost is *scheduled* by the distance to the obstacles: full weight
where the plan passes within ``near`` of one, the ``far`` weight beyond ``far``, a
smoothstep in between (:func:`proximity_share`, :func:`path_weights`).

Distances are the SAT world's signed pair distances (:func:`pair_table`: every body against
every obstacle, and the checked self pairs; chains and trees) of the NOMINAL plan at the
controller's ticks [m].
"""

from __future__ import annotations

import numpy as np

from ffplanner.collision.distance import pair_distances
from ffplanner.collision.tree_certificate import tree_pair_distances
from ffplanner.collision.tree_world import make_sat_world
from ffplanner.core.treekin import tree_absolute_angles
from ffplanner.problem.scenario import Scenario

__all__ = ["pair_table", "reference_clearance", "proximity_share", "path_weights"]


def pair_table(sc: Scenario, Q: np.ndarray, cutoff: float) -> np.ndarray:
    """Every checked pair's signed distance [m] (K, P) at configurations Q (K, n+1) [rad]:
    the SAT world's pairs, body-obstacle pairs first (n+1 per obstacle), then the self pairs
    (a tree's: every pair not joined by a joint, inter-arm included); pairs whose bounding
    boxes are farther apart than ``cutoff`` [m] get their gap instead."""
    world = make_sat_world(sc.model, sc.dem, sc.obstacle_polygons)
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    if sc.model.is_tree:
        return tree_pair_distances(world, tree_absolute_angles(sc.dem, Q), cutoff)
    return pair_distances(world, np.cumsum(Q, axis=1), cutoff)


def reference_clearance(scenario: Scenario, Q: np.ndarray, cutoff: float
                        ) -> tuple[np.ndarray, np.ndarray]:
    """The smallest body-obstacle distance and the smallest checked self-pair distance [m]
    of each configuration ``Q`` (K, n+1) [rad], each capped at ``cutoff`` [m]
    (``cutoff`` where no pair of the kind is checked)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    d = pair_table(scenario, Q, cutoff)
    n_obs = scenario.model.n_bodies * len(scenario.obstacle_polygons)
    out = []
    for part in (d[:, :n_obs], d[:, n_obs:]):
        out.append(np.minimum(part.min(axis=1), cutoff) if part.shape[1]
                   else np.full(len(Q), float(cutoff)))
    return out[0], out[1]


def proximity_share(d: np.ndarray, near: float, far: float) -> np.ndarray:
    """1 at distances ``d <= near``, 0 at ``d >= far``, a smoothstep between [m]; in [0, 1]
    and non-increasing in ``d``."""
    if not 0.0 <= near < far:
        raise ValueError(f"need 0 <= near < far (got {near}, {far})")
    s = np.clip((far - np.asarray(d, dtype=float)) / (far - near), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def path_weights(scenario: Scenario, Q: np.ndarray, scale_near: float, scale_far: float,
                 near: float, far: float) -> np.ndarray:
    """Quadratic weight [1/m^2 per second] of the end-effector path cost at configurations
    ``Q`` (K, n+1): ``1/scale_near^2`` within ``near`` [m] of an obstacle,
    ``1/scale_far^2`` beyond ``far`` (a scale of inf: no cost), blended by
    :func:`proximity_share`.  The arm's own bodies do not count (see the module doc)."""
    def weight(scale: float) -> float:
        return 0.0 if not np.isfinite(scale) else 1.0 / scale**2

    obstacles, _ = reference_clearance(scenario, Q, 2.0 * far)
    share = proximity_share(obstacles, near, far)
    return weight(scale_far) + (weight(scale_near) - weight(scale_far)) * share
