"""The SAT world check of a tree model (two arms on one base): joint limits, obstacles and
every pair of bodies not joined by a joint (siblings and links of different arms included;
siblings mounted at the same point are exempt).  The same protocol and SAT as
:class:`ffplanner.collision.world.SATWorld`; the bodies are placed by the tree core
(:func:`ffplanner.core.treecore.tree_frames`), the checks are the chain world's
(:func:`ffplanner.collision.world.placed_valid`, margins included).  Touching counts as
collision.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from ffplanner.collision.world import SATWorld, check_scratch, placed_valid, within_bounds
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
                       self_pairs, self_shapes, grow_self, group,
                       out):  # pragma: no cover - compiled
    """out[g] = True if all ``group`` consecutive configurations of group g are valid: the
    chain world's check (:func:`~ffplanner.collision.world.placed_valid`) on the bodies
    placed by the tree core."""
    K = Q.shape[0]
    n = parent.shape[0]
    (world, bmin, bmax, ox, oy, c, s, grown, gmin, gmax,
     scratch) = check_scratch(n, shapes.shape[1], obst.shape[1], grow_self)
    phi = np.empty(n)
    for g in range(K // group):
        ok = True
        for r in range(g * group, (g + 1) * group):
            q = Q[r]
            if not within_bounds(q, lo, hi):
                ok = False
                break
            tree_frames(q, parent, moff, O, ox, oy, c, s, phi)
            if not placed_valid(shapes, shape_n, obst, obst_n, omin, omax, self_pairs,
                                self_shapes, grow_self, world, bmin, bmax, grown, gmin, gmax,
                                ox, oy, c, s, scratch):
                ok = False
                break
        out[g] = ok


@dataclass
class TreeSATWorld(SATWorld):
    """Validity checker of a tree: :class:`~ffplanner.collision.world.SATWorld` (the same
    fields, margins, checks and interface) with the tree's self pairs
    (:func:`tree_self_pairs`) and its bodies placed by the tree core."""

    dem: TreeDEM

    def _checked_self_pairs(self) -> np.ndarray:
        return tree_self_pairs(self.model)

    def _setup_kinematics(self) -> None:
        self._a = TreeArrays(self.dem)

    @property
    def tree_arrays(self) -> TreeArrays:
        """The tree core's arrays of :attr:`dem` (read-only use)."""
        return self._a

    @property
    def lengths(self) -> np.ndarray:
        raise AttributeError("a tree has no SM chain lengths (see tree_arrays)")

    def geometry_arrays(self) -> tuple[np.ndarray, ...]:
        raise AttributeError("a tree's bodies are placed by tree_arrays, not Build SM")

    def kernel_args(self) -> tuple:
        raise AttributeError("the compiled expansion takes chains only")

    def _run(self, flat: np.ndarray, group: int, out: np.ndarray) -> None:
        a = self._a
        _tree_world_kernel(flat, a.parent, a.moff, a.O, *self.check_arrays(), group, out)

    def body_polygons(self, q: np.ndarray) -> list[np.ndarray]:
        """The bodies' polygons [m, inertial frame] at ``q``."""
        return tree_body_polygons(self.model, self.dem, np.asarray(q, dtype=float))


def make_sat_world(model: ArmModel, dem, obstacles: Sequence[np.ndarray] = (),
                   self_margin: float = 0.0, limit_margin: float = 0.0) -> SATWorld:
    """The SAT world of a model: :class:`TreeSATWorld` for a tree, else
    :class:`~ffplanner.collision.world.SATWorld`; ``self_margin`` [m] and ``limit_margin``
    [rad] as :class:`~ffplanner.collision.world.SATWorld`'s, for both."""
    cls = TreeSATWorld if isinstance(dem, TreeDEM) else SATWorld
    return cls(model, dem, obstacles, self_margin=self_margin, limit_margin=limit_margin)
