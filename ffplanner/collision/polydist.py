"""The signed distance of two convex polygons: one compiled kernel, with witness points.

Polygons are counter-clockwise vertex arrays [m] in one frame (packed: ``(V, 2)`` with the
first ``n`` rows used).  :func:`signed_distance` is

* the exact Euclidean distance when they are disjoint (the closest vertex-edge pair of
  both polygons, exact for disjoint convex polygons);
* otherwise the (non-positive) best Separating Axis gap: 0 when they touch, minus the
  penetration depth along the best edge normal when they overlap,

and never exceeds the true (unsigned) distance.  It is the one polygon distance of the
package: every checked pair of :mod:`ffplanner.collision.distance` (the certificate, the
refinement's clearance), :func:`polygon_distance` (random maps, ``SATWorld.clearance``) and
:func:`polygon_distances` (``collision.world.min_clearance``, the plans' measured clearance).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ffplanner.collision.sat import edge_normal, ordered_pair

__all__ = ["signed_distance", "polygon_distance", "polygon_distances"]


@numba.njit(cache=True, nogil=True, inline="always")
def _segment_closest(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    """Closest point on segment a-b to p."""
    ex = bx - ax
    ey = by - ay
    ee = ex * ex + ey * ey
    t = 0.0 if ee == 0.0 else ((px - ax) * ex + (py - ay) * ey) / ee
    t = min(1.0, max(0.0, t))
    return ax + t * ex, ay + t * ey


@numba.njit(cache=True, nogil=True, inline="always")
def _put_witnesses(wit, flip, px, py, qx, qy):  # pragma: no cover - compiled
    """wit[0:4] = (p_A, p_B) = (p, q), or (q, p) when ``flip``."""
    if flip:
        px, py, qx, qy = qx, qy, px, py
    wit[0] = px
    wit[1] = py
    wit[2] = qx
    wit[3] = qy


@numba.njit(cache=True, nogil=True)
def signed_distance(A, na, B, nb, wit):  # pragma: no cover - compiled
    """Signed distance [m] of convex CCW polygons A (na vertices) and B (see the module);
    witnesses into ``wit`` = [pA_x, pA_y, pB_x, pB_y, n_x, n_y] (n: unit, from B towards A).
    """
    # SAT: the largest separation over the edge normals of both polygons
    best = -math.inf
    for which in range(2):
        P, npp, Q, nq = ordered_pair(which, A, na, B, nb)
        for i in range(npp):
            mx, my, le = edge_normal(P, npp, i)  # outward normal of P's edge i (CCW)
            if le == 0.0:
                continue
            c = mx * P[i, 0] + my * P[i, 1]  # max over P of m . x
            k_min = 0
            v_min = math.inf
            for k in range(nq):
                v = mx * Q[k, 0] + my * Q[k, 1]
                if v < v_min:
                    v_min = v
                    k_min = k
            sep = v_min - c
            if sep > best:
                best = sep
                # the deepest vertex of Q and its projection on P's edge line; m points
                # from A to B when P is A (n = -m), from B to A otherwise (n = m)
                qx = Q[k_min, 0]
                qy = Q[k_min, 1]
                _put_witnesses(wit, which == 1, qx - sep * mx, qy - sep * my, qx, qy)
                sign = -1.0 if which == 0 else 1.0
                wit[4] = sign * mx
                wit[5] = sign * my
    if best <= 0.0:
        return best  # overlapping (or touching): minus the penetration depth
    return _closest_pair(A, na, B, nb, wit)


@numba.njit(cache=True, nogil=True)
def _closest_pair(A, na, B, nb, wit):  # pragma: no cover - compiled
    """Distance of disjoint convex polygons: the closest vertex-edge pair, both ways."""
    d2 = math.inf
    for which in range(2):
        P, npp, Q, nq = ordered_pair(which, A, na, B, nb)
        for k in range(nq):
            for i in range(npp):
                j = i + 1 if i + 1 < npp else 0
                cx, cy = _segment_closest(Q[k, 0], Q[k, 1], P[i, 0], P[i, 1], P[j, 0], P[j, 1])
                dx = Q[k, 0] - cx
                dy = Q[k, 1] - cy
                dd = dx * dx + dy * dy
                if dd < d2:
                    d2 = dd  # which 0: Q is B's vertex, the closest point is on A
                    _put_witnesses(wit, which == 1, cx, cy, Q[k, 0], Q[k, 1])
    d = math.sqrt(d2)
    wit[4] = (wit[0] - wit[2]) / d
    wit[5] = (wit[1] - wit[3]) / d
    return d


def polygon_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance [m] between two convex CCW polygons (V, 2), 0 when they touch or overlap:
    :func:`signed_distance` clipped at 0."""
    A = np.ascontiguousarray(a, dtype=np.float64)
    B = np.ascontiguousarray(b, dtype=np.float64)
    return max(0.0, float(signed_distance(A, A.shape[0], B, B.shape[0], np.empty(6))))


@numba.njit(cache=True, nogil=True)
def _distances_to(P, n_p, B, nb, out):  # pragma: no cover - compiled
    """out[k] = max(0, signed distance of polygon P[k] (n_p vertices) and B (nb))."""
    wit = np.empty(6)
    for k in range(P.shape[0]):
        out[k] = max(0.0, signed_distance(P[k], n_p, B, nb, wit))


def polygon_distances(polys: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances [m] of each convex CCW polygon ``polys[k]`` (K, V, 2) to the polygon ``b``
    (V_b, 2), 0 where they touch or overlap: (K,), :func:`polygon_distance` of each."""
    P = np.ascontiguousarray(polys, dtype=np.float64)
    B = np.ascontiguousarray(b, dtype=np.float64)
    out = np.empty(P.shape[0])
    _distances_to(P, P.shape[1], B, B.shape[0], out)
    return out
