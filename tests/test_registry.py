"""The planner registry (ffplanner/planners.py): one list of planners for plan, bench and
the Python API."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ffplanner
from ffplanner import cli
from ffplanner.bench.campaign import PLANNERS, planner_options, run_campaign
from ffplanner.errors import InputError
from ffplanner.planners.registry import (
    Budget,
    PlannerEntry,
    get_planner,
    planner_names,
    register_planner,
    solve,
    unregister_planner,
)
from ffplanner.planners.rrt import plan
from ffplanner.planners.rrt.presets import preset_options
from ffplanner.problem.scenario import fly_through, load_scenario


@pytest.fixture(scope="module")
def fly():
    return fly_through(load_scenario("paper_task"))


def _taus(result):
    return np.array([c.tau for c in result.controls])


def test_every_family_and_the_paper_preset_are_registered():
    names = planner_names()
    assert {"birrt", "rrt", "birrt-paper", "rrt-paper", "ompl-RRT", "fixed-base"} <= set(names)
    assert {get_planner(n).family for n in names} == {"ffplanner", "ompl", "fixed-base"}
    assert get_planner("birrt-paper").settings == preset_options("paper")
    assert list(PLANNERS) == names  # bench's table is the registry's


def test_budgets_go_where_each_family_spends_them():
    b = Budget(max_nodes=300, time_limit=5.0, cpu_limit=2.0, time_budget=7.0)
    assert get_planner("rrt").options(b) == {"algorithm": "rrt", "max_nodes": 300,
                                             "time_limit": 5.0, "cpu_limit": 2.0}
    assert get_planner("ompl-EST").options(b) == {"ompl": "EST", "setup": "fair",
                                                  "cpu_limit": 2.0}
    assert get_planner("ompl-EST").options(Budget(time_budget=7.0))["time_budget"] == 7.0
    with pytest.raises(InputError, match="no CPU cap"):
        get_planner("fixed-base").options(b)
    assert planner_options("rrt", 300, 7.0, 5.0, 2.0) == get_planner("rrt").options(b)


def test_unknown_names_and_families_are_refused():
    with pytest.raises(InputError, match="unknown planner 'nope'.*birrt"):
        get_planner("nope")
    with pytest.raises(ValueError, match="family"):
        PlannerEntry("x", "moveit")
    with pytest.raises(ValueError, match="already registered"):
        register_planner(PlannerEntry("birrt", "ffplanner"))


def test_solve_is_plan_for_ours_and_refuses_options_for_ompl(fly):
    a = solve(fly, planner="rrt", seed=3, budget=Budget(max_nodes=25000))
    b = plan(fly, seed=3, options={"algorithm": "rrt"})
    assert a.solved and a.seed == 3
    np.testing.assert_array_equal(_taus(a), _taus(b))
    c = ffplanner.plan(fly, "rrt", seed=3, budget=Budget(max_nodes=25000))
    np.testing.assert_array_equal(_taus(a), _taus(c))  # the public plan() is solve()
    with pytest.raises(InputError, match="takes no planner options"):
        solve(fly, planner="ompl-RRT", options={"k": 3})
    with pytest.raises(InputError, match="takes no parts"):
        ffplanner.plan(fly, "ompl-RRT", parts=lambda sc, opts: None)


def test_a_registered_planner_runs_in_bench_by_name(fly, tmp_path):
    """An entry added at run time (an ablation variant) is a bench planner; its settings
    are stored with each trial and its trials are those of the same options in plan()."""
    register_planner(PlannerEntry("test-no-dive", "ffplanner", {"goal_dive": 0},
                                  "the goal dive off"))
    try:
        rows = run_campaign(fly, ["test-no-dive"], trials=2, seed0=1, max_nodes=25000,
                            db_path=tmp_path / "r.sqlite", progress=False)
    finally:
        unregister_planner("test-no-dive")
    assert "test-no-dive" not in PLANNERS
    assert [r["planner"] for r in rows] == ["test-no-dive"] * 2
    assert json.loads(rows[0]["options"]) == {"goal_dive": 0, "max_nodes": 25000}
    direct = plan(fly, seed=1, options={"goal_dive": 0})
    assert rows[0]["status"] == direct.status
    assert rows[0]["controls"] == len(direct.controls)


def test_plan_cli_takes_registered_planners(tmp_path, capsys):
    out_a, out_b = tmp_path / "a.json", tmp_path / "b.json"
    assert cli.main(["plan", "paper_task", "--planner", "rrt", "--seed", "1", "-q",
                     "--out", str(out_a)]) == 0
    assert cli.main(["plan", "paper_task", "--set", "algorithm=rrt", "--seed", "1", "-q",
                     "--out", str(out_b)]) == 0
    a, b = json.loads(out_a.read_text()), json.loads(out_b.read_text())
    assert a["controls"] == b["controls"]


@pytest.mark.parametrize("argv, message", [
    (["--planner", "nope"], "--planner: unknown planner 'nope'"),
    (["--planner", "ompl-RRT", "--set", "k=3"], "takes no planner options (got --set)"),
    (["--planner", "ompl-RRT", "--dt", "0.01"], "takes no planner options (got --dt)"),
])
def test_plan_cli_bad_planner_is_one_line_exit_2(tmp_path, capsys, argv, message):
    out = tmp_path / "p.json"
    assert cli.main(["plan", "paper_task", "-q", "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not out.exists()
