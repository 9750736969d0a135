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
``d p / d q_j = sum_{k >= j} a_ik e_perp(phi_k) + [j <= i] perp(p - o_i)``.

:class:`ClearanceResidual` wraps this as a Crocoddyl residual (one entry per pair).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numba
import numpy as np

from ..collision.sat import pack_polygons
from ..collision.world import sm_frames
from ..dem import DEMParameters
from ..model import ArmModel

__all__ = ["ClearanceTerms", "pair_labels"]


@numba.njit(cache=True, nogil=True, inline="always")
def _segment_closest(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    """Closest point on segment a-b to p."""
    ex = bx - ax
    ey = by - ay
    ee = ex * ex + ey * ey
    t = 0.0 if ee == 0.0 else ((px - ax) * ex + (py - ay) * ey) / ee
    t = min(1.0, max(0.0, t))
    return ax + t * ex, ay + t * ey


@numba.njit(cache=True, nogil=True)
def _signed_distance(A, na, B, nb, wit):  # pragma: no cover - compiled
    """Signed distance of convex CCW polygons A (na vertices) and B; witnesses into ``wit``
    = [pA_x, pA_y, pB_x, pB_y, n_x, n_y] (n: unit, from B towards A)."""
    # SAT: the largest separation over the edge normals of both polygons
    best = -np.inf
    for which in range(2):
        P = A if which == 0 else B
        npp = na if which == 0 else nb
        Q = B if which == 0 else A
        nq = nb if which == 0 else na
        for i in range(npp):
            j = i + 1 if i + 1 < npp else 0
            ex = P[j, 0] - P[i, 0]
            ey = P[j, 1] - P[i, 1]
            le = math.sqrt(ex * ex + ey * ey)
            if le == 0.0:
                continue
            mx = ey / le  # outward normal of P's edge i (CCW)
            my = -ex / le
            c = mx * P[i, 0] + my * P[i, 1]  # max over P of m . x
            k_min = 0
            v_min = np.inf
            for k in range(nq):
                v = mx * Q[k, 0] + my * Q[k, 1]
                if v < v_min:
                    v_min = v
                    k_min = k
            sep = v_min - c
            if sep > best:
                best = sep
                # the deepest vertex of Q and its projection on P's edge line
                qx = Q[k_min, 0]
                qy = Q[k_min, 1]
                px = qx - sep * mx
                py = qy - sep * my
                if which == 0:  # m points from A to B: n = -m, pA on A, pB = Q's vertex
                    wit[0] = px
                    wit[1] = py
                    wit[2] = qx
                    wit[3] = qy
                    wit[4] = -mx
                    wit[5] = -my
                else:  # m points from B to A: n = m, pA = Q's vertex
                    wit[0] = qx
                    wit[1] = qy
                    wit[2] = px
                    wit[3] = py
                    wit[4] = mx
                    wit[5] = my
    if best <= 0.0:
        return best  # overlapping (or touching): minus the penetration depth
    return _closest_pair(A, na, B, nb, wit)


@numba.njit(cache=True, nogil=True)
def _closest_pair(A, na, B, nb, wit):  # pragma: no cover - compiled
    """Distance of disjoint convex polygons: the closest vertex-edge pair, both ways."""
    d2 = np.inf
    for which in range(2):
        P = A if which == 0 else B
        npp = na if which == 0 else nb
        Q = B if which == 0 else A
        nq = nb if which == 0 else na
        for k in range(nq):
            for i in range(npp):
                j = i + 1 if i + 1 < npp else 0
                cx, cy = _segment_closest(Q[k, 0], Q[k, 1], P[i, 0], P[i, 1], P[j, 0], P[j, 1])
                dx = Q[k, 0] - cx
                dy = Q[k, 1] - cy
                dd = dx * dx + dy * dy
                if dd < d2:
                    d2 = dd
                    if which == 0:  # Q = B's vertex, closest point on A
                        wit[0] = cx
                        wit[1] = cy
                        wit[2] = Q[k, 0]
                        wit[3] = Q[k, 1]
                    else:
                        wit[0] = Q[k, 0]
                        wit[1] = Q[k, 1]
                        wit[2] = cx
                        wit[3] = cy
    d = math.sqrt(d2)
    wit[4] = (wit[0] - wit[2]) / d
    wit[5] = (wit[1] - wit[3]) / d
    return d


@numba.njit(cache=True, nogil=True)
def _frames(q, W, lengths, shapes, shape_n, world, ox, oy, c, s):  # pragma: no cover
    """Body polygons in the inertial frame into ``world`` (Build SM, as SATWorld)."""
    n = W.shape[0]
    sm_frames(q, W, lengths, ox, oy, c, s)
    for i in range(n):
        for v in range(shape_n[i]):
            x = shapes[i, v, 0]
            y = shapes[i, v, 1]
            world[i, v, 0] = ox[i] + c[i] * x - s[i] * y
            world[i, v, 1] = oy[i] + s[i] * x + c[i] * y


@numba.njit(cache=True, nogil=True, inline="always")
def _point_jacobian(i, px, py, sign, nx, ny, W, lengths, ox, oy, c, s, row):  # pragma: no cover
    """row[j] += sign * n . d p / d q_j for the point p fixed in body i."""
    n = W.shape[0]
    acc_x = 0.0  # sum_{k >= j} a_ik e_perp(phi_k), built from the last joint back
    acc_y = 0.0
    for j in range(n - 1, -1, -1):
        a = W[j] - (lengths[j] if j >= i else 0.0)
        acc_x -= a * s[j]
        acc_y += a * c[j]
        gx = acc_x
        gy = acc_y
        if j <= i:  # the body turns with joint j: perp(p - o_i)
            gx -= py - oy[i]
            gy += px - ox[i]
        row[j] += sign * (nx * gx + ny * gy)


@numba.njit(cache=True, nogil=True)
def _clearance_kernel(q, W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs,
                      want_grad, d_out, J_out):  # pragma: no cover - compiled
    """Signed distances of every (body, obstacle) pair, then every self pair; gradients
    (rows of ``J_out``, d d / d q) when ``want_grad``."""
    n = W.shape[0]
    V = shapes.shape[1]
    world = np.empty((n, V, 2))
    ox = np.empty(n)
    oy = np.empty(n)
    c = np.empty(n)
    s = np.empty(n)
    wit = np.empty(6)
    _frames(q, W, lengths, shapes, shape_n, world, ox, oy, c, s)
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
            _point_jacobian(a, wit[0], wit[1], 1.0, wit[4], wit[5], W, lengths, ox, oy, c,
                            s, J_out[r])
            if r >= P:
                _point_jacobian(b, wit[2], wit[3], -1.0, wit[4], wit[5], W, lengths, ox, oy,
                                c, s, J_out[r])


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
        self.lengths = np.concatenate(([model.R[0]], (model.L + model.R)[1:])).astype(
            np.float64)
        self.shapes, self.shape_n = pack_polygons([b.shape for b in model.bodies])
        obs = [np.asarray(o, dtype=np.float64) for o in obstacles]
        if obs:
            self.obst, self.obst_n = pack_polygons(obs)
        else:
            self.obst = np.zeros((0, 3, 2))
            self.obst_n = np.zeros(0, dtype=np.int64)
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
