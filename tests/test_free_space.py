"""Free space: a scenario with ``obstacles: []`` plans, and every built-in writer of JSON
writes valid JSON (no ``Infinity``/``NaN``: the clearance with no obstacles is ``null``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ffplanner.cli import main
from ffplanner.output import dumps, json_safe

FREE = """\
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.33, 0.25], tolerance: 0.01, max_rate: 0.01}
obstacles: []
"""


def _reject(constant: str):
    raise AssertionError(f"not JSON: {constant}")


def strict_load(text: str):
    """json.loads that fails on the Infinity / NaN extension Python writes by default."""
    return json.loads(text, parse_constant=_reject)


@pytest.fixture(scope="module")
def free(tmp_path_factory) -> dict[str, Path]:
    """The free-space scenario and its plan (``ffplanner plan --out``), once per module."""
    d = tmp_path_factory.mktemp("free")
    sc = d / "free.yaml"
    sc.write_text(FREE)
    out = d / "plan.json"
    assert main(["plan", str(sc), "--out", str(out), "-q"]) == 0
    return {"dir": d, "scenario": sc, "plan": out}


def test_json_safe_maps_non_finite_numbers_to_null():
    doc = {"a": math.inf, "b": [1.0, -math.inf, float("nan")], "c": np.float64(np.inf),
           "d": np.array([0.5, np.nan]), "e": (1, 2), "f": "inf", "g": True, "h": 3}
    assert json_safe(doc) == {"a": None, "b": [1.0, None, None], "c": None,
                              "d": [0.5, None], "e": [1, 2], "f": "inf", "g": True, "h": 3}
    assert strict_load(dumps(doc))["b"] == [1.0, None, None]


def test_plan_writes_a_solved_free_space_plan(free, capsys):
    data = strict_load(free["plan"].read_text())
    assert data["status"] == "solved"
    assert data["scenario"]["obstacles"] == []
    assert data["checks"]["min_clearance_m"] is None  # nothing to be clear of
    assert data["checks"]["continuous"]["min_clearance_m"] is None
    # the self-clearance of the links is still certified (a finite, positive bound)
    assert data["checks"]["certified_clearance_m"] > 0


def test_plan_summary_says_no_obstacles(free, capsys):
    out = free["dir"] / "again.json"
    assert main(["plan", str(free["scenario"]), "--out", str(out), "-q"]) == 0
    line = capsys.readouterr().out
    assert "no obstacles" in line and "inf" not in line
    # the same scenario and seed give the same plan
    assert strict_load(out.read_text())["controls"] == strict_load(
        free["plan"].read_text())["controls"]


def test_refine_writes_valid_json(free):
    out = free["dir"] / "refined.json"
    assert main(["refine", str(free["plan"]), "--out", str(out)]) == 0
    data = strict_load(out.read_text())
    assert data["status"] == "solved" and data["checks"]["min_clearance_m"] is None


def test_track_trial_files_and_json_are_valid(free, capsys):
    out = free["dir"] / "trials"
    assert main(["track", str(free["plan"]), "--model-error", "0.02", "--trials", "2",
                 "--controller", "open-loop", "pd", "--out-dir", str(out), "--json",
                 "-q"]) == 0
    doc = strict_load(capsys.readouterr().out)
    assert doc["controllers"]["pd"]["min_clearance_m"] is None
    for f in sorted(out.rglob("trial_*.json")):
        assert strict_load(f.read_text())["checks"]["min_clearance_m"] is None
    assert len(list(out.rglob("trial_*.json"))) == 4
    # the table says "-" for the clearance, not inf
    assert main(["track", str(free["plan"]), "--model-error", "0.02", "--trials", "1",
                 "--out-dir", str(out / "t"), "-q"]) == 0
    assert "inf" not in capsys.readouterr().out


def test_bench_json_and_database(free, capsys):
    db = free["dir"] / "runs.sqlite"
    assert main(["bench", str(free["scenario"]), "--trials", "1", "--max-nodes", "3000",
                 "--db", str(db), "--json", "-q"]) == 0
    doc = strict_load(capsys.readouterr().out)
    assert doc["stats"]["birrt"]["solved"] == 1
    assert doc["trials"][0]["status"] == "solved"


def test_task_witness_of_a_free_space_motion_is_valid_json(free):
    """The random tasks' writer (verification checks + witness file) with no obstacles."""
    from ffplanner.plans.plan import Control
    from ffplanner.problem.scenario import load_scenario
    from ffplanner.tasks.writer import verify_task, witness_result

    sc = load_scenario(free["scenario"])
    plan = strict_load(free["plan"].read_text())
    controls = [Control(np.array(c["tau"]), c["steps"]) for c in plan["controls"]]
    checks = verify_task(sc, controls, plan["dt"], margin=0.0, rest_bound=0.01)
    assert checks["dense_clearance_m"] is None and checks["min_clearance_m"] is None
    w = witness_result(sc, sc.start_state, controls, np.zeros((0, 6)), plan["dt"], checks,
                       seed=0, stats={})
    assert strict_load(w.to_json())["checks"]["dense_clearance_m"] is None


def test_figures_html_and_csv_of_a_free_space_plan(free, capsys):
    out = free["dir"] / "figs"
    assert main(["plot", str(free["plan"]), "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"trees.png", "path.png", "timeseries.png"}
    html = free["dir"] / "play.html"
    assert main(["view", str(free["plan"]), "--html", str(html)]) == 0
    assert html.stat().st_size > 0
    csv = free["dir"] / "plan.csv"
    assert main(["export", str(free["plan"]), "--csv", str(csv)]) == 0
    rows = csv.read_text().splitlines()
    assert rows[1].split(",")[:4] == ["0.0", "0.0", "1.2", "0.6"]  # shortest exact floats
    assert not list(free["dir"].glob(".*.part*"))  # no temporary file left behind
