"""OMPL's control planners (RRT, KPIECE1, EST) on our problems: setup, agreement, bench."""

from __future__ import annotations

import sqlite3

import numpy as np
import ompl  # noqa: E402,F401  (a test dependency: fail, never skip, when missing)
import pytest

from ffplanner.baselines import OMPL_PLANNERS, solve_ompl  # noqa: E402
from ffplanner.baselines.ompl_control import INVALID_RATE, OmplProblem  # noqa: E402
from ffplanner.bench import run_campaign  # noqa: E402
from ffplanner.integrators import BatchPropagator  # noqa: E402
from ffplanner.kinematics import solve_ik  # noqa: E402
from ffplanner.planner.checks import goal_error, in_goal, resimulate  # noqa: E402
from ffplanner.planner.result import PlanResult  # noqa: E402
from ffplanner.scenario import load_scenario  # noqa: E402

DT, STEPS, MAX_SPEED = 0.005, 30, 2.0


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("paper_task")


@pytest.fixture(scope="module")
def problem(scenario):
    return OmplProblem(scenario, "RRT", dt=DT, steps=STEPS, max_speed=MAX_SPEED)


@pytest.mark.parametrize("name", OMPL_PLANNERS)
def test_planner_runs_and_solutions_verify(scenario, name):
    result = solve_ompl(scenario, name, seed=0, time_budget=3.0, dt=DT, steps=STEPS,
                        max_speed=MAX_SPEED)
    assert isinstance(result, PlanResult)
    assert result.status in ("solved", "failed")
    assert result.stats["time_s"] < 3.0 + 2.0
    assert result.stats["planner"] == f"ompl-{name}"
    if result.solved:
        assert result.controls and all(c.steps == STEPS for c in result.controls)
        sim = resimulate(scenario, OmplProblem(scenario, name).world, result.controls, DT,
                         "rk4", max_speed=MAX_SPEED)
        assert sim.valid and sim.reached
        assert result.checks["reached_goal"] and result.checks["collision_free"]
        np.testing.assert_allclose(sim.states, result.states, atol=1e-9)
    else:
        assert result.message


def test_propagator_agrees_with_batch_propagator(scenario, problem):
    rng = np.random.default_rng(3)
    prop = BatchPropagator(scenario.dem, dt=DT, method="rk4")
    start, ctrl, out = problem.si.allocState(), problem.si.allocControl(), problem.si.allocState()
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
            np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
            assert problem.state_valid(out)
        else:  # flagged: some step of the edge is invalid, and the checker rejects it
            assert not problem.state_valid(out)
    # through OMPL's own propagation call (step size * 1 control duration)
    problem.si.propagate(start, ctrl, 1, out)
    assert problem.si.getPropagationStepSize() == pytest.approx(STEPS * DT)


def test_invalid_edge_is_flagged(scenario, problem):
    start, ctrl, out = problem.si.allocState(), problem.si.allocControl(), problem.si.allocState()
    x = scenario.start_state.copy()
    x[problem.n1:] = 1.99  # rates at the bound: full torque pushes some past max_speed
    problem._write(start, x)
    for i in range(problem.n):
        ctrl[i] = float(problem.limits[i])
    _, ok = problem.edge(x, problem.limits.copy(), STEPS * DT)
    problem.propagate_state(start, ctrl, STEPS * DT, out)
    assert problem.state_valid(out) == ok
    if not ok:
        assert problem._read(out)[problem.n1] == INVALID_RATE


def test_goal_region_agrees_with_in_goal(scenario, problem):
    rng = np.random.default_rng(1)
    state = problem.si.allocState()
    n1 = problem.n1
    qs = solve_ik(scenario.model, scenario.dem, scenario.goal.end_effector, rng, count=4)
    samples = [np.concatenate([q + rng.normal(0, s, n1), np.zeros(n1)])
               for q in qs for s in (0.0, 0.002, 0.005, 0.01, 0.05)]
    samples += [np.concatenate([rng.uniform(problem.lo[:n1] / 4, problem.hi[:n1] / 4),
                                np.zeros(n1)]) for _ in range(100)]
    inside = 0
    for x in samples:
        problem._write(state, x)
        assert problem.goal.distanceGoal(state) == pytest.approx(goal_error(scenario, x))
        assert problem.goal.isSatisfied(state) == in_goal(scenario, x)
        inside += in_goal(scenario, x)
    assert 4 <= inside < len(samples)  # both sides of the boundary are exercised
    assert problem.goal.getThreshold() == pytest.approx(scenario.goal.tolerance)


def test_bench_campaign_writes_rows(tmp_path, scenario):
    db = tmp_path / "ompl.sqlite"
    trials = run_campaign(scenario, ["ompl-RRT"], 2, db_path=db, time_budget=1.0,
                          progress=False)
    assert [t["seed"] for t in trials] == [0, 1]
    conn = sqlite3.connect(str(db))
    try:
        rows = conn.execute("SELECT planner, status, nodes, options FROM trials").fetchall()
    finally:
        conn.close()
    assert len(rows) == 2
    assert all(r[0] == "ompl-RRT" and r[1] in ("solved", "failed") for r in rows)
    assert all(r[2] >= 1 or r[2] == -1 for r in rows)
    assert '"time_budget": 1.0' in rows[0][3]


LEAK_SCRIPT = """
import weakref
from ffplanner.baselines.fixed_base import FixedBaseProblem
from ffplanner.baselines.ompl_control import OmplProblem
from ffplanner.scenario import load_scenario

sc = load_scenario("paper_task")
problems = [OmplProblem(sc, name) for name in ("RRT", "KPIECE1", "EST")]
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
