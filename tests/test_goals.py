"""Arrive and stop: the goal fields (rest, base attitude), their validation, the goal
report, the arrival steering function, and rest-to-rest plans on every built-in map.

A plan is ``solved`` only when its forward re-simulation meets *every* goal condition:
these tests re-simulate independently (our own loop over the controls, and DOP853) and
read the final state, never the planner's word for it.
"""

from __future__ import annotations

import copy
import math
import multiprocessing as mp

import numpy as np
import pytest
import yaml

from ffplanner.cli import main
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector, solve_ik
from ffplanner.core.momentum import attitude_along, attitude_gradient
from ffplanner.errors import InputError
from ffplanner.planners.rrt import PlannerOptions, plan
from ffplanner.planners.rrt.arrive import ArrivalSteer
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
from ffplanner.plans.checks import goal_report, wrap_angle
from ffplanner.problem.scenario import BUILTIN_SCENARIOS, builtin_scenario_path, load_scenario

PAPER = {
    "model": "uarm-e",
    "start": {"q": [0.0, 1.2, 0.6]},
    "goal": {"end_effector": [0.3766, 0.1142], "tolerance": 0.01, "max_rate": 0.01},
    "obstacles": [{"box": {"center": [0.235, 0.367], "size": [0.087, 0.052]}}],
}


def _write(tmp_path, data, name="task.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


# ----------------------------------------------------------------------------- the fields
def test_builtin_scenarios_ask_for_rest_and_load_by_model_name():
    for name in BUILTIN_SCENARIOS:
        sc = load_scenario(name)
        assert sc.goal.max_rate == 0.01, name
        assert "model: uarm-e" in builtin_scenario_path(name).read_text(), name
    att = load_scenario("paper_task_attitude").goal
    assert (att.base_attitude, att.attitude_tolerance) == (1.55, 0.05)


def test_a_copied_scenario_still_loads(tmp_path):
    """``model: uarm-e`` is a built-in name, not a relative path."""
    copy_path = tmp_path / "elsewhere" / "paper.yaml"
    copy_path.parent.mkdir()
    copy_path.write_text(builtin_scenario_path("paper_task").read_text())
    assert load_scenario(copy_path).goal.max_rate == 0.01


BAD_GOALS = [
    ({"max_rate": 0}, "goal.max_rate", "> 0"),
    ({"max_rate": -0.1}, "goal.max_rate", "> 0"),
    ({"max_rate": float("nan")}, "goal.max_rate", "finite"),
    ({"max_rate": "slow"}, "goal.max_rate", "number"),
    ({"base_attitude": 1.0}, "goal.attitude_tolerance", "together"),
    ({"attitude_tolerance": 0.1}, "goal.base_attitude", "together"),
    ({"base_attitude": float("nan"), "attitude_tolerance": 0.1}, "goal.base_attitude",
     "finite"),
    ({"base_attitude": 1.0, "attitude_tolerance": 0}, "goal.attitude_tolerance", "> 0"),
    ({"base_attitude": 1.0, "attitude_tolerance": -1}, "goal.attitude_tolerance", "> 0"),
    ({"tolerance": 0}, "goal.tolerance", "> 0"),
    ({"speed": 1}, "goal.speed", "unknown"),
]


@pytest.mark.parametrize("extra, field, why", BAD_GOALS)
def test_bad_goal_fields_exit_2_with_one_line_naming_file_and_field(tmp_path, capsys, extra,
                                                                    field, why):
    data = copy.deepcopy(PAPER)
    data["goal"].update(extra)
    path = _write(tmp_path, data)
    out = tmp_path / "plan.json"
    assert main(["plan", str(path), "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert str(path) in err[0] and field in err[0] and why in err[0], err[0]
    assert not out.exists()


def test_the_new_fields_work_with_q_goals_too(tmp_path):
    data = copy.deepcopy(PAPER)
    data["goal"] = {"q": [1.5, -1.2, -0.6], "q_tolerance": 0.05, "max_rate": 0.02,
                    "base_attitude": 1.55, "attitude_tolerance": 0.1}
    g = load_scenario(_write(tmp_path, data)).goal
    assert (g.max_rate, g.base_attitude, g.attitude_tolerance) == (0.02, 1.55, 0.1)
    assert g.to_dict()["max_rate"] == 0.02
    data["goal"]["max_rate"] = 0.0
    with pytest.raises(InputError, match="goal.max_rate"):
        load_scenario(_write(tmp_path, data))


def test_leaving_max_rate_out_keeps_the_fly_through_goal(tmp_path):
    data = copy.deepcopy(PAPER)
    del data["goal"]["max_rate"]
    sc = load_scenario(_write(tmp_path, data))
    assert sc.goal.max_rate is None and not sc.goal.at_rest
    fast = np.concatenate([solve_ik(sc.model, sc.dem, sc.goal.end_effector,
                                    np.random.default_rng(0))[0], [0.5, 1.5, -1.0]])
    assert goal_report(sc, fast).met  # any speed counts
    rest = load_scenario("paper_task")
    report = goal_report(rest, fast)
    assert report.position_ok and not report.rate_ok and not report.met
    assert "final rate 1.5 rad/s > max_rate 0.01" in report.missed()[0]


def test_goal_report_wraps_the_attitude_and_checks_the_base_rate():
    sc = load_scenario("paper_task_attitude")
    q = solve_ik(sc.model, sc.dem, sc.goal.end_effector, np.random.default_rng(1),
                 base_attitude=(1.55, 0.01))[0]
    x = np.concatenate([q, np.zeros(3)])
    assert goal_report(sc, x).met
    x2 = x.copy()
    x2[0] += 2 * math.pi  # the same attitude, one turn later
    r2 = goal_report(sc, x2)
    assert r2.attitude_error == pytest.approx(abs(q[0] - 1.55), abs=1e-12)
    x3 = x.copy()
    x3[3] = 0.02  # only the base rate over the limit
    r3 = goal_report(sc, x3)
    assert not r3.rate_ok and r3.final_max_rate == 0.02
    x4 = x.copy()
    x4[0] = 1.55 + 0.3
    assert "base attitude error" in " ".join(goal_report(sc, x4).missed())


def test_ik_with_an_asked_attitude_stays_in_the_band():
    sc = load_scenario("paper_task_attitude")
    qs = solve_ik(sc.model, sc.dem, sc.goal.end_effector, np.random.default_rng(2), count=6,
                  base_attitude=(1.55, 0.04))
    assert np.all(np.abs(wrap_angle(qs[:, 0] - 1.55)) <= 0.04)
    assert np.allclose(end_effector(sc.dem, qs), sc.goal.end_effector, atol=1e-9)


# ----------------------------------------------------------------------------- zero momentum
def test_compiled_attitude_gradient_equals_the_mass_matrix_row(uarm_dem):
    from ffplanner.core.dynamics import mass_matrix

    Q = np.random.default_rng(3).uniform(-2.5, 2.5, (50, 2))
    M = mass_matrix(uarm_dem, np.column_stack([np.zeros(50), Q]))
    assert np.allclose(attitude_gradient(uarm_dem, Q), -M[:, 0, 1:] / M[:, 0, :1],
                       atol=1e-14)


# ----------------------------------------------------------------------------- the arrival
def _steer(name: str, **options):
    sc = load_scenario(name)
    opts = PlannerOptions.from_dict(options)
    p = KinodynamicRRT(sc, opts, np.random.default_rng(0))
    return sc, opts, ArrivalSteer(sc, p.world, opts, opts.max_speed)


@pytest.mark.parametrize("name", ["paper_task", "paper_task_attitude"])
def test_an_arrival_from_a_moving_state_ends_at_rest_on_the_goal(name):
    """Re-simulated with our own loop over its controls, the arrival ends at rest within
    every goal condition, from a state that moves at about 1 rad/s."""
    sc, opts, steer = _steer(name)
    # near the goal (an elbow-down goal pose with the base 0.1 rad short of the asked
    # attitude, the joints 0.15 rad off), moving at up to 0.9 rad/s
    q = solve_ik(sc.model, sc.dem, sc.goal.end_effector, np.random.default_rng(0),
                 base_attitude=(1.45, 0.0))[0]
    x0 = np.concatenate([q + [0.0, 0.15, -0.15], [0.0, 0.9, -0.7]])
    x0[3] = float(np.einsum("j,j->", attitude_gradient(sc.dem, x0[1:3]), x0[4:]))
    arrival = steer.steer(x0, np.random.default_rng(0), tries=3)
    assert arrival is not None, steer.failures
    prop = BatchPropagator(sc.dem, dt=opts.dt, method=opts.integrator)
    x = x0.copy()
    for c in arrival.controls:
        assert np.all(np.abs(c.tau) <= sc.model.torque_limits + 1e-12)
        x = prop.propagate(x, c.tau[None], c.steps)[0, -1]
    report = goal_report(sc, x)
    assert report.met, report.missed()
    assert report.final_max_rate <= 0.3 * sc.goal.max_rate


def test_the_arrival_shape_predicts_the_base_attitude_by_zero_momentum():
    """The shape solve's Gauss quadrature of the attitude integral agrees with the dense
    trapezoid of :func:`attitude_along` on the same path."""
    sc, _, steer = _steer("paper_task_attitude")
    x0 = np.array([0.2, 0.8, 0.3, 0.0, 0.0, 0.0])
    a1, w = steer.shape(x0, 2.0, np.zeros(2), np.array([-1.2, -0.6]))
    s = np.linspace(0.0, 1.0, 4001)
    a, _, _ = steer.path(x0[1:3], x0[4:] * 2.0, a1, w, s=s)
    th_dense = attitude_along(sc.dem, x0[0], a)[-1]
    assert abs(wrap_angle(th_dense - 1.55)) <= 0.25 * 0.05 + 1e-6


# ----------------------------------------------------------------------------- end to end
def _plan(job):
    name, seed = job
    return name, seed, plan(name, seed=seed, options={"max_nodes": 25000})  # nodes, not time


@pytest.fixture(scope="module")
def rest_plans():
    """One seeded plan of every built-in scenario (all ask for rest), two at a time."""
    jobs = [(name, 0) for name in BUILTIN_SCENARIOS]
    with mp.get_context("fork").Pool(2) as pool:
        return {name: r for name, _, r in pool.imap(_plan, jobs)}


@pytest.mark.parametrize("name", BUILTIN_SCENARIOS)
def test_every_builtin_scenario_is_solved_at_rest(rest_plans, name):
    r = rest_plans[name]
    assert r.solved, r.message
    sc = load_scenario(name)
    prop = BatchPropagator(sc.dem, dt=r.dt, method=r.integrator)
    x = r.start_state.copy()
    for c in r.controls:
        x = prop.propagate(x, c.tau[None], c.steps)[0, -1]
    report = goal_report(sc, x)
    assert report.met, report.missed()
    c = r.checks
    assert c["final_max_rate"] == pytest.approx(report.final_max_rate, abs=1e-12)
    assert c["final_max_rate"] <= sc.goal.max_rate
    assert c["continuous"]["ok"] and c["continuous"]["final_max_rate"] <= sc.goal.max_rate
    if sc.goal.base_attitude is not None:
        assert c["base_attitude_error_rad"] <= sc.goal.attitude_tolerance
    else:
        assert "base_attitude_error_rad" not in c


def test_a_failed_search_says_which_condition_it_missed():
    r = plan("paper_task", seed=0, options={"max_nodes": 30})
    assert r.status == "failed"
    assert "within 30 nodes" in r.message and "closest forward node" in r.message
    assert "final rate" in r.message or "goal error" in r.message


def test_torque_headroom_keeps_the_plan_within_the_reduced_limits():
    """``torque_headroom`` reserves a share of every torque limit for feedback: every
    control of the plan, the arrival's included, stays within (1 - headroom) x the limit."""
    r = plan("paper_task", seed=4, options={"torque_headroom": 0.3, "max_nodes": 25000})
    assert r.solved, r.message
    sc = load_scenario("paper_task")
    taus = np.abs(np.array([c.tau for c in r.controls]))
    assert np.all(taus <= 0.7 * sc.model.torque_limits + 1e-12)
    assert taus.max() > 0.5 * 0.7 * sc.model.torque_limits.min()  # it does use them
    with pytest.raises(InputError, match="torque_headroom"):
        PlannerOptions.from_dict({"torque_headroom": 1.0})
