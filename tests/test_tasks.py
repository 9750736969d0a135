"""``ffplanner tasks``: random tasks, solvable by construction.

Each generated task is judged from its files alone, with code the generator does not use:
the witness is replayed with the per-call integrator on Pinocchio's ABA (the generator
replays with the compiled batch kernel), its clearance is measured on a 1 ms replay, and
the straight joint-space path is rebuilt with Pinocchio's CRBA for the base's reaction.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from ffplanner.cli import main
from ffplanner.collision.world import SATWorld, min_clearance, polygon_distance
from ffplanner.core.dynamics import DEMDynamics, PinocchioDEM, mass_matrix
from ffplanner.core.integrators import simulate
from ffplanner.core.pinocchio_models import dem_pin_model
from ffplanner.model.loading import models_dir
from ffplanner.plans.checks import goal_report
from ffplanner.plans.plan import read_json
from ffplanner.problem.scenario import load_scenario
from ffplanner.tasks.obstacles import Box, body_sweep, sweep_distance
from ffplanner.tasks.witness import (
    JointPath,
    WitnessOptions,
    duration_for,
    smooth_motion,
)

N_TASKS = 3
SEED = 3


def run_main(*args) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in args])
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("tasks") / "out"
    rc, stdout, _ = run_main("tasks", "--n", N_TASKS, "--seed", SEED, "--out-dir", out)
    assert rc == 0
    return out, stdout


def task_files(out: Path) -> list[tuple[Path, Path]]:
    ys = sorted(out.glob("task_*.yaml"))
    return [(y, y.with_name(y.stem + ".witness.json")) for y in ys]


def replay(scenario, plan: dict, dt: float) -> np.ndarray:
    """Every state of the witness controls replayed at step ``dt`` with Pinocchio's ABA."""
    dyn = PinocchioDEM(scenario.model, scenario.dem)
    x = scenario.start_state
    pieces = [x[None]]
    for c in plan["controls"]:
        steps = int(round(c["steps"] * plan["dt"] / dt))
        traj = simulate(dyn, x, np.array(c["tau"]), dt, steps, "rk4")
        pieces.append(traj[1:])
        x = traj[-1]
    return np.concatenate(pieces)


def straight_path_pinocchio(scenario, end_a: np.ndarray, samples: int = 1001) -> np.ndarray:
    """The straight joint-space path, the base reacting under zero angular momentum,
    with the base's rate from Pinocchio's CRBA, integrated by the trapezoidal rule."""
    pm = dem_pin_model(scenario.model, scenario.dem)
    data = pm.createData()
    q0 = scenario.start_q
    sigma = np.linspace(0.0, 1.0, samples)
    qa = q0[1:] + sigma[:, None] * (end_a - q0[1:])
    g = []
    for row in qa:
        M = pin.crba(pm, data, np.concatenate([[0.0], row]))
        g.append(-M[0, 1:] @ (end_a - q0[1:]) / M[0, 0])
    g = np.array(g)
    th = q0[0] + np.concatenate([[0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(sigma))])
    return np.column_stack([th, qa])


# ----------------------------------------------------------------------------- the tasks


def test_every_task_loads_and_its_witness_meets_the_goal(generated):
    out, _ = generated
    files = task_files(out)
    assert len(files) == N_TASKS
    for y, w in files:
        scenario = load_scenario(y)
        plan = read_json(w)
        assert plan["status"] == "solved" and plan["stats"]["planner"] == "witness"
        assert plan["scenario"]["goal"] == scenario.goal.to_dict()
        assert 1 <= len(scenario.obstacles) <= 3
        assert scenario.goal.max_rate == 0.01 and scenario.goal.tolerance == 0.01
        np.testing.assert_array_equal(plan["start_state"], scenario.start_state)
        taus = np.array([c["tau"] for c in plan["controls"]])
        assert np.all(np.abs(taus) <= scenario.model.torque_limits)
        traj = replay(scenario, plan, plan["dt"])
        report = goal_report(scenario, traj[-1])
        assert report.met, report.missed()
        assert report.final_max_rate <= 0.5 * scenario.goal.max_rate
        # the recorded states are those of the replay (same start, same torques)
        ends = np.cumsum([c["steps"] for c in plan["controls"]])
        np.testing.assert_allclose(plan["states"], traj[ends], atol=1e-9)
        world = SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons)
        assert np.all(world.valid(traj[:, :3]))
        assert np.abs(traj[:, 3:]).max() <= 2.0  # the planner's default joint-rate bound


def test_witness_keeps_the_margin_every_millisecond(generated):
    out, _ = generated
    for y, w in task_files(out):
        scenario = load_scenario(y)
        plan = read_json(w)
        traj = replay(scenario, plan, 0.001)
        world = SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons)
        margin = scenario.task["margin_m"]
        assert margin == 0.02
        # the 1 ms replay departs from the 5 ms one by far less than a micrometre
        assert min_clearance(world, traj[:, :3]) >= margin - 1e-6


def test_straight_path_blocked_as_recorded_and_reported(generated):
    out, stdout = generated
    blocked = 0
    for y, _ in task_files(out):
        scenario = load_scenario(y)
        end_a = np.array(scenario.task["end_q"][1:])
        Q = straight_path_pinocchio(scenario, end_a)
        free = SATWorld(scenario.model, scenario.dem, []).valid(Q)
        hits = [bool(np.any(free & ~SATWorld(scenario.model, scenario.dem, [p]).valid(Q)))
                for p in scenario.obstacle_polygons]
        assert scenario.task["blocking_obstacles"] == [i for i, h in enumerate(hits) if h]
        assert scenario.task["straight_path_blocked"] == any(hits)
        blocked += any(hits)
    m = re.search(r"straight path blocked in (\d+) of (\d+)", stdout)
    assert m and (int(m[1]), int(m[2])) == (blocked, N_TASKS)
    assert blocked >= 1  # the blocked share is not vacuous (all 3 are blocked for seed 3)


def test_same_seed_same_files_and_task_i_independent_of_n(generated, tmp_path):
    out, _ = generated
    rc, _, _ = run_main("tasks", "--n", 1, "--seed", SEED, "--out-dir", tmp_path / "again")
    assert rc == 0
    for y, w in task_files(tmp_path / "again"):
        assert y.read_bytes() == (out / y.name).read_bytes()
        assert w.read_bytes() == (out / w.name).read_bytes()
    rc, _, _ = run_main("tasks", "--n", 1, "--seed", SEED + 1, "--out-dir", tmp_path / "other")
    assert rc == 0
    a = yaml.safe_load((out / "task_000.yaml").read_text())
    b = yaml.safe_load((tmp_path / "other" / "task_000.yaml").read_text())
    assert a["start"] != b["start"] and a["goal"] != b["goal"]


def test_fly_through_and_a_model_file(generated, tmp_path):
    """--fly-through drops max_rate only; a model given as a file is referenced relative to
    the task file and gives the same task as the built-in name."""
    out, _ = generated
    (tmp_path / "models").mkdir()
    shutil.copy(models_dir() / "uarm_e.yaml", tmp_path / "models" / "arm.yaml")
    dest = tmp_path / "fly"
    rc, _, _ = run_main("tasks", "--n", 1, "--seed", SEED, "--out-dir", dest, "--model",
                        tmp_path / "models" / "arm.yaml", "--fly-through")
    assert rc == 0
    fly = yaml.safe_load((dest / "task_000.yaml").read_text())
    rest = yaml.safe_load((out / "task_000.yaml").read_text())
    assert fly["model"] == "../models/arm.yaml"
    assert "max_rate" not in fly["goal"]
    assert {k: v for k, v in rest["goal"].items() if k != "max_rate"} == fly["goal"]
    assert fly["start"] == rest["start"] and fly["obstacles"] == rest["obstacles"]
    scenario = load_scenario(dest / "task_000.yaml")
    assert scenario.goal.max_rate is None and scenario.model.name == "uarm-e"


@pytest.mark.parametrize("args, field", [
    (["--n", 0], "--n"),
    (["--n", -3], "--n"),
    (["--n", 2, "--seed", -1], "--seed"),
    (["--n", 2, "--model", "no-such-arm"], "--model"),
    (["--n", 2, "--obstacles", "0-2"], "--obstacles"),
    (["--n", 2, "--obstacles", "3-1"], "--obstacles"),
    (["--n", 2, "--obstacles", "two"], "--obstacles"),
])
def test_bad_options_exit_2_and_write_nothing(tmp_path, args, field):
    dest = tmp_path / "out"
    rc, stdout, stderr = run_main("tasks", *args, "--out-dir", dest)
    assert rc == 2 and stdout == ""
    assert len(stderr.splitlines()) == 1 and field in stderr and "Traceback" not in stderr
    assert not dest.exists()


def test_out_dir_that_is_a_file_exits_2(tmp_path):
    f = tmp_path / "taken"
    f.write_text("keep me")
    rc, stdout, stderr = run_main("tasks", "--n", 1, "--out-dir", f)
    assert rc == 2 and stdout == "" and len(stderr.splitlines()) == 1 and "--out-dir" in stderr
    assert f.read_text() == "keep me" and list(tmp_path.iterdir()) == [f]


def test_task_block_must_be_a_mapping(tmp_path):
    from ffplanner.errors import InputError

    p = tmp_path / "t.yaml"
    p.write_text("model: uarm-e\nstart: {q: [0, 1.2, 0.6]}\n"
                 "goal: {end_effector: [0.3766, 0.1142]}\ntask: [1, 2]\n")
    with pytest.raises(InputError, match="t.yaml: task: must be a mapping"):
        load_scenario(p)


# ----------------------------------------------------------------------------- the witness

angles = st.floats(-2.3, 2.3)
joint_vec = st.tuples(angles, angles).map(np.array)


@given(joint_vec, joint_vec, joint_vec)
def test_joint_path_starts_and_ends_at_rest_through_its_via_point(a, b, v):
    path = JointPath(start=a, end=b, via=v)
    q, dq, ddq = path.evaluate(np.array([0.0, 0.5, 1.0]))
    np.testing.assert_allclose(q, [a, v, b], atol=1e-12)
    np.testing.assert_allclose(dq[[0, 2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(ddq[[0, 2]], 0.0, atol=1e-12)
    s = np.linspace(0.05, 0.95, 7)
    h = 1e-5
    qp, dqp, _ = path.evaluate(s + h)
    qm, dqm, _ = path.evaluate(s - h)
    _, dq, ddq = path.evaluate(s)
    np.testing.assert_allclose((qp - qm) / (2 * h), dq, atol=1e-7)
    np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, atol=1e-6)


@given(joint_vec, joint_vec, joint_vec, st.floats(2.0, 20.0))
def test_smooth_torques_drive_the_dem_along_the_path(uarm_dem, a, b, v, T):
    """Forward dynamics under the inverse-dynamics torques gives back the path's
    accelerations, the base's rate keeps the angular momentum zero, torques go as 1/T^2."""
    path = JointPath(start=a, end=b, via=v)
    t = np.linspace(0.0, T, 9)
    tau, dq = smooth_motion(uarm_dem, path, T, t)
    qa, _, dds = path.evaluate(t / T)
    fd = DEMDynamics(uarm_dem)
    for k in range(len(t)):
        q = np.concatenate([[0.7], qa[k]])  # any base attitude: the dynamics ignore it
        ddq = fd.forward_dynamics(q, dq[k], tau[k])
        np.testing.assert_allclose(ddq[1:], dds[k] / T**2, atol=1e-10)
        assert abs(mass_matrix(uarm_dem, q)[0] @ dq[k]) < 1e-12
    tau2, _ = smooth_motion(uarm_dem, path, 2 * T, 2 * t)
    np.testing.assert_allclose(tau2, tau / 4, atol=1e-14)


def test_duration_is_the_shortest_whole_number_of_controls(uarm, uarm_dem):
    opts = WitnessOptions()
    lim = uarm.torque_limits
    path = JointPath(start=np.array([1.2, 0.6]), end=np.array([-1.2, -0.6]),
                     via=np.array([0.3, 1.8]))
    T = duration_for(uarm_dem, path, lim, opts)
    assert math.isclose(T / opts.control_s, round(T / opts.control_s))
    s = np.linspace(0, 1, 2001)

    def worst(T):
        tau, dq = smooth_motion(uarm_dem, path, T, s * T)
        return max(np.max(np.abs(tau) / lim) / opts.torque_share,
                   np.max(np.abs(dq)) / (opts.speed_share * opts.max_speed))

    assert worst(T) <= 1.0 + 1e-3 and worst(T - opts.control_s) > 1.0


# ----------------------------------------------------------------------------- obstacles


def test_sweep_distance_matches_polygon_distance(uarm, uarm_dem):
    rng = np.random.default_rng(7)
    Q = rng.uniform(-2.4, 2.4, (15, 3))
    sweep = body_sweep(uarm, uarm_dem, Q)
    pts = rng.uniform(-0.6, 0.6, (60, 2))
    got = sweep_distance(pts, sweep)
    tiny = 1e-7 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    want = [min(polygon_distance(tiny + p, body[k]) for body in sweep for k in range(len(Q)))
            for p in pts]
    np.testing.assert_allclose(got, want, atol=2e-7)
    assert np.sum(got == 0) > 0 and np.sum(got > 0) > 0  # inside and outside points


def test_box_polygon_is_the_scenario_files_box(tmp_path):
    box = Box(center=(0.21, -0.3), size=(0.05, 0.02), angle=0.7)
    p = tmp_path / "b.yaml"
    p.write_text("model: uarm-e\nstart: {q: [0, 1.2, 0.6]}\n"
                 "goal: {end_effector: [0.3766, 0.1142]}\n"
                 f"obstacles:\n  - {json.dumps(box.to_spec())}\n")
    np.testing.assert_allclose(load_scenario(p).obstacle_polygons[0], box.polygon)
