"""Cross-checks of the SAT polygon test (reference + numba) against Coal and exact geometry.

Touching counts as collision. Coal may disagree with exact SAT only for pairs whose true
signed distance is within ``COAL_TOUCH_BAND`` of zero, and then only conservatively (Coal
says "collision" for a tiny positive gap).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from ffplanner.collision import (
    COAL_TOUCH_BAND,
    PRISM_HALF_HEIGHT,
    CoalBody,
    CoalPolygonSet,
    any_collision_grouped,
    coal_collide,
    coal_distance,
    ensure_ccw,
    pack_polygons,
    polygon_axes,
    sat_collide,
    sat_collide_batch,
    signed_area,
    validate_convex_polygon,
)

# --------------------------------------------------------------------------------------------
# Independent geometry helpers (no SAT early exit / dedup; brute force where possible)
# --------------------------------------------------------------------------------------------


def hull(points: np.ndarray) -> np.ndarray:
    """Andrew monotone-chain convex hull, CCW, collinear points dropped."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) < 3:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def box(w: float, h: float, theta: float = 0.0, center=(0.0, 0.0)) -> np.ndarray:
    p = np.array([[-w, -h], [w, -h], [w, h], [-w, h]], dtype=float) / 2.0
    return p @ rot(theta).T + np.asarray(center, dtype=float)


def clean(poly: np.ndarray) -> np.ndarray:
    """Drop each vertex equal to the next one (cyclically): no zero-length edges.

    A translation can merge vertices that were distinct (say 5e-83 apart) by rounding; the
    reference helpers below need every edge to have a direction (SAT skips such edges too).
    """
    p = np.asarray(poly, dtype=float)
    return p[np.any(p != np.roll(p, -1, axis=0), axis=1)]


def boundary_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Exact minimum distance between the polygon boundaries (vertex-to-segment, both ways)."""
    a, b = clean(a), clean(b)
    best = math.inf
    for p, q in ((a, b), (b, a)):
        s0 = q
        s1 = np.roll(q, -1, axis=0)
        ab = s1 - s0
        for v in p:
            t = np.clip(np.einsum("ij,ij->i", v - s0, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
            d = np.hypot(*(v - (s0 + t[:, None] * ab)).T)
            best = min(best, float(d.min()))
    return best


def signed_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Exact 2-D signed distance: > 0 separation, <= 0 minus the penetration depth.

    Penetration depth of convex polygons = min overlap over all edge normals of both.
    Zero-length edges are dropped first (their normal is NaN and would poison ``ov.min()``,
    silently discarding every axis of that polygon).
    """
    a, b = clean(a), clean(b)
    best_overlap = math.inf
    for poly in (a, b):
        e = np.roll(poly, -1, axis=0) - poly
        n = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
        pa, pb = a @ n.T, b @ n.T
        ov = np.minimum(pa.max(0) - pb.min(0), pb.max(0) - pa.min(0))
        best_overlap = min(best_overlap, float(ov.min()))
    if best_overlap < 0:
        return boundary_distance(a, b)
    return -best_overlap


def point_in_convex(p: np.ndarray, poly: np.ndarray) -> bool:
    """Closed point-in-convex-polygon test by edge orientation signs."""
    e = np.roll(poly, -1, axis=0) - poly
    r = p - poly
    return bool(np.all(e[:, 0] * r[:, 1] - e[:, 1] * r[:, 0] >= 0))


def point_segment_distance(p, a, b) -> float:
    ab = b - a
    t = min(1.0, max(0.0, float(np.dot(p - a, ab) / np.dot(ab, ab))))
    return float(np.hypot(*(p - (a + t * ab))))


SEGMENT_TOUCH_TOL = 1e-10
"""Endpoint-to-segment gap (m) counted as touching by :func:`segments_intersect`. The brute
force oracle is only compared where the exact distance is > 1e-9, so any gap up to 1e-10 is
safely "touching"; a smaller tolerance (1e-13 before) left a hole: a crossing whose endpoint
lies 1e-12 beyond the other segment (orientations below the robust threshold) was missed."""


def segments_intersect(p1, p2, q1, q2) -> bool:
    """Closed segment intersection: robust strict crossing, else endpoint gap <= tolerance."""

    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d = [orient(q1, q2, p1), orient(q1, q2, p2), orient(p1, p2, q1), orient(p1, p2, q2)]
    scale = float(np.hypot(*(p2 - p1)) * np.hypot(*(q2 - q1)))
    if d[0] * d[1] < 0 and d[2] * d[3] < 0 and min(map(abs, d)) > 1e-12 * scale:
        return True
    gap = min(
        point_segment_distance(p1, q1, q2),
        point_segment_distance(p2, q1, q2),
        point_segment_distance(q1, p1, p2),
        point_segment_distance(q2, p1, p2),
    )
    return gap <= SEGMENT_TOUCH_TOL


def brute_force_intersect(a: np.ndarray, b: np.ndarray) -> bool:
    """Polygons (closed) intersect iff a vertex lies in the other or two edges intersect."""
    a, b = clean(a), clean(b)
    if any(point_in_convex(v, b) for v in a) or any(point_in_convex(v, a) for v in b):
        return True
    for i in range(len(a)):
        for j in range(len(b)):
            if segments_intersect(a[i], a[(i + 1) % len(a)], b[j], b[(j + 1) % len(b)]):
                return True
    return False


def near_touch(a: np.ndarray, b: np.ndarray, edge: int, t: float, gap: float) -> np.ndarray:
    """Translate ``b`` so its extreme vertex sits at signed ``gap`` off edge ``edge`` of ``a``.

    With ``gap > 0`` the exact distance is ``gap`` (the separation along that edge normal is
    ``gap`` and the vertex is ``gap`` from an edge-interior point).
    """
    i, j = edge % len(a), (edge + 1) % len(a)
    e = a[j] - a[i]
    n = np.array([e[1], -e[0]]) / math.hypot(e[0], e[1])
    p = a[i] + t * e
    k = int(np.argmin(b @ n))
    return b + (p + gap * n - b[k])


def check_pair(a: np.ndarray, b: np.ndarray) -> tuple[bool, bool]:
    """Assert the SAT / batch / Coal contract for one pair; return (sat, coal)."""
    s = sat_collide(a, b)
    # batched numba path agrees exactly with the reference (both prefilter modes)
    va, ca = pack_polygons([a])
    vb, cb = pack_polygons([b])
    assert bool(sat_collide_batch(va, ca, vb, cb)[0]) == s
    assert bool(sat_collide_batch(va, ca, vb, cb, aabb_prefilter=True)[0]) == sat_collide(
        a, b, aabb_prefilter=True
    )
    c = coal_collide(a, b)
    if c != s:
        d = signed_distance(a, b)
        # disagreement only inside the band, and only conservatively
        assert c and not s, (d, s, c)
        assert 0 <= d <= COAL_TOUCH_BAND, d
    return s, c


# --------------------------------------------------------------------------------------------
# Hand cases
# --------------------------------------------------------------------------------------------

SQ = box(1.0, 1.0, center=(0.5, 0.5))  # unit square [0,1]^2


@pytest.mark.parametrize(
    "name, a, b, expected",
    [
        ("separated", SQ, SQ + [2.0, 0.0], False),
        ("separated diagonal", SQ, SQ + [1.1, 1.1], False),
        ("overlapping", SQ, SQ + [0.5, 0.25], True),
        ("touching edge", SQ, SQ + [1.0, 0.0], True),
        ("touching partial edge", SQ, SQ + [1.0, 0.5], True),
        ("touching vertex", SQ, SQ + [1.0, 1.0], True),
        ("vertex on edge", SQ, np.array([[1.0, 0.5], [1.5, 0.0], [2.0, 0.5], [1.5, 1.0]]), True),
        ("nested", SQ, box(0.2, 0.3, 0.3, (0.5, 0.5)), True),
        ("identical", SQ, SQ.copy(), True),
        ("rotated overlapping", box(2, 0.5, 0.4), box(2, 0.5, -0.9, (0.7, 0.2)), True),
        (
            "rotated separated",
            box(2, 0.2, math.pi / 4),
            box(2, 0.2, math.pi / 4, (1.0, -1.0)),
            False,
        ),
        ("gap 1e-6", SQ, SQ + [1.0 + 1e-6, 0.0], False),
        ("overlap 1e-6", SQ, SQ + [1.0 - 1e-6, 0.0], True),
        ("sliver crossing", box(4, 1e-6, 0.3), box(4, 1e-6, 1.7), True),
        ("sliver parallel gap", box(4, 1e-6), box(4, 1e-6, center=(0, 2e-6)), False),
        ("sliver parallel touch", box(4, 1e-6), box(4, 1e-6, center=(0, 1e-6)), True),
        ("sliver tip in square", SQ, box(1.0, 1e-5, 0.2, (1.45, 0.5)), True),
        ("triangle vs square far", np.array([[3.0, 0.0], [4.0, 0.0], [3.5, 1.0]]), SQ, False),
        # AABBs overlap but the polygons are disjoint (needs a rotated axis)
        ("diamond corners", box(1, 1, math.pi / 4), box(1, 1, math.pi / 4, (1.0, 1.0)), False),
    ],
)
def test_hand_cases(name, a, b, expected):
    for x, y in ((a, b), (b, a)):
        validate_convex_polygon(x)
        assert sat_collide(x, y) is expected, name
        assert sat_collide(x, y, aabb_prefilter=True) is expected, name
        va, ca = pack_polygons([x])
        vb, cb = pack_polygons([y])
        assert bool(sat_collide_batch(va, ca, vb, cb)[0]) is expected
        assert brute_force_intersect(x, y) is expected
        d = signed_distance(x, y)
        assert (d <= 0) is expected
        if abs(d) > COAL_TOUCH_BAND:
            assert coal_collide(x, y) is expected, name
        elif expected:
            assert coal_collide(x, y), name  # touching must be reported by Coal as well


def test_touching_semantics_coal_distance():
    assert coal_distance(SQ, SQ + [2.0, 0.0]) == pytest.approx(1.0, abs=1e-9)
    assert coal_distance(SQ, SQ + [1.0 + 1e-6, 0.0]) == pytest.approx(1e-6, abs=1e-9)
    assert abs(coal_distance(SQ, SQ + [1.0, 0.0])) <= COAL_TOUCH_BAND
    assert coal_distance(SQ, SQ + [0.98, 0.0]) == pytest.approx(-0.02, abs=1e-9)
    # deep penetration saturates at the prism height 2h
    assert coal_distance(SQ, SQ + [0.5, 0.0]) == pytest.approx(-2 * PRISM_HALF_HEIGHT, abs=1e-9)


def test_polygon_axes_dedup():
    assert polygon_axes(SQ).shape == (2, 2)
    assert polygon_axes(box(2, 1, 0.3)).shape == (2, 2)
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    assert polygon_axes(tri).shape == (3, 2)
    hexagon = np.array([[math.cos(k * math.pi / 3), math.sin(k * math.pi / 3)] for k in range(6)])
    ax = polygon_axes(hexagon)
    assert ax.shape == (3, 2)
    np.testing.assert_allclose(np.hypot(ax[:, 0], ax[:, 1]), 1.0)
    # a collinear extra vertex adds no axis
    sq5 = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert polygon_axes(sq5).shape == (2, 2)
    # outward normals of a CCW square, first occurrence kept
    np.testing.assert_allclose(polygon_axes(SQ), [[0.0, -1.0], [1.0, 0.0]], atol=1e-15)


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "poly, match",
    [
        (np.zeros((4, 3)), "shape"),
        (np.zeros(8), "shape"),
        (np.array([[0.0, 0.0], [1.0, 0.0]]), "at least 3"),
        (np.array([[0.0, 0.0], [1.0, np.nan], [0.0, 1.0]]), "NaN"),
        (np.array([[0.0, 0.0], [np.inf, 0.0], [0.0, 1.0]]), "NaN or infinite"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), "zero area"),
        (np.array([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]), "zero area"),
        (SQ[::-1].copy(), "clockwise"),
        (np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]]), "not convex"),
        (np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]), "zero-length"),
        (
            np.array([[math.cos(a), math.sin(a)] for a in np.arange(5) * 4 * math.pi / 5]),
            "not simple",
        ),
        (np.array([["a", "b"], ["c", "d"], ["e", "f"]]), "real numbers"),
    ],
)
def test_validate_rejects(poly, match):
    with pytest.raises(ValueError, match=match):
        validate_convex_polygon(poly)


def test_validate_accepts_and_ensure_ccw():
    validate_convex_polygon(SQ)
    validate_convex_polygon(box(3, 1e-5, 0.7, (10, -3)))  # thin sliver is fine
    validate_convex_polygon(np.array([[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1]]))  # collinear
    validate_convex_polygon([[0, 0], [1, 0], [0, 1]])  # lists / ints are converted
    cw = SQ[::-1].copy()
    fixed = ensure_ccw(cw)
    assert signed_area(fixed) > 0
    validate_convex_polygon(fixed)
    np.testing.assert_array_equal(ensure_ccw(SQ), SQ)
    assert ensure_ccw(SQ) is not SQ


# --------------------------------------------------------------------------------------------
# Hypothesis strategies
# --------------------------------------------------------------------------------------------

coord = st.floats(-10.0, 10.0, allow_nan=False)
angle = st.floats(0.0, 2 * math.pi, allow_nan=False)
log_scale = st.floats(-1.5, 0.7, allow_nan=False).map(lambda e: 10.0**e)


@st.composite
def hull_polygons(draw) -> np.ndarray:
    """Convex hull of 3..12 random points (scaled, shifted)."""
    n = draw(st.integers(3, 12))
    raw = draw(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=n, max_size=n))
    scale = draw(log_scale)
    center = np.array([draw(coord), draw(coord)])
    h = hull(np.array(raw) * scale)
    if len(h) >= 3:  # drop near-coincident vertices (e.g. 5e-83 apart): not a real edge
        h = h[np.hypot(*(np.roll(h, -1, axis=0) - h).T) > 1e-9 * scale]
    area = signed_area(h) if len(h) >= 3 else 0.0
    if area <= 1e-4 * scale * scale:  # degenerate draw: fall back to a triangle
        h = np.array([[-1.0, -1.0], [1.0, -1.0], [0.0, 1.0]]) * scale
    return h + center


@st.composite
def circle_polygons(draw) -> np.ndarray:
    """Affine image of a polygon inscribed in a circle (always convex)."""
    n = draw(st.integers(3, 16))
    w = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    ang = np.cumsum(w) / w.sum() * 2 * math.pi
    p = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    sx, sy = draw(log_scale), draw(log_scale)
    p = (p * [sx, sy]) @ rot(draw(angle)).T
    return p + [draw(coord), draw(coord)]


@st.composite
def boxes(draw) -> np.ndarray:
    return box(draw(log_scale), draw(log_scale), draw(angle), (draw(coord), draw(coord)))


@st.composite
def slivers(draw) -> np.ndarray:
    """Thin rectangles or needle triangles, aspect ratio down to 1e-6."""
    length = draw(log_scale)
    width = length * 10.0 ** draw(st.floats(-6.0, -2.0))
    theta, center = draw(angle), (draw(coord), draw(coord))
    if draw(st.booleans()):
        return box(length, width, theta, center)
    tri = np.array([[-length / 2, -width / 2], [length / 2, 0.0], [-length / 2, width / 2]])
    return tri @ rot(theta).T + center


any_polygon = st.one_of(hull_polygons(), circle_polygons(), boxes(), slivers())

HYP = dict(deadline=None, derandomize=True, database=None, suppress_health_check=list(HealthCheck))

#: the default suite runs each property on this share of its full count of examples; the
#: ``slow`` suite (``pytest -m slow``) on all of them (the same property, the same draws first)
DEFAULT_SHARE = 10


def properties(n_full: int, *examples, **strategies):
    """``f`` as two tests of the same property: the default one on ``n_full //
    DEFAULT_SHARE`` examples and the ``slow`` one on ``n_full``; ``examples`` (explicit
    :func:`hypothesis.example` cases) run in both."""

    def make(f):
        def build(n: int):
            test = settings(max_examples=n, **HYP)(given(**strategies)(f))
            for ex in examples:
                test = ex(test)
            return test

        return build(max(n_full // DEFAULT_SHARE, 50)), pytest.mark.slow(build(n_full))

    return make


def _random_pairs(a, b):
    """Unrelated random polygons (mostly far apart)."""
    s, _ = check_pair(a, b)
    d = signed_distance(a, b)
    if abs(d) > 1e-12:
        assert s == (d <= 0)
    if abs(d) > 1e-9:
        assert brute_force_intersect(a, b) == s


test_random_pairs, test_random_pairs_full = properties(
    2500, a=any_polygon, b=any_polygon)(_random_pairs)


# Regression: found when the whole suite ran (Hypothesis draws constants from every loaded
# local module, so the examples depend on which modules are imported). After the shift, b's
# vertices (5e-83, 0) and (0, 0) round to the same point: a zero-length edge whose NaN normal
# made the reference ``signed_distance`` drop all of b's axes and report a false overlap.
def _close_pairs(a, b, dx, dy):
    """b moved next to a (centroids within ~1.5 size units): lots of overlaps and misses."""
    size = max(np.ptp(a, axis=0).max(), np.ptp(b, axis=0).max())
    b = b - b.mean(axis=0) + a.mean(axis=0) + size * np.array([dx, dy])
    s, _ = check_pair(a, b)
    d = signed_distance(a, b)
    if abs(d) > 1e-12:
        assert s == (d <= 0)
    if abs(d) > 1e-9:
        assert brute_force_intersect(a, b) == s


test_close_pairs, test_close_pairs_full = properties(
    2500,
    example(
        a=np.array([[-1.0, 0.0], [0.0, 0.0], [0.0, 0.5]]),
        b=np.array([[-1.0, -1.0], [0.0, -1.0], [5.04157542e-83, 0.0], [0.0, 0.0]]),
        dx=1.0,
        dy=0.0,
    ),
    a=any_polygon, b=any_polygon, dx=st.floats(-1.5, 1.5), dy=st.floats(-1.5, 1.5),
)(_close_pairs)


def _near_touching_pairs(a, b, edge, t, log_eps, sign):
    """b's extreme vertex placed exactly eps (1e-9..1e-3) outside / inside an edge of a."""
    eps = 10.0**log_eps
    b = near_touch(a, b, edge, t, sign * eps)
    s, c = check_pair(a, b)
    if sign > 0:
        assert not s  # exact distance eps >= 1e-9 >> rounding
        assert boundary_distance(a, b) == pytest.approx(eps, rel=1e-5, abs=1e-13)
        if eps > COAL_TOUCH_BAND:
            assert not c
            assert coal_distance(a, b) == pytest.approx(eps, rel=1e-6, abs=1e-8)
    else:
        i, j = edge % len(a), (edge + 1) % len(a)
        e = a[j] - a[i]
        tip = a[i] + t * e - eps * np.array([e[1], -e[0]]) / math.hypot(*e)  # b's vertex
        if point_in_convex(tip, a):
            assert s  # a vertex of b lies inside a
            if eps > COAL_TOUCH_BAND:
                assert c
                assert -eps - 1e-8 <= coal_distance(a, b) <= COAL_TOUCH_BAND


test_near_touching_pairs, test_near_touching_pairs_full = properties(
    3000, a=any_polygon, b=any_polygon, edge=st.integers(0, 15), t=st.floats(0.2, 0.8),
    log_eps=st.floats(-9.0, -3.0), sign=st.sampled_from([-1.0, 1.0]),
)(_near_touching_pairs)


def _nested(a, scale):
    """A shrunken copy of a (about its vertex centroid) lies inside a: collision."""
    c = a.mean(axis=0)
    inner = (a - c) * scale + c
    for x, y in ((a, inner), (inner, a)):
        s, _ = check_pair(x, y)
        assert s
    assert coal_collide(a, inner) and coal_collide(inner, a)


test_nested, test_nested_full = properties(
    1000, a=any_polygon, scale=st.floats(0.01, 0.99))(_nested)


def _symmetry_and_rigid_invariance(a, b, theta, tx, ty, dx):
    size = max(np.ptp(a, axis=0).max(), np.ptp(b, axis=0).max())
    b = b - b.mean(axis=0) + a.mean(axis=0) + [size * dx, 0.0]
    s = sat_collide(a, b)
    d = signed_distance(a, b)
    if abs(d) > 1e-9:
        assert sat_collide(b, a) == s
        r = rot(theta)
        a2, b2 = a @ r.T + [tx, ty], b @ r.T + [tx, ty]
        assert sat_collide(a2, b2) == s
        assert sat_collide(b2, a2) == s
    # far away translation: never a collision
    far = (2 * np.ptp(a, axis=0).max() + 2 * np.ptp(b, axis=0).max() + 1.0) * np.array(
        [math.cos(theta), math.sin(theta)]
    )
    b_far = b - b.mean(axis=0) + a.mean(axis=0) + far
    assert not sat_collide(a, b_far)
    assert not sat_collide(b_far, a)
    assert not coal_collide(a, b_far)


test_symmetry_and_rigid_invariance, test_symmetry_and_rigid_invariance_full = properties(
    1000, a=any_polygon, b=any_polygon, theta=angle, tx=coord, ty=coord, dx=st.floats(-1, 1),
)(_symmetry_and_rigid_invariance)


# --------------------------------------------------------------------------------------------
# Explicit 10,000-pair seeded loop: reference SAT vs numba batch vs Coal
# --------------------------------------------------------------------------------------------


def _random_convex(rng: np.random.Generator) -> np.ndarray:
    kind = rng.integers(4)
    center = rng.uniform(-10, 10, 2)
    if kind == 0:
        scale = 10 ** rng.uniform(-1.5, 0.7)
        while True:
            h = hull(rng.normal(size=(rng.integers(3, 12), 2)) * scale)
            if len(h) >= 3 and signed_area(h) > 1e-4 * scale**2:
                return h + center
    if kind == 1:
        return box(*(10 ** rng.uniform(-1.5, 0.7, 2)), rng.uniform(0, 2 * math.pi), center)
    if kind == 2:
        length = 10 ** rng.uniform(-1, 0.7)
        return box(length, length * 10 ** rng.uniform(-6, -2), rng.uniform(0, 2 * math.pi), center)
    n = rng.integers(3, 20)
    ang = np.cumsum(rng.uniform(0.2, 1.0, n))
    ang *= 2 * math.pi / ang[-1]
    p = np.stack([np.cos(ang), np.sin(ang)], axis=1) * 10 ** rng.uniform(-1.5, 0.7, 2)
    return p @ rot(rng.uniform(0, 2 * math.pi)).T + center


@pytest.mark.slow
def test_seeded_10000_pairs_sat_batch_coal():
    seeded_pairs_sat_batch_coal(10_000)


def test_seeded_1000_pairs_sat_batch_coal():
    """The default suite's share of the 10,000 pairs (the same draws first)."""
    seeded_pairs_sat_batch_coal(1_000)


def seeded_pairs_sat_batch_coal(n_pairs: int) -> None:
    """``n_pairs`` seeded pairs: the reference SAT, the numba batch and Coal agree."""
    rng = np.random.default_rng(20240611)
    a_list, b_list, plus_gap = [], [], []
    for _ in range(n_pairs):
        a, b = _random_convex(rng), _random_convex(rng)
        mode = rng.random()
        gap = np.nan
        if mode < 0.5:  # near touching, |gap| in [1e-9, 1e-3]
            gap = rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-9, -3)
            b = near_touch(a, b, int(rng.integers(len(a))), rng.uniform(0.2, 0.8), gap)
        elif mode < 0.9:  # close
            size = max(np.ptp(a, axis=0).max(), np.ptp(b, axis=0).max())
            b = b - b.mean(axis=0) + a.mean(axis=0) + size * rng.uniform(-1.2, 1.2, 2)
        a_list.append(a)
        b_list.append(b)
        plus_gap.append(gap)
    for p in a_list[:200] + b_list[:200]:
        validate_convex_polygon(p)

    ref = np.array([sat_collide(a, b) for a, b in zip(a_list, b_list, strict=True)])
    va, ca = pack_polygons(a_list)
    vb, cb = pack_polygons(b_list)
    np.testing.assert_array_equal(sat_collide_batch(va, ca, vb, cb), ref)
    pairs = np.stack([np.arange(n_pairs), np.arange(n_pairs)], axis=1)[::-1]
    np.testing.assert_array_equal(sat_collide_batch(va, ca, vb, cb, pairs), ref[::-1])
    ref_aabb = np.array(
        [sat_collide(a, b, aabb_prefilter=True) for a, b in zip(a_list, b_list, strict=True)]
    )
    np.testing.assert_array_equal(sat_collide_batch(va, ca, vb, cb, aabb_prefilter=True), ref_aabb)
    np.testing.assert_array_equal(ref_aabb, ref)  # no knife-edge cases in this sample

    gaps = np.array(plus_gap)
    assert not ref[gaps > 0].any()  # exact positive gaps >= 1e-9 are never collisions
    assert 0.2 < ref.mean() < 0.8  # a balanced sample

    coal_res = np.array([coal_collide(a, b) for a, b in zip(a_list, b_list, strict=True)])
    bad = np.flatnonzero(coal_res != ref)
    for k in bad:
        d = signed_distance(a_list[k], b_list[k])
        assert coal_res[k] and not ref[k] and 0 <= d <= COAL_TOUCH_BAND, (k, d)
    assert len(bad) < 0.01 * n_pairs


def test_batch_pairs_and_grouped_any():
    rng = np.random.default_rng(7)
    bodies = [_random_convex(rng) * 0.2 for _ in range(12)]  # 4 configurations x 3 bodies
    obstacles = [_random_convex(rng) * 0.3 for _ in range(9)]
    vb, cb = pack_polygons(bodies, vmax=24)
    vo, co = pack_polygons(obstacles)
    pairs = np.array([(i, j) for i in range(len(bodies)) for j in range(len(obstacles))])
    got = sat_collide_batch(vb, cb, vo, co, pairs)
    ref = np.array([sat_collide(bodies[i], obstacles[j]) for i, j in pairs])
    np.testing.assert_array_equal(got, ref)
    assert ref.any() and not ref.all()
    group_ptr = np.array([0, 3, 6, 9, 12])
    for prefilter in (False, True):
        res = any_collision_grouped(vb, cb, group_ptr, vo, co, aabb_prefilter=prefilter)
        exp = [
            any(sat_collide(bodies[i], o, prefilter) for i in range(g0, g1) for o in obstacles)
            for g0, g1 in zip(group_ptr[:-1], group_ptr[1:], strict=True)
        ]
        np.testing.assert_array_equal(res, exp)
    empty = any_collision_grouped(vb[:0], cb[:0], np.array([0]), vo, co)
    assert empty.shape == (0,)
    with pytest.raises(ValueError):
        sat_collide_batch(vb, cb, vo, co)  # different lengths without pairs
    with pytest.raises(ValueError):
        sat_collide_batch(vb, cb, vo, co, np.array([[0, 99]]))
    with pytest.raises(ValueError):
        pack_polygons(bodies, vmax=3)


# Pairs (found by random search) on which Coal 3.0.3's GJK exhausts its iterations with the
# first request (tolerance 1e-9, z-tilted guess) and reports a collision although the exact gap
# is 3.1e-8 / 1.5e-8 m; the retry ladder must recover "free" and the right distance.
GJK_FAILURE_CASES = [
    (
        [
            [-7.582085825928857, -6.646610835520679],
            [-7.263805704339259, -6.856433085668996],
            [-5.631630511779049, -4.380580699297308],
            [-5.9499106333686465, -4.170758449148991],
        ],
        [
            [-8.000759654729269, -5.9391441370443525],
            [-7.548433985333364, -6.486957468192489],
            [-7.077315164214789, -5.8809223572883775],
            [-6.78265855545378, -5.431318169703856],
            [-7.686488757434342, -5.6450323863800485],
        ],
        3.10323982601593e-08,
    ),
    (
        [
            [-0.6223821408223844, 7.326837098487164],
            [-0.3170727606291095, 6.798007461486584],
            [-0.007505529621749996, 6.56001444583017],
            [0.16579371430144146, 6.480738359241834],
            [0.4708531159519379, 6.40839969224165],
            [1.235605653298124, 8.814018363263319],
            [-0.24720917673120357, 8.644833654712572],
            [-0.26648859180145756, 8.627150259807122],
            [-0.5036473004734279, 8.327401485736514],
        ],
        [
            [0.9183436323527179, 7.815718492237311],
            [0.9671536633431259, 7.715158032016817],
            [0.9741083620349897, 7.712367859560598],
            [1.0638650916863286, 7.73199716882453],
            [1.090128952970752, 7.787251826190319],
            [1.09017738556396, 7.801643690548346],
            [1.0625979197319673, 7.858686658123759],
            [1.0343942613485844, 7.87628028091069],
            [1.0030756704431925, 7.88207262065737],
            [0.993176965347903, 7.881504915293121],
            [0.9691570508532621, 7.8751986159311755],
            [0.932982923187172, 7.8467776915868],
            [0.9187745594989849, 7.81738900306153],
        ],
        1.4738860640787713e-08,
    ),
]


@pytest.mark.parametrize("a, b, gap", GJK_FAILURE_CASES)
def test_coal_retry_ladder_recovers_gjk_failures(a, b, gap):
    import coal

    from ffplanner.collision import coal_backend as cb

    a, b = np.array(a), np.array(b)
    validate_convex_polygon(a)
    validate_convex_polygon(b)
    assert signed_distance(a, b) == pytest.approx(gap, rel=1e-6)
    assert not sat_collide(a, b)
    # the single plain Coal query is wrong here (this is what the retry ladder is for)
    req = cb.make_collision_request()
    ga, gb = cb.polygon_to_convex(a), cb.polygon_to_convex(b)
    assert coal.collide(ga, cb._IDENTITY, gb, cb._IDENTITY, req, coal.CollisionResult())
    assert not coal_collide(a, b)
    assert coal_distance(a, b) == pytest.approx(gap, rel=1e-6)
    world = CoalPolygonSet([a])
    assert not world.collides(b)
    assert world.distance(b) == pytest.approx(gap, rel=1e-6)


# --------------------------------------------------------------------------------------------
# Coal broad phase and cached bodies
# --------------------------------------------------------------------------------------------


def test_coal_polygon_set_matches_sat():
    rng = np.random.default_rng(99)
    obstacles = [
        box(*rng.uniform(0.3, 1.5, 2), rng.uniform(0, math.pi), (x, y))
        for x in np.arange(-12.0, 12.1, 3.0)
        for y in np.arange(-12.0, 12.1, 3.0)
    ]
    world = CoalPolygonSet(obstacles)
    assert len(world) == len(obstacles)
    body_shape = box(1.2, 0.3)  # body frame
    body = world.make_body(body_shape)
    n_hit = 0
    for _ in range(400):
        x, y, th = rng.uniform(-13, 13), rng.uniform(-13, 13), rng.uniform(-math.pi, math.pi)
        body.set_pose(x, y, th)
        poly = body_shape @ rot(th).T + [x, y]
        np.testing.assert_allclose(body.world_polygon(), poly, atol=1e-12)
        ref = any(sat_collide(poly, o) for o in obstacles)
        d_ref = min(signed_distance(poly, o) for o in obstacles)
        n_hit += ref
        if abs(d_ref) > COAL_TOUCH_BAND:
            assert world.collides_body(body) == ref
            assert world.collides(poly) == ref
        d = world.distance_body(body)
        if d_ref > 0:
            assert d == pytest.approx(d_ref, abs=1e-8)
        else:
            assert d <= COAL_TOUCH_BAND
    assert 20 < n_hit < 380


def test_coal_body_touching_and_gaps():
    world = CoalPolygonSet([SQ, SQ + [3.0, 0.0]])
    body = world.make_body(box(1.0, 1.0))  # centred unit square
    body.set_pose(1.5, 0.5, 0.0)  # shares the edge x = 1 with SQ
    assert world.collides_body(body)
    body.set_pose(2.5, 1.5, 0.0)  # shares only the corner (3, 1) with the second obstacle
    assert world.collides_body(body)
    body.set_pose(1.5 + 1e-6, 0.5, 0.0)
    assert not world.collides_body(body)
    assert world.distance_body(body) == pytest.approx(1e-6, abs=1e-9)
    body.set_pose(2.0, 0.5, 0.0)  # free, 0.5 from both
    assert not world.collides_body(body)
    assert world.distance_body(body) == pytest.approx(0.5, abs=1e-9)
    body.set_pose(1.3, 0.5, 0.25)  # rotated: penetrates SQ
    assert world.collides_body(body)
    assert world.distance_body(body) < 0
    other = CoalBody(SQ)
    body.set_pose(1.5, 1.5, 0.0)
    assert body.collides(other)  # corner touch
    assert body.distance(other) == pytest.approx(0.0, abs=COAL_TOUCH_BAND)
    body.set_pose(1.5, 1.5 + 1e-6, math.pi / 2)
    assert not body.collides(other)
    assert body.distance(other) == pytest.approx(1e-6, abs=1e-9)
    assert CoalPolygonSet([]).collides(SQ) is False
    assert CoalPolygonSet([]).distance(SQ) == math.inf
    body.set_pose(10.0, 10.0, 0.3)
    assert not world.collides_body(body)
    assert world.distance_body(body) == pytest.approx(
        min(boundary_distance(body.world_polygon(), o) for o in world.polygons), abs=1e-8
    )


def test_coal_polygon_set_collides_bodies():
    world = CoalPolygonSet([SQ, SQ + [3.0, 0.0]])
    link = box(1.0, 0.2)
    bodies = [world.make_body(link), world.make_body(link)]
    assert not world.collides_bodies(bodies, [[2.0, 0.5, 0.0], [2.0, 2.0, 0.0]])
    assert world.collides_bodies(bodies, [[2.0, 2.0, 0.0], [1.5, 0.5, 0.0]])  # touches SQ
    assert world.collides_bodies(bodies, [[0.5, 0.5, 1.0], [9.0, 9.0, 0.0]])
    with pytest.raises(ValueError):
        world.collides_bodies(bodies, [[0.0, 0.0, 0.0]])
