"""Signed distances of every checked pair (body-obstacle and self), batched and compiled.

For configurations given by their absolute body angles ``phi`` (K, n+1) [rad] (the
cumulative sum of the DEM's relative angles ``q``), :func:`pair_distances` returns, for
every *checked pair* of a :class:`~ffplanner.collision.world.SATWorld`, the signed distance
[m] of the two convex polygons in the inertial frame:

* the exact Euclidean distance when they are disjoint (the minimum over the vertex-to-edge
  distances of both polygons, exact for disjoint convex polygons);
* otherwise the (non-positive) best Separating Axis gap: 0 when they touch, minus the
  penetration depth along the best edge normal when they overlap.

Either way the value never exceeds the true (unsigned) distance.  With a finite ``cutoff``
pairs whose bounding boxes are farther apart than it get the boxes' gap instead (also never
above the true distance, and above ``cutoff``).

The pairs are, in this order (:func:`pair_labels` names them): every body with every
obstacle (body-major: pair ``j * n_obstacles + o``), then ``SATWorld.self_pairs`` (the
non-adjacent bodies).  The SM is built as in :func:`ffplanner.kinematics.sm_body_frames`
(end-effector first, then back along the chain).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .world import SATWorld

__all__ = ["pair_distances", "pair_labels", "pair_bodies"]


@numba.njit(cache=True, nogil=True, inline="always")
def _signed_distance(A, na, B, nb):  # pragma: no cover - compiled
    """Signed distance of two convex polygons (either orientation), see the module doc."""
    gap = -math.inf
    for side in range(2):
        X = A if side == 0 else B
        nx = na if side == 0 else nb
        Y = B if side == 0 else A
        ny = nb if side == 0 else na
        for i in range(nx):
            j = i + 1 if i + 1 < nx else 0
            ex = X[j, 0] - X[i, 0]
            ey = X[j, 1] - X[i, 1]
            norm = math.sqrt(ex * ex + ey * ey)
            ux = ey / norm
            uy = -ex / norm
            xmin = math.inf
            xmax = -math.inf
            for v in range(nx):
                p = ux * X[v, 0] + uy * X[v, 1]
                xmin = min(xmin, p)
                xmax = max(xmax, p)
            ymin = math.inf
            ymax = -math.inf
            for v in range(ny):
                p = ux * Y[v, 0] + uy * Y[v, 1]
                ymin = min(ymin, p)
                ymax = max(ymax, p)
            gap = max(gap, ymin - xmax, xmin - ymax)
    if gap <= 0.0:
        return gap
    best = math.inf
    for side in range(2):
        X = A if side == 0 else B  # edges
        nx = na if side == 0 else nb
        Y = B if side == 0 else A  # vertices
        ny = nb if side == 0 else na
        for i in range(nx):
            j = i + 1 if i + 1 < nx else 0
            ax = X[i, 0]
            ay = X[i, 1]
            ex = X[j, 0] - ax
            ey = X[j, 1] - ay
            ee = ex * ex + ey * ey
            for v in range(ny):
                px = Y[v, 0] - ax
                py = Y[v, 1] - ay
                t = min(1.0, max(0.0, (px * ex + py * ey) / ee))
                dx = px - t * ex
                dy = py - t * ey
                best = min(best, dx * dx + dy * dy)
    return math.sqrt(best)


@numba.njit(cache=True, nogil=True, inline="always")
def _box_gap(amin, amax, bmin, bmax):  # pragma: no cover - compiled
    """Distance between two axis-aligned boxes: a lower bound on their contents' distance."""
    gx = max(0.0, bmin[0] - amax[0], amin[0] - bmax[0])
    gy = max(0.0, bmin[1] - amax[1], amin[1] - bmax[1])
    return math.sqrt(gx * gx + gy * gy)


@numba.njit(cache=True, nogil=True)
def _pair_kernel(PHI, W, lengths, shapes, shape_n, obst, obst_n, omin, omax, self_pairs,
                 cutoff, out):  # pragma: no cover - compiled
    """out[r, p]: signed distance of pair p at absolute angles PHI[r] (module order), or
    the bounding-box gap (a lower bound) where that gap exceeds ``cutoff``."""
    R = PHI.shape[0]
    n = W.shape[0]
    V = shapes.shape[1]
    n_obs = obst.shape[0]
    world = np.empty((n, V, 2))
    bmin = np.empty((n, 2))
    bmax = np.empty((n, 2))
    c = np.empty(n)
    s = np.empty(n)
    for r in range(R):
        ex = 0.0
        ey = 0.0
        for i in range(n):
            c[i] = math.cos(PHI[r, i])
            s[i] = math.sin(PHI[r, i])
            ex += W[i] * c[i]
            ey += W[i] * s[i]
        px = ex
        py = ey
        for i in range(n - 1, -1, -1):
            px -= lengths[i] * c[i]
            py -= lengths[i] * s[i]
            for d in range(2):
                bmin[i, d] = math.inf
                bmax[i, d] = -math.inf
            for v in range(shape_n[i]):
                x = shapes[i, v, 0]
                y = shapes[i, v, 1]
                wx = px + c[i] * x - s[i] * y
                wy = py + s[i] * x + c[i] * y
                world[i, v, 0] = wx
                world[i, v, 1] = wy
                bmin[i, 0] = min(bmin[i, 0], wx)
                bmin[i, 1] = min(bmin[i, 1], wy)
                bmax[i, 0] = max(bmax[i, 0], wx)
                bmax[i, 1] = max(bmax[i, 1], wy)
        p = 0
        for i in range(n):
            for o in range(n_obs):
                g = _box_gap(bmin[i], bmax[i], omin[o], omax[o])
                if g > cutoff:
                    out[r, p] = g
                else:
                    out[r, p] = _signed_distance(world[i], shape_n[i], obst[o], obst_n[o])
                p += 1
        for k in range(self_pairs.shape[0]):
            a = self_pairs[k, 0]
            b = self_pairs[k, 1]
            g = _box_gap(bmin[a], bmax[a], bmin[b], bmax[b])
            if g > cutoff:
                out[r, p] = g
            else:
                out[r, p] = _signed_distance(world[a], shape_n[a], world[b], shape_n[b])
            p += 1


def pair_bodies(world: SATWorld) -> np.ndarray:
    """(P, 2) int: for each checked pair, its body and the obstacle index (``-1 - o``), or
    its two bodies (self pairs); module order."""
    n1 = world.model.n_bodies
    n_obs = len(world.obstacles)
    obs = np.array([(j, -1 - o) for j in range(n1) for o in range(n_obs)], dtype=np.int64)
    return np.concatenate([obs.reshape(-1, 2), world.self_pairs.reshape(-1, 2)], axis=0)


def pair_labels(world: SATWorld) -> tuple[str, ...]:
    """Readable names of the checked pairs ("link3 / obstacle 0", "base / link3")."""
    names = [b.name for b in world.model.bodies]
    out = []
    for a, b in pair_bodies(world):
        out.append(f"{names[a]} / " + (f"obstacle {-1 - b}" if b < 0 else names[b]))
    return tuple(out)


def pair_distances(world: SATWorld, phi: np.ndarray, cutoff: float = math.inf) -> np.ndarray:
    """Signed distance [m] of every checked pair at absolute angles ``phi`` (K, n+1) [rad].

    Returns (K, P), pairs in the module order.  ``phi`` is ``numpy.cumsum(q, axis=-1)`` of
    DEM configurations ``q``.  Where the pair's axis-aligned bounding boxes are farther
    apart than ``cutoff`` [m], their gap is returned instead (a cheaper lower bound).
    """
    phi = np.ascontiguousarray(np.atleast_2d(np.asarray(phi, dtype=np.float64)))
    n1 = world.model.n_bodies
    if phi.ndim != 2 or phi.shape[1] != n1:
        raise ValueError(f"phi must have shape (K, {n1}), got {phi.shape}")
    P = n1 * len(world.obstacles) + len(world.self_pairs)
    out = np.empty((phi.shape[0], P))
    _pair_kernel(phi, world._W, world._lengths, world._shapes, world._shape_n, world._obst,
                 world._obst_n, world._omin, world._omax, world.self_pairs, float(cutoff), out)
    return out
