"""Planning with a safety margin: grown obstacles (inflate_polygon) and the clearance option."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from ffplanner.collision.sat import sat_collide
from ffplanner.collision.world import inflate_polygon, polygon_distance
from ffplanner.errors import InputError
from ffplanner.model.loading import check_convex_ccw
from ffplanner.planners.rrt import plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.problem.scenario import load_scenario

few = settings(max_examples=200, derandomize=True, deadline=None, database=None)


def convex(seed: int) -> np.ndarray:
    pts = np.random.default_rng(seed).uniform(-0.2, 0.2, size=(12, 2))
    return pts[ConvexHull(pts).vertices]  # counter-clockwise


@few
@given(st.integers(0, 10**6), st.floats(1e-4, 0.05), st.floats(0, 2 * np.pi))
def test_grown_polygon_contains_every_point_within_the_margin(seed, margin, angle):
    poly = convex(seed)
    grown = inflate_polygon(poly, margin)
    check_convex_ccw(grown, "grown", "polygon")  # still a valid obstacle
    # a point just inside the margin from any vertex or edge point is inside the grown one
    k = seed % len(poly)
    t = (seed % 97) / 97
    p = poly[k] + t * (poly[(k + 1) % len(poly)] - poly[k])
    q = p + 0.999 * margin * np.array([np.cos(angle), np.sin(angle)])
    tiny = q + 1e-9 * np.array([[0, 0], [1, 0], [0, 1]])
    assert sat_collide(tiny, grown)
    # and a polygon clear of the grown one keeps at least the margin from the original
    far = q + 3 * margin * (q - p) / max(np.linalg.norm(q - p), 1e-12)
    if not sat_collide(far + 1e-9 * np.array([[0, 0], [1, 0], [0, 1]]), grown):
        assert polygon_distance(far + 1e-9 * np.array([[0, 0], [1, 0], [0, 1]]), poly) >= (
            margin - 1e-9)


def test_grown_box_is_the_box_with_the_margin_on_every_side():
    box = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], dtype=float)
    grown = inflate_polygon(box, 0.1)
    np.testing.assert_allclose(grown, [[-0.1, -0.1], [2.1, -0.1], [2.1, 1.1], [-0.1, 1.1]],
                               atol=1e-12)
    np.testing.assert_array_equal(inflate_polygon(box, 0.0), box)
    # a collinear vertex moves along its edge's normal
    five = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1]], dtype=float)
    np.testing.assert_allclose(inflate_polygon(five, 0.1)[1], [1.0, -0.1], atol=1e-12)


def test_plan_with_clearance_keeps_it():
    sc = load_scenario(None)
    margin = 0.01
    r = plan(sc, seed=0, options={"clearance": margin})
    assert r.solved
    assert r.checks["min_clearance_m"] >= margin - 1e-9  # measured against the true box
    assert r.options["clearance"] == margin


@pytest.mark.parametrize("value", [-0.01, float("nan"), float("inf")])
def test_bad_clearance_is_one_line(value):
    with pytest.raises(InputError, match="clearance"):
        PlannerOptions.from_dict({"clearance": value})


def test_start_too_close_for_the_clearance_names_it():
    with pytest.raises(InputError) as err:
        plan(load_scenario(None), seed=0, options={"clearance": 0.3, "max_nodes": 10})
    msg = str(err.value)
    assert "start.q" in msg and "margin of 300 mm" in msg and "short by" in msg
    assert "--set clearance=" in msg and "\n" not in msg
