"""Plan figures (Figs. 6-8 of the paper and the time series) from a hand-made plan dict."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from ffplanner.collision.world import body_polygons
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import dem_joint_positions, end_effector
from ffplanner.core.pinocchio_models import dem_angular_momentum as pin_momentum
from ffplanner.core.pinocchio_models import dem_pin_model
from ffplanner.plans.plan import Control, Plan, as_rollout, read_json
from ffplanner.problem.scenario import load_scenario
from ffplanner.viz.figures import (
    BACKWARD_COLOR,
    FORWARD_COLOR,
    OKABE_ITO,
    dem_angular_momentum,
    goal_region,
    plan_figure,
    plot_path,
    plot_time_series,
    plot_trees,
)
from ffplanner.viz.files import save_figures


def scenario_from_plan(plan):
    return Plan.coerce(plan).scenario


def plan_trajectory(plan):
    view = as_rollout(plan)
    return view.times, view.states

DT = 0.005
START_DQ = np.array([0.05, -0.1, 0.2])  # moving start: a non-zero angular momentum


def _make_plan(method: str = "rk4", with_dq: bool = True) -> dict:
    """A Plan built by hand on the paper task: constant-torque controls, fake trees."""
    sc = load_scenario("paper_task")
    scenario = sc.to_dict()
    x0 = sc.start_state.copy()
    if with_dq:
        scenario["start"]["dq"] = START_DQ.tolist()
        x0[3:] = START_DQ
    controls = [Control(np.array(t), s) for t, s in
                [([0.02, -0.01], 80), ([-0.03, 0.02], 60), ([0.0, 0.015], 100),
                 ([0.01, -0.02], 60)]]
    prop = BatchPropagator(sc.dem, dt=DT, method=method)
    states, x = [], x0
    for c in controls:
        x = prop.propagate(x, c.tau[None], c.steps)[0, -1]
        states.append(x)
    rng = np.random.default_rng(0)
    start_ee = end_effector(sc.dem, x0[:3])
    trees = {"forward": start_ee + rng.normal(0, 0.05, size=(300, 2)),
             "backward": sc.goal.end_effector + rng.normal(0, 0.05, size=(250, 2))}
    result = Plan(status="solved", scenario=scenario, integrator=method, dt=DT,
                        start_state=x0, controls=controls, states=np.array(states),
                        stats={"nodes": 550, "iterations": 300, "restarts": 0},
                        checks={"goal_error_m": 0.05, "min_clearance_m": 0.02},
                        seed=7, trees=trees)
    return json.loads(result.to_json())  # exactly what a plan file holds


@pytest.fixture(scope="module")
def plan():
    return _make_plan()


def test_scenario_from_plan_round_trips(plan):
    ref = load_scenario("paper_task")
    sc = scenario_from_plan(plan)
    np.testing.assert_allclose(sc.model.masses, ref.model.masses)
    np.testing.assert_allclose(sc.dem.W, ref.dem.W)
    np.testing.assert_allclose(sc.obstacle_polygons[0], ref.obstacle_polygons[0])
    np.testing.assert_allclose(sc.goal.end_effector, ref.goal.end_effector)
    np.testing.assert_allclose(sc.start_dq, START_DQ)
    assert plan["scenario"]["source"] and "label" in plan["scenario"]["obstacles"][0]


def test_trajectory_matches_plan_states(plan):
    t, X = plan_trajectory(plan)
    total = sum(c["steps"] for c in plan["controls"])
    assert X.shape == (total + 1, 6)
    np.testing.assert_allclose(t[-1], total * DT)
    np.testing.assert_array_equal(X[-1], plan["states"][-1])  # same integrator, bitwise
    np.testing.assert_array_equal(X[0], plan["start_state"])


def test_angular_momentum_equals_pinocchio(plan):
    sc = scenario_from_plan(plan)
    pm = dem_pin_model(sc.model, sc.dem)
    pd = pm.createData()
    rng = np.random.default_rng(3)
    X = np.c_[rng.uniform(-2, 2, (20, 3)), rng.uniform(-1, 1, (20, 3))]
    ours = dem_angular_momentum(sc.dem, X)
    ref = [pin_momentum(pm, pd, x[:3], x[3:]) for x in X]
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12)


def test_save_figures_writes_non_trivial_pngs(plan, tmp_path):
    files = save_figures(plan, tmp_path / "figs")
    assert [f.name for f in files] == ["trees.png", "path.png", "timeseries.png"]
    for f in files:
        assert f.is_file() and f.stat().st_size > 10_000
        img = imread(f)
        assert img.ndim == 3 and min(img.shape[:2]) > 300
        assert float(img[..., :3].std()) > 0.02  # not a uniform image


def test_plan_figure_is_two_panels(plan, tmp_path):
    out = plan_figure(plan, tmp_path / "tree.png")
    img = imread(out)
    assert img.shape[1] > 1.8 * img.shape[0]  # side by side
    assert float(img[..., :3].std()) > 0.02


def test_trees_figure_draws_both_trees_and_the_scene(plan):
    ax = plot_trees(plan)
    by_gid = {a.get_gid(): a for a in ax.get_children() if a.get_gid()}
    fwd, bwd = by_gid["tree-forward"], by_gid["tree-backward"]
    assert len(fwd.get_offsets()) == 300 and len(bwd.get_offsets()) == 250
    # colour-blind-safe (Okabe-Ito) and visible
    assert to_rgb(fwd.get_facecolor()[0]) == to_rgb(OKABE_ITO["blue"]) == to_rgb(FORWARD_COLOR)
    assert to_rgb(bwd.get_facecolor()[0]) == to_rgb(OKABE_ITO["vermillion"])
    assert to_rgb(BACKWARD_COLOR) == to_rgb(OKABE_ITO["vermillion"])
    assert min(fwd.get_sizes()) >= 5 and min(bwd.get_sizes()) >= 5
    assert "paper_task, seed 7" in ax.get_title()
    assert to_rgb(by_gid["obstacle-0"].get_facecolor()) == (0.0, 0.0, 0.0)
    goal = by_gid["goal-region"]
    np.testing.assert_allclose(goal.center, plan["scenario"]["goal"]["end_effector"])
    assert goal.radius == pytest.approx(0.01)
    assert ax.get_aspect() == 1.0


def test_path_draws_the_arm_darkening_towards_the_goal(plan):
    ax = plot_path(plan, n_poses=10)
    sc = scenario_from_plan(plan)
    n1 = sc.model.n_bodies
    _, X = plan_trajectory(plan)
    idx = np.unique(np.linspace(0, len(X) - 1, 10).round().astype(int))
    # the real arm: every SM body's polygon at each of the 10 instants
    sm = {p.get_gid(): p for p in ax.patches if (p.get_gid() or "").startswith("sm-pose-")}
    assert len(sm) == 10 * n1
    grey = []
    for k, i in enumerate(idx):
        for b, poly in enumerate(body_polygons(sc.model, sc.dem, X[i, :n1])):
            patch = sm[f"sm-pose-{k}-{b}"]
            np.testing.assert_allclose(patch.get_xy()[:len(poly)], poly, atol=1e-12)
        grey.append(np.mean(to_rgb(sm[f"sm-pose-{k}-0"].get_edgecolor())))
    assert np.all(np.diff(grey) < 0)  # strictly darker, pose after pose
    assert grey[0] > 0.6 and grey[-1] == 0.0  # light grey at the start, black at the end
    # and its DEM, from the CoM origin to the end-effector, at the same instants
    poses = sorted((a for a in ax.get_lines() if (a.get_gid() or "").startswith("dem-pose-")),
                   key=lambda a: int(a.get_gid().rsplit("-", 1)[1]))
    assert len(poses) == 10
    first, last = poses[0].get_xydata(), poses[-1].get_xydata()
    np.testing.assert_allclose(first[0], [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(first[-1], end_effector(sc.dem, X[0, :3]), atol=1e-12)
    np.testing.assert_allclose(last[-1], end_effector(sc.dem, X[-1, :3]), atol=1e-12)
    trace = next(a for a in ax.get_lines() if a.get_gid() == "ee-trace")
    assert len(trace.get_xdata()) == len(X)
    assert "paper_task, seed 7" in ax.get_title()


def test_time_series_momentum_is_flat(plan):
    fig = plot_time_series(plan)
    lines = {ln.get_gid(): ln for a in fig.axes for ln in a.get_lines() if ln.get_gid()}
    h = np.asarray(lines["angular-momentum"].get_ydata())
    assert abs(h.mean()) > 1e-3  # the start moves: a real, non-zero momentum
    assert (h.max() - h.min()) / abs(h.mean()) < 1e-8
    t = np.asarray(lines["q-0"].get_xdata())
    assert t[-1] == pytest.approx(sum(c["steps"] for c in plan["controls"]) * DT)
    tau_artists = [a for ax in fig.axes for a in ax.patches
                   if (a.get_gid() or "").startswith("tau-")]
    assert len(tau_artists) == 2  # one step plot per actuated joint
    # a hand-made plan that says solved and misses the goal is titled INVALID
    assert fig._suptitle.get_text().startswith("paper_task, seed 7 (INVALID: ")
    # the rates panel: every DEM rate of the re-simulation
    _, X = plan_trajectory(plan)
    for j in range(3):
        np.testing.assert_array_equal(lines[f"dq-{j}"].get_ydata(), X[:, 3 + j])


def test_figures_from_a_plan_file(tmp_path):
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(_make_plan(method="euler", with_dq=False)))
    plan = read_json(path)
    fig = plot_time_series(plan)
    h = next(ln for a in fig.axes for ln in a.get_lines()
             if ln.get_gid() == "angular-momentum").get_ydata()
    assert np.abs(h).max() < 1e-4  # at rest: zero momentum, kept up to Euler's O(dt) drift
    assert len(save_figures(plan, tmp_path)) == 3


def test_failed_plan_and_joint_goal(tmp_path):
    plan = _make_plan(with_dq=False)
    plan.update(status="failed", controls=[], states=[])
    plan["trees"].pop("backward")
    q_goal = [0.3, -0.5, 0.8]
    plan["scenario"]["goal"] = {"q": q_goal, "q_tolerance": 0.05}
    sc = scenario_from_plan(plan)
    centre, radius = goal_region(sc)
    np.testing.assert_allclose(centre, end_effector(sc.dem, np.array(q_goal)))
    joints = dem_joint_positions(sc.dem, np.array(q_goal))
    reach = np.hypot(*(joints[-1] - joints[:-1]).T).sum()
    assert radius == pytest.approx(0.05 * reach)
    files = save_figures(plan, tmp_path)
    assert all(f.stat().st_size > 5_000 for f in files)
    ax = plot_path(plan)
    assert len([a for a in ax.get_lines() if (a.get_gid() or "").startswith("dem-pose-")]) == 1
    assert "seed 7" in ax.get_title() and "failed" in ax.get_title()


def _span_y(patch) -> tuple[float, float]:
    """The y extent [data units] of an axhspan (a Rectangle or a Polygon, by version)."""
    ys = patch.get_path().transformed(patch.get_patch_transform()).vertices[:, 1]
    return float(ys.min()), float(ys.max())


def _by_gid(fig):
    out = {}
    for a in [*fig.axes, *(c for ax in fig.axes for c in ax.child_axes)]:
        if a.get_gid():
            out[a.get_gid()] = a
        for artist in [*a.patches, *a.get_lines()]:
            if artist.get_gid():
                out[artist.get_gid()] = artist
    return out


def test_time_series_draws_the_rest_band_and_zooms_on_the_end(plan):
    assert plan["scenario"]["goal"]["max_rate"] == 0.01  # the paper task: rest-to-rest
    fig = plot_time_series(plan)
    art = _by_gid(fig)
    assert _span_y(art["rate-limit"]) == pytest.approx((-0.01, 0.01))
    assert "final" in art["rate-limit"].get_label()
    ins = art["rate-inset"]
    T = sum(c["steps"] for c in plan["controls"]) * DT
    assert ins.get_xlim() == pytest.approx((T - 1.0, T))  # the last second
    assert ins.get_ylim() == pytest.approx((-0.03, 0.03))  # the band at a readable scale
    band = [p for p in ins.patches if _span_y(p) == pytest.approx((-0.01, 0.01))]
    assert len(band) == 1
    _, X = plan_trajectory(plan)
    t0 = T - 1.0
    shown = ins.get_lines()[0]
    assert min(shown.get_xdata()) >= t0 - 1e-12
    np.testing.assert_array_equal(shown.get_ydata()[-1], X[-1, 3])  # ends at the final rate
    assert "attitude-band" not in art  # no attitude asked


def test_time_series_draws_the_attitude_band_at_the_nearest_turn():
    plan = _make_plan()
    _, X = plan_trajectory(plan)
    final = float(X[-1, 0])
    target = final + 0.02 - 2 * np.pi  # a turn away: the band is drawn near the motion
    plan["scenario"]["goal"].update(base_attitude=target, attitude_tolerance=0.05)
    art = _by_gid(plot_time_series(plan))
    lo, hi = _span_y(art["attitude-band"])
    assert (lo, hi) == pytest.approx((final + 0.02 - 0.05, final + 0.02 + 0.05))
    assert lo < final < hi
    assert art["attitude-band"].get_label().endswith("(final error 0.02 ≤ 0.05)")


def test_time_series_of_a_fly_through_goal_has_no_goal_bands():
    plan = _make_plan()
    del plan["scenario"]["goal"]["max_rate"]
    art = _by_gid(plot_time_series(plan))
    assert not {"rate-limit", "rate-inset", "attitude-band"} & set(art)
    assert {"dq-0", "dq-1", "dq-2", "base-attitude", "angular-momentum"} <= set(art)
