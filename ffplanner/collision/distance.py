"""Signed distances of every checked pair (body-obstacle and self), batched and compiled.

For configurations given by their absolute body angles ``phi`` (K, n+1) [rad] (the
cumulative sum of the DEM's relative angles ``q``), :func:`pair_distances` returns, for
every *checked pair* of a :class:`~ffplanner.collision.world.SATWorld`, the signed distance
[m] of the two convex counter-clockwise polygons in the inertial frame
(:func:`ffplanner.collision.polydist.signed_distance`, the package's one polygon distance,
also the refinement's, with witness points): the exact Euclidean distance when they are
disjoint, otherwise the (non-positive) best Separating Axis gap; it never exceeds the true
(unsigned) distance.  With a finite ``cutoff``
pairs whose bounding boxes are farther apart than it get the boxes' gap instead (also never
above the true distance, and above ``cutoff``).

The pairs are, in this order (:func:`pair_labels` names them): every body with every
obstacle (body-major: pair ``j * n_obstacles + o``), then ``SATWorld.self_pairs`` (the
non-adjacent bodies).  The bodies are placed by the kinematics core
(:mod:`ffplanner.core.kincore`: Build SM from the end-effector back, as the SAT world).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ffplanner.collision.polydist import signed_distance
from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.collision.world import SATWorld
from ffplanner.core.kincore import cos_sin_absolute, place_bodies, placement_scratch, sm_origins
from ffplanner.core.treecore import tree_origins

__all__ = ["pair_distances", "pair_labels", "pair_bodies", "signed_distance"]


@numba.njit(cache=True, nogil=True, inline="always")
def _box_gap(amin, amax, bmin, bmax):  # pragma: no cover - compiled
    """Distance between two axis-aligned boxes: a lower bound on their contents' distance."""
    gx = max(0.0, bmin[0] - amax[0], amin[0] - bmax[0])
    gy = max(0.0, bmin[1] - amax[1], amin[1] - bmax[1])
    return math.sqrt(gx * gx + gy * gy)


@numba.njit(cache=True, nogil=True, inline="always")
def _pair_value(A, na, amin, amax, B, nb, bmin, bmax, cutoff, wit):  # pragma: no cover
    """The signed distance of A and B, or their boxes' gap where it exceeds ``cutoff``."""
    g = _box_gap(amin, amax, bmin, bmax)
    if g > cutoff:
        return g
    return signed_distance(A, na, B, nb, wit)


@numba.njit(cache=True, nogil=True, inline="always")
def _placed_pair_values(shapes, shape_n, obst, obst_n, omin, omax, self_pairs, cutoff, world,
                        bmin, bmax, ox, oy, c, s, wit, out):  # pragma: no cover - compiled
    """out[p]: the value of every checked pair (module order) of the bodies placed at
    origins ``(ox, oy)`` [m] with absolute-angle cos / sin ``(c, s)``."""
    n = shape_n.shape[0]
    n_obs = obst.shape[0]
    place_bodies(shapes, shape_n, ox, oy, c, s, world, bmin, bmax)
    p = 0
    for i in range(n):
        for o in range(n_obs):
            out[p] = _pair_value(world[i], shape_n[i], bmin[i], bmax[i], obst[o], obst_n[o],
                                 omin[o], omax[o], cutoff, wit)
            p += 1
    for k in range(self_pairs.shape[0]):
        a = self_pairs[k, 0]
        b = self_pairs[k, 1]
        out[p] = _pair_value(world[a], shape_n[a], bmin[a], bmax[a], world[b], shape_n[b],
                             bmin[b], bmax[b], cutoff, wit)
        p += 1


@numba.njit(cache=True, nogil=True)
def _pair_kernel(PHI, W, lengths, shapes, shape_n, obst, obst_n, omin, omax, self_pairs,
                 cutoff, out):  # pragma: no cover - compiled
    """out[r, p]: signed distance of pair p at absolute angles PHI[r] (module order), or
    the bounding-box gap (a lower bound) where that gap exceeds ``cutoff``; a chain's
    bodies placed by Build SM."""
    world, bmin, bmax, ox, oy, c, s = placement_scratch(W.shape[0], shapes.shape[1])
    wit = np.empty(6)
    for r in range(PHI.shape[0]):
        cos_sin_absolute(PHI[r], c, s)
        sm_origins(W, lengths, c, s, ox, oy)
        _placed_pair_values(shapes, shape_n, obst, obst_n, omin, omax, self_pairs, cutoff,
                            world, bmin, bmax, ox, oy, c, s, wit, out[r])


@numba.njit(cache=True, nogil=True)
def _tree_pair_kernel(PHI, O, shapes, shape_n, obst, obst_n, omin, omax, self_pairs, cutoff,
                      out):  # pragma: no cover - compiled
    """:func:`_pair_kernel` of a tree: its bodies placed by the tree core
    (:func:`~ffplanner.core.treecore.tree_origins`) at absolute angles PHI[r]."""
    world, bmin, bmax, ox, oy, c, s = placement_scratch(O.shape[0], shapes.shape[1])
    wit = np.empty(6)
    for r in range(PHI.shape[0]):
        cos_sin_absolute(PHI[r], c, s)
        tree_origins(O, c, s, ox, oy)
        _placed_pair_values(shapes, shape_n, obst, obst_n, omin, omax, self_pairs, cutoff,
                            world, bmin, bmax, ox, oy, c, s, wit, out[r])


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
    if isinstance(world, TreeSATWorld):  # the absolute angles of tree_absolute_angles
        _tree_pair_kernel(phi, world.tree_arrays.O, *world.shape_arrays(), world.self_pairs,
                          float(cutoff), out)
    else:
        _pair_kernel(phi, *world.geometry_arrays(), world.self_pairs, float(cutoff), out)
    return out
