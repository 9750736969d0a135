"""One argument for compiled kernels that serve chains and trees alike: the *model tuple*.

numba compiles a kernel once per argument type; a kernel that takes this tuple and
branches on its first field (0 a chain's DEM, 1 a tree's :class:`TreeDEM`) serves both
topologies (:func:`ffplanner.core.dynamics.passive_id_kernel`, the reorientation's loop
kernels).  Units as the DEMs': lengths [m], masses [kg], inertias [kg m^2].
"""

from __future__ import annotations

import numpy as np

from ffplanner.model.treedem import TreeDEM

__all__ = ["model_tuple", "cached_model_tuple", "per_object"]

_CACHE: dict[int, tuple] = {}


def model_tuple(dem) -> tuple:
    """The kernels' model ``(kind, W, lc, m, I, parent, moff, O, anc, K, Mt)``: kind 0 for
    a chain's DEM (the tree fields empty), 1 for a :class:`TreeDEM` (the chain fields
    empty); contiguous float64 / int64 arrays."""
    f = np.float64
    z1, z3 = np.zeros(0), np.zeros((0, 0, 2))
    if isinstance(dem, TreeDEM):
        return (1, z1, z1, z1, z1, np.ascontiguousarray(dem.parent, dtype=np.int64),
                np.ascontiguousarray(dem.mount_angle, dtype=f),
                np.ascontiguousarray(dem.O, dtype=f), np.ascontiguousarray(dem.anc, dtype=f),
                np.ascontiguousarray(dem.K, dtype=f), float(dem.total_mass))
    return (0, np.ascontiguousarray(dem.W, dtype=f), np.ascontiguousarray(dem.lc, dtype=f),
            np.ascontiguousarray(dem.mass, dtype=f), np.ascontiguousarray(dem.inertia, dtype=f),
            np.zeros(0, dtype=np.int64), z1, z3, np.zeros((0, 0)), z1, 0.0)


def per_object(cache: dict, obj, make):
    """``make(obj)``, built once per live object ``obj`` and kept in ``cache`` (keyed by
    ``id``, checked by identity; cleared past 64 entries)."""
    hit = cache.get(id(obj))
    if hit is None or hit[0] is not obj:
        if len(cache) > 64:
            cache.clear()
        hit = (obj, make(obj))
        cache[id(obj)] = hit
    return hit[1]


def cached_model_tuple(dem) -> tuple:
    """:func:`model_tuple` of ``dem``, built once per DEM object."""
    return per_object(_CACHE, dem, model_tuple)
