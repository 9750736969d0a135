"""Trajectory optimisation (``ffplanner.trajopt``): the pieces against independent references,
then seeded plans of the paper task (rest-to-rest and fly-through) refined end to end and
re-checked here with the planner's own re-simulation, not the refiner's certificate."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ffplanner.cli import main
from ffplanner.collision.sat import sat_collide
from ffplanner.collision.world import SATWorld, body_polygons, polygon_distance
from ffplanner.core.integrators import BatchPropagator
from ffplanner.errors import InputError
from ffplanner.planners.rrt import plan
from ffplanner.plans.checks import goal_report, resimulate
from ffplanner.plans.plan import Control, Plan, as_rollout
from ffplanner.problem.scenario import fly_through, load_scenario, scenario_from_dict
from ffplanner.trajopt.clearance import ClearanceTerms
from ffplanner.trajopt.problem import ProblemSpec, build_problem, terminal_residuals
from ffplanner.trajopt.stats import effort, max_torque_jump
from ffplanner.trajopt.warmstart import Guess

STATS_KEYS = {"solver", "iterations", "time_s", "effort_before", "effort_after",
              "duration_before", "duration_after", "max_torque_jump_before",
              "max_torque_jump_after"}


# ----------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def fly_scenario(tmp_path_factory):
    """The paper task with the fly-through goal (no max_rate), as a scenario file."""
    path = tmp_path_factory.mktemp("fly") / "paper_fly.yaml"
    path.write_text("model: uarm-e\nstart: {q: [0.0, 1.2, 0.6]}\n"
                    "goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}\n"
                    "obstacles:\n  - box: {center: [0.235, 0.367], size: [0.087, 0.052]}\n")
    return path


@pytest.fixture(scope="module")
def rest_files(tmp_path_factory):
    """A seeded rest-to-rest plan of the paper task and its refinement by the CLI."""
    d = tmp_path_factory.mktemp("rest")
    result = plan("paper_task", seed=3)
    assert result.solved
    src = d / "plan.json"
    src.write_text(result.to_json())
    out = d / "refined.json"
    assert main(["refine", str(src), "--out", str(out)]) == 0
    return src, out


@pytest.fixture(scope="module")
def fly_files(tmp_path_factory, fly_scenario):
    """A seeded fly-through plan refined by ``ffplanner plan --refine``."""
    out = tmp_path_factory.mktemp("flyplan") / "refined.json"
    status = main(["plan", str(fly_scenario), "--seed", "1", "--refine", "--out", str(out),
                   "-q"])
    return status, out


def _independent_check(data: dict) -> None:
    """Re-simulate a plan file with the planner's checks (not the refiner's certificate)."""
    sc = Plan.coerce(data).scenario
    controls = [Control(np.array(c["tau"]), c["steps"]) for c in data["controls"]]
    world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    sim = resimulate(sc, world, controls, data["dt"], data["integrator"],
                     data["options"]["max_speed"],
                     start_state=np.array(data["start_state"]))
    assert sim.valid, f"invalid at step {sim.first_invalid_step}"
    report = goal_report(sc, sim.trajectory[-1])
    assert report.met, report.missed()
    lim = sc.model.torque_limits
    assert all(np.all(np.abs(c.tau) <= lim) for c in controls)
    np.testing.assert_allclose(sim.states[-1], data["states"][-1], atol=1e-12)


# ----------------------------------------------------------------------------- pieces


def test_signed_distances_match_the_polygon_distance(rng):
    sc = load_scenario("narrow_passage")
    terms = ClearanceTerms(sc.model, sc.dem, sc.obstacle_polygons)
    apart = overlapping = 0
    for _ in range(300):
        q = np.concatenate([rng.uniform(-math.pi, math.pi, 1), rng.uniform(-2.5, 2.5, 2)])
        d, J = terms.distances_and_jacobian(q)
        polys = body_polygons(sc.model, sc.dem, q)
        pairs = [(polys[i], sc.obstacle_polygons[o]) for i, o in terms.pairs]
        pairs += [(polys[i], polys[j]) for i, j in terms.self_pairs]
        for p, (a, b) in enumerate(pairs):
            if sat_collide(a, b):
                overlapping += 1
                assert d[p] <= 0.0
            else:
                apart += 1
                assert d[p] == pytest.approx(polygon_distance(a, b), abs=1e-12)
        h = 1e-7
        num = np.array([(terms.distances(q + h * e) - terms.distances(q - h * e)) / (2 * h)
                        for e in np.eye(3)]).T
        ok = d > 1e-4
        np.testing.assert_allclose(J[ok], num[ok], atol=1e-5)
    assert apart > 100 and overlapping > 10


def test_penetration_depth_of_overlapping_squares():
    """Two unit-free squares overlapping by 0.03 m along x: d = -0.03."""
    from ffplanner.trajopt.clearance import _signed_distance

    a = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]])
    b = a + [0.07, 0.02]
    wit = np.empty(6)
    assert _signed_distance(a, 4, b, 4, wit) == pytest.approx(-0.03)
    np.testing.assert_allclose(wit[4:], [-1.0, 0.0], atol=1e-12)  # from b towards a
    assert _signed_distance(a, 4, a + [0.15, 0.0], 4, wit) == pytest.approx(0.05)


def _spec(sc, integrator="rk4", dt=0.005, substeps=10, **kw):
    return ProblemSpec(scenario=sc, dt=dt, integrator=integrator, substeps=substeps, nodes=3,
                       samples=10, margin=0.01, self_margin=0.005, max_speed=2.0, **kw)


@pytest.mark.parametrize("integrator", ["rk4", "euler"])
def test_step_model_is_the_plans_own_integration(integrator, rng):
    sc = load_scenario("paper_task")
    model = build_problem(_spec(sc, integrator), sc.start_state).running
    data = model.createData()
    prop = BatchPropagator(sc.dem, dt=0.005, method=integrator)
    for _ in range(5):
        x = np.concatenate([sc.start_q + rng.normal(0, 0.3, 3), rng.normal(0, 0.3, 3)])
        u = rng.uniform(-0.1, 0.1, 2)
        model.calc(data, x, u)
        np.testing.assert_array_equal(np.array(data.xnext),
                                      prop.propagate(x, u[None], 10)[0, -1])


def test_step_and_cost_derivatives_match_finite_differences():
    """Fx, Fu, Lx, Lu against central differences of calc, near the obstacle (the clearance
    term active) and with a joint beyond its bound (the bound term active)."""
    sc = load_scenario("paper_task")
    spec = _spec(sc, dt=0.025, substeps=2, softness=0.001)
    model = build_problem(spec, sc.start_state).running
    terms = ClearanceTerms(sc.model, sc.dem, sc.obstacle_polygons)
    rng = np.random.default_rng(7)
    for _ in range(20000):  # a configuration within the margin of the box
        q = np.concatenate([rng.uniform(-math.pi, math.pi, 1), rng.uniform(-2.5, 2.5, 2)])
        if 0.002 < terms.distances(q)[: terms.n_obstacle_pairs].min() < 0.008:
            break
    else:  # pragma: no cover
        pytest.fail("no configuration near the obstacle")
    x = np.concatenate([q, [0.05, -0.1, 1.85]])  # the last rate beyond 0.9 max_speed
    u = np.array([0.02, -0.03])
    data = model.createData()
    model.calc(data, x, u)
    assert data.cost > 0
    model.calcDiff(data, x, u)
    Fx, Fu = np.array(data.Fx), np.array(data.Fu)
    Lx, Lu = np.array(data.Lx), np.array(data.Lu)

    def f(x, u):
        model.calc(data, x, u)
        return np.array(data.xnext), data.cost

    for i in range(6):
        e = np.eye(6)[i] * 1e-6
        (xp, cp), (xm, cm) = f(x + e, u), f(x - e, u)
        np.testing.assert_allclose(Fx[:, i], (xp - xm) / 2e-6, atol=2e-5)
        assert Lx[i] == pytest.approx((cp - cm) / 2e-6, rel=1e-3, abs=1e-6)
    for j in range(2):
        e = np.eye(2)[j] * 1e-7
        (xp, cp), (xm, cm) = f(x, u + e), f(x, u - e)
        np.testing.assert_allclose(Fu[:, j], (xp - xm) / 2e-7, rtol=1e-4, atol=1e-4)
        assert Lu[j] == pytest.approx((cp - cm) / 2e-7, rel=1e-3, abs=1e-6)


@pytest.mark.parametrize("name", ["paper_task", "paper_task_attitude"])
def test_terminal_residual_jacobian(name):
    sc = load_scenario(name)
    spec = _spec(sc, attitude_target=1.55 if name.endswith("attitude") else None)
    x = np.array([1.3, -1.1, -0.7, 0.02, -0.01, 0.03])
    r, J = terminal_residuals(spec, x)
    assert len(r) == 2 + 3 + (1 if name.endswith("attitude") else 0)
    num = np.array([(terminal_residuals(spec, x + 1e-7 * e)[0]
                     - terminal_residuals(spec, x - 1e-7 * e)[0]) / 2e-7 for e in np.eye(6)]).T
    np.testing.assert_allclose(J, num, atol=1e-5)


def test_time_scaling_is_exact_for_the_dem(rng):
    """q_new(t) = q(s t) under u_new(t) = s^2 u(s t): the same path, s times faster, the
    passive base attitude included (zero gravity, no external force)."""
    sc = load_scenario("paper_task")
    s = 1.6
    dt = 0.0005
    taus = rng.uniform(-0.05, 0.05, (8, 2))
    steps = 1000  # each torque held 0.5 s at the slow pace
    slow = BatchPropagator(sc.dem, dt=dt, method="rk4")
    x = sc.start_state
    for tau in taus:
        x = slow.propagate(x, tau[None], steps)[0, -1]
    fast = BatchPropagator(sc.dem, dt=dt / s, method="rk4")
    y = sc.start_state
    for tau in taus:
        y = fast.propagate(y, s * s * tau[None], steps)[0, -1]
    np.testing.assert_allclose(y[:3], x[:3], atol=1e-9)
    np.testing.assert_allclose(y[3:], s * x[3:], atol=1e-9)


def test_guess_scaled_keeps_the_path_and_scales_rates_and_torques():
    taus = np.array([[0.01, -0.02], [0.03, 0.0]])
    states = np.array([[0.0, 1.0, 2.0, 0.1, 0.2, 0.3]] * 3) + np.arange(3)[:, None]
    g = Guess(taus, states, step=1.0)  # 2 s
    us, xs = g.scaled(1.0, 2, np.array([1.0, 1.0]))  # twice as fast
    np.testing.assert_allclose(us, 4 * taus)
    np.testing.assert_allclose(xs[:, :3], states[:, :3])
    np.testing.assert_allclose(xs[:, 3:], 2 * states[:, 3:])
    us, _ = g.scaled(1.0, 2, np.array([0.05, 0.05]))
    assert np.abs(us).max() == pytest.approx(0.05)  # clipped to the limits


def test_effort_duration_and_jump_of_known_controls():
    controls = [Control(np.array([0.1, 0.0]), 10), Control(np.array([0.0, -0.05]), 20)]
    assert effort(controls, 0.01) == pytest.approx(0.01 * 10 * 0.01 + 0.0025 * 20 * 0.01)
    assert max_torque_jump(controls) == pytest.approx(0.1)
    assert max_torque_jump(controls[:1]) == 0.0


def test_refine_is_a_function_of_the_api_and_crocoddyl_loads_lazily():
    code = ("import sys, ffplanner, ffplanner.trajopt as t; "
            "assert 'crocoddyl' not in sys.modules, 'crocoddyl loaded by import ffplanner'; "
            "assert callable(ffplanner.refine) and not isinstance(ffplanner.refine, type(t)); "
            "assert issubclass(t.RefinementFailed, RuntimeError); "
            "assert 'crocoddyl' in sys.modules, 'RefinementFailed did not load the solver'")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


# ----------------------------------------------------------------------------- plans


def test_refined_rest_plan_is_certified_smoother_and_cheaper(rest_files):
    src, out = rest_files
    before, after = json.loads(src.read_text()), json.loads(out.read_text())
    assert after["format"] == "ffplanner.plan/1" and after["status"] == "solved"
    assert (after["dt"], after["integrator"]) == (before["dt"], before["integrator"])
    _independent_check(after)
    c = after["checks"]
    assert c["reached_goal"] and c["collision_free"] and c["continuous"]["ok"]
    assert c["certified_clearance_m"] > 0
    assert c["final_max_rate"] <= 0.01  # at rest
    st = after["stats"]["refine"]
    assert STATS_KEYS <= set(st)
    assert st["effort_after"] < 0.5 * st["effort_before"]
    assert st["max_torque_jump_after"] < st["max_torque_jump_before"]
    # the plan's duration to the nearest optimiser step
    assert st["duration_after"] == pytest.approx(st["duration_before"],
                                                 abs=st["step_s"] / 2 + 1e-9)
    assert after["stats"]["nodes"] == before["stats"]["nodes"]  # the planner's stats kept
    assert after["refined_from"]["controls"] == before["controls"]


def test_plan_refine_fly_through(fly_files):
    status, out = fly_files
    assert status == 0
    data = json.loads(out.read_text())
    assert "max_rate" not in data["scenario"]["goal"]
    _independent_check(data)
    st = data["stats"]["refine"]
    assert st["effort_after"] < 0.5 * st["effort_before"]
    assert data["checks"]["certified_clearance_m"] > 0


def test_fly_through_plan_refined_onto_the_rest_goal(tmp_path):
    """A plan that arrives moving (fly-through task) becomes a rest-to-rest one: ``refine
    --scenario`` with the rest task, at the plan's duration (the way OMPL's RRT, which
    solves no rest-to-rest task, gets its rows in bench:refine)."""
    rest = load_scenario("paper_task")
    result = plan(fly_through(rest), seed=1)
    assert result.solved
    arrival = np.abs(result.states[-1][rest.model.n_bodies:]).max()
    assert arrival > 10 * rest.goal.max_rate  # it arrives moving
    src, out = tmp_path / "fly.json", tmp_path / "rest.json"
    src.write_text(result.to_json())
    assert main(["refine", str(src), "--scenario", "paper_task", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["scenario"]["goal"]["max_rate"] == rest.goal.max_rate
    _independent_check(data)  # the rest goal met by the planner's own re-simulation
    assert data["checks"]["final_max_rate"] <= rest.goal.max_rate
    assert data["checks"]["certified_clearance_m"] > 0


def test_original_plan_replays_the_input(rest_files):
    from ffplanner.trajopt import original_plan

    src, out = rest_files
    before = json.loads(src.read_text())
    orig = original_plan(json.loads(out.read_text()))
    view = as_rollout(orig)
    np.testing.assert_allclose(view.states[-1], before["states"][-1], atol=1e-12)
    assert as_rollout(out).duration == pytest.approx(json.loads(out.read_text())["stats"][
        "refine"]["duration_after"])


def test_refinement_figure_and_plot(rest_files, tmp_path):
    from ffplanner.viz.files import save_figures
    from ffplanner.viz.refine_figure import refinement_figure

    data = json.loads(rest_files[1].read_text())
    fig = refinement_figure(data)
    gids = {a.get_gid() for ax in fig.axes for a in [*ax.lines, *ax.patches]}
    assert {"tau-before-2", "tau-after-3", "q-after-0", "ee-before", "joints-after"} <= gids
    files = save_figures(data, tmp_path)
    assert [f.name for f in files][-1] == "refine.png" and files[-1].stat().st_size > 10000


def test_time_objective_is_shorter_within_the_torque_limits(rest_files):
    from ffplanner.trajopt import refine

    result = refine(rest_files[0], objective="time", time_solves=1)
    st = result.stats["refine"]
    assert st["duration_after"] < st["duration_before"]
    _independent_check(result.to_dict())


# ----------------------------------------------------------------------------- CLI input


def _modified(src, tmp_path, change) -> str:
    data = json.loads(src.read_text())
    change(data)
    path = tmp_path / "modified.json"
    path.write_text(json.dumps(data))
    return str(path)


def _heavier_base(data):
    data["scenario"]["model"]["bodies"][0]["mass"] = 9.0


@pytest.mark.parametrize("case", ["corrupt", "failed", "other model", "bad duration",
                                  "missing plan"])
def test_bad_input_exits_2_and_writes_nothing(case, rest_files, tmp_path, capsys):
    src = rest_files[0]
    args = {
        "corrupt": lambda: [str(tmp_path / "c.json")],
        "failed": lambda: [_modified(src, tmp_path, lambda d: d.update(status="failed"))],
        "other model": lambda: [_modified(src, tmp_path, _heavier_base), "--scenario",
                                "paper_task"],
        "bad duration": lambda: [str(src), "--duration", "-1"],
        "missing plan": lambda: [str(tmp_path / "none.json")],
    }
    (tmp_path / "c.json").write_text('{"format": "ffplanner.plan/1", "controls": [')
    out = tmp_path / "out.json"
    capsys.readouterr()
    assert main(["refine", *args[case](), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ffplanner: error: "), err
    assert not out.exists()
    if case == "other model":
        assert "model" in err[0]


def test_api_rejects_another_start(rest_files):
    from ffplanner.trajopt import refine

    data = json.loads(rest_files[0].read_text())
    sc = scenario_from_dict({"model": "uarm-e", "start": {"q": [0.0, 1.0, 0.6]},
                             "goal": {"end_effector": [0.3766, 0.1142], "tolerance": 0.01}})
    with pytest.raises(InputError, match="start_state"):
        refine(data, scenario=sc)


def test_no_valid_refinement_exits_1_and_writes_the_input_unchanged(rest_files, tmp_path,
                                                                    capsys):
    src = rest_files[0]
    out = tmp_path / "out.json"
    # 0.5 s is far too short to cross the workspace and stop within 0.1 N m
    assert main(["refine", str(src), "--out", str(out), "--duration", "0.5"]) == 1
    assert out.read_bytes() == src.read_bytes()
    assert "not refined" in capsys.readouterr().out


def test_api_takes_a_plan_result_and_raises_when_nothing_certifies(rest_files):
    """The API takes a Plan too and returns one (solved, certified)."""
    from ffplanner.trajopt import RefinementFailed, refine

    data = json.loads(rest_files[0].read_text())
    result = Plan(status="solved", scenario=data["scenario"], integrator="rk4",
                        dt=data["dt"], start_state=np.array(data["start_state"]),
                        controls=[Control(np.array(c["tau"]), c["steps"])
                                  for c in data["controls"]], options=data["options"])
    with pytest.raises(RefinementFailed):
        refine(result, duration=0.5, attempts=1)


def test_plan_refine_keeps_the_planned_plan_when_refinement_fails(monkeypatch, rest_files):
    import argparse

    from ffplanner.cli.refine import refine_planned
    from ffplanner.trajopt import RefinementFailed, api

    def fail(*args, **kwargs):
        raise RefinementFailed("nothing certified")

    monkeypatch.setattr(api, "refine", fail)
    planned = object()
    result, status = refine_planned(planned, None, argparse.Namespace(refine_objective="effort"))
    assert result is planned and status == 1
