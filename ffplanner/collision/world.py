"""The arm's world check with the paper's SAT: joint limits, obstacles, self-collision.

The validity of a DEM configuration ``q`` (relative angles [rad]) is decided as in the
paper's Collision Detection block: the actuated joints' limits are checked first (and
SAT is skipped when they fail); then every SM body polygon (built through Build SM, in the
inertial frame) is tested against every obstacle, and every pair of non-adjacent bodies
against each other (adjacent bodies share a joint and are kept apart by the limits).
Touching counts as collision.

Everything for a batch of configurations runs in one compiled call (frames, transforms,
SAT with an AABB prefilter, early exit), the path the planner uses for every integration
step of every candidate expansion.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from ffplanner.collision.polydist import polygon_distance, polygon_distances
from ffplanner.collision.sat import _sat_pair_nb, pack_polygons, sat_collide
from ffplanner.core.kincore import place_bodies, placement_scratch, sm_frames, sm_lengths
from ffplanner.core.kinematics import sm_body_polygons
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import ArmModel

__all__ = ["SATWorld", "body_polygons", "collision_report", "config_valid", "inflate_polygon",
           "polygon_distance"]


def body_polygons(model: ArmModel, dem: DEMParameters, q: np.ndarray) -> list[np.ndarray]:
    """The SM bodies' convex polygons in the inertial frame [m] for configuration ``q``."""
    return sm_body_polygons(model, dem, np.asarray(q, dtype=float))


def inflate_polygon(poly: np.ndarray, margin: float) -> np.ndarray:
    """A convex counter-clockwise polygon grown by ``margin`` [m]: every edge moved
    outward by ``margin``, the vertices where the moved edges meet (mitred corners).

    The result contains every point within ``margin`` of ``poly`` (it contains the
    Minkowski sum with a disc of that radius), so a configuration valid against it keeps at
    least ``margin`` of clearance from ``poly``.  Collinear vertices are moved along
    their edge's normal.
    """
    poly = np.asarray(poly, dtype=float)
    if margin == 0:
        return poly.copy()
    d = np.roll(poly, -1, axis=0) - poly
    n = np.stack([d[:, 1], -d[:, 0]], axis=1) / np.hypot(d[:, 0], d[:, 1])[:, None]  # outward
    c = np.einsum("ij,ij->i", n, poly) + margin
    n_prev, c_prev = np.roll(n, 1, axis=0), np.roll(c, 1)
    det = n_prev[:, 0] * n[:, 1] - n_prev[:, 1] * n[:, 0]
    safe = np.where(np.abs(det) > 1e-12, det, 1.0)
    x = (c_prev * n[:, 1] - c * n_prev[:, 1]) / safe
    y = (n_prev[:, 0] * c - n[:, 0] * c_prev) / safe
    out = np.stack([x, y], axis=1)
    straight = np.abs(det) <= 1e-12
    out[straight] = poly[straight] + margin * n[straight]
    return out


@numba.njit(cache=True, nogil=True, inline="always")
def within_bounds(q, lo, hi):  # pragma: no cover - compiled
    """The actuated joints ``q[1:n+1]`` within ``[lo, hi]`` (n,) [rad]."""
    for j in range(1, lo.shape[0] + 1):
        if q[j] < lo[j - 1] or q[j] > hi[j - 1]:
            return False
    return True


@numba.njit(cache=True, nogil=True, inline="always")
def placed_valid(shapes, shape_n, obst, obst_n, omin, omax, self_pairs, self_shapes,
                 grow_self, world, bmin, bmax, grown, gmin, gmax, ox, oy, c, s,
                 scratch):  # pragma: no cover - compiled
    """Validity of the bodies placed at origins ``(ox, oy)`` [m] with absolute-angle
    cos / sin ``(c, s)`` (a chain's or a tree's frames): SAT against every obstacle (AABB
    prefilter) and between the ``self_pairs`` (on ``self_shapes``, the bodies grown by half
    the self margin, when ``grow_self``).  Scratch as :func:`config_valid`'s."""
    n = shape_n.shape[0]
    place_bodies(shapes, shape_n, ox, oy, c, s, world, bmin, bmax)
    for i in range(n):
        for o in range(obst.shape[0]):
            if (bmax[i, 0] < omin[o, 0] or omax[o, 0] < bmin[i, 0]
                    or bmax[i, 1] < omin[o, 1] or omax[o, 1] < bmin[i, 1]):
                continue  # bounding boxes apart: no SAT needed
            if _sat_pair_nb(world[i], shape_n[i], obst[o], obst_n[o], scratch, False):
                return False
    if grow_self and self_pairs.shape[0] > 0:
        place_bodies(self_shapes, shape_n, ox, oy, c, s, grown, gmin, gmax)
    for p in range(self_pairs.shape[0]):
        a = self_pairs[p, 0]
        b = self_pairs[p, 1]
        if _sat_pair_nb(grown[a], shape_n[a], grown[b], shape_n[b], scratch, True):
            return False
    return True


@numba.njit(cache=True, nogil=True, inline="always")
def check_scratch(n, V, V_obst, grow_self):  # pragma: no cover - compiled
    """The scratch of :func:`placed_valid` for n bodies of at most V vertices and obstacles
    of at most V_obst: ``(world, bmin, bmax, ox, oy, c, s, grown, gmin, gmax, scratch)``
    (``grown`` is ``world`` unless ``grow_self``)."""
    world, bmin, bmax, ox, oy, c, s = placement_scratch(n, V)
    grown = np.empty_like(world) if grow_self else world
    gmin = np.empty_like(bmin)
    gmax = np.empty_like(bmax)
    scratch = np.empty((V + V_obst + V, 2))
    return world, bmin, bmax, ox, oy, c, s, grown, gmin, gmax, scratch


@numba.njit(cache=True, nogil=True, inline="always")
def config_valid(q, W, lengths, lo, hi, shapes, shape_n, obst, obst_n, omin, omax,
                 self_pairs, self_shapes, grow_self, world, bmin, bmax, grown, gmin, gmax,
                 ox, oy, c, s, scratch):  # pragma: no cover - compiled
    """Validity of one configuration ``q`` (n+1,): the joint limits, then the bodies placed
    by Build SM (:func:`placed_valid`).  Scratch: that of
    :func:`~ffplanner.core.kincore.placement_scratch`, ``grown`` / ``gmin`` / ``gmax``
    like ``world`` / ``bmin`` / ``bmax`` (``grown`` may be ``world`` when not
    ``grow_self``) and ``scratch`` (2V + V_obst, 2)."""
    if not within_bounds(q, lo, hi):
        return False
    sm_frames(q, W, lengths, ox, oy, c, s)
    return placed_valid(shapes, shape_n, obst, obst_n, omin, omax, self_pairs, self_shapes,
                        grow_self, world, bmin, bmax, grown, gmin, gmax, ox, oy, c, s,
                        scratch)


@numba.njit(cache=True, nogil=True)
def _world_kernel(Q, W, lengths, lo, hi, shapes, shape_n, obst, obst_n, omin, omax,
                  self_pairs, self_shapes, grow_self, group, out):  # pragma: no cover
    """out[g] = True if all ``group`` consecutive configurations of group g are valid.

    Self pairs are tested on ``self_shapes`` (the bodies grown by half the self margin)
    when ``grow_self``, else on ``shapes``."""
    K = Q.shape[0]
    (world, bmin, bmax, ox, oy, c, s, grown, gmin, gmax,
     scratch) = check_scratch(W.shape[0], shapes.shape[1], obst.shape[1], grow_self)
    G = K // group
    for g in range(G):
        ok = True
        for r in range(g * group, (g + 1) * group):
            if not config_valid(Q[r], W, lengths, lo, hi, shapes, shape_n, obst, obst_n,
                                omin, omax, self_pairs, self_shapes, grow_self, world, bmin,
                                bmax, grown, gmin, gmax, ox, oy, c, s, scratch):
                ok = False
                break
        out[g] = ok


@dataclass
class SATWorld:
    """Validity checker (OMPL's StateValidityChecker role) with the hand-written SAT.

    ``obstacles`` are convex CCW polygons in the inertial frame [m].  ``self_margin`` [m]:
    non-adjacent bodies must stay more than this apart (each is grown by half of it,
    :func:`inflate_polygon`, for the self pairs only; 0: touching is the only
    self-collision).  The obstacle checks use the true bodies: grow the obstacles for an
    obstacle margin.  ``limit_margin`` [rad]: the actuated joints must stay this far inside
    their limits.
    """

    model: ArmModel
    dem: DEMParameters
    obstacles: Sequence[np.ndarray] = ()
    self_margin: float = 0.0
    limit_margin: float = 0.0

    def __post_init__(self) -> None:
        m = self.model
        if not (math.isfinite(self.limit_margin) and self.limit_margin >= 0):
            raise ValueError(f"limit_margin must be finite and >= 0 (got {self.limit_margin})")
        self._lo = np.ascontiguousarray(m.joint_lower, dtype=np.float64) + self.limit_margin
        self._hi = np.ascontiguousarray(m.joint_upper, dtype=np.float64) - self.limit_margin
        self._shapes, self._shape_n = pack_polygons([b.shape for b in m.bodies])
        if not (math.isfinite(self.self_margin) and self.self_margin >= 0):
            raise ValueError(f"self_margin must be finite and >= 0 (got {self.self_margin})")
        self._self_shapes = (pack_polygons([inflate_polygon(b.shape, self.self_margin / 2)
                                            for b in m.bodies])[0]
                             if self.self_margin > 0 else self._shapes)
        obs = [np.asarray(o, dtype=float) for o in self.obstacles]
        self._obst, self._obst_n = pack_polygons(obs)
        self._omin = np.array([o.min(axis=0) for o in obs]).reshape(-1, 2)
        self._omax = np.array([o.max(axis=0) for o in obs]).reshape(-1, 2)
        self.self_pairs = self._checked_self_pairs()
        self._setup_kinematics()

    def _checked_self_pairs(self) -> np.ndarray:
        """(P, 2) int64: the non-adjacent bodies of the chain."""
        n = self.model.n_bodies
        pairs = [(i, j) for i in range(n) for j in range(i + 2, n)]
        return np.array(pairs, dtype=np.int64).reshape(-1, 2)

    def _setup_kinematics(self) -> None:
        """The chain's arrays of Build SM."""
        self._W = np.ascontiguousarray(self.dem.W, dtype=np.float64)
        self._lengths = sm_lengths(self.model)

    @property
    def lengths(self) -> np.ndarray:
        """(n+1,) [m]: the SM lengths of the bodies (read-only use)."""
        return self._lengths

    @property
    def joint_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The actuated joints' lower and upper limits (n,) [rad, relative angles]."""
        return self._lo, self._hi

    def shape_arrays(self) -> tuple[np.ndarray, ...]:
        """The packed polygons of the compiled kernels: ``(shapes, shape_n, obstacles,
        obstacle_n, obstacle_min, obstacle_max)`` (read-only use)."""
        return (self._shapes, self._shape_n, self._obst, self._obst_n, self._omin,
                self._omax)

    def geometry_arrays(self) -> tuple[np.ndarray, ...]:
        """``(W, lengths)`` of Build SM, then :meth:`shape_arrays` (read-only use)."""
        return (self._W, self._lengths, *self.shape_arrays())

    def check_arrays(self) -> tuple:
        """The arrays of :func:`placed_valid` after the frames, with the joint bounds first:
        ``(lo, hi, shapes, shape_n, obstacles, obstacle_n, obstacle_min, obstacle_max,
        self_pairs, self_shapes, grow_self)``."""
        return (self._lo, self._hi, *self.shape_arrays(), self.self_pairs,
                self._self_shapes, self.self_margin > 0)

    def valid(self, Q: np.ndarray) -> np.ndarray:
        """Validity of each configuration in ``Q`` (..., n+1) -> bool (...)."""
        Q = np.asarray(Q, dtype=np.float64)
        shape = Q.shape[:-1]
        flat = np.ascontiguousarray(Q.reshape(-1, Q.shape[-1]))
        out = np.empty(flat.shape[0], dtype=np.bool_)
        self._run(flat, 1, out)
        return out.reshape(shape)

    def valid_paths(self, Q: np.ndarray) -> np.ndarray:
        """For (B, S, n+1) configurations: True where all S steps of row b are valid."""
        Q = np.asarray(Q, dtype=np.float64)
        B, S, n1 = Q.shape
        out = np.empty(B, dtype=np.bool_)
        self._run(np.ascontiguousarray(Q.reshape(B * S, n1)), S, out)
        return out

    def is_valid(self, q: np.ndarray) -> bool:
        """Validity of one configuration."""
        return bool(self.valid(np.asarray(q)[None])[0])

    def within_limits(self, Q: np.ndarray) -> np.ndarray:
        Q = np.asarray(Q)
        return np.all((Q[..., 1:] >= self._lo) & (Q[..., 1:] <= self._hi), axis=-1)

    def kernel_args(self) -> tuple:
        """The arrays of :func:`config_valid` after ``q`` (the compiled expansion's)."""
        return (self._W, self._lengths, *self.check_arrays())

    def _run(self, flat: np.ndarray, group: int, out: np.ndarray) -> None:
        _world_kernel(flat, *self.kernel_args(), group, out)

    def body_polygons(self, q: np.ndarray) -> list[np.ndarray]:
        return body_polygons(self.model, self.dem, q)

    def clearance(self, q: np.ndarray) -> float:
        """Smallest distance [m] from any SM body to any obstacle (inf with no obstacles)."""
        polys = self.body_polygons(q)
        best = math.inf
        for o in self.obstacles:
            for p in polys:
                best = min(best, polygon_distance(p, np.asarray(o)))
        return best


def min_clearance(world: SATWorld, Q: np.ndarray) -> float:
    """Smallest body-to-obstacle distance [m] over configurations ``Q`` (K, n+1).

    0 if any configuration collides; inf with no obstacles.  One compiled pass per body and
    obstacle (:func:`~ffplanner.collision.polydist.polygon_distances`).
    """
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    if not world.obstacles:
        return math.inf
    if not np.all(world.valid(Q)):
        return 0.0
    best = math.inf
    for poly in sm_body_polygons(world.model, world.dem, Q):  # (K, V, 2) per body
        poly = np.ascontiguousarray(poly, dtype=np.float64)
        for o in world.obstacles:
            best = min(best, float(polygon_distances(poly, o).min()))
    return best


def collision_report(world, q: np.ndarray) -> str:
    """Why configuration ``q`` is invalid in ``world`` (a validity checker with ``model``,
    ``obstacles`` and ``self_pairs``, as the SAT and Coal worlds), in words: a joint limit,
    an obstacle or a self-collision."""
    model = world.model
    lo, hi = model.joint_lower, model.joint_upper
    for j in range(model.n_actuated):
        if not lo[j] <= q[j + 1] <= hi[j]:
            return f"joint {j + 2} angle {q[j + 1]:.4f} outside [{lo[j]}, {hi[j]}]"
    polys = world.body_polygons(q)
    for body, p in zip(model.bodies, polys):
        for i, o in enumerate(world.obstacles):
            if sat_collide(p, o):
                return f"body '{body.name}' collides with obstacle {i}"
    for a, b in world.self_pairs:
        if sat_collide(polys[a], polys[b]):
            return f"self-collision of '{model.bodies[a].name}' and '{model.bodies[b].name}'"
    return "valid"
