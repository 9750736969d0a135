"""The arm's world check through Coal: two cross-check backends for :class:`SATWorld`.

Both classes take the same arguments and answer the same questions as
:class:`ffplanner.collision.world.SATWorld` (``valid(Q)``, ``valid_paths(Q)``,
``is_valid(q)``, ``clearance(q)``, ``body_polygons(q)``, ``self_pairs``), with the same
rule as the paper's Collision Detection block: the actuated joints' limits are checked
first (no geometry is touched when they fail), then every SM body against every obstacle,
then every pair of non-adjacent bodies.  Touching counts as collision.

* :class:`CoalWorld` -- each SM body polygon is a Coal convex prism built once
  (:class:`~ffplanner.collision.coal_backend.CoalBody`) and only moved by a transform; the
  obstacles are a :class:`~ffplanner.collision.coal_backend.CoalPolygonSet`.  With many
  obstacles (``>= BROAD_PHASE_MIN_OBSTACLES``) the bodies are queried through Coal's
  dynamic AABB-tree collision manager (broad phase); with few, pair by pair.  One Coal
  query per pair (``robust=True``: the retry ladder of :mod:`.coal_backend`).
* :class:`PinocchioCollisionWorld` -- the Pinocchio route: the SM URDF's collision boxes
  (``sm_geometry_models``) under the planar floating root (``sm_pin_model``), the obstacles
  added as universe-fixed ``GeometryObject``s (``coal.Box`` for rectangles, ``coal.Convex``
  prisms otherwise), collision pairs robot-vs-obstacle and non-adjacent self pairs, and
  ``pin.computeCollisions`` / ``pin.computeDistance`` at the SM configuration given by
  :func:`~ffplanner.core.pinocchio_models.sm_state_from_dem`.  The URDF boxes are the bodies'
  bounding boxes, which are the bodies themselves for rectangular shapes (UARM-E).

Frames and units: inertial frame (origin = system CoM), metres, radians.  Agreement with
the exact SAT is expected except for configurations whose exact signed clearance (over all
checked pairs) is within ``COAL_TOUCH_BAND`` (1e-7 m) of zero.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable
from typing import Any

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ffplanner.collision.coal_backend import (
    GJK_TOLERANCE,
    PRISM_HALF_HEIGHT,
    CoalPolygonSet,
    _pair_collide,
    _pair_distance,
    make_collision_request,
    polygon_to_convex,
)
from ffplanner.collision.tree_world import tree_self_pairs
from ffplanner.collision.world import body_polygons
from ffplanner.core.kinematics import sm_body_frames
from ffplanner.core.pinocchio_models import sm_geometry_models, sm_pin_model, sm_state_from_dem
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import ArmModel
from ffplanner.model.urdf_write import shape_box

logger = logging.getLogger(__name__)

__all__ = [
    "BROAD_PHASE_MIN_OBSTACLES",
    "CoalWorld",
    "PinocchioCollisionWorld",
    "sm_configurations",
]

BROAD_PHASE_MIN_OBSTACLES: int = 8
"""From this many obstacles on, :class:`CoalWorld` queries Coal's AABB-tree manager."""

FloatArray = NDArray[np.float64]


def _as_polygons(obstacles: Iterable[Any]) -> list[FloatArray]:
    """Obstacle polygons (N, 2) [m, inertial] from arrays or ``Obstacle`` objects."""
    return [np.array(getattr(o, "polygon", o), dtype=np.float64) for o in obstacles]


def sm_configurations(model: ArmModel, dem: DEMParameters, Q: ArrayLike) -> FloatArray:
    """Pinocchio SM configurations ``(..., 4 + n)`` for DEM configurations ``Q (..., n+1)``.

    Batched twin of the ``q_pin`` of :func:`sm_state_from_dem`:
    ``[x, y, cos(theta_1), sin(theta_1), theta_2, ...]`` with (x, y) the base CoM [m].
    """
    Q = np.asarray(Q, dtype=np.float64)
    origins, _ = sm_body_frames(model, dem, Q)
    th = Q[..., :1]
    return np.concatenate([origins[..., 0, :], np.cos(th), np.sin(th), Q[..., 1:]], axis=-1)


class _ArmWorld:
    """What the three backends share: limits, self pairs, batching over configurations."""

    def __init__(self, model: ArmModel, dem: DEMParameters, obstacles: Iterable[Any] = ()):
        self.model = model
        self.dem = dem
        self.obstacles: list[FloatArray] = _as_polygons(obstacles)
        self._lo = np.asarray(model.joint_lower, dtype=np.float64)
        self._hi = np.asarray(model.joint_upper, dtype=np.float64)
        n = model.n_bodies
        pairs = [(i, j) for i in range(n) for j in range(i + 2, n)]
        #: (P, 2) non-adjacent body index pairs checked for self-collision (a tree: every
        #: pair not joined by a joint, :func:`~.tree_world.tree_self_pairs`)
        self.self_pairs = (tree_self_pairs(model) if model.is_tree
                           else np.array(pairs, dtype=np.int64).reshape(-1, 2))

    # -- joint limits --------------------------------------------------------------------
    def within_limits(self, Q: ArrayLike) -> NDArray[np.bool_]:
        """True where the actuated joints of ``Q (..., n+1)`` are within their limits."""
        Q = np.asarray(Q, dtype=np.float64)
        return np.all((Q[..., 1:] >= self._lo) & (Q[..., 1:] <= self._hi), axis=-1)

    def _limits_ok(self, q: FloatArray) -> bool:
        return bool(np.all(q[1:] >= self._lo) and np.all(q[1:] <= self._hi))

    # -- geometry, implemented by the backends -------------------------------------------
    def _free(self, k: int, frames: tuple[FloatArray, ...]) -> bool:
        """Collision-free test of row ``k`` of precomputed batch ``frames`` (no limits)."""
        raise NotImplementedError

    def _frames(self, flat: FloatArray) -> tuple[FloatArray, ...]:
        """Per-configuration placement data for a (K, n+1) batch."""
        raise NotImplementedError

    # -- public interface (same as SATWorld) ---------------------------------------------
    def is_valid(self, q: ArrayLike) -> bool:
        """Validity of one configuration ``q (n+1,)``: limits, obstacles, self-collision."""
        return bool(self.valid(np.asarray(q, dtype=np.float64)[None])[0])

    def valid(self, Q: ArrayLike) -> NDArray[np.bool_]:
        """Validity of each configuration in ``Q (..., n+1)`` -> bool ``(...)``."""
        Q = np.asarray(Q, dtype=np.float64)
        shape = Q.shape[:-1]
        flat = Q.reshape(-1, Q.shape[-1])
        out = self.within_limits(flat)
        idx = np.flatnonzero(out)
        if idx.size:
            frames = self._frames(flat[idx])
            for k, i in enumerate(idx):
                out[i] = self._free(k, frames)
        return out.reshape(shape)

    def valid_paths(self, Q: ArrayLike) -> NDArray[np.bool_]:
        """For ``(B, S, n+1)`` configurations: True where all S steps of row b are valid.

        Each row stops at its first invalid step (steps are checked in order).
        """
        Q = np.asarray(Q, dtype=np.float64)
        B, S, _ = Q.shape
        lim = self.within_limits(Q)
        out = np.empty(B, dtype=np.bool_)
        for b in range(B):
            bad = np.flatnonzero(~lim[b])
            stop = int(bad[0]) if bad.size else S
            ok = stop == S
            if stop:
                frames = self._frames(Q[b, :stop])
                for k in range(stop):
                    if not self._free(k, frames):
                        ok = False
                        break
            out[b] = ok
        return out

    def body_polygons(self, q: ArrayLike) -> list[FloatArray]:
        """The SM bodies' convex polygons [m], inertial frame, for configuration ``q``."""
        return body_polygons(self.model, self.dem, np.asarray(q, dtype=np.float64))

    def signed_clearance(self, q: ArrayLike) -> float:
        """Smallest signed body-to-obstacle distance [m] (< 0: penetration; inf: no map)."""
        raise NotImplementedError

    def clearance(self, q: ArrayLike) -> float:
        """Smallest distance [m] from any SM body to any obstacle: 0 if one overlaps, inf if
        there are no obstacles (as :meth:`SATWorld.clearance`; joint limits ignored)."""
        return max(0.0, self.signed_clearance(q))


class CoalWorld(_ArmWorld):
    """Validity checker on Coal prisms: rigid bodies moved by transform, optional broad phase.

    ``obstacles``: convex CCW polygons [m, inertial frame] (or ``Obstacle`` objects).
    ``broad_phase``: query Coal's ``DynamicAABBTreeCollisionManager`` (of the
    :class:`CoalPolygonSet`) instead of every body-obstacle pair; ``None`` = automatic (from
    :data:`BROAD_PHASE_MIN_OBSTACLES` obstacles on).  ``half_height`` [m]: the prisms' z
    half-extent.

    ``robust=False`` (default): one ``coal.collide`` per pair (tolerance and security margin
    ``GJK_TOLERANCE``), as Pinocchio does; measured to agree with exact SAT outside the
    ``COAL_TOUCH_BAND``.  ``robust=True``: the retry ladder of
    :mod:`~ffplanner.collision.coal_backend` for every pair found colliding (tighter inside
    the band, up to 4x slower on collisions).  Not thread-safe (bodies hold the last pose).
    """

    def __init__(
        self,
        model: ArmModel,
        dem: DEMParameters,
        obstacles: Iterable[Any] = (),
        broad_phase: bool | None = None,
        half_height: float = PRISM_HALF_HEIGHT,
        robust: bool = False,
    ) -> None:
        super().__init__(model, dem, obstacles)
        self.obstacle_set = CoalPolygonSet(self.obstacles, half_height)
        self.bodies = [self.obstacle_set.make_body(b.shape) for b in model.bodies]
        self._tfs = [coal.Transform3s() for _ in self.bodies]
        self._obstacle_geoms = [polygon_to_convex(p, half_height) for p in self.obstacles]
        self._identity = coal.Transform3s()
        if broad_phase is None:
            broad_phase = len(self.obstacles) >= BROAD_PHASE_MIN_OBSTACLES
        self.broad_phase = bool(broad_phase)
        self.robust = bool(robust)
        # this world's own request / result / callback: no state shared with other worlds
        self._req = make_collision_request()
        self._guess = np.array(self._req.cached_gjk_guess, dtype=np.float64)
        self._res = coal.CollisionResult()
        self._cb = coal.CollisionCallBackDefault()
        logger.debug("CoalWorld: %d obstacles, broad phase %s, robust %s",
                     len(self.obstacles), self.broad_phase, self.robust)

    def _frames(self, flat: FloatArray) -> tuple[FloatArray, ...]:
        """Body rotations (K, n+1, 3, 3) and translations (K, n+1, 3), inertial frame."""
        origins, phi = sm_body_frames(self.model, self.dem, flat)
        c, s = np.cos(phi), np.sin(phi)
        rot = np.zeros(phi.shape + (3, 3))
        rot[..., 0, 0] = c
        rot[..., 0, 1] = -s
        rot[..., 1, 0] = s
        rot[..., 1, 1] = c
        rot[..., 2, 2] = 1.0
        trans = np.zeros(phi.shape + (3,))
        trans[..., :2] = origins
        return rot, trans

    def _place(self, rot: FloatArray, trans: FloatArray) -> None:
        """Move every body to its (rotation, translation) row; AABBs only for the manager."""
        for body, tf, r, t in zip(self.bodies, self._tfs, rot, trans):
            tf.setRotation(r)
            tf.setTranslation(t)
            body.obj.setTransform(tf)
            if self.broad_phase:
                body.obj.computeAABB()

    def _collide(self, g1: coal.CollisionGeometry, t1: coal.Transform3s,
                 g2: coal.CollisionGeometry, t2: coal.Transform3s) -> bool:
        if self.robust:
            return _pair_collide(g1, t1, g2, t2)
        self._req.cached_gjk_guess = self._guess  # Coal overwrites it with the last ray
        self._res.clear()
        return bool(coal.collide(g1, t1, g2, t2, self._req, self._res))

    def _body_hits_obstacle(self, i: int) -> bool:
        body, tf = self.bodies[i], self._tfs[i]
        if self.broad_phase:
            if self.robust:
                return self.obstacle_set.collides_body(body)
            cb = self._cb
            cb.data.clear()
            self._req.cached_gjk_guess = self._guess
            cb.data.request = self._req
            self.obstacle_set.manager.collide(body.obj, cb)
            return bool(cb.data.result.isCollision())
        return any(self._collide(body.geometry, tf, g, self._identity)
                   for g in self._obstacle_geoms)

    def _free(self, k: int, frames: tuple[FloatArray, ...]) -> bool:
        rot, trans = frames
        self._place(rot[k], trans[k])
        for i in range(len(self.bodies)):
            if self._body_hits_obstacle(i):
                return False
        for a, b in self.self_pairs:
            if self._collide(self.bodies[a].geometry, self._tfs[a],
                             self.bodies[b].geometry, self._tfs[b]):
                return False
        return True

    def _place_one(self, q: ArrayLike) -> None:
        rot, trans = self._frames(np.asarray(q, dtype=np.float64)[None])
        self._place(rot[0], trans[0])

    def signed_clearance(self, q: ArrayLike) -> float:
        """Smallest signed body-to-obstacle distance [m] from Coal (see ``coal_distance``)."""
        if not self.obstacles:
            return math.inf
        self._place_one(q)
        best = math.inf
        for body, tf in zip(self.bodies, self._tfs):
            if self.broad_phase:
                body.obj.computeAABB()
                d = self.obstacle_set.distance_body(body)
            else:
                d = min(_pair_distance(body.geometry, tf, g, self._identity)
                        for g in self._obstacle_geoms)
            best = min(best, d)
        return best

    def self_clearance(self, q: ArrayLike) -> float:
        """Smallest signed distance [m] between non-adjacent bodies (inf if there are none)."""
        self._place_one(q)
        return min((_pair_distance(self.bodies[a].geometry, self._tfs[a],
                                   self.bodies[b].geometry, self._tfs[b])
                    for a, b in self.self_pairs), default=math.inf)


def _rectangle(poly: FloatArray, rtol: float = 1e-9) -> tuple[FloatArray, FloatArray, float] | None:
    """``(center (2,), size (2,), angle)`` if ``poly`` is a rectangle (CCW), else None."""
    if poly.shape != (4, 2):
        return None
    e = np.roll(poly, -1, axis=0) - poly
    lengths = np.hypot(e[:, 0], e[:, 1])
    scale = float(lengths.max())
    if scale <= 0.0:
        return None
    if np.any(np.abs(e[:2] + e[2:]) > rtol * scale):  # opposite edges equal and parallel
        return None
    if abs(float(e[0] @ e[1])) > rtol * scale * scale:  # a right angle
        return None
    angle = math.atan2(e[0, 1], e[0, 0])
    return poly.mean(axis=0), lengths[:2].copy(), angle


def _obstacle_geometry(poly: FloatArray, half_height: float
                       ) -> tuple[coal.CollisionGeometry, pin.SE3, str]:
    """Coal geometry, its placement in the inertial frame and its kind for one obstacle."""
    rect = _rectangle(poly)
    if rect is not None:
        center, size, angle = rect
        c, s = math.cos(angle), math.sin(angle)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        shape = coal.Box(float(size[0]), float(size[1]), 2.0 * half_height)
        return shape, pin.SE3(rot, np.array([center[0], center[1], 0.0])), "box"
    return polygon_to_convex(poly, half_height), pin.SE3.Identity(), "convex"


class PinocchioCollisionWorld(_ArmWorld):
    """Validity checker through Pinocchio's GeometryModel of the SM URDF and Coal.

    ``obstacles``: convex CCW polygons [m, inertial frame] (or ``Obstacle`` objects);
    rectangles become ``coal.Box`` objects, other polygons ``coal.Convex`` prisms, of z
    half-extent ``obstacle_half_height`` [m] (taller than the URDF's 0.05 m boxes, so no
    faces are coplanar).  ``broad_phase``: query through Pinocchio's
    ``BroadPhaseManager_DynamicAABBTreeCollisionManager`` instead of the pair list.
    Requests: security margin and GJK/EPA tolerance ``GJK_TOLERANCE`` (touching counts).
    """

    def __init__(
        self,
        model: ArmModel,
        dem: DEMParameters,
        obstacles: Iterable[Any] = (),
        broad_phase: bool = False,
        obstacle_half_height: float = PRISM_HALF_HEIGHT,
    ) -> None:
        if model.is_tree:
            raise ValueError("PinocchioCollisionWorld: chains only (a tree: use 'sat' or "
                             "'coal')")
        super().__init__(model, dem, obstacles)
        inexact = [b.name for b in model.bodies if not shape_box(b.shape)[2]]
        if inexact:
            logger.warning("PinocchioCollisionWorld: bodies %s are not rectangles; the URDF "
                           "boxes are their bounding boxes (conservative)", inexact)
        self.pin_model = sm_pin_model(model)
        self.pin_data = self.pin_model.createData()
        _, gm = sm_geometry_models(model, self.pin_model)
        #: geometry id of each SM body's collision box, in body order
        self.body_geometry_ids = [gm.getGeometryId(f"{b.name}_0") for b in model.bodies]
        if any(g >= gm.ngeoms for g in self.body_geometry_ids):
            raise ValueError("SM collision model lacks a '<body>_0' object for some body")
        self.obstacle_geometry_ids: list[int] = []
        self.obstacle_kinds: list[str] = []
        for i, poly in enumerate(self.obstacles):
            shape, placement, kind = _obstacle_geometry(poly, obstacle_half_height)
            gid = gm.addGeometryObject(pin.GeometryObject(f"obstacle_{i}", 0, 0, placement,
                                                          shape))
            self.obstacle_geometry_ids.append(gid)
            self.obstacle_kinds.append(kind)
        #: collision-pair indices of body-vs-obstacle pairs (for clearance)
        self.obstacle_pair_ids: list[int] = []
        for g in self.body_geometry_ids:
            for o in self.obstacle_geometry_ids:
                gm.addCollisionPair(pin.CollisionPair(g, o))
                self.obstacle_pair_ids.append(len(gm.collisionPairs) - 1)
        for a, b in self.self_pairs:
            gm.addCollisionPair(pin.CollisionPair(self.body_geometry_ids[a],
                                                  self.body_geometry_ids[b]))
        self.geom_model = gm
        self.geom_data = gm.createData()
        for req in self.geom_data.collisionRequests:
            req.security_margin = GJK_TOLERANCE
            req.gjk_tolerance = GJK_TOLERANCE
            req.epa_tolerance = GJK_TOLERANCE
            req.enable_contact = False
            req.num_max_contacts = 1
        for dreq in self.geom_data.distanceRequests:
            dreq.gjk_tolerance = GJK_TOLERANCE
            dreq.epa_tolerance = GJK_TOLERANCE
            dreq.enable_signed_distance = True
        self.broad_phase = bool(broad_phase)
        self.manager = (
            pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(
                self.pin_model, self.geom_model, self.geom_data)
            if self.broad_phase else None
        )
        logger.debug("PinocchioCollisionWorld: %d geometries, %d pairs", gm.ngeoms,
                     len(gm.collisionPairs))

    def sm_configuration(self, q: ArrayLike) -> FloatArray:
        """Pinocchio SM configuration ``q_pin (4 + n,)`` of DEM configuration ``q``."""
        q = np.asarray(q, dtype=np.float64)
        return sm_state_from_dem(self.model, self.dem, q, np.zeros_like(q))[0]

    def _frames(self, flat: FloatArray) -> tuple[FloatArray, ...]:
        qp = sm_configurations(self.model, self.dem, flat)
        return qp, qp, flat

    def _collides_pin(self, q_pin: FloatArray) -> bool:
        if self.manager is not None:
            return bool(pin.computeCollisions(self.pin_model, self.pin_data, self.manager,
                                              q_pin, True))
        return bool(pin.computeCollisions(self.pin_model, self.pin_data, self.geom_model,
                                          self.geom_data, q_pin, True))

    def _free(self, k: int, frames: tuple[FloatArray, ...]) -> bool:
        return not self._collides_pin(np.ascontiguousarray(frames[0][k]))

    def is_valid(self, q: ArrayLike) -> bool:
        """Validity of one configuration, through :func:`sm_state_from_dem`."""
        q = np.asarray(q, dtype=np.float64)
        if not self._limits_ok(q):
            return False
        return not self._collides_pin(self.sm_configuration(q))

    def update_placements(self, q: ArrayLike) -> pin.GeometryData:
        """Run ``pin.updateGeometryPlacements`` at DEM configuration ``q``; the geometry data."""
        pin.updateGeometryPlacements(self.pin_model, self.pin_data, self.geom_model,
                                     self.geom_data, self.sm_configuration(q))
        return self.geom_data

    def body_box_polygons(self, q: ArrayLike) -> list[FloatArray]:
        """The SM URDF collision boxes placed by Pinocchio: their xy corners (4, 2) [m],
        inertial frame, CCW from the body-frame (-x, -y) corner, one per body."""
        gd = self.update_placements(q)
        signs = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
        out = []
        for g in self.body_geometry_ids:
            half = np.asarray(self.geom_model.geometryObjects[g].geometry.halfSide)
            local = np.column_stack([signs * half[:2], np.zeros(4)])
            M = gd.oMg[g]
            out.append((local @ np.asarray(M.rotation).T + np.asarray(M.translation))[:, :2])
        return out

    def signed_clearance(self, q: ArrayLike) -> float:
        """Smallest signed body-to-obstacle distance [m] from ``pin.computeDistance``."""
        if not self.obstacles:
            return math.inf
        self.update_placements(q)
        return min(
            float(pin.computeDistance(self.geom_model, self.geom_data, k).min_distance)
            for k in self.obstacle_pair_ids
        )

