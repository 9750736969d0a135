"""benchmarks/tasks_report.py: the random-task campaign's tables from stored trials."""

from __future__ import annotations

import json
from pathlib import Path

from conftest import benchmark_module

ROOT = Path(__file__).resolve().parents[1]


def _module():
    return benchmark_module("tasks_report")


def _row(scenario, planner, status, cpu, steps, share=None):
    opts = {"cpu_limit": 5.0}
    return {"scenario": scenario, "planner": planner, "seed": 0, "status": status,
            "nodes": 10, "iterations": 10, "restarts": 0, "time_s": 2 * cpu, "controls": 3,
            "motion_s": 1.0 if status == "solved" else None,
            "goal_error_m": 0.004 if status == "solved" else None,
            "options": json.dumps(opts), "cpu_s": cpu,
            "final_max_rate": 0.002 if status == "solved" else None,
            "attitude_error_rad": None,
            "certified_clearance_m": 0.001 if status == "solved" else None,
            "steps_propagated": steps, "callback_share": share}


def test_tables_fit_100_columns_in_a_fixed_order_with_solved_medians():
    mod = _module()
    rows = [_row("task_000", "ompl-RRT", "failed", 5.0, 2e6, 0.7),
            _row("task_001", "ompl-RRT", "solved", 1.0, 4e5, 0.5),
            _row("task_002", "ompl-RRT", "solved", 3.0, 8e5, 0.6),
            _row("task_000", "birrt", "solved", 0.2, 1e5),
            _row("task_001", "birrt", "solved", 0.4, 3e5),
            _row("task_002", "birrt", "failed", 5.0, 9e6),
            _row("task_000-fly", "birrt", "solved", 0.1, 5e4)]
    text = mod.section(rows)
    assert max(len(line) for line in text.splitlines() if line.startswith("|")) <= 100
    body = [line for line in text.splitlines() if line.startswith("| `")]
    assert [line.split("|")[1].strip() for line in body[:3]] == [
        "`birrt`", "`ompl-RRT`", "`birrt`"]  # birrt first at rest, then fly
    cells = [c.strip() for c in body[1].split("|")[1:-1]]
    # ompl-RRT at rest: 2 of 3, CPU medians over all (3.0) and solved (2.0), 0.8 Msteps
    assert cells == ["`ompl-RRT`", "rest", "2 / 3", "3.00", "2.00", "6.00", "0.80"]
    share = [c.strip() for c in body[4].split("|")[1:-1]]
    assert share[:3] == ["`ompl-RRT`", "rest", "0.60"]
    assert "5 s of process CPU time" in text
    assert "- rest: 3 of 3 tasks solved by at least one planner; by none: —." in text
