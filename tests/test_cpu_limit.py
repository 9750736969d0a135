"""The load-independent time cap: ``cpu_limit`` (ours), OMPL's CPU termination condition,
and ``bench --cpu-limit``.

The clocks are spies: ``time.process_time`` is replaced by a counter that advances a fixed
step per call, so the caps are checked against a known count of clock reads, never against
the machine's speed or load.
"""

from __future__ import annotations

import time

import ompl  # noqa: F401  (a test dependency: fail, never skip, when missing)
import pytest

from ffplanner.bench.campaign import planner_options, run_campaign
from ffplanner.cli import main
from ffplanner.errors import InputError
from ffplanner.planners.ompl import solve_ompl
from ffplanner.planners.rrt import PlannerOptions, plan
from ffplanner.problem.scenario import load_scenario


class FakeCPU:
    """A stand-in for ``time.process_time``: ``step`` seconds more at every call."""

    def __init__(self, step: float):
        self.step, self.now, self.calls = step, 0.0, 0

    def __call__(self) -> float:
        self.calls += 1
        self.now += self.step
        return self.now


def test_our_search_stops_at_the_cpu_limit_of_a_spy_clock(monkeypatch):
    """One clock read at the start (1 s: the deadline is 6.5 s) and one per iteration
    (2, 3, ... s): a spy advancing 1 s per read with cpu_limit 5.5 stops the search at the
    read of 7 s, after exactly 6 iterations; unlimited, the same seed runs on (the node
    budget, not the cap, ends it)."""
    free = plan("paper_task", seed=0, options={"max_nodes": 300})
    assert free.stats["iterations"] > 20
    clock = FakeCPU(1.0)
    monkeypatch.setattr(time, "process_time", clock)
    capped = plan("paper_task", seed=0, options={"max_nodes": 300, "cpu_limit": 5.5})
    assert capped.status == "failed"
    assert "CPU limit of 5.5 s" in capped.message
    assert capped.stats["iterations"] == 6
    assert clock.calls == 7


def test_cpu_limit_is_validated_like_time_limit():
    assert PlannerOptions.from_dict({"cpu_limit": 2}).cpu_limit == 2.0
    for bad in (-1.0, float("inf"), float("nan")):
        with pytest.raises(InputError, match="cpu_limit"):
            PlannerOptions.from_dict({"cpu_limit": bad})
    with pytest.raises(InputError, match="cpu_limit"):
        PlannerOptions.from_dict({"cpu_limit": True})


def test_ompl_search_stops_on_the_cpu_condition(monkeypatch):
    """OMPL checks the Python termination condition between its iterations: with a spy
    clock at 0.01 s per read and a 0.5 s cap, the search ends after a few dozen
    propagations (unlimited it would run its whole wall budget), and says why."""
    clock = FakeCPU(0.01)
    monkeypatch.setattr(time, "process_time", clock)
    r = solve_ompl(load_scenario("paper_task"), "RRT", seed=0, time_budget=None,
                   cpu_limit=0.5, steps=30)
    assert r.status == "failed"
    assert "0.5 s of CPU time" in r.message
    assert 1 <= r.stats["iterations"] <= 60
    assert 40 <= clock.calls <= 120  # every check read the CPU clock
    with pytest.raises(InputError, match="time budget or a CPU limit"):
        solve_ompl(load_scenario("paper_task"), "RRT", time_budget=None)
    with pytest.raises(InputError, match="--cpu-limit"):
        solve_ompl(load_scenario("paper_task"), "RRT", cpu_limit=-1.0)


def test_bench_options_with_a_cpu_limit():
    ours = planner_options("birrt", 25000, 10.0, None, 5.0)
    assert ours["cpu_limit"] == 5.0 and ours["max_nodes"] == 25000
    assert "time_limit" not in ours
    omp = planner_options("ompl-EST", 25000, 10.0, None, 5.0)
    assert omp == {"ompl": "EST", "setup": "fair", "cpu_limit": 5.0}
    assert planner_options("ompl-EST", 25000, 10.0)["time_budget"] == 10.0
    with pytest.raises(InputError, match="fixed-base"):
        planner_options("fixed-base", 25000, 10.0, None, 5.0)
    with pytest.raises(InputError, match="--cpu-limit"):
        run_campaign("paper_task", ["birrt"], 1, cpu_limit=0.0, progress=False)


def test_bench_cli_passes_the_cpu_limit_to_every_trial(monkeypatch, tmp_path, capsys):
    seen = []

    def spy(scenario, planners, trials, **kw):
        seen.append(kw["cpu_limit"])
        return []

    monkeypatch.setattr("ffplanner.bench.campaign.run_campaign", spy)
    assert main(["bench", "paper_task", "--trials", "1", "--cpu-limit", "2.5", "-q"]) == 0
    assert seen == [2.5]
    assert "2.5 s of CPU time per trial" in capsys.readouterr().out
    monkeypatch.undo()
    assert main(["bench", "paper_task", "--trials", "1", "--cpu-limit", "-1",
                 "--db", str(tmp_path / "x.sqlite"), "-q"]) == 2
    assert "--cpu-limit" in capsys.readouterr().err
    assert not (tmp_path / "x.sqlite").exists()


def test_the_kernels_are_loaded_before_the_first_trial(monkeypatch, tmp_path):
    """The first trial of a process must not pay numba's cache load inside its cap: one
    warm-up plan runs before it (once per process), none when nothing is left to run."""
    import ffplanner.bench.campaign as bench
    import ffplanner.planners.rrt as planner_pkg

    calls = []
    real = planner_pkg.plan

    def spy(scenario, **kw):
        calls.append(getattr(scenario, "name", scenario))
        return real(scenario, **kw)

    # the warm-up and every trial of ours (the registry's run) plan through this function
    monkeypatch.setattr(planner_pkg, "plan", spy)
    monkeypatch.setattr(bench, "_warm", False)
    db = tmp_path / "w.sqlite"
    for _ in range(2):
        run_campaign("narrow_passage", ["birrt"], 1, db_path=db, max_nodes=50, progress=False)
    run_campaign("narrow_passage", ["birrt"], 2, db_path=db, max_nodes=50, progress=False)
    assert calls == ["paper_task_attitude", "narrow_passage", "narrow_passage"]
