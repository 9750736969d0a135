"""OMPL's control planners (RRT, KPIECE1, EST) on our problems: setup, agreement, bench.

The fair setup (SO(2) attitude, goal samples from our IK, goals checked along edges) and
the basic one; pinned seeds that solve a small problem, and the work counters.
"""

from __future__ import annotations

import math
import sqlite3

import numpy as np
import ompl  # noqa: F401  (a test dependency: fail, never skip, when missing)
import pytest

from ffplanner.bench.campaign import run_campaign
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector, solve_ik
from ffplanner.planners.ompl import OMPL_PLANNERS, solve_ompl
from ffplanner.planners.ompl.control import GOAL_STOP_MARGIN, INVALID_RATE, OmplProblem
from ffplanner.plans.checks import goal_error, in_goal, resimulate, wrap_angle
from ffplanner.plans.plan import Plan
from ffplanner.problem.scenario import fly_through, load_scenario, scenario_from_dict

DT, STEPS, MAX_SPEED = 0.005, 30, 2.0

#: pinned seeds that solve SMALL (exact solutions are reproducible whatever the machine;
#: the budget is only there to end a search that has gone wrong)
PINNED = {"RRT": (1, 2), "EST": (2,), "KPIECE1": (1,)}


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("paper_task")


@pytest.fixture(scope="module")
def small():
    """The paper task's map with a fly-through goal 6.7 cm from the start, 2 cm wide."""
    sc = load_scenario("paper_task")
    ee = end_effector(sc.dem, sc.start_q)
    return scenario_from_dict({
        "model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
        "goal": {"end_effector": [float(ee[0]) + 0.06, float(ee[1]) - 0.03], "tolerance": 0.02},
        "obstacles": [{"box": {"center": [0.235, 0.367], "size": [0.087, 0.052],
                               "angle": 0.0}}],
        "planner": {"steps": STEPS}}, source="small")  # the bench's OMPL edges: 30 steps


@pytest.fixture(scope="module", params=["fair", "basic"])
def problem(request, scenario):
    return OmplProblem(scenario, "RRT", dt=DT, steps=STEPS, max_speed=MAX_SPEED,
                       setup=request.param)


@pytest.mark.parametrize("name", OMPL_PLANNERS)
def test_pinned_seeds_solve_and_verify(small, name):
    for seed in PINNED[name]:
        result = solve_ompl(small, name, seed=seed, time_budget=60.0, dt=DT, steps=STEPS,
                            max_speed=MAX_SPEED)
        assert isinstance(result, Plan)
        assert result.status == "solved", (name, seed, result.message)
        st = result.stats
        assert st["planner"] == f"ompl-{name}"
        # the work counters: every OMPL propagation is one whole edge of STEPS steps
        assert st["steps_propagated"] == STEPS * st["iterations"] > 0
        assert 0 < st["callback_time_s"] <= st["search_time_s"] + 1e-3
        assert 0 < st["callback_share"] <= 1.0
        assert st["goal_samples"] > 0 if name in ("RRT", "EST") else st["goal_samples"] == 0
        # the verification is ours, independent of OMPL: forward and DOP853
        cs = result.controls
        assert cs and all(c.steps == STEPS for c in cs[:-1]) and 1 <= cs[-1].steps <= STEPS
        sim = resimulate(small, OmplProblem(small, name).world, cs, DT, "rk4",
                         max_speed=MAX_SPEED)
        assert sim.valid and in_goal(small, sim.trajectory[-1])
        assert result.checks["continuous"]["ok"]
        assert result.checks["certified_clearance_m"] > 0
        np.testing.assert_allclose(sim.states, result.states, atol=1e-12)
        # reproducible: the same seed, the same solution
        again = solve_ompl(small, name, seed=seed, time_budget=60.0, dt=DT, steps=STEPS,
                           max_speed=MAX_SPEED)
        assert [c.to_dict() for c in again.controls] == [c.to_dict() for c in cs]


def test_goal_is_checked_along_the_edge(scenario):
    """An edge that passes through the goal ends at the first step inside it (fair); the
    basic setup sees only the edge's end, outside the goal."""
    x0 = scenario.start_state
    tau = scenario.model.torque_limits * np.array([1.0, 1.0])
    traj = BatchPropagator(scenario.dem, dt=DT).propagate(x0, tau[None], STEPS)[0]
    n1 = scenario.model.n_bodies
    goal = end_effector(scenario.dem, traj[19, :n1])  # passed at step 20 of 30
    tol = 0.001
    sc = scenario_from_dict({"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
                             "goal": {"end_effector": [float(v) for v in goal],
                                      "tolerance": tol}}, source="along")
    assert goal_error(sc, x0) > tol and goal_error(sc, traj[-1]) > tol  # both ends outside
    fair = OmplProblem(sc, "RRT", dt=DT, steps=STEPS, setup="fair")
    end, ok, taken = fair.edge(x0, tau, STEPS * DT)
    assert ok and 10 < taken <= 20 and goal_error(sc, end) <= GOAL_STOP_MARGIN * tol
    assert goal_error(sc, traj[taken - 2]) > GOAL_STOP_MARGIN * tol  # the first step inside
    np.testing.assert_array_equal(end, traj[taken - 1])
    basic = OmplProblem(sc, "RRT", dt=DT, steps=STEPS, setup="basic")
    end, ok, taken = basic.edge(x0, tau, STEPS * DT)
    assert ok and taken == STEPS and np.array_equal(end, traj[-1])


def test_propagator_agrees_with_batch_propagator(scenario, problem):
    rng = np.random.default_rng(3)
    prop = BatchPropagator(scenario.dem, dt=DT, method="rk4")
    start, ctrl, out = problem.si.allocState(), problem.si.allocControl(), problem.si.allocState()
    flagged = 0
    for _ in range(5):
        x = scenario.start_state.copy()
        x[problem.n1:] = rng.uniform(-0.2, 0.2, problem.n1)
        tau = rng.uniform(-1, 1, problem.n) * problem.limits
        problem._write(start, x)
        for i, t in enumerate(tau):
            ctrl[i] = float(t)
        problem.propagate_state(start, ctrl, STEPS * DT, out)
        expected = prop.propagate(x, tau[None], STEPS)[0, -1]
        got = problem._read(out)
        if np.all(np.abs(got[problem.n1:]) < INVALID_RATE):
            np.testing.assert_allclose(got[1:], expected[1:], rtol=0, atol=1e-12)
            assert abs(wrap_angle(got[0] - expected[0])) < 1e-12  # SO(2) wraps theta_1
            assert problem.state_valid(out)
        else:  # flagged: some step of the edge is invalid, and the checker rejects it
            flagged += 1
            assert not problem.state_valid(out)
    assert flagged < 5
    problem.si.propagate(start, ctrl, 1, out)  # through OMPL's own propagation call
    assert problem.si.getPropagationStepSize() == pytest.approx(STEPS * DT)


def test_attitude_is_so2_in_the_fair_setup(scenario):
    fair = OmplProblem(scenario, "RRT", setup="fair")
    basic = OmplProblem(scenario, "RRT", setup="basic")
    x = np.concatenate([[1.5 * math.pi], scenario.start_q[1:], [0.1, -0.2, 0.3]])
    for p in (fair, basic):
        a, b = p.si.allocState(), p.si.allocState()
        p._write(a, x)
        y = x.copy()
        y[0] -= 2 * math.pi - 0.01  # nearly one turn less: the same attitude, nearly
        p._write(b, y)
        got = p._read(a)
        np.testing.assert_allclose(got[1:], x[1:], atol=0)
        if p is fair:
            assert got[0] == pytest.approx(-0.5 * math.pi)  # wrapped
            assert p.si.distance(a, b) == pytest.approx(0.01, abs=1e-9)
        else:
            assert got[0] == x[0] and p.si.distance(a, b) > 6.0


def test_goal_region_agrees_with_in_goal(scenario, problem):
    """isSatisfied holds exactly when every goal condition does (rest included); samples
    at rest and slightly moving exercise both sides of every boundary."""
    rng = np.random.default_rng(1)
    state = problem.si.allocState()
    n1 = problem.n1
    qs = solve_ik(scenario.model, scenario.dem, scenario.goal.end_effector, rng, count=4)
    samples = [np.concatenate([q + rng.normal(0, s, n1), rng.normal(0, r, n1)])
               for q in qs for s in (0.0, 0.002, 0.005, 0.01, 0.05) for r in (0.0, 0.01)]
    samples += [np.concatenate([rng.uniform(problem.lo[:n1] / 4, problem.hi[:n1] / 4),
                                np.zeros(n1)]) for _ in range(100)]
    inside = near_but_moving = 0
    for x in samples:
        problem._write(state, x)
        d = problem.goal.distanceGoal(state)
        assert d >= goal_error(scenario, x) - 1e-12  # the position part is a lower bound
        assert problem.goal.isSatisfied(state) == in_goal(scenario, x)
        inside += in_goal(scenario, x)
        near_but_moving += goal_error(scenario, x) <= 0.01 and not in_goal(scenario, x)
    assert 4 <= inside < len(samples) and near_but_moving > 0
    assert problem.goal.getThreshold() == pytest.approx(scenario.goal.tolerance)
    fly = fly_through(scenario)  # without max_rate the distance is the position error
    p = OmplProblem(fly, "RRT", setup=problem.setup)
    for x in samples[:20]:
        p._write(state, x)
        assert p.goal.distanceGoal(state) == pytest.approx(goal_error(fly, x), abs=1e-12)


def test_goal_samples_are_valid_goal_states_at_rest(scenario):
    p = OmplProblem(scenario, "RRT", setup="fair", seed=4)
    state = p.si.allocState()
    seen = set()
    for _ in range(30):
        p.goal.sampleGoal(state)
        x = p._read(state)
        assert np.all(x[p.n1:] == 0.0) and p.state_valid(state)
        assert p.goal.isSatisfied(state) and in_goal(scenario, x)
        seen.add(tuple(np.round(x, 9)))
    assert len(seen) > 1 and p.goal.maxSampleCount() == len(p.goal_pool) == 16
    assert p.goal_samples == 30


def test_invalid_edge_is_flagged(scenario, problem):
    start, ctrl, out = problem.si.allocState(), problem.si.allocControl(), problem.si.allocState()
    x = scenario.start_state.copy()
    x[problem.n1:] = 1.99  # rates at the bound: full torque pushes some past max_speed
    problem._write(start, x)
    for i in range(problem.n):
        ctrl[i] = float(problem.limits[i])
    _, ok, _ = problem.edge(x, problem.limits.copy(), STEPS * DT)
    assert not ok
    problem.propagate_state(start, ctrl, STEPS * DT, out)
    assert not problem.state_valid(out)
    assert problem._read(out)[problem.n1] == INVALID_RATE


def test_bench_campaign_writes_rows(tmp_path, small):
    db = tmp_path / "ompl.sqlite"
    trials = run_campaign(small, ["ompl-RRT", "ompl-RRT-v1"], 2, db_path=db,
                          time_budget=20.0, progress=False, seed0=1)
    assert [(t["planner"], t["seed"]) for t in trials] == [
        ("ompl-RRT", 1), ("ompl-RRT", 2), ("ompl-RRT-v1", 1), ("ompl-RRT-v1", 2)]
    conn = sqlite3.connect(str(db))
    try:
        rows = conn.execute("SELECT planner, seed, status, steps_propagated, callback_share, "
                            "options FROM trials ORDER BY planner, seed").fetchall()
    finally:
        conn.close()
    fair = [r for r in rows if r[0] == "ompl-RRT"]
    assert [r[2] for r in fair] == ["solved", "solved"]  # the pinned seeds
    assert all(r[3] > 0 and 0 < r[4] <= 1 for r in rows)
    assert '"setup": "fair"' in fair[0][5] and '"time_budget": 20.0' in fair[0][5]


LEAK_SCRIPT = """
import weakref
from ffplanner.planners.fixed_base import FixedBaseProblem
from ffplanner.planners.ompl.control import OmplProblem
from ffplanner.problem.scenario import load_scenario

sc = load_scenario("paper_task")
problems = [OmplProblem(sc, name, setup=setup) for name in ("RRT", "KPIECE1", "EST")
            for setup in ("fair", "basic")]
problems.append(FixedBaseProblem(sc))
problems[0].ss.setup()
problems[0].ss.solve(0.05)
refs = [weakref.ref(p) for p in problems]
del problems
print("alive:", sum(r() is not None for r in refs))
"""


def test_dropped_ompl_problems_are_freed_and_nothing_leaks_at_exit(tmp_path):
    """What OMPL holds refers to our problems weakly: no reference cycle through C++, so a
    dropped problem is freed at once (no gc needed) and nanobind reports no leak at exit
    (its warnings after pytest's summary read like a failure)."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    p = subprocess.run([sys.executable, "-c", LEAK_SCRIPT], cwd=root, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[-1] == "alive: 0", p.stdout
    assert "leaked" not in p.stderr, p.stderr[-2000:]


def test_a_solution_that_fails_the_verification_is_demoted(small, monkeypatch):
    """As our planner does, OMPL's search goes on after a solution that fails the DOP853
    check (here the first one, by a spy), and the next solution is verified afresh."""
    import ffplanner.plans.verify as verify_mod

    real, calls = verify_mod.continuous_check, []

    def first_fails(*args, **kwargs):
        out = real(*args, **kwargs)
        calls.append(out["ok"])
        return {**out, "ok": False, "missed": ["spy"]} if len(calls) == 1 else out

    monkeypatch.setattr(verify_mod, "continuous_check", first_fails)
    r = solve_ompl(small, "RRT", seed=1, time_budget=60.0, dt=DT, steps=STEPS,
                   max_speed=MAX_SPEED)
    assert r.status == "solved" and r.stats["demoted"] == 1 and len(calls) == 2
    plain = solve_ompl(small, "RRT", seed=1, time_budget=60.0, dt=DT, steps=STEPS,
                       max_speed=MAX_SPEED)
    assert plain.stats["demoted"] == 0
    assert r.stats["iterations"] > plain.stats["iterations"]  # it searched on, further
    assert [c.to_dict() for c in r.controls] != [c.to_dict() for c in plain.controls]
