"""The switches of our planner's extras, the ``paper`` preset and the ablation's variants.

The preset must be the paper's algorithm and nothing of ours: spies make every extra
(bridge, repair, goal steering, arrival, mid-edge goal stop) fail the test if it is ever
called, and the integration-step counter must add up to Euler edges of 400 steps only.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import benchmark_module

from ffplanner import cli
from ffplanner.bench.campaign import PLANNERS
from ffplanner.cli.support import planner_overrides
from ffplanner.errors import InputError
from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions, plan
from ffplanner.planners.rrt.arrive import ArrivalSteer
from ffplanner.planners.rrt.presets import PRESETS, preset_options
from ffplanner.planners.rrt.steering import Steering
from ffplanner.problem.goal import ScenarioGoal
from ffplanner.problem.scenario import fly_through, load_scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


def test_preset_sits_over_the_scenario_block_and_under_explicit_options(paper):
    import dataclasses

    sc = dataclasses.replace(paper, planner={"steps": 30, "goal_bias": 0.05})
    overrides, opts = planner_overrides(sc, ["k=7"], {"dt": 0.002, "max_nodes": None},
                                        preset="paper")
    assert opts.steps == 400  # the preset replaces the scenario's block ...
    assert opts.goal_bias == PRESETS["paper"]["goal_bias"] != 0.05
    assert opts.k == 7 and opts.dt == 0.002  # ... and --set and the flags replace the preset
    assert opts.integrator == "euler" and opts.metric == "paper" and opts.sampling == "state"
    assert overrides["k"] == 7 and overrides["bridge"] is False
    _, plain = planner_overrides(sc, None, {})
    assert plain.steps == 30 and plain.integrator == "rk4"  # no preset: the block as it is


def test_unknown_preset_is_a_one_line_error(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert cli.main(["plan", "--preset", "bogus", "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["ffplanner: error: --preset: unknown preset 'bogus' (known: paper)"]
    assert not out.exists()
    with pytest.raises(InputError, match="--preset"):
        preset_options("nope")


def test_switch_values_are_validated():
    for field in ("goal_dive", "reset_min_growth", "connect_tries", "reset_patience"):
        assert getattr(PlannerOptions.from_dict({field: 0}), field) == 0
        with pytest.raises(InputError, match=field):
            PlannerOptions.from_dict({field: -1})
    with pytest.raises(InputError, match="bridge"):
        PlannerOptions.from_dict({"bridge": 1})  # a switch is true or false, not a number


def _forbid(monkeypatch, *names: str) -> None:
    def boom(*_a, **_k):
        raise AssertionError("an extra of ours ran under the paper preset")

    for name in names:
        owner, attr = name.split(".")
        owners = {"rrt": KinodynamicRRT, "arrive": ArrivalSteer, "steering": Steering,
                  "goal": ScenarioGoal}
        monkeypatch.setattr(owners[owner], attr, boom)


@pytest.mark.parametrize("fly", [False, True])
def test_paper_preset_runs_none_of_our_extras(paper, monkeypatch, fly):
    _forbid(monkeypatch, "steering.bridge", "steering.repair", "steering.steer_to_goal",
            "rrt.try_goal", "rrt.try_arrive", "goal.hits", "arrive.steer")
    sc = fly_through(paper) if fly else paper
    # a wide delta so that connections are tried within a small budget (the preset's 0.007
    # tries them only when the trees touch)
    r = plan(sc, seed=1, options={**PRESETS["paper"], "max_nodes": 300, "connect_delta": 0.2})
    st = r.stats
    assert st["connection_attempts"] > 0  # connections were tried, without bridge or repair
    assert st["restarts"] == 0 and (st["nodes"] >= 300 or r.solved)
    # every propagation is an expansion: Euler edges of at most 400 steps (a candidate stops
    # at its first invalid step), at most 9 sets each, a whole edge for every node that is
    # not a root (start + one goal root)
    assert 400 * (st["nodes"] - 2) <= st["steps_propagated"] <= 9 * 400 * st["expansions"]
    assert r.options["integrator"] == "euler" and r.options["dt"] == 0.001


def test_default_counts_steps_of_every_propagation(paper):
    """steps_propagated = the rows times the steps of every propagation of the planner and
    of its arrival steering (an injected counting propagator: the arrival integrates with
    a copy of it, which counts on its own).  Seed 1: its arrivals reach the tracking stage
    within the budget (on seeds 0 and 2-7 every arrival fails at its shape solve within
    400 nodes since the start's loops are deferred)."""
    import copy

    from test_parts import CountingPropagator, with_parts

    opts = PlannerOptions(max_nodes=400)
    prop = CountingPropagator(paper.dem, opts.dt, opts.integrator)
    p = KinodynamicRRT(paper, opts, np.random.default_rng(1),
                       parts=with_parts(paper, opts, propagator=prop))
    assert p.prop is prop and p.arrival.prop is not prop
    calls_before = copy.copy(p.arrival.prop.calls)
    r = p.solve()
    assert r.stats["arrive_attempts"] > 0  # not only expansions propagate
    assert p.arrival.prop.calls > calls_before  # the arrival integrated with its copy
    assert prop.calls >= r.stats["expansions"]
    assert r.stats["steps_propagated"] == prop.steps_propagated + p.arrival.prop.steps_propagated


def test_bench_names(paper):
    assert PLANNERS["birrt-paper"] == PRESETS["paper"]
    assert PLANNERS["rrt-paper"] == {**PRESETS["paper"], "algorithm": "rrt"}
    assert PLANNERS["birrt-eq45"] == {"metric": "paper"}
    assert PLANNERS["rrt-eq45"] == {"algorithm": "rrt", "metric": "paper"}


def _ablation_module():
    return benchmark_module("bench_ablation")


def test_ablation_switches_off_one_extra_each():
    mod = _ablation_module()
    default = PlannerOptions()
    changed = {}
    for name, (opts, what) in mod.VARIANTS.items():
        o = PlannerOptions.from_dict(opts, source=name)
        changed[name] = {k for k, v in o.to_dict().items() if v != getattr(default, k)}
        assert what
    assert changed.pop("default") == set()
    singles = {n: c for n, c in changed.items() if n not in ("euler", "no-extras")}
    assert all(len(c) == 1 for c in singles.values()), singles
    # every extra the paper preset switches off has its own variant
    extras = set(mod.NO_EXTRAS)
    assert extras <= set().union(*singles.values())
    assert changed["no-extras"] == extras
    assert changed["euler"] == {"integrator", "dt", "steps"}


def test_ablation_report_table():
    mod = _ablation_module()
    rows = [{"planner": "ablate-default", "status": s, "nodes": n, "time_s": t, "cpu_s": c,
             "steps_propagated": k}
            for s, n, t, c, k in (("solved", 100, 1.0, 0.5, 2e6), ("failed", 900, 3.0, 2.5, 9e6),
                                  ("solved", 300, 2.0, 1.5, 4e6))]
    line = mod.table(rows, ["ablate-default"]).splitlines()[2]
    assert [c.strip() for c in line.split("|")[1:-1]] == [
        "default", "2/3", "200", "2.00", "1.50", "4.00"]
    assert json.dumps(mod.VARIANTS)  # plain data: the options go to the campaign database
