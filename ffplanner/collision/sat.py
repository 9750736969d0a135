"""Separating Axis Theorem (SAT) collision test for 2-D convex polygons (paper's Algorithm 4).

Conventions
-----------
* A convex polygon is a float64 array of shape ``(N, 2)``, ``N >= 3``, vertices in
  counter-clockwise (CCW) order, coordinates in metres.
* **Touching counts as collision**: two polygons whose projections merely touch on every
  candidate axis (shared edge, shared vertex, distance exactly 0) are reported as colliding.
  An axis separates only if the projected intervals are *strictly* disjoint
  (``max_a < min_b`` or ``max_b < min_a``).
* Candidate axes are the unit outward edge normals of both polygons. Parallel axes (``n`` and
  ``-n`` are the same axis) are deduplicated with the test ``|n1 x n2| <= AXIS_PARALLEL_TOL``,
  keeping the first occurrence (polygon ``a`` first, then ``b``, in edge order). Dropping an
  axis that is parallel within ``1e-12`` rad can only hide a separation of order
  ``1e-12 * polygon size``, i.e. it can only turn a "just separated" pair into "touching".

Two implementations are provided and agree *exactly* (same arithmetic, same axis order):

* :func:`sat_collide` -- readable numpy/python reference.
* :func:`sat_collide_batch`, :func:`any_collision_grouped` -- numba-compiled batched paths
  over polygons packed with :func:`pack_polygons` into a padded ``(P, Vmax, 2)`` array plus a
  ``(P,)`` vertex-count array.

Optionally (``aabb_prefilter=True``) an axis-aligned bounding-box rejection is run first. A
strict AABB gap proves the polygons are disjoint, so this never changes the answer except for
pairs whose true gap is at floating-point rounding level (~1e-16 relative), where it may report
"separated" while the pure edge-normal SAT reports "touching". The batched functions take the
same flag and then agree exactly with ``sat_collide(..., aabb_prefilter=True)``.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

logger = logging.getLogger(__name__)

AXIS_PARALLEL_TOL: float = 1e-12
"""Two unit axes are considered parallel (same SAT axis) if ``|n1 x n2| <= AXIS_PARALLEL_TOL``."""

COLLINEAR_TOL: float = 1e-9
"""Relative turn tolerance: a vertex with ``|e_prev x e_next| <= tol * |e_prev| |e_next|`` is
collinear (a straight angle); a more negative turn is a reflex (non-convex) vertex."""

ZERO_AREA_TOL: float = 1e-12
"""A polygon whose ``|area| <= ZERO_AREA_TOL * extent**2`` is rejected as having zero area."""

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------------


def signed_area(poly: ArrayLike) -> float:
    """Return the shoelace signed area of a polygon (positive for CCW order)."""
    p = np.asarray(poly, dtype=np.float64)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def ensure_ccw(poly: ArrayLike) -> FloatArray:
    """Return a float64 copy of ``poly`` with vertices in counter-clockwise order.

    The vertex order is reversed if the signed area is negative; otherwise it is unchanged.
    """
    p = np.array(poly, dtype=np.float64, copy=True)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"polygon must have shape (N, 2), got {p.shape}")
    if signed_area(p) < 0.0:
        p = p[::-1].copy()
    return p


def validate_convex_polygon(poly: ArrayLike) -> None:
    """Check that ``poly`` is a valid convex polygon; raise ``ValueError`` otherwise.

    Rejected: shape other than ``(N, 2)``; ``N < 3``; NaN/inf coordinates; zero area
    (``|area| <= ZERO_AREA_TOL * extent**2``); clockwise order; coincident consecutive
    vertices (zero-length edge, whose normal is undefined); reflex (non-convex) vertices; and
    self-winding polygons (e.g. a pentagram, all turns left but total turning 4*pi).

    Collinear vertices (a straight angle, within ``COLLINEAR_TOL``) are *accepted*: they are
    harmless for SAT (their duplicate edge normals are deduplicated) and for Coal.
    """
    p = np.asarray(poly)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"polygon must have shape (N, 2), got {p.shape}")
    if p.shape[0] < 3:
        raise ValueError(f"polygon needs at least 3 vertices, got {p.shape[0]}")
    try:
        p = p.astype(np.float64, copy=False)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"polygon coordinates must be real numbers: {exc}") from None
    if not np.all(np.isfinite(p)):
        raise ValueError("polygon has NaN or infinite coordinates")
    extent = float(np.max(np.ptp(p, axis=0)))
    area = signed_area(p)
    if extent == 0.0 or abs(area) <= ZERO_AREA_TOL * extent * extent:
        raise ValueError("polygon has zero area")
    if area < 0.0:
        raise ValueError("polygon vertices are clockwise; counter-clockwise order required")
    edges = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    if np.any(lengths <= 1e-15 * extent):
        raise ValueError("polygon has coincident consecutive vertices (zero-length edge)")
    nxt = np.roll(edges, -1, axis=0)
    cross = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    dot = edges[:, 0] * nxt[:, 0] + edges[:, 1] * nxt[:, 1]
    if np.any(cross < -COLLINEAR_TOL * lengths * np.roll(lengths, -1)):
        raise ValueError("polygon is not convex (reflex vertex)")
    turning = float(np.sum(np.arctan2(np.maximum(cross, 0.0), dot)))
    if abs(turning - 2.0 * np.pi) > 1e-6:
        raise ValueError("polygon is not simple (winds around more than once)")


# --------------------------------------------------------------------------------------------
# Reference implementation
# --------------------------------------------------------------------------------------------


def _edge_normals(poly: FloatArray) -> FloatArray:
    """Unit outward normals of a CCW polygon's edges, in edge order (no deduplication)."""
    ex = np.roll(poly[:, 0], -1) - poly[:, 0]
    ey = np.roll(poly[:, 1], -1) - poly[:, 1]
    length = np.sqrt(ex * ex + ey * ey)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([ey / length, -ex / length], axis=1)


def _dedup_axes(candidates: FloatArray, kept: list[FloatArray]) -> list[FloatArray]:
    """Append to ``kept`` each candidate axis not parallel to an already kept one."""
    for n in candidates:
        if not np.isfinite(n).all():  # zero-length edge: no axis
            continue
        parallel = False
        for m in kept:
            if abs(m[0] * n[1] - m[1] * n[0]) <= AXIS_PARALLEL_TOL:
                parallel = True
                break
        if not parallel:
            kept.append(n)
    return kept


def polygon_axes(poly: ArrayLike) -> FloatArray:
    """Return the ``(M, 2)`` unit outward edge normals of ``poly``, parallel ones deduplicated.

    ``n`` and ``-n`` are the same axis; the first occurrence (in edge order) is kept.
    """
    p = np.asarray(poly, dtype=np.float64)
    kept = _dedup_axes(_edge_normals(p), [])
    return np.array(kept, dtype=np.float64).reshape(-1, 2)


def _aabb_separated(a: FloatArray, b: FloatArray) -> bool:
    """True if the axis-aligned bounding boxes of ``a`` and ``b`` are strictly disjoint."""
    amin, amax = a.min(axis=0), a.max(axis=0)
    bmin, bmax = b.min(axis=0), b.max(axis=0)
    return bool(np.any(amax < bmin) or np.any(bmax < amin))


def sat_collide(a: ArrayLike, b: ArrayLike, aabb_prefilter: bool = False) -> bool:
    """Return True if convex polygons ``a`` and ``b`` collide (touching counts as collision).

    Reference implementation of Algorithm 4: candidate axes are the deduplicated unit edge
    normals of ``a`` then ``b``; the test exits on the first strictly separating axis.
    With ``aabb_prefilter`` a strict AABB gap is checked first (see module docstring).
    Inputs are not validated (hot path); check them once with :func:`validate_convex_polygon`.
    """
    pa = np.asarray(a, dtype=np.float64)
    pb = np.asarray(b, dtype=np.float64)
    if aabb_prefilter and _aabb_separated(pa, pb):
        return False
    kept: list[FloatArray] = []
    for cand in (_edge_normals(pa), _edge_normals(pb)):
        for n in cand:
            n_kept = len(kept)
            _dedup_axes(n[None, :], kept)
            if len(kept) == n_kept:  # parallel to an axis already tested
                continue
            proj_a = pa[:, 0] * n[0] + pa[:, 1] * n[1]
            proj_b = pb[:, 0] * n[0] + pb[:, 1] * n[1]
            if proj_a.max() < proj_b.min() or proj_b.max() < proj_a.min():
                return False
    return True


# --------------------------------------------------------------------------------------------
# Packed / batched numba implementation
# --------------------------------------------------------------------------------------------


def pack_polygons(
    polys: Sequence[ArrayLike], vmax: int | None = None
) -> tuple[FloatArray, NDArray[np.int64]]:
    """Pack polygons into a zero-padded ``(P, Vmax, 2)`` float64 array and ``(P,)`` counts."""
    arrs = [np.asarray(p, dtype=np.float64) for p in polys]
    counts = np.array([len(p) for p in arrs], dtype=np.int64)
    width = int(counts.max(initial=3)) if vmax is None else int(vmax)
    if counts.size and counts.max() > width:
        raise ValueError(f"vmax={width} is smaller than the largest polygon ({counts.max()})")
    verts = np.zeros((len(arrs), width, 2), dtype=np.float64)
    for i, p in enumerate(arrs):
        verts[i, : len(p)] = p
    return verts, counts


@numba.njit(cache=True, nogil=True, inline="always")
def ordered_pair(which, A, na, B, nb):  # pragma: no cover - compiled
    """``(A, na, B, nb)`` for ``which == 0``, ``(B, nb, A, na)`` otherwise: the two roles
    of a pair of packed polygons (edges of the first, vertices of the second)."""
    if which == 0:
        return A, na, B, nb
    return B, nb, A, na


@numba.njit(cache=True, nogil=True, inline="always")
def edge_normal(P, npts, i):  # pragma: no cover - compiled
    """``(n_x, n_y, length)`` of edge i (vertex i -> i+1) of the packed polygon ``P``: its
    unit outward normal (counter-clockwise order) and its length [m] (0: no normal)."""
    j = i + 1 if i + 1 < npts else 0
    ex = P[j, 0] - P[i, 0]
    ey = P[j, 1] - P[i, 1]
    length = np.sqrt(ex * ex + ey * ey)
    if length == 0.0:
        return 0.0, 0.0, 0.0
    return ey / length, -ex / length, length


@numba.njit(cache=True, nogil=True, inline="always")
def _interval(P, npts, nx, ny):  # pragma: no cover - compiled
    """(min, max) of the projections of the packed polygon ``P`` on the axis (nx, ny)."""
    lo = np.inf
    hi = -np.inf
    for k in range(npts):
        p = P[k, 0] * nx + P[k, 1] * ny
        lo = min(lo, p)
        hi = max(hi, p)
    return lo, hi


@numba.njit(cache=True)
def _aabb_separated_nb(va: FloatArray, na: int, vb: FloatArray, nb: int) -> bool:
    """Numba twin of :func:`_aabb_separated` for one packed pair."""
    for k in range(2):
        ux = 1.0 if k == 0 else 0.0
        amin, amax = _interval(va, na, ux, 1.0 - ux)
        bmin, bmax = _interval(vb, nb, ux, 1.0 - ux)
        if amax < bmin or bmax < amin:
            return True
    return False


@numba.njit(cache=True)
def _sat_pair_nb(
    va: FloatArray, na: int, vb: FloatArray, nb: int, scratch: FloatArray, use_aabb: bool
) -> bool:
    """Numba twin of :func:`sat_collide` for one packed pair; ``scratch`` is ``(>=na+nb, 2)``.

    Kernel building block, also called from other compiled code (``collision.world``): keep the
    signature ``(va, na, vb, nb, scratch, use_aabb) -> bool`` stable.
    """
    if use_aabb and _aabb_separated_nb(va, na, vb, nb):
        return False
    n_kept = 0
    for which in range(2):
        poly, npts, _, _ = ordered_pair(which, va, na, vb, nb)
        for i in range(npts):
            nx, ny, length = edge_normal(poly, npts, i)
            # zero-length edge: no axis (the reference yields NaN and skips)
            if length == 0.0 or not (np.isfinite(nx) and np.isfinite(ny)):
                continue
            parallel = False
            for m in range(n_kept):
                if abs(scratch[m, 0] * ny - scratch[m, 1] * nx) <= AXIS_PARALLEL_TOL:
                    parallel = True
                    break
            if parallel:
                continue
            scratch[n_kept, 0] = nx
            scratch[n_kept, 1] = ny
            n_kept += 1
            amin, amax = _interval(va, na, nx, ny)
            bmin, bmax = _interval(vb, nb, nx, ny)
            if amax < bmin or bmax < amin:
                return False
    return True


@numba.njit(cache=True)
def _sat_pairs_kernel(
    verts_a: FloatArray,
    counts_a: NDArray[np.int64],
    verts_b: FloatArray,
    counts_b: NDArray[np.int64],
    pairs: NDArray[np.int64],
    use_aabb: bool,
) -> NDArray[np.bool_]:
    out = np.empty(pairs.shape[0], dtype=np.bool_)
    scratch = np.empty((verts_a.shape[1] + verts_b.shape[1], 2), dtype=np.float64)
    for k in range(pairs.shape[0]):
        i = pairs[k, 0]
        j = pairs[k, 1]
        out[k] = _sat_pair_nb(verts_a[i], counts_a[i], verts_b[j], counts_b[j], scratch, use_aabb)
    return out


@numba.njit(cache=True)
def _any_grouped_kernel(
    verts_a: FloatArray,
    counts_a: NDArray[np.int64],
    group_ptr: NDArray[np.int64],
    verts_b: FloatArray,
    counts_b: NDArray[np.int64],
    use_aabb: bool,
) -> NDArray[np.bool_]:
    n_groups = group_ptr.shape[0] - 1
    out = np.zeros(n_groups, dtype=np.bool_)
    scratch = np.empty((verts_a.shape[1] + verts_b.shape[1], 2), dtype=np.float64)
    for g in range(n_groups):
        hit = False
        for i in range(group_ptr[g], group_ptr[g + 1]):
            for j in range(verts_b.shape[0]):
                if _sat_pair_nb(
                    verts_a[i], counts_a[i], verts_b[j], counts_b[j], scratch, use_aabb
                ):
                    hit = True
                    break
            if hit:
                break
        out[g] = hit
    return out


def _packed(verts: ArrayLike, counts: ArrayLike, name: str
            ) -> tuple[FloatArray, NDArray[np.int64]]:
    """Contiguous float64 / int64 copies of a pack, checked (:func:`_check_packed`)."""
    v = np.ascontiguousarray(verts, dtype=np.float64)
    c = np.ascontiguousarray(counts, dtype=np.int64)
    _check_packed(v, c, name)
    return v, c


def _check_packed(verts: FloatArray, counts: NDArray[np.int64], name: str) -> None:
    if verts.ndim != 3 or verts.shape[2] != 2:
        raise ValueError(f"{name}: packed vertices must have shape (P, Vmax, 2), got {verts.shape}")
    if counts.shape != (verts.shape[0],):
        raise ValueError(f"{name}: counts must have shape ({verts.shape[0]},), got {counts.shape}")
    if counts.size and (counts.min() < 3 or counts.max() > verts.shape[1]):
        raise ValueError(f"{name}: vertex counts must be in [3, {verts.shape[1]}]")


def sat_collide_batch(
    verts_a: ArrayLike,
    counts_a: ArrayLike,
    verts_b: ArrayLike,
    counts_b: ArrayLike,
    pairs: ArrayLike | None = None,
    aabb_prefilter: bool = False,
) -> NDArray[np.bool_]:
    """Batched compiled SAT over packed polygons (see :func:`pack_polygons`).

    If ``pairs`` is None, polygon ``k`` of ``a`` is tested against polygon ``k`` of ``b``
    (both packs must have the same length) and a ``(P,)`` bool array is returned. Otherwise
    ``pairs`` is a ``(K, 2)`` int array of ``(index_in_a, index_in_b)`` and a ``(K,)`` bool
    array is returned. True means collision; touching counts as collision. Agrees exactly with
    :func:`sat_collide` called with the same ``aabb_prefilter``.
    """
    va, ca = _packed(verts_a, counts_a, "a")
    vb, cb = _packed(verts_b, counts_b, "b")
    if pairs is None:
        if va.shape[0] != vb.shape[0]:
            raise ValueError("without pairs, a and b must contain the same number of polygons")
        pr = np.repeat(np.arange(va.shape[0], dtype=np.int64)[:, None], 2, axis=1)
        return _sat_pairs_kernel(va, ca, vb, cb, pr, bool(aabb_prefilter))
    pr = np.ascontiguousarray(pairs, dtype=np.int64).reshape(-1, 2)
    if pr.size and (
        pr[:, 0].min() < 0
        or pr[:, 1].min() < 0
        or pr[:, 0].max() >= va.shape[0]
        or pr[:, 1].max() >= vb.shape[0]
    ):
        raise ValueError("pair indices out of range")
    return _sat_pairs_kernel(va, ca, vb, cb, pr, bool(aabb_prefilter))


def any_collision_grouped(
    verts_a: ArrayLike,
    counts_a: ArrayLike,
    group_ptr: ArrayLike,
    verts_b: ArrayLike,
    counts_b: ArrayLike,
    aabb_prefilter: bool = True,
) -> NDArray[np.bool_]:
    """Per group, whether any polygon of the group collides with any polygon of ``b``.

    Group ``g`` is ``a[group_ptr[g]:group_ptr[g + 1]]`` (CSR-style, ``len(group_ptr) = G + 1``),
    e.g. all robot bodies at configuration ``g``; ``b`` is e.g. all obstacles. Returns a
    ``(G,)`` bool array; each group exits on its first colliding pair. Touching counts as
    collision. Agrees exactly with ``any(sat_collide(x, y, aabb_prefilter) ...)``.
    """
    va, ca = _packed(verts_a, counts_a, "a")
    vb, cb = _packed(verts_b, counts_b, "b")
    gp = np.ascontiguousarray(group_ptr, dtype=np.int64)
    if gp.ndim != 1 or gp.size < 1 or gp[0] != 0 or gp[-1] != va.shape[0]:
        raise ValueError("group_ptr must be 1-D, start at 0 and end at len(verts_a)")
    if np.any(np.diff(gp) < 0):
        raise ValueError("group_ptr must be non-decreasing")
    return _any_grouped_kernel(va, ca, gp, vb, cb, bool(aabb_prefilter))
