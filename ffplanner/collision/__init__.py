"""2-D convex polygon collision primitives.

Polygons are float64 ``(N, 2)`` arrays, ``N >= 3``, counter-clockwise, in metres.
Touching (distance exactly 0) counts as collision everywhere in this package.

* :mod:`.sat` -- exact Separating Axis Theorem test (reference + numba batched paths).
* :mod:`.coal_backend` -- Coal GJK/EPA cross-check, distances and a broad-phase obstacle set.
"""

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

__all__ = [
    "COAL_TOUCH_BAND",
    "PRISM_HALF_HEIGHT",
    "CoalBody",
    "CoalPolygonSet",
    "any_collision_grouped",
    "coal_collide",
    "coal_distance",
    "ensure_ccw",
    "pack_polygons",
    "polygon_axes",
    "polygon_to_convex",
    "pose_to_transform",
    "sat_collide",
    "sat_collide_batch",
    "signed_area",
    "validate_convex_polygon",
]
