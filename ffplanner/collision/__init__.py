"""Collision: 2-D convex polygon primitives and the arm's world checks (SAT, Coal, Pinocchio).

Polygons are float64 ``(N, 2)`` arrays, ``N >= 3``, counter-clockwise, in metres.
Touching (distance exactly 0) counts as collision everywhere in this package.

* :mod:`.sat` -- exact Separating Axis Theorem test (reference + numba batched paths).
* :mod:`.coal_backend` -- Coal GJK/EPA cross-check, distances and a broad-phase obstacle set.
* :mod:`.world` -- the arm's world check with SAT (:class:`SATWorld`, the planner's).
* :mod:`.coal_world` -- the same check through Coal (:class:`CoalWorld`) and through
  Pinocchio's GeometryModel of the SM URDF (:class:`PinocchioCollisionWorld`); imported
  lazily (they load Pinocchio).
"""

from typing import Any

from ffplanner.collision.coal_backend import (
    COAL_TOUCH_BAND,
    PRISM_HALF_HEIGHT,
    CoalBody,
    CoalPolygonSet,
    coal_collide,
    coal_distance,
    polygon_to_convex,
    pose_to_transform,
)
from ffplanner.collision.sat import (
    any_collision_grouped,
    ensure_ccw,
    pack_polygons,
    polygon_axes,
    sat_collide,
    sat_collide_batch,
    signed_area,
    validate_convex_polygon,
)
from ffplanner.collision.world import SATWorld, body_polygons, min_clearance

_LAZY = ("BROAD_PHASE_MIN_OBSTACLES", "CoalWorld", "PinocchioCollisionWorld", "sm_configurations")


def __getattr__(name: str) -> Any:
    """Lazy access to the Coal / Pinocchio world checkers (PEP 562)."""
    if name in _LAZY:
        from ffplanner.collision import coal_world

        return getattr(coal_world, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BROAD_PHASE_MIN_OBSTACLES",
    "COAL_TOUCH_BAND",
    "PRISM_HALF_HEIGHT",
    "CoalBody",
    "CoalPolygonSet",
    "CoalWorld",
    "PinocchioCollisionWorld",
    "SATWorld",
    "any_collision_grouped",
    "body_polygons",
    "coal_collide",
    "coal_distance",
    "ensure_ccw",
    "min_clearance",
    "pack_polygons",
    "polygon_axes",
    "polygon_to_convex",
    "pose_to_transform",
    "sat_collide",
    "sat_collide_batch",
    "signed_area",
    "sm_configurations",
    "validate_convex_polygon",
]
