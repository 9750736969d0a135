"""The package's one polygon distance (collision.polydist) against a brute-force oracle:
the closest vertex-edge pair in numpy, and 0 exactly when SAT says the polygons touch."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplanner.collision.polydist import polygon_distance, polygon_distances, signed_distance
from ffplanner.collision.sat import sat_collide


def _vertex_edge(P: np.ndarray, A: np.ndarray) -> float:
    """Min distance from the vertices of P to the edges of A (numpy, broadcast)."""
    ab = np.roll(A, -1, axis=0) - A
    ap = P[:, None, :] - A[None, :, :]
    t = np.clip((ap * ab[None]).sum(-1) / (ab * ab).sum(-1)[None], 0.0, 1.0)
    return float(np.sqrt(((ap - t[..., None] * ab[None]) ** 2).sum(-1)).min())


def _polygon(seed: int, center) -> np.ndarray:
    """A random convex CCW polygon (3..7 vertices on an ellipse) around ``center`` [m]."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(3, 8))
    ang = np.sort(rng.uniform(0.0, 2 * np.pi, k))
    r = rng.uniform(0.05, 0.3, 2)
    c, s = np.cos(rng.uniform(0, np.pi)), np.sin(rng.uniform(0, np.pi))
    pts = np.stack([r[0] * np.cos(ang), r[1] * np.sin(ang)], axis=1) @ np.array([[c, s],
                                                                                [-s, c]])
    return pts + np.asarray(center)


@given(st.integers(0, 10**6), st.integers(0, 10**6), st.floats(-0.8, 0.8),
       st.floats(-0.8, 0.8))
def test_polygon_distance_is_the_closest_vertex_edge_pair_or_zero(sa, sb, dx, dy):
    a = _polygon(sa, [0.0, 0.0])
    b = _polygon(sb, [dx, dy])
    d = polygon_distance(a, b)
    if sat_collide(a, b):
        assert d == 0.0
        assert signed_distance(a, len(a), b, len(b), np.empty(6)) <= 0.0
    else:
        want = min(_vertex_edge(a, b), _vertex_edge(b, a))
        assert d == pytest.approx(want, rel=1e-12, abs=1e-15)
        assert d == polygon_distance(b, a)  # symmetric


def test_the_batch_is_each_distance():
    sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    polys = np.stack([sq + [2.0, 0.0], sq + [0.5, 0.5], sq + [3.0, 4.0]])
    np.testing.assert_array_equal(polygon_distances(polys, sq), [1.0, 0.0, np.hypot(2.0, 3.0)])


def test_min_clearance_is_the_smallest_body_obstacle_distance():
    """collision.world.min_clearance on its compiled distances against the numpy oracle
    over every configuration, body and obstacle of random valid configurations."""
    from ffplanner.collision.tree_world import make_sat_world
    from ffplanner.collision.world import min_clearance
    from ffplanner.core.kinematics import sm_body_polygons
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("paper_task")
    world = make_sat_world(sc.model, sc.dem, sc.obstacle_polygons)
    rng = np.random.default_rng(3)
    Q = np.column_stack([rng.uniform(-np.pi, np.pi, 200), rng.uniform(-1.5, 1.5, (200, 2))])
    Q = Q[world.valid(Q)][:40]
    assert len(Q) >= 10
    want = min(min(_vertex_edge(p, np.asarray(o)), _vertex_edge(np.asarray(o), p))
               for body in sm_body_polygons(sc.model, sc.dem, Q) for p in body
               for o in world.obstacles)
    assert min_clearance(world, Q) == pytest.approx(want, rel=1e-12)
