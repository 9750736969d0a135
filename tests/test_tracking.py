"""Closed-loop execution under model error (ffplanner.tracking, ``ffplanner track``).

The plans are built here without the planner: short rest-to-rest motions of the paper
task's arm (a smooth joint path, torques from the nominal DEM's inverse dynamics), with the
goal put where the motion ends.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ffplanner
from ffplanner.core.dynamics import DEMDynamics, passive_inverse_dynamics
from ffplanner.core.kinematics import end_effector, sm_body_frames
from ffplanner.errors import InputError
from ffplanner.plans.checks import goal_report
from ffplanner.plans.plan import Plan, as_rollout
from ffplanner.problem.scenario import Goal, load_scenario
from ffplanner.tracking.controllers import ComputedTorquePD, passive_torques
from ffplanner.tracking.jacobians import (
    dynamic_conditioning,
    end_effector_jacobian,
    generalized_jacobian,
)
from ffplanner.tracking.make import make_controller
from ffplanner.tracking.perturbation import Perturbation, perturbed_model, true_scenario
from ffplanner.tracking.reference import HarmonicPath, make_reference, rest_to_rest_plan
from ffplanner.tracking.simulate import simulate_trial, trial_outcome
from ffplanner.tracking.trials import run_trials, summarize, trial_perturbation

ROOT = Path(__file__).resolve().parent.parent


def plan_trajectory(plan):
    """Times [s] and every state of a plan's own re-simulation (its integrator and step)."""
    view = as_rollout(plan)
    return view.times, view.states


def scenario_from_plan(plan):
    return Plan.coerce(plan).scenario
CONTROLLERS = ("open-loop", "pd", "ddp")


def short_plan(end=(0.8, 1.0), duration=2.0, max_rate=0.01, dt=0.001, period=0.01):
    """A solved rest-to-rest plan of the paper task's arm, its goal where it ends."""
    sc = load_scenario("paper_task")
    path = HarmonicPath(sc.start_q[1:], np.array(end), np.array([[0.1, -0.1]]))
    probe = rest_to_rest_plan(sc, path, duration, dt=dt, period=period)
    ee = end_effector(sc.dem, probe.states[-1][: sc.model.n_bodies])
    sc = dataclasses.replace(sc, goal=Goal(end_effector=ee, tolerance=0.01, max_rate=max_rate))
    plan = rest_to_rest_plan(sc, path, duration, dt=dt, period=period)
    assert plan.solved, plan.message
    return plan.to_dict(include_trees=False)


@pytest.fixture(scope="module")
def plan():
    return short_plan()


@pytest.fixture(scope="module")
def reference(plan):
    return make_reference(plan, settle=1.0)


@pytest.fixture(scope="module")
def controllers(reference):
    return {name: make_controller(name, reference) for name in CONTROLLERS}


# ----------------------------------------------------------------------------- reference


def test_rest_to_rest_plan_ends_at_rest_and_within_limits(plan):
    sc = scenario_from_plan(plan)
    _, X = plan_trajectory(plan)
    n1 = sc.model.n_bodies
    assert np.abs(X[-1, n1:]).max() < 1e-4  # zero-order hold of a rest-to-rest motion
    assert np.abs(X[-1, 1:n1] - [0.8, 1.0]).max() < 1e-3
    taus = np.array([c["tau"] for c in plan["controls"]])
    assert np.all(np.abs(taus) <= sc.model.torque_limits)
    with pytest.raises(InputError, match="duration"):
        rest_to_rest_plan(sc, HarmonicPath(sc.start_q[1:], np.array([-1.0, -1.0]),
                                           np.zeros((1, 2))), 0.5)


def test_reference_segments_cover_every_step(plan, reference):
    ref = reference
    assert ref.plan_steps == sum(c["steps"] for c in plan["controls"])
    assert ref.steps == ref.plan_steps + 1000  # 1 s settle at 1 ms
    cuts = [(a, b) for a, b, _ in ref.segments]
    assert cuts[0][0] == 0 and cuts[-1][1] == ref.steps
    assert all(b0 == a1 for (_, b0), (a1, _) in zip(cuts[:-1], cuts[1:]))
    assert all(np.all(ref.u[a:b] == ref.u[a]) for a, b in cuts)
    # after the plan: the final configuration at rest, no feed-forward
    assert np.all(ref.u[ref.plan_steps:] == 0)
    assert np.all(ref.x[ref.plan_steps + 1:, 3:] == 0)


def test_failed_or_malformed_plans_are_bad_input(plan, tmp_path):
    with pytest.raises(InputError, match="not 'solved'"):
        make_reference({**plan, "status": "failed"})
    with pytest.raises(InputError, match="period"):
        make_reference(plan, period=0.0105)
    with pytest.raises(InputError, match="cannot read"):
        make_reference(tmp_path / "missing.json")


# ----------------------------------------------------------------------------- zero error


@pytest.mark.parametrize("name", CONTROLLERS)
def test_zero_perturbation_reproduces_the_plan(plan, reference, controllers, name):
    """On the nominal robot every controller flies the plan: the state when the plan ends
    is the plan's own re-simulation's (1e-9), the torques the plan's."""
    _, X = plan_trajectory(plan)
    trial = simulate_trial(controllers[name], None)
    assert np.abs(trial.trajectory[reference.plan_steps] - X[-1]).max() <= 1e-9
    applied = np.concatenate([np.broadcast_to(c.tau, (c.steps, 2)) for c in trial.controls])
    assert np.abs(applied[: reference.plan_steps] - reference.u[: reference.plan_steps]
                  ).max() <= 1e-12
    assert trial.success and trial.min_clearance > 0
    if name == "open-loop":  # bitwise: the same integrator on the same pieces
        assert np.array_equal(trial.trajectory[reference.plan_steps], X[-1])


def test_track_is_exported_and_takes_a_plan_file(plan, tmp_path):
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(plan))
    trial = ffplanner.track(path, None, "open-loop", settle=0.5)
    _, X = plan_trajectory(plan)
    assert np.array_equal(trial.trajectory[len(X) - 1], X[-1])
    assert trial.settle == 0.5 and trial.success


# ----------------------------------------------------------------------------- perturbation


def test_perturbed_model_really_differs_and_is_seeded(reference):
    nominal = reference.scenario
    a = trial_perturbation(3, 0, 3, 0.1, 0.01)
    assert a == a and np.array_equal(a.mass_factors,
                                      trial_perturbation(3, 0, 3, 0.1, 0.01).mass_factors)
    b = trial_perturbation(3, 1, 3, 0.1, 0.01)
    assert not np.array_equal(a.mass_factors, b.mass_factors)
    for p in (a, b):
        for f in (p.mass_factors, p.inertia_factors):
            assert np.all((f >= 0.9) & (f <= 1.1)) and np.all(f != 1.0)
        assert np.all(np.abs(p.start_error[:3]) <= 0.01) and np.all(p.start_error[3:] == 0)
    model = perturbed_model(nominal.model, a)
    np.testing.assert_allclose(model.masses, nominal.model.masses * a.mass_factors)
    np.testing.assert_allclose(model.inertias, nominal.model.inertias * a.inertia_factors)
    assert np.array_equal(model.L, nominal.model.L) and np.array_equal(model.R, nominal.model.R)
    sc, _ = true_scenario(nominal, reference.x[0], a)
    assert np.abs(sc.dem.W - nominal.dem.W).max() > 1e-4  # eq. (1) moves the DEM lengths
    # the same controller on the perturbed robot ends elsewhere (model error is felt)
    trial = simulate_trial(make_controller("open-loop", reference), a)
    assert np.abs(trial.trajectory[-1, :3] - reference.x[-1, :3]).max() > 1e-3


def test_the_world_is_anchored_at_the_base(reference):
    """The real base CoM starts where the plan puts it, in world coordinates."""
    nominal = reference.scenario
    p = trial_perturbation(5, 0, 3, 0.1, 0.02)
    sc, offset = true_scenario(nominal, reference.x[0], p)
    base_true = sm_body_frames(sc.model, sc.dem, sc.start_q)[0][0]
    base_plan = sm_body_frames(nominal.model, nominal.dem, reference.x[0, :3])[0][0]
    np.testing.assert_allclose(base_true - offset, base_plan, atol=1e-15)
    np.testing.assert_allclose(sc.goal.end_effector - offset, nominal.goal.end_effector)
    for o_true, o_plan in zip(sc.obstacles, nominal.obstacles):
        np.testing.assert_allclose(o_true.polygon - offset, o_plan.polygon)
    assert 1e-5 < np.hypot(*offset) < 0.02


# ----------------------------------------------------------------------------- physics


def test_a_base_attitude_error_is_invisible_to_joint_feedback(reference, controllers):
    """The DEM's dynamics do not depend on theta_1: a start attitude error alone rotates the
    whole motion.  The PD sees no joint error, does what it does on the nominal robot and
    ends rotated by exactly that error; the DDP gains use the attitude and end nearer the
    goal."""
    err = np.zeros(6)
    err[0] = 0.02
    p = dataclasses.replace(Perturbation.none(3), start_error=err)
    pd = simulate_trial(controllers["pd"], p)
    nominal = simulate_trial(controllers["pd"], None)
    assert np.abs(pd.trajectory[:, 1:] - nominal.trajectory[:, 1:]).max() < 1e-12
    np.testing.assert_allclose(pd.trajectory[:, 0] - nominal.trajectory[:, 0], 0.02,
                               atol=1e-12)
    # in the world (anchored at the base CoM) the end-effector turned about the start base
    c, s = np.cos(0.02), np.sin(0.02)
    rot = np.array([[c - 1, -s], [s, c - 1]])
    base0 = sm_body_frames(reference.scenario.model, reference.scenario.dem,
                           reference.x[0, :3])[0][0]
    ee = nominal.end_effector_world()[-1]
    np.testing.assert_allclose(pd.end_effector_world()[-1] - ee, rot @ (ee - base0), atol=1e-12)
    ddp = simulate_trial(controllers["ddp"], p)
    assert ddp.final_error < 0.5 * pd.final_error


def test_closed_loop_beats_open_loop_on_the_same_robots():
    """10 % model error: feedback stops the arm (rates 5x smaller at least for the PD, 4x
    for the DDP, whose path cost is weak away from the obstacle: 7.3e-4 rad/s against the
    open loop's 3.3e-3 and the goal's 0.01) nearer the goal, and the DDP, which also feeds
    back the base attitude, nearer than the PD."""
    ref = make_reference(short_plan(end=(0.3, 1.6), duration=4.0), settle=1.0)
    results = run_trials(ref, CONTROLLERS, 3, 0.1, 0.01, seed=11)
    s = {name: summarize(rows) for name, rows in results.items()}
    for name, share in (("pd", 0.2), ("ddp", 0.25)):
        assert s[name]["max_final_rate"] < share * s["open-loop"]["median_final_rate"]
        assert s[name]["max_final_rate"] < 0.1 * ref.scenario.goal.max_rate
        assert s[name]["median_final_error"] < s["open-loop"]["median_final_error"]
    assert s["ddp"]["median_final_error"] < s["pd"]["median_final_error"]


def test_saturation_is_respected(reference):
    """Stiff PD gains on a badly started robot ask for more than the motors give: every
    applied torque stays within its limit, and some sit on it."""
    ctrl = ComputedTorquePD(reference, omega=40.0)
    err = np.zeros(6)
    err[1:3] = [0.1, -0.1]
    p = Perturbation(mass_factors=np.full(3, 1.1), inertia_factors=np.full(3, 0.9),
                     start_error=err, torque_noise=0.02, noise_seed=1)
    trial = simulate_trial(ctrl, p)
    limits = reference.torque_limits
    taus = np.array([c.tau for c in trial.controls])
    assert np.all(np.abs(taus) <= limits)
    assert trial.saturated_share > 0.01 and trial.peak_torque_share == pytest.approx(1.0)


# ----------------------------------------------------------------------------- trial files


@pytest.mark.parametrize("name", ["pd", "ddp"])
def test_a_trial_file_resimulates_to_the_same_outcome(reference, controllers, name, tmp_path):
    p = trial_perturbation(2, 0, 3, 0.1, 0.01, torque_noise=0.002)
    trial = simulate_trial(controllers[name], p)
    path = tmp_path / "trial.json"
    path.write_text(json.dumps(trial.to_plan("plan.json")))
    doc = json.loads(path.read_text())
    assert doc["format"] == "ffplanner.plan/1"
    assert doc["status"] == ("solved" if trial.success else "failed")
    sc = scenario_from_plan(doc)
    np.testing.assert_allclose(sc.model.masses,
                               reference.scenario.model.masses * p.mass_factors)
    _, X = plan_trajectory(doc)
    assert np.array_equal(X, trial.trajectory)  # the same steps, bit for bit
    report, free, _, clearance = trial_outcome(sc, X, len(X) - 1, doc["dt"])
    assert report == trial.report and free == trial.collision_free
    assert clearance == trial.min_clearance
    assert doc["checks"]["goal_error_m"] == goal_report(sc, X[-1]).goal_error
    assert doc["tracking"]["perturbation"]["noise_seed"] == p.noise_seed


def test_a_fly_through_goal_is_judged_when_the_plan_ends():
    plan = short_plan(max_rate=None)
    ref = make_reference(plan, settle=3.0)
    assert ref.settle == 0.0 and ref.steps == ref.plan_steps
    trial = simulate_trial(make_controller("pd", ref), trial_perturbation(1, 0, 3, 0.05))
    assert trial.judged_step == ref.plan_steps
    assert trial.report.max_rate is None and trial.success == (
        trial.collision_free and trial.final_error <= 0.01)


# ----------------------------------------------------------------------------- helpers


@given(st.lists(st.floats(-3, 3), min_size=8, max_size=8))
def test_passive_torques_are_the_passive_inverse_dynamics(v):
    sc = load_scenario("paper_task")
    q, dq, a = np.array(v[:3]), np.array(v[3:6]), np.array(v[6:])
    np.testing.assert_allclose(passive_torques(DEMDynamics(sc.dem), q, dq, a),
                               passive_inverse_dynamics(sc.dem, q, dq, a)[0], atol=1e-12)


@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3))
def test_end_effector_jacobian_is_the_derivative(v):
    sc = load_scenario("paper_task")
    q = np.array(v)
    eps = 1e-6
    fd = np.column_stack([(end_effector(sc.dem, q + eps * e) - end_effector(sc.dem, q - eps * e))
                          / (2 * eps) for e in np.eye(3)])
    np.testing.assert_allclose(end_effector_jacobian(sc.dem, q), fd, atol=1e-8)


def test_the_generalized_jacobian_moves_the_end_effector(reference):
    """Along a motion from rest (zero momentum) the end-effector velocity is the generalized
    Jacobian times the joint rates, the base reacting."""
    dem, dt = reference.scenario.dem, reference.dt
    X = reference.x[: reference.plan_steps + 1]
    ee = end_effector(dem, X[:, :3])
    for j in (300, 1000, 1700):
        v = (ee[j + 1] - ee[j - 1]) / (2 * dt)
        np.testing.assert_allclose(generalized_jacobian(dem, X[j, :3]) @ X[j, 4:], v,
                                   rtol=1e-4, atol=1e-9)
    smallest, cond = dynamic_conditioning(dem, X[-1, :3])
    assert 0 < smallest and cond >= 1


def test_a_plan_at_5_ms_is_simulated_at_1_ms():
    """The plan's own RK4 at 5 ms and the trial's at 1 ms agree to 1e-9 (open loop)."""
    plan = short_plan(dt=0.005)
    _, X = plan_trajectory(plan)
    ref = make_reference(plan, settle=0.0)
    assert ref.dt == 0.001 and ref.plan_steps == 5 * (len(X) - 1)
    trial = simulate_trial(make_controller("open-loop", ref))
    assert np.abs(trial.trajectory[-1] - X[-1]).max() < 1e-9


# ----------------------------------------------------------------------------- command line


def run_cli(*args, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "ffplanner.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300, env=env)


@pytest.fixture(scope="module")
def plan_file(plan, tmp_path_factory):
    path = tmp_path_factory.mktemp("track") / "plan.json"
    path.write_text(json.dumps(plan))
    return path


def test_track_writes_trial_files_and_prints_the_table(plan_file, tmp_path):
    out = tmp_path / "trials"
    p = run_cli("track", plan_file, "--model-error", 0.05, "--state-error", 0.01, "--trials",
                2, "--controller", "pd", "--settle", 1, "--out-dir", out, "--json", "-q",
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    assert doc["controllers"]["pd"]["trials"] == 2 and doc["settle_s"] == 1.0
    files = sorted(out.iterdir())
    assert [f.name for f in files] == ["trial_000.json", "trial_001.json"]
    trial = json.loads(files[0].read_text())
    assert trial["tracking"]["controller"]["name"] == "pd"
    assert trial["status"] in ("solved", "failed")
    p = run_cli("track", plan_file, "--model-error", 0.05, "--trials", 1, "--controller",
                "open-loop", "pd", "--out-dir", tmp_path / "two", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "open-loop" in p.stdout and "pd" in p.stdout and "success" in p.stdout
    assert (tmp_path / "two" / "pd" / "trial_000.json").is_file()


BAD_TRACK = {
    "negative model error": (["--model-error", "-0.1"], "--model-error"),
    "model error of 100 %": (["--model-error", "1.0"], "--model-error"),
    "zero trials": (["--trials", "0"], "--trials"),
    "negative state error": (["--state-error", "-0.01"], "--state-error"),
    "negative torque noise": (["--torque-noise", "-1"], "--torque-noise"),
    "negative settle": (["--settle", "-1"], "--settle"),
    "unknown controller": (["--controller", "lqr"], "controller"),
}


@pytest.mark.parametrize("case", list(BAD_TRACK))
def test_track_bad_options_exit_2(plan_file, tmp_path, case):
    extra, word = BAD_TRACK[case]
    out = tmp_path / "out"
    base = {"--model-error": "0.1", "--trials": "2"}
    args = [a for k, v in base.items() if k not in extra for a in (k, v)]
    p = run_cli("track", plan_file, *args, *extra, "--out-dir", out, cwd=tmp_path)
    _assert_bad(p, out, word)


def test_track_bad_plans_exit_2(plan, tmp_path):
    out = tmp_path / "out"
    failed = tmp_path / "failed.json"
    failed.write_text(json.dumps({**plan, "status": "failed"}))
    for path, word in ((tmp_path / "missing.json", "missing.json"), (failed, "solved")):
        p = run_cli("track", path, "--model-error", 0.1, "--trials", 2, "--out-dir", out,
                    cwd=tmp_path)
        _assert_bad(p, out, word)
    blocker = tmp_path / "file"
    blocker.write_text("")
    p = run_cli("track", failed, "--model-error", 0.1, "--trials", 2, "--out-dir", blocker,
                cwd=tmp_path)
    assert p.returncode == 2 and "--out-dir" in p.stderr


def _assert_bad(p: subprocess.CompletedProcess, out: Path, word: str) -> None:
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and p.stdout == ""
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and "error" in lines[0] and word in lines[0], p.stderr
    assert not out.exists()
