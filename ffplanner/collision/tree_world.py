"""The SAT world check of a tree model (two arms on one base): joint limits, obstacles and
every pair of bodies not joined by a joint (siblings and links of different arms included;
siblings mounted at the same point are exempt).  The same protocol and SAT as
:class:`ffplanner.collision.world.SATWorld`; the bodies are placed by the tree core
(:func:`ffplanner.core.treecore.tree_frames`).  Touching counts as collision.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from ffplanner.collision.sat import _sat_pair_nb, pack_polygons
from ffplanner.collision.world import SATWorld, polygon_distance
from ffplanner.core.kincore import place_bodies, placement_scratch
from ffplanner.core.treecore import TreeArrays, tree_frames
from ffplanner.core.treekin import tree_body_polygons
from ffplanner.model.arm import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = ["TreeSATWorld", "tree_self_pairs", "make_sat_world"]


def tree_self_pairs(model: ArmModel) -> np.ndarray:
    """(P, 2) int64 body pairs checked for self-collision: every pair not joined by a joint
    (parent and child), except siblings mounted at the same point."""
    par = model.parents
    at = model.mounts
    pairs = []
    for i in range(model.n_bodies):
        for j in range(i + 1, model.n_bodies):
            if par[j] == i or par[i] == j:
                continue
            if par[i] == par[j] and i > 0 and np.array_equal(at[i], at[j]):
                continue
            pairs.append((i, j))
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


@numba.njit(cache=True, nogil=True)
def _tree_world_kernel(Q, parent, moff, O, lo, hi, shapes, shape_n, obst, obst_n, omin, omax,
                       self_pairs, group, out):  # pragma: no cover - compiled
    """out[g] = True if all ``group`` consecutive configurations of group g are valid."""
    K = Q.shape[0]
    n = parent.shape[0]
    V = shapes.shape[1]
    world, bmin, bmax, ox, oy, c, s = placement_scratch(n, V)
    phi = np.empty(n)
    scratch = np.empty((V + obst.shape[1] + V, 2))
    for g in range(K // group):
        ok = True
        for r in range(g * group, (g + 1) * group):
            q = Q[r]
            for j in range(1, n):
                if q[j] < lo[j - 1] or q[j] > hi[j - 1]:
                    ok = False
            if not ok:
                break
            tree_frames(q, parent, moff, O, ox, oy, c, s, phi)
            place_bodies(shapes, shape_n, ox, oy, c, s, world, bmin, bmax)
            for i in range(n):
                for o in range(obst.shape[0]):
                    if (bmax[i, 0] < omin[o, 0] or omax[o, 0] < bmin[i, 0]
                            or bmax[i, 1] < omin[o, 1] or omax[o, 1] < bmin[i, 1]):
                        continue
                    if _sat_pair_nb(world[i], shape_n[i], obst[o], obst_n[o], scratch, False):
                        ok = False
                        break
                if not ok:
                    break
            if not ok:
                break
            for p in range(self_pairs.shape[0]):
                a = self_pairs[p, 0]
                b = self_pairs[p, 1]
                if _sat_pair_nb(world[a], shape_n[a], world[b], shape_n[b], scratch, True):
                    ok = False
                    break
            if not ok:
                break
        out[g] = ok


@dataclass
class TreeSATWorld:
    """Validity checker of a tree (the :class:`~ffplanner.collision.world.SATWorld`
    interface: ``valid``, ``valid_paths``, ``is_valid``, ``within_limits``,
    ``body_polygons``, ``clearance``); ``obstacles`` convex CCW polygons [m]."""

    model: ArmModel
    dem: TreeDEM
    obstacles: Sequence[np.ndarray] = ()
    limit_margin: float = 0.0  # rad: the actuated joints stay this far inside their limits

    def __post_init__(self) -> None:
        m = self.model
        self._a = TreeArrays(self.dem)
        self._lo = np.ascontiguousarray(m.joint_lower, dtype=np.float64) + self.limit_margin
        self._hi = np.ascontiguousarray(m.joint_upper, dtype=np.float64) - self.limit_margin
        self._shapes, self._shape_n = pack_polygons([b.shape for b in m.bodies])
        obs = [np.asarray(o, dtype=float) for o in self.obstacles]
        self._obst, self._obst_n = pack_polygons(obs)
        self._omin = np.array([o.min(axis=0) for o in obs]).reshape(-1, 2)
        self._omax = np.array([o.max(axis=0) for o in obs]).reshape(-1, 2)
        self.self_pairs = tree_self_pairs(m)

    def valid(self, Q: np.ndarray) -> np.ndarray:
        """Validity of each configuration in ``Q`` (..., n+1) -> bool (...)."""
        Q = np.asarray(Q, dtype=np.float64)
        flat = np.ascontiguousarray(Q.reshape(-1, Q.shape[-1]))
        out = np.empty(flat.shape[0], dtype=np.bool_)
        self._run(flat, 1, out)
        return out.reshape(Q.shape[:-1])

    def valid_paths(self, Q: np.ndarray) -> np.ndarray:
        """For (B, S, n+1) configurations: True where all S steps of row b are valid."""
        Q = np.asarray(Q, dtype=np.float64)
        B, S, n1 = Q.shape
        out = np.empty(B, dtype=np.bool_)
        self._run(np.ascontiguousarray(Q.reshape(B * S, n1)), S, out)
        return out

    def is_valid(self, q: np.ndarray) -> bool:
        return bool(self.valid(np.asarray(q)[None])[0])

    def within_limits(self, Q: np.ndarray) -> np.ndarray:
        Q = np.asarray(Q)
        return np.all((Q[..., 1:] >= self._lo) & (Q[..., 1:] <= self._hi), axis=-1)

    def _run(self, flat: np.ndarray, group: int, out: np.ndarray) -> None:
        a = self._a
        _tree_world_kernel(flat, a.parent, a.moff, a.O, self._lo, self._hi, self._shapes,
                           self._shape_n, self._obst, self._obst_n, self._omin, self._omax,
                           self.self_pairs, group, out)

    def body_polygons(self, q: np.ndarray) -> list[np.ndarray]:
        """The bodies' polygons [m, inertial frame] at ``q``."""
        return tree_body_polygons(self.model, self.dem, np.asarray(q, dtype=float))

    def clearance(self, q: np.ndarray) -> float:
        """Smallest distance [m] from any body to any obstacle (inf with no obstacles)."""
        best = math.inf
        for o in self.obstacles:
            for p in self.body_polygons(q):
                best = min(best, polygon_distance(p, np.asarray(o)))
        return best


def make_sat_world(model: ArmModel, dem, obstacles: Sequence[np.ndarray] = (),
                   self_margin: float = 0.0, limit_margin: float = 0.0):
    """The SAT world of a model: :class:`TreeSATWorld` for a tree, else
    :class:`~ffplanner.collision.world.SATWorld`; ``self_margin`` [m] and ``limit_margin``
    [rad] as :class:`~ffplanner.collision.world.SATWorld`'s (a tree keeps the joint-limit
    margin; its self pairs are checked for touching, the certificate still holds every
    plan to the clearance margin)."""
    if isinstance(dem, TreeDEM):
        return TreeSATWorld(model, dem, obstacles, limit_margin=limit_margin)
    return SATWorld(model, dem, obstacles, self_margin=self_margin, limit_margin=limit_margin)
