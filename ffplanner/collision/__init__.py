"""Collision: 2-D convex polygon primitives and the arm's world checks (SAT, Coal, Pinocchio).

Polygons are float64 ``(N, 2)`` arrays, ``N >= 3``, counter-clockwise, in metres.
Touching (distance exactly 0) counts as collision everywhere in this package.

* :mod:`.sat` -- exact Separating Axis Theorem test (reference + numba batched paths).
* :mod:`.coal_backend` -- Coal GJK/EPA cross-check, distances and a broad-phase obstacle set
  (imported lazily: Coal loads only when one of its names is used).
* :mod:`.world` -- the arm's world check with SAT (:class:`SATWorld`, the planner's).
* :mod:`.coal_world` -- the same check through Coal (:class:`CoalWorld`) and through
  Pinocchio's GeometryModel of the SM URDF (:class:`PinocchioCollisionWorld`); imported
  lazily (they load Pinocchio).
* :mod:`.certificate` -- a proven lower bound on the clearance over the whole continuous
  motion (:func:`certified_clearance`), with :mod:`.distance` (every checked pair's signed
  distance, batched) and :mod:`.enclosure` (the DEM's acceleration bound); imported lazily.
"""

from typing import Any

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
from ffplanner.core import jit as _jit  # noqa: F401  (numba's cache keyed by every kernel source)

_LAZY = {
    # Coal is loaded only when used (importing it takes about 0.3-2 s)
    **dict.fromkeys(("COAL_TOUCH_BAND", "PRISM_HALF_HEIGHT", "CoalBody", "CoalPolygonSet",
                     "coal_collide", "coal_distance", "polygon_to_convex",
                     "pose_to_transform"), "coal_backend"),
    **dict.fromkeys(("BROAD_PHASE_MIN_OBSTACLES", "CoalWorld", "PinocchioCollisionWorld",
                     "sm_configurations"), "coal_world"),
    **dict.fromkeys(("ClearanceCertificate", "certified_clearance", "certify_clearance",
                     "interval_clearance_bounds"), "certificate"),
    **dict.fromkeys(("pair_distances", "pair_labels"), "distance"),
}


def __getattr__(name: str) -> Any:
    """Lazy access to Coal, the Coal / Pinocchio world checkers and the certificate
    (PEP 562)."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BROAD_PHASE_MIN_OBSTACLES",
    "COAL_TOUCH_BAND",
    "PRISM_HALF_HEIGHT",
    "CoalBody",
    "CoalPolygonSet",
    "ClearanceCertificate",
    "CoalWorld",
    "PinocchioCollisionWorld",
    "SATWorld",
    "any_collision_grouped",
    "body_polygons",
    "certified_clearance",
    "certify_clearance",
    "coal_collide",
    "coal_distance",
    "ensure_ccw",
    "interval_clearance_bounds",
    "min_clearance",
    "pack_polygons",
    "pair_distances",
    "pair_labels",
    "polygon_axes",
    "polygon_to_convex",
    "pose_to_transform",
    "sat_collide",
    "sat_collide_batch",
    "signed_area",
    "sm_configurations",
    "validate_convex_polygon",
]
