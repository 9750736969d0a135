"""benchmarks/bench_robust.py: the targets table and the failure reasons from stored records
(``--from``), without planning or flying anything."""

from __future__ import annotations

import json

from conftest import benchmark_module


def _trial(ok, free=True, missed=(), error=0.1, controller="ddp"):
    return {"variant": "plan", "controller": controller, "error": error, "success": ok,
            "collision_free": free, "min_clearance_m": 0.01 if free else 0.0,
            "goal_error_m": 0.002, "trial": 0, "missed": list(missed)}


def _records():
    att = "base attitude error 0.07 rad > attitude_tolerance 0.05"
    pos = "goal error 0.012 m > tolerance 0.01"
    return [
        {"map": "paper_task_attitude", "seed": 2, "solved": True, "plan_cpu_s": 1.0,
         "certified_clearance_m": 0.012, "fly_cpu_s": {"ddp": 2.0},
         "trials": [_trial(True), _trial(False, missed=[att]),
                    _trial(False, missed=[pos, att])]},
        {"map": "two_obstacles", "seed": 0, "solved": False, "plan_cpu_s": 30.0,
         "message": "no path within the CPU limit of 30 s; closest forward node: ...",
         "trials": []},
        {"map": "two_obstacles", "seed": 2, "solved": True, "plan_cpu_s": 2.0,
         "certified_clearance_m": 0.011, "fly_cpu_s": {"ddp": 1.0},
         "trials": [_trial(False, free=False, missed=["collision at 7.199 s"]),
                    _trial(True)]},
    ]


def test_failures_are_classified_by_what_was_missed():
    mod = benchmark_module("bench_robust")
    rec = _records()
    assert mod._reason(rec[0]["trials"][1]) == "attitude"
    assert mod._reason(rec[0]["trials"][2]) == "position + attitude"
    assert mod._reason(rec[2]["trials"][0]) == "collision"  # a collision comes first
    table = mod.failure_table(rec)
    assert "attitude at 10 % (seed 2): 1" in table
    assert "position + attitude at 10 % (seed 2): 1" in table
    assert "| two_obstacles | 1 (seed 0: no path within the CPU limit of 30 s) |" in table
    assert "collision at 10 % (seed 2): 1" in table


def test_from_merges_stored_runs_into_one_table(tmp_path, capsys):
    mod = benchmark_module("bench_robust")
    rec = _records()
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    a.write_text(json.dumps(rec[0]) + "\n")
    b.write_text("".join(json.dumps(r) + "\n" for r in rec[1:]))
    assert mod.main(["targets", "--from", str(a), str(b), "--controller", "ddp"]) == 0
    out = capsys.readouterr().out
    assert "3 plans" in out and "| **all** | 2/3 (66.7 %) |" in out
    assert "| **all** | | | ddp | 10 % | 2/5 (40.0 %) | 1 |" in out


def test_kept_plans_are_flown_without_planning(tmp_path, monkeypatch):
    """``--plans DIR``: a plan kept there is loaded and flown, the planner is not called."""
    from test_tracking import short_plan

    import ffplanner.planners.rrt as rrt

    mod = benchmark_module("bench_robust")
    args = mod.main.__globals__["argparse"].Namespace(
        plans=tmp_path / "kept", set=[], cpu_limit=1.0, mode="targets", controller=["pd"],
        errors=[0.1], trials=2, robot_seed=0, state_error=0.01, ddp=[])
    job = {"map": "paper_task", "scenario": "paper_task", "seed": 0}
    path = mod._cached(job, args)
    assert path == tmp_path / "kept" / "paper_task_paper_task_s0.json"
    kept = short_plan()
    kept["checks"]["certified_clearance_m"] = 0.02  # a planned plan's certificate
    path.write_text(json.dumps(kept))

    def no_planning(*a, **k):
        raise AssertionError("the kept plan was planned again")

    monkeypatch.setattr(rrt, "plan", no_planning)
    rec = mod.fly(job, args)
    assert rec["solved"] and len(rec["trials"]) == 2
    assert rec["certified_clearance_m"] == 0.02 and rec["duration_s"] == 2.0
    assert all(t["controller"] == "pd" for t in rec["trials"])
