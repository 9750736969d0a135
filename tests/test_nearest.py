"""The compiled Closest Neighbor (ffplanner.planner.nearest) against the numpy path."""

from __future__ import annotations

import numpy as np

from ffplanner.planners.rrt.metric import euclidean, make_metric
from ffplanner.planners.rrt.nearest import KEEP, nearest_euclidean
from ffplanner.problem.scenario import load_scenario


def test_without_rejections_it_is_the_numpy_argmin_ties_to_the_lowest_index():
    rng = np.random.default_rng(0)
    feats = np.round(rng.normal(size=(3000, 7)), 1)  # coarse grid: many exact ties
    feats[1500:] = feats[:1500]
    alive = rng.random(3000) > 0.1
    cvf = rng.random(3000)
    for _ in range(200):
        t = np.round(rng.normal(size=7), 1)
        d = np.where(alive, euclidean(feats, t), np.inf)
        assert nearest_euclidean(feats, t, alive, cvf, 3000, False, rng) == int(np.argmin(d))
    assert nearest_euclidean(feats, t, np.zeros(3000, bool), cvf, 3000, False, rng) == -1


def test_euclidean_is_the_default_metric_distance():
    sc = load_scenario("paper_task")
    metric = make_metric("default", sc.dem)
    rng = np.random.default_rng(1)
    f = metric.features(rng.normal(size=(50, 6)), rng.normal(size=(50, 2)))
    d = f - f[3]
    np.testing.assert_allclose(metric.distance(f, f[3]), np.sqrt((d * d).sum(axis=1)),
                               rtol=1e-15)


def test_lazy_rejections_have_the_law_of_one_draw_per_node():
    """Node 0 (nearest, CVF 0.3), node 1 (CVF 0.5), node 2 (CVF 0): P = 0.7, 0.15, 0.15;
    and past KEEP rejected nodes the second pass finds the next one."""
    rng = np.random.default_rng(2)
    feats = np.array([[0.0], [1.0], [2.0]])
    cvf = np.array([0.3, 0.5, 0.0])
    alive = np.ones(3, bool)
    got = np.bincount([nearest_euclidean(feats, np.zeros(1), alive, cvf, 3, True, rng)
                       for _ in range(20000)], minlength=3) / 20000
    np.testing.assert_allclose(got, [0.7, 0.15, 0.15], atol=0.015)
    n = 3 * KEEP
    feats = np.arange(n, dtype=float)[:, None]
    cvf = np.where(np.arange(n) < 2 * KEEP + 1, 1.0, 0.0)  # the nearest 2 KEEP + 1 always rejected
    assert nearest_euclidean(feats, np.zeros(1), np.ones(n, bool), cvf, n, True,
                             rng) == 2 * KEEP + 1
