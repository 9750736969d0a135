"""Coal (GJK/EPA) backend for 2-D convex polygon collision, used as a cross-check for SAT.

Each 2-D polygon is extruded into a convex prism ``z in [-h, h]`` (``h = PRISM_HALF_HEIGHT``)
built from explicit vertices and outward-oriented triangles (``coal.Convex``; no qhull call).
All prisms share the same z-slab, so the 3-D distance equals the 2-D distance whenever the
polygons are separated, and the prisms intersect iff the polygons do.

Touching semantics and tolerance band
-------------------------------------
**Touching counts as collision**, as in :mod:`ffplanner.collision.sat`. Coal is run with
``GJK_TOLERANCE = 1e-9`` (Coal's default 1e-6 reports a 1e-7 gap as a collision) and a
security margin of the same size, so a pair is reported colliding when Coal's distance
estimate is ``<= 1e-9`` m. Two robustness measures are needed for prisms:

* The GJK initial guess has a z component. With Coal's default guess ``(1, 0, 0)`` every
  support query ties between the top and bottom faces, GJK runs inside the degenerate plane
  ``z = 0`` and frequently exhausts its iterations (reported as a collision) for gaps up to
  ~1e-5 m.
* GJK can still cycle (and report a collision) when the gap is ~1-30 tolerances. A
  "collision" answer without a clear EPA penetration (``distance_lower_bound`` not below
  ``-(margin + tolerance)``; a failed GJK run reports distance 0) is therefore re-checked
  with other initial guesses and then a 10x looser tolerance (``_RETRY_LADDER``); any
  "no collision" answer wins, since GJK only returns it with a separation certificate.
  Pairs that are free (the common case) or clearly penetrating cost a single Coal query.

Result: :func:`coal_collide` agrees with the exact SAT test except possibly when the true
signed distance satisfies ``|d| <= COAL_TOUCH_BAND = 1e-7`` m. Measured on 6e5 random pairs
(90 % placed at a gap of +/-1e-13..1e-3 m, coordinates up to ~15 m): every disagreement was
Coal reporting a collision for a gap <= 8.7e-9 m; without the retries the worst was 3e-8 m,
with Coal's default guess 1e-5 m. Inside the band the disagreement is conservative.
Coordinates are assumed to be within ~100 m of the origin (rounding stays << band).

Signed distance
---------------
:func:`coal_distance` returns the Euclidean distance when separated (``> 0``), ``~0`` (within
the band) when touching, and ``-depth`` when overlapping, where ``depth`` is the EPA
penetration depth of the *prisms*: it equals the 2-D penetration depth but saturates at
``2 * h`` (a prism can always be pushed out along z). Use it for clearance, not for the
magnitude of deep penetrations.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import coal
import numpy as np
from numpy.typing import ArrayLike, NDArray

logger = logging.getLogger(__name__)

PRISM_HALF_HEIGHT: float = 0.05
"""Half-height ``h`` (m) of the z-extrusion used to turn polygons into Coal prisms."""

GJK_TOLERANCE: float = 1e-9
"""GJK/EPA tolerance (m) and collision security margin of the first Coal attempt."""

COAL_TOUCH_BAND: float = 1e-7
"""Documented band (m): Coal and exact SAT may disagree only if ``|true distance| <= band``."""

FloatArray = NDArray[np.float64]

_GOLDEN_ANGLE = 2.399963229728653


def _guess(k: int) -> FloatArray:
    """k-th GJK initial guess: a horizontal direction (golden-angle spread) tilted up in z."""
    return np.array([math.cos(k * _GOLDEN_ANGLE), math.sin(k * _GOLDEN_ANGLE), 1.0])


_RETRY_LADDER: tuple[tuple[float, int], ...] = (
    (GJK_TOLERANCE, 0),
    (GJK_TOLERANCE, 1),
    (10.0 * GJK_TOLERANCE, 0),
    (10.0 * GJK_TOLERANCE, 2),
)
"""(tolerance, guess index) of successive attempts for an ambiguous near-touching pair."""


def make_collision_request(
    tolerance: float = GJK_TOLERANCE, guess: ArrayLike | None = None
) -> coal.CollisionRequest:
    """Boolean-only CollisionRequest: tolerance/margin ``tolerance``, z-tilted initial guess."""
    req = coal.CollisionRequest()
    req.gjk_tolerance = tolerance
    req.epa_tolerance = tolerance
    req.security_margin = tolerance
    req.enable_contact = False
    req.num_max_contacts = 1
    req.gjk_initial_guess = coal.GJKInitialGuess.CachedGuess
    req.cached_gjk_guess = np.asarray(_guess(0) if guess is None else guess, dtype=np.float64)
    return req


def make_distance_request(
    tolerance: float = GJK_TOLERANCE, guess: ArrayLike | None = None
) -> coal.DistanceRequest:
    """Signed-distance DistanceRequest with tolerance ``tolerance`` and z-tilted guess."""
    req = coal.DistanceRequest()
    req.gjk_tolerance = tolerance
    req.epa_tolerance = tolerance
    req.enable_signed_distance = True
    req.gjk_initial_guess = coal.GJKInitialGuess.CachedGuess
    req.cached_gjk_guess = np.asarray(_guess(0) if guess is None else guess, dtype=np.float64)
    return req


# Coal's Python ``collide``/``distance`` overwrite ``request.cached_gjk_guess`` with the final
# GJK ray, so the guess is reset before every call. These shared requests make the module's
# query functions non-reentrant across threads (fine under the GIL, one query at a time).
_COLLISION_LADDER = tuple(
    (make_collision_request(t, _guess(k)), _guess(k)) for t, k in _RETRY_LADDER
)
_DISTANCE_LADDER = tuple((make_distance_request(t, _guess(k)), _guess(k)) for t, k in _RETRY_LADDER)
_IDENTITY = coal.Transform3s()


def polygon_to_convex(poly: ArrayLike, half_height: float = PRISM_HALF_HEIGHT) -> coal.Convex:
    """Build the ``coal.Convex`` prism of a CCW convex polygon extruded to ``z in [-h, h]``."""
    p = np.asarray(poly, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3:
        raise ValueError(f"polygon must have shape (N>=3, 2), got {p.shape}")
    n = p.shape[0]
    h = float(half_height)
    pts = coal.StdVec_Vec3s()
    for z in (-h, h):
        for x, y in p:
            pts.append(np.array([x, y, z]))
    tris = coal.StdVec_Triangle()
    for i in range(1, n - 1):
        tris.append(coal.Triangle(0, i + 1, i))  # bottom face, normal -z
        tris.append(coal.Triangle(n, n + i, n + i + 1))  # top face, normal +z
    for i in range(n):
        j = (i + 1) % n
        tris.append(coal.Triangle(i, j, n + j))  # side faces, outward for CCW input
        tris.append(coal.Triangle(i, n + j, n + i))
    return coal.Convex(pts, tris)


def pose_to_transform(x: float, y: float, theta: float) -> coal.Transform3s:
    """``coal.Transform3s`` of a planar rigid motion: rotation ``theta`` about z, then (x, y)."""
    c, s = math.cos(theta), math.sin(theta)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return coal.Transform3s(rot, np.array([float(x), float(y), 0.0]))


def _pair_collide(
    g1: coal.CollisionGeometry,
    t1: coal.Transform3s,
    g2: coal.CollisionGeometry,
    t2: coal.Transform3s,
) -> bool:
    """Robust Coal collision of two placed geometries (touching counts), see module doc."""
    for attempt, (req, guess) in enumerate(_COLLISION_LADDER):
        req.cached_gjk_guess = guess
        res = coal.CollisionResult()
        if not coal.collide(g1, t1, g2, t2, req, res):
            if attempt:
                logger.debug("coal: ambiguous collision resolved as free on attempt %d", attempt)
            return False
        # distance_lower_bound is (estimated distance - security margin); a failed GJK run
        # reports distance 0, so only a penetration deeper than margin + tolerance is "clear".
        if res.distance_lower_bound < -(req.security_margin + req.gjk_tolerance):
            return True
    return True


def _pair_distance(
    g1: coal.CollisionGeometry,
    t1: coal.Transform3s,
    g2: coal.CollisionGeometry,
    t2: coal.Transform3s,
) -> float:
    """Robust Coal signed distance of two placed geometries, see module doc."""
    best = -math.inf
    for req, guess in _DISTANCE_LADDER:
        req.cached_gjk_guess = guess
        d = float(coal.distance(g1, t1, g2, t2, req, coal.DistanceResult()))
        best = max(best, d)
        if abs(d) > COAL_TOUCH_BAND:  # unambiguous (a failed GJK run reports exactly 0)
            return d
    return best


def coal_collide(a: ArrayLike, b: ArrayLike) -> bool:
    """Return True if convex polygons ``a`` and ``b`` collide according to Coal.

    Touching counts as collision. Agrees with exact SAT except possibly when the true
    distance is within ``COAL_TOUCH_BAND`` of zero (see module docstring). Builds both prisms
    on every call; for repeated queries use :class:`CoalBody` / :class:`CoalPolygonSet`.
    """
    return _pair_collide(polygon_to_convex(a), _IDENTITY, polygon_to_convex(b), _IDENTITY)


def coal_distance(a: ArrayLike, b: ArrayLike) -> float:
    """Signed minimum distance (m) between convex polygons according to Coal.

    ``> COAL_TOUCH_BAND``: separated (Euclidean distance). ``<= 0``: in collision, ``-depth``
    with the depth saturating at ``2 * PRISM_HALF_HEIGHT``. Values within the band mean
    touching / undecided (see module docstring).
    """
    return _pair_distance(polygon_to_convex(a), _IDENTITY, polygon_to_convex(b), _IDENTITY)


class CoalBody:
    """A rigid polygon (body frame) whose Coal prism is built once and then only moved.

    :meth:`set_pose` updates the ``coal.Transform3s`` and AABB; the hull is never rebuilt.
    """

    def __init__(self, body_poly: ArrayLike, half_height: float = PRISM_HALF_HEIGHT) -> None:
        self.body_poly: FloatArray = np.array(body_poly, dtype=np.float64)
        self.geometry = polygon_to_convex(self.body_poly, half_height)
        self.obj = coal.CollisionObject(self.geometry, coal.Transform3s())
        self.obj.computeAABB()

    def set_pose(self, x: float, y: float, theta: float) -> None:
        """Place the body frame at planar pose ``(x, y, theta)`` (rotation about z, radians)."""
        self.obj.setTransform(pose_to_transform(x, y, theta))
        self.obj.computeAABB()

    def world_polygon(self) -> FloatArray:
        """The body polygon in world coordinates at the current pose."""
        tf = self.obj.getTransform()
        rot = np.asarray(tf.getRotation())[:2, :2]
        t = np.asarray(tf.getTranslation())[:2]
        return self.body_poly @ rot.T + t

    def collides(self, other: CoalBody) -> bool:
        """True if this body collides with ``other`` at their current poses (touching counts)."""
        return _pair_collide(
            self.geometry, self.obj.getTransform(), other.geometry, other.obj.getTransform()
        )

    def distance(self, other: CoalBody) -> float:
        """Signed distance to ``other`` at the current poses (see :func:`coal_distance`)."""
        return _pair_distance(
            self.geometry, self.obj.getTransform(), other.geometry, other.obj.getTransform()
        )


class CoalPolygonSet:
    """Fixed obstacle polygons in a Coal ``DynamicAABBTreeCollisionManager`` (broad phase).

    Answers "does this polygon / body collide with any obstacle" (touching counts) and
    "minimum signed distance to the obstacles". Obstacle prisms are built once.
    """

    def __init__(self, obstacles: Sequence[ArrayLike], half_height: float = PRISM_HALF_HEIGHT):
        self.half_height = float(half_height)
        self.polygons: list[FloatArray] = [np.array(p, dtype=np.float64) for p in obstacles]
        self._geoms = [polygon_to_convex(p, self.half_height) for p in self.polygons]
        self._objects = [coal.CollisionObject(g, coal.Transform3s()) for g in self._geoms]
        self.manager = coal.DynamicAABBTreeCollisionManager()
        for obj in self._objects:
            obj.computeAABB()
            self.manager.registerObject(obj)
        self.manager.setup()
        boxes = [(o.getAABB().min_[:2], o.getAABB().max_[:2]) for o in self._objects]
        self._aabb_min = np.array([b[0] for b in boxes], dtype=np.float64).reshape(-1, 2)
        self._aabb_max = np.array([b[1] for b in boxes], dtype=np.float64).reshape(-1, 2)
        self._col_cb = coal.CollisionCallBackDefault()
        self._dist_cb = coal.DistanceCallBackDefault()
        logger.debug("CoalPolygonSet with %d obstacles", len(self._objects))

    def __len__(self) -> int:
        return len(self._objects)

    def make_body(self, body_poly: ArrayLike) -> CoalBody:
        """Create a :class:`CoalBody` with this set's prism height."""
        return CoalBody(body_poly, self.half_height)

    def collides_body(self, body: CoalBody) -> bool:
        """True if ``body`` at its current pose collides with any obstacle (touching counts)."""
        if not self._objects:
            return False
        cb = self._col_cb
        cb.data.clear()
        req, guess = _COLLISION_LADDER[0]
        req.cached_gjk_guess = guess
        cb.data.request = req
        self.manager.collide(body.obj, cb)
        if not cb.data.result.isCollision():
            return False  # Coal's "free" answers carry a separation certificate
        if cb.data.result.distance_lower_bound < -(req.security_margin + req.gjk_tolerance):
            return True
        # Ambiguous (near-touching or a failed GJK run): re-check the AABB candidates robustly.
        tf = body.obj.getTransform()
        return any(_pair_collide(body.geometry, tf, g, _IDENTITY) for g in self._candidates(body))

    def collides_bodies(self, bodies: Sequence[CoalBody], poses: ArrayLike) -> bool:
        """Move each body to its ``(x, y, theta)`` row of ``poses``; True if any collides.

        Exits on the first colliding body (bodies after it keep their previous pose).
        """
        p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        if len(p) != len(bodies):
            raise ValueError(f"got {len(p)} poses for {len(bodies)} bodies")
        for body, (x, y, th) in zip(bodies, p, strict=True):
            body.set_pose(x, y, th)
            if self.collides_body(body):
                return True
        return False

    def _candidates(self, body: CoalBody) -> list[coal.CollisionGeometry]:
        """Obstacle geometries whose (padded, closed) xy-AABB overlaps the body's AABB."""
        box = body.obj.getAABB()
        lo = np.asarray(box.min_)[:2] - COAL_TOUCH_BAND
        hi = np.asarray(box.max_)[:2] + COAL_TOUCH_BAND
        hit = np.all((self._aabb_min <= hi) & (lo <= self._aabb_max), axis=1)
        return [self._geoms[i] for i in np.flatnonzero(hit)]

    def distance_body(self, body: CoalBody) -> float:
        """Minimum signed distance from ``body`` to the obstacles (``inf`` if there are none)."""
        if not self._objects:
            return math.inf
        cb = self._dist_cb
        cb.data.clear()
        req, guess = _DISTANCE_LADDER[0]
        req.cached_gjk_guess = guess
        cb.data.request = req
        self.manager.distance(body.obj, cb)
        d = float(cb.data.result.min_distance)
        if abs(d) > COAL_TOUCH_BAND:
            return d
        # Ambiguous: robust pairwise distances (rare path).
        tf = body.obj.getTransform()
        return min(_pair_distance(body.geometry, tf, g, _IDENTITY) for g in self._geoms)

    def collides(self, poly: ArrayLike) -> bool:
        """True if world-frame polygon ``poly`` collides with any obstacle (builds its prism)."""
        return self.collides_body(CoalBody(poly, self.half_height))

    def distance(self, poly: ArrayLike) -> float:
        """Minimum signed distance from world-frame polygon ``poly`` to the obstacles."""
        return self.distance_body(CoalBody(poly, self.half_height))
