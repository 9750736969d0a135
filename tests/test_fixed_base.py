"""The fixed-base baseline (issue 5): plan with the base held, execute on the free base."""

from __future__ import annotations

import json
import re
import sqlite3

import numpy as np
import ompl  # noqa: F401  (a test dependency: fail, never skip, when missing)
import pytest

from ffplanner import cli
from ffplanner.bench.campaign import PLANNERS, campaign_stats, format_table, run_campaign
from ffplanner.collision.world import SATWorld
from ffplanner.core.dynamics import mass_matrix
from ffplanner.core.kinematics import end_effector
from ffplanner.errors import InputError
from ffplanner.planners.fixed_base import (
    FixedBaseProblem,
    fixed_base_motion,
    interpolate_path,
    solve_fixed_base,
)
from ffplanner.plans.checks import goal_error
from ffplanner.plans.plan import Plan
from ffplanner.problem.scenario import load_scenario, scenario_from_dict

BUDGET = 2.0  # s; RRTConnect finds the paper task's fixed-base path in ~0.01-0.05 s
RES = 0.005  # rad

#: measured with ompl 2.0.1 on the paper task (seeds 0..99: 91 collided, 9 missed, 0 solved)
MEASURED = {0: "collided", 1: "collided", 6: "collided", 7: "missed"}


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(None)


@pytest.fixture(scope="module")
def motions(scenario):
    return {seed: fixed_base_motion(scenario, seed=seed, time_budget=BUDGET) for seed in MEASURED}


def test_registry():
    assert PLANNERS["fixed-base"] == {"fixed_base": "RRTConnect"}


@pytest.mark.parametrize("seed", sorted(MEASURED))
def test_fixed_base_plan_valid_but_fails_on_the_free_base(scenario, motions, seed):
    m = motions[seed]
    r = m.result
    world = SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons)
    n1 = scenario.model.n_bodies
    th0 = float(scenario.start_q[0])
    # the fixed-base plan: found, from the start to a fixed-base IK solution, valid with
    # the base held at theta1_0 at every interpolated sample (joint steps <= RES)
    assert len(m.waypoints) >= 2
    np.testing.assert_array_equal(m.waypoints[0], scenario.start_q[1:])
    assert any(np.allclose(m.waypoints[-1], g) for g in m.goal_states)
    assert np.abs(np.diff(m.qa, axis=0)).max() <= RES + 1e-12
    np.testing.assert_array_equal(m.planned[:, 0], th0)
    np.testing.assert_array_equal(m.planned[:, 1:], m.qa)
    assert world.valid(m.planned).all()
    assert np.hypot(*(end_effector(scenario.dem, m.planned[-1]) - scenario.goal.end_effector)
                    ) < 1e-9
    assert r.checks["fixed_base_valid"] and r.checks["fixed_base_goal_error_m"] < 1e-9
    assert r.stats["path_length_rad"] == pytest.approx(
        np.linalg.norm(np.diff(m.waypoints, axis=0), axis=1).sum())
    # executed on the free base: same joint path, the base turns under zero momentum
    np.testing.assert_array_equal(m.executed[:, 1:], m.qa)
    assert m.executed[0, 0] == th0
    dq = np.diff(m.executed, axis=0)
    mid = 0.5 * (m.executed[1:] + m.executed[:-1])
    momentum = np.einsum("kj,kj->k", mass_matrix(scenario.dem, mid)[:, 0, :], dq)
    assert np.abs(momentum).max() < 1e-5 * np.abs(dq).max()
    turn = r.checks["attitude_change_rad"]
    assert turn == pytest.approx(m.executed[-1, 0] - th0)
    assert turn > 0.35  # measured 0.38-0.80 rad over seeds 0..99
    assert r.checks["theta1_final_rad"] == pytest.approx(th0 + turn)
    # ... and the motion fails as measured: it hits the box, or misses the goal by > 0.1 m
    assert r.status == MEASURED[seed] and not r.solved
    err = goal_error(scenario, m.executed[-1])
    assert r.checks["goal_error_m"] == pytest.approx(err) and err > 0.1  # measured >= 0.147
    assert not r.checks["reached_goal"]
    if r.status == "collided":
        i = r.checks["first_invalid_sample"]
        assert i > 0 and not m.executed_valid[i] and m.executed_valid[:i].all()
        assert r.checks["collision"] == "obstacle" and not r.checks["collision_free"]
        assert 0 < r.checks["first_invalid_fraction"] <= 1
    else:
        assert m.executed_valid.all() and r.checks["collision_free"]
        assert r.checks["first_invalid_sample"] == -1 and r.checks["min_clearance_m"] > 0
        assert err > scenario.goal.tolerance
    # a geometric plan: no controls, no motion time; the result still serializes
    assert r.controls == [] and r.states is None and r.duration == 0.0
    d = json.loads(r.to_json())
    assert d["status"] == r.status and d["controls"] == [] and d["states"] == []
    assert d["options"]["fixed_base"] == "RRTConnect"
    assert m.planned.shape == m.executed.shape == (len(m.qa), n1)
    assert m.executed_valid.shape == (len(m.qa),)


def test_same_seed_same_result(scenario, motions):
    again = fixed_base_motion(scenario, seed=1, time_budget=BUDGET)
    first = motions[1]
    np.testing.assert_array_equal(again.waypoints, first.waypoints)
    np.testing.assert_array_equal(again.executed, first.executed)
    assert again.result.status == first.result.status
    assert again.result.checks == first.result.checks
    timing = {"time_s"}
    assert ({k: v for k, v in again.result.stats.items() if k not in timing}
            == {k: v for k, v in first.result.stats.items() if k not in timing})
    assert isinstance(solve_fixed_base(scenario, seed=1, time_budget=BUDGET), Plan)


def test_interpolate_path():
    W = np.array([[0.0, 0.0], [0.1, -0.02], [0.1, -0.02], [0.1, 0.0]])
    Q = interpolate_path(W, 0.03)
    assert np.abs(np.diff(Q, axis=0)).max() <= 0.03 + 1e-12
    for w in W:  # every waypoint is kept
        assert np.any(np.all(np.isclose(Q, w), axis=1))
    np.testing.assert_array_equal(Q[[0, -1]], W[[0, -1]])
    assert len(Q) == 1 + 4 + 1 + 1


def test_joint_goal(scenario):
    goal_q = [0.0, -0.3300686, 1.403759]  # a fixed-base IK solution of the paper task
    d = {"model": "uarm-e", "start": {"q": scenario.start_q.tolist()},
         "goal": {"q": goal_q, "q_tolerance": 0.05},
         "obstacles": [o.spec for o in scenario.obstacles]}
    sc = scenario_from_dict(d)
    m = fixed_base_motion(sc, seed=0, time_budget=BUDGET)
    np.testing.assert_allclose(m.goal_states, [goal_q[1:]])
    np.testing.assert_allclose(m.waypoints[-1], goal_q[1:])
    assert m.result.status in ("collided", "missed")
    # joint angles end where planned; the base attitude is what misses the goal box
    assert m.result.checks["goal_error_m"] == pytest.approx(abs(m.executed[-1, 0]))


def test_bench_campaign_counts_outcomes(tmp_path, scenario, capsys):
    db = tmp_path / "fixed.sqlite"
    trials = run_campaign(scenario, ["fixed-base"], 2, db_path=db, time_budget=1.0, seed0=6,
                          progress=False)
    assert [(t["seed"], t["status"]) for t in trials] == [(6, "collided"), (7, "missed")]
    conn = sqlite3.connect(str(db))
    try:
        rows = conn.execute("SELECT planner, seed, status, controls, motion_s, goal_error_m, "
                            "options FROM trials ORDER BY seed").fetchall()
    finally:
        conn.close()
    assert [r[:3] for r in rows] == [("fixed-base", 6, "collided"), ("fixed-base", 7, "missed")]
    assert all(r[3] == 0 and r[4] is None for r in rows)
    assert rows[0][5] is None and rows[1][5] > 0.1  # how far the missed motion misses
    assert json.loads(rows[0][6]) == {"fixed_base": "RRTConnect", "time_budget": 1.0}
    st = campaign_stats(trials)["fixed-base"]
    assert (st["trials"], st["solved"], st["collided"], st["missed"]) == (2, 0, 1, 1)
    assert st["success_rate"] == 0 and st["path_nodes_median"] is None
    table = format_table(campaign_stats(trials))
    lines = table.split("\n\n")[0].splitlines()
    assert "collided / missed" in lines[0]
    assert all(line.count("|") == lines[0].count("|") for line in lines)
    assert lines[3].split("|")[-2].strip() == "1 / 1"
    assert lines[2].split("|")[-2].strip() == "—" and re.search(r"\|\s+89 \|", lines[2])
    # the note says why the row has no path figures (no trial solved)
    assert "fixed-base:" in table and "1 missed the goal" in table.replace("\n", " ")
    # the command line: same rows from the file, the table printed
    assert cli.main(["bench", "--trials", "2", "--seed0", "6", "--planner", "fixed-base",
                     "--time-budget", "1", "--db", str(db), "-q"]) == 0
    assert "| fixed-base |" in capsys.readouterr().out


def _paper_dict(scenario, **changes):
    d = {"model": "uarm-e", "start": {"q": scenario.start_q.tolist()},
         "goal": {"end_effector": scenario.goal.end_effector.tolist(), "tolerance": 0.01},
         "obstacles": [o.spec for o in scenario.obstacles]}
    d.update(changes)
    return d


@pytest.mark.parametrize("changes, field, words", [
    ({"obstacles": [{"box": {"center": [0.0, 0.0], "size": [0.05, 0.05]}}]}, "start.q",
     "in collision"),
    ({"goal": {"end_effector": [0.9, 0.0]}}, "goal.end_effector", "out of reach"),
    # reachable with the base turned (solve_ik finds it), not with the base held at 0
    ({"goal": {"end_effector": [-0.3, 0.0]}}, "goal.end_effector",
     "no valid inverse-kinematics solution"),
    ({"start": {"q": [0.0, 1.2, 0.6], "dq": [0.0, 0.1, 0.0]}}, "start.dq", "at rest"),
])
def test_impossible_cases_raise_input_errors(scenario, tmp_path, changes, field, words):
    sc = scenario_from_dict(_paper_dict(scenario, **changes), source="bad.yaml")
    with pytest.raises(InputError) as exc:
        solve_fixed_base(sc, seed=0, time_budget=BUDGET)
    text = str(exc.value)
    assert "\n" not in text and text.startswith(f"bad.yaml: {field}: ") and words in text
    with pytest.raises(InputError, match=field):
        FixedBaseProblem(sc)
    db = tmp_path / "x.sqlite"
    with pytest.raises(InputError, match=field):  # before anything is written
        run_campaign(sc, ["fixed-base"], 1, db_path=db, time_budget=1.0, progress=False)
    assert not db.exists()


def test_bad_budget(scenario):
    with pytest.raises(InputError, match="--time-budget"):
        solve_fixed_base(scenario, time_budget=0.0)


def test_three_link_arm_samples_goal_states():
    """More than two links: the joints before the last two are drawn from the seed."""
    import yaml

    from ffplanner.model.loading import builtin_model_path

    model = yaml.safe_load(builtin_model_path("uarm-e").read_text())
    model["bodies"].append(dict(model["bodies"][2], name="link4"))
    model["name"] = "three-link"
    goal = [0.45, 0.1]
    sc = scenario_from_dict({"model": model, "start": {"q": [0.0, 1.2, 0.6, 0.3]},
                             "goal": {"end_effector": goal, "tolerance": 0.01}})
    a, b = FixedBaseProblem(sc, seed=0), FixedBaseProblem(sc, seed=0)
    assert a.goal_states.shape == (8, 3)
    np.testing.assert_array_equal(a.goal_states, b.goal_states)
    assert not np.array_equal(a.goal_states, FixedBaseProblem(sc, seed=1).goal_states)
    Q = a.fixed(a.goal_states)
    assert a.world.valid(Q).all()
    assert np.abs(end_effector(sc.dem, Q) - goal).max() < 1e-12
    m = fixed_base_motion(sc, seed=0, time_budget=BUDGET)
    assert m.result.status in ("collided", "missed", "solved") and len(m.waypoints) >= 2
