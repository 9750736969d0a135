"""What the figures, the meshcat scene, the HTML and the GIF show of a two-arm plan: both
arms, every named leaf's goal and trace, and the base-attitude band."""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.core.treekin import tree_end_effectors
from ffplanner.planners.rrt import plan
from ffplanner.plans.plan import as_rollout
from ffplanner.problem.scenario import scenario_from_dict
from ffplanner.viz import viewer
from ffplanner.viz.figures import plot_path, plot_time_series
from ffplanner.viz.viewer.scene import goal_summary

GOAL = {"a3": [0.30, 0.30], "b3": [-0.25, 0.35]}


@pytest.fixture(scope="module")
def result():
    sc = scenario_from_dict({
        "model": "uarm-e-2arm", "start": {"q": [0.0, 1.2, 0.6, -1.2, -0.6]},
        "goal": {"end_effector": GOAL, "tolerance": 0.01, "max_rate": 0.01},
        "path": {"base_attitude": [-0.3, 0.3]}}, source="views test")
    r = plan(sc, seed=0)
    assert r.solved
    return r


def test_the_path_figure_draws_both_arms_goals_and_traces(result):
    ax = plot_path(result.to_dict())
    gids = {a.get_gid() for a in [*ax.get_lines(), *ax.patches] if a.get_gid()}
    assert {"goal-region", "goal-region-b3", "ee-trace-a3", "ee-trace-b3"} <= gids
    assert not any(g.startswith("dem-pose-") for g in gids)  # no DEM chain for a tree
    arms = [a for a in ax.get_lines() if (a.get_gid() or "").startswith("arm-pose-")]
    assert {a.get_gid().rsplit("-", 1)[1] for a in arms} == {"a3", "b3"}
    view = as_rollout(result.to_dict())
    q_end = view.states[-1, :5]
    last = max(int(a.get_gid().split("-")[2]) for a in arms)
    for leaf, e in (("a3", 0), ("b3", 1)):  # each arm's polyline ends at its end-effector
        line = next(a for a in arms if a.get_gid() == f"arm-pose-{last}-{leaf}")
        tip = np.array([line.get_xdata()[-1], line.get_ydata()[-1]])
        np.testing.assert_allclose(tip, tree_end_effectors(view.dem, q_end)[e], atol=1e-12)
        trace = next(a for a in ax.get_lines() if a.get_gid() == f"ee-trace-{leaf}")
        assert np.hypot(trace.get_xdata()[-1] - GOAL[leaf][0],
                        trace.get_ydata()[-1] - GOAL[leaf][1]) <= 0.01


def test_the_time_series_shows_the_band(result):
    fig = plot_time_series(result.to_dict())
    bands = [p for a in fig.axes for p in a.patches if p.get_gid() == "path-band"]
    assert len(bands) == 1
    band = bands[0]  # axhspan: a rectangle, y and height in data units
    assert band.get_y() == pytest.approx(-0.3) and band.get_height() == pytest.approx(0.6)


def test_the_scene_has_both_goals_and_end_effectors_and_no_dem(result):
    vis = viewer.offline_visualizer()
    paths = viewer.build_scene(vis, result.to_dict())
    names = {p.rsplit("/", 1)[1] for p in paths}
    assert {"goal", "goal_b3", "ee", "ee_b3", "path", "path_b3", "a2", "a3", "b2", "b3"} <= names
    assert not any("/dem/" in p for p in paths)
    anim = viewer.plan_animation(vis, result.to_dict(), fps=10)
    clips = {p.lower().rsplit("/", 1)[1]: c for p, c in anim.clips.items()}
    view = as_rollout(result.to_dict())
    end = tree_end_effectors(view.dem, view.states[-1, :5])
    np.testing.assert_allclose(clips["ee"].tracks["position"].values[-1][:2], end[0], atol=1e-12)
    np.testing.assert_allclose(clips["ee_b3"].tracks["position"].values[-1][:2], end[1],
                               atol=1e-12)
    assert "b3 (-0.250, 0.350)" in goal_summary(view)
    assert "throughout" in goal_summary(view)


def test_html_and_gif_of_a_two_arm_plan(result, tmp_path):
    html = viewer.write_html(result, tmp_path / "two.html")
    assert html.stat().st_size > 100_000
    from ffplanner.viz.viewer.video import write_gif

    gif = write_gif(result, tmp_path / "two.gif", fps=5)
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames >= 5
