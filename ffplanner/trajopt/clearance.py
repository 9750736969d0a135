"""Signed distances between the SM bodies and the obstacles, with their gradients in q.

The clearance of a configuration ``q`` (DEM relative angles [rad]) is measured pair by
pair: every SM body polygon against every obstacle polygon (inertial frame [m]), and every
pair of non-adjacent bodies (self-collision), as in :class:`ffplanner.collision.SATWorld`.
For two convex polygons A and B the *signed distance* is

* their Euclidean distance when they are apart (closest vertex-edge pair), and
* minus their penetration depth when they overlap (the smallest overlap over the edge
  normals of both polygons: exact for convex polygons in the plane).

Written as ``d = n . (p_A - p_B)`` with witness points ``p_A`` on A and ``p_B`` on B and
``n`` the unit direction from B to A, its gradient is ``n^T (J_A(p_A) - J_B(p_B))`` where
``J_X(p)`` is the Jacobian of the point ``p`` held fixed in body X's frame (exact when the
polygons are apart, by the envelope theorem; the rotation of ``n`` is neglected inside).

Points of the SM depend on *every* joint, the base attitude included: the bodies are
placed from the end-effector back (Build SM), which keeps the system CoM at the origin.
For body i with origin ``o_i = sum_k a_ik e(phi_k)``, ``a_ik = W_k - [k >= i] len_k``,
``d p / d q_j = sum_{k >= j} a_ik e_perp(phi_k) + [j <= i] perp(p - o_i)``
(:func:`ffplanner.core.kincore.sm_point_jacobian`; the signed distance with its witnesses is
:func:`ffplanner.collision.distance.signed_distance`).

:class:`ClearanceResidual` wraps this as a Crocoddyl residual (one entry per pair).
"""

from __future__ import annotations

from collections.abc import Sequence

import numba
import numpy as np

from ffplanner.collision.distance import signed_distance as _signed_distance
from ffplanner.collision.sat import pack_polygons
from ffplanner.core.kincore import (
    place_bodies,
    placement_scratch,
    sm_frames,
    sm_lengths,
    sm_point_jacobian,
)
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import ArmModel

__all__ = ["ClearanceTerms", "pair_labels"]


@numba.njit(cache=True, nogil=True)
def _clearance_kernel(q, W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs,
                      want_grad, d_out, J_out):  # pragma: no cover - compiled
    """Signed distances of every (body, obstacle) pair, then every self pair; gradients
    (rows of ``J_out``, d d / d q) when ``want_grad``."""
    n = W.shape[0]
    world, bmin, bmax, ox, oy, c, s = placement_scratch(n, shapes.shape[1])
    wit = np.empty(6)
    sm_frames(q, W, lengths, ox, oy, c, s)
    place_bodies(shapes, shape_n, ox, oy, c, s, world, bmin, bmax)
    P = pairs.shape[0]
    for r in range(P + self_pairs.shape[0]):
        if r < P:
            a = pairs[r, 0]
            o = pairs[r, 1]
            d_out[r] = _signed_distance(world[a], shape_n[a], obst[o], obst_n[o], wit)
        else:
            a = self_pairs[r - P, 0]
            b = self_pairs[r - P, 1]
            d_out[r] = _signed_distance(world[a], shape_n[a], world[b], shape_n[b], wit)
        if want_grad:
            for j in range(n):
                J_out[r, j] = 0.0
            sm_point_jacobian(a, wit[0], wit[1], 1.0, wit[4], wit[5], W, lengths, ox, oy,
                              c, s, J_out[r])
            if r >= P:
                sm_point_jacobian(b, wit[2], wit[3], -1.0, wit[4], wit[5], W, lengths, ox,
                                  oy, c, s, J_out[r])


class ClearanceTerms:
    """Signed distances [m] of one arm to a set of convex obstacles, pair by pair.

    Pairs: (body i, obstacle o) for every body and obstacle, in that order (body-major),
    then the non-adjacent body pairs (i, j), j >= i + 2.  ``obstacles`` are CCW polygons in
    the inertial frame [m]; pass the obstacles the motion must stay away from.
    """

    def __init__(self, model: ArmModel, dem: DEMParameters,
                 obstacles: Sequence[np.ndarray] = ()):
        self.model = model
        self.W = np.ascontiguousarray(dem.W, dtype=np.float64)
        self.lengths = sm_lengths(model)
        self.shapes, self.shape_n = pack_polygons([b.shape for b in model.bodies])
        obs = [np.asarray(o, dtype=np.float64) for o in obstacles]
        self.obst, self.obst_n = pack_polygons(obs)
        n1 = model.n_bodies
        self.pairs = np.array([(i, o) for i in range(n1) for o in range(len(obs))],
                              dtype=np.int64).reshape(-1, 2)
        self.self_pairs = np.array([(i, j) for i in range(n1) for j in range(i + 2, n1)],
                                   dtype=np.int64).reshape(-1, 2)
        self.n_obstacle_pairs = len(self.pairs)
        self.n_terms = len(self.pairs) + len(self.self_pairs)
        self._J = np.zeros((self.n_terms, n1))

    def distances(self, q: np.ndarray) -> np.ndarray:
        """Signed distance of every pair [m] at configuration ``q`` (n+1,)."""
        d = np.empty(self.n_terms)
        self._run(np.asarray(q, dtype=np.float64), False, d, self._J)
        return d

    def distances_and_jacobian(self, q: np.ndarray, d: np.ndarray | None = None,
                               J: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Signed distances (P,) [m] and their gradients d d / d q (P, n+1) [m/rad]."""
        d = np.empty(self.n_terms) if d is None else d
        J = np.empty((self.n_terms, self.model.n_bodies)) if J is None else J
        self._run(np.asarray(q, dtype=np.float64), True, d, J)
        return d, J

    def _run(self, q: np.ndarray, grad: bool, d: np.ndarray, J: np.ndarray) -> None:
        _clearance_kernel(q, self.W, self.lengths, self.shapes, self.shape_n, self.obst,
                          self.obst_n, self.pairs, self.self_pairs, grad, d, J)


def pair_labels(terms: ClearanceTerms) -> list[str]:
    """Readable names of the pairs, in the order of :meth:`ClearanceTerms.distances`."""
    names = [b.name for b in terms.model.bodies]
    out = [f"{names[i]} / obstacle {o}" for i, o in terms.pairs]
    out += [f"{names[i]} / {names[j]}" for i, j in terms.self_pairs]
    return out
