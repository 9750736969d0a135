"""The one plan type: hashable controls, valid JSON in free space, the file read back, and
readers of plan files that never overstate (a hand-edited plan is INVALID everywhere)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import ffplanner
from ffplanner.cli import main
from ffplanner.errors import InputError
from ffplanner.plans.plan import Control, Plan

FREE = """model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}
obstacles: []
"""


def test_controls_compare_and_hash_by_value():
    a = Control(np.array([0.1, -0.2]), 80)
    b = Control([0.1, -0.2], 80)
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    assert a != Control([0.1, -0.2], 79) and a != Control([0.1, 0.2], 80)
    with pytest.raises(ValueError):
        a.tau[0] = 1.0  # read-only: the hash cannot change under it


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """A solved plan of the paper task (rrt, seed 1: about 100 nodes) and its file."""
    p = ffplanner.plan("paper_task", planner="rrt", seed=1,
                       budget=ffplanner.Budget(max_nodes=3000))
    assert p.solved
    path = p.save(tmp_path_factory.mktemp("plan") / "plan.json")
    return p, path


def test_a_plan_reads_back_as_it_was_written(solved):
    p, path = solved
    q = Plan.load(path)
    np.testing.assert_array_equal(q.taus, p.taus)
    np.testing.assert_array_equal(q.steps, p.steps)
    assert q.taus.shape == (len(p.controls), 2) and q.controls == p.controls
    assert q.to_json() == p.to_json() and q.source == str(path)
    assert q.verify().ok and q.verify().checks == {
        "start": True, "steps": True, "goal": True, "torque": True, "continuous": True,
        "status": True}


def test_a_free_space_plan_is_valid_json_and_reads_back(tmp_path):
    sc = tmp_path / "free.yaml"
    sc.write_text(FREE)
    p = ffplanner.plan(str(sc), seed=0, budget=ffplanner.Budget(max_nodes=3000))
    assert p.solved and p.checks["min_clearance_m"] == math.inf
    path = p.save(tmp_path / "free.json")
    doc = json.loads(path.read_text())  # strict JSON: no Infinity
    assert doc["checks"]["min_clearance_m"] is None
    assert Plan.load(path).checks["min_clearance_m"] == math.inf
    assert "Infinity" not in path.read_text() and "NaN" not in path.read_text()
    assert main(["plan", str(sc), "--seed", "0", "--max-nodes", "3000",
                 "--out", str(tmp_path / "cli.json"), "-q"]) == 0
    assert Plan.load(tmp_path / "cli.json").solved


@pytest.fixture(scope="module")
def edited(solved, tmp_path_factory):
    """The solved plan with one torque tripled by hand (still valid JSON)."""
    _, path = solved
    doc = json.loads(path.read_text())
    doc["controls"][0]["tau"] = [3 * t for t in doc["controls"][0]["tau"]]
    out = tmp_path_factory.mktemp("edited") / "edited.json"
    out.write_text(json.dumps(doc))
    return out


def test_verify_names_what_failed(edited):
    v = ffplanner.verify(str(edited))
    assert not v.ok and v.failed and v.summary().startswith("INVALID: ")
    assert set(v.failed) <= {"steps", "goal", "torque"}
    assert all(v.checks[name] is False for name in v.failed)


def test_displays_say_invalid_in_the_title_and_the_exit_status(edited, tmp_path, capsys):
    html = tmp_path / "play.html"
    assert main(["view", str(edited), "--html", str(html)]) == 1
    assert "INVALID: " in html.read_text() and "· solved" not in html.read_text()
    assert main(["plot", str(edited), "--out", str(tmp_path / "figs")]) == 1
    assert "INVALID: " in capsys.readouterr().err


def test_users_of_an_invalid_plan_refuse_it_unless_forced(edited, tmp_path, capsys):
    csv = tmp_path / "plan.csv"
    assert main(["export", str(edited), "--csv", str(csv)]) == 1
    assert not csv.exists() and "INVALID: " in capsys.readouterr().err
    assert main(["export", str(edited), "--csv", str(csv), "--force"]) == 0 and csv.exists()
    assert main(["track", str(edited), "--model-error", "0.1", "--trials", "1",
                 "--out-dir", str(tmp_path / "trials"), "-q"]) == 1
    assert not (tmp_path / "trials").exists()
    refined = tmp_path / "refined.json"
    assert main(["refine", str(edited), "--out", str(refined)]) == 1
    assert not refined.exists()
    err = capsys.readouterr().err
    assert err.count("INVALID: ") == 3 and "export anyway: --force" in err


def test_a_start_state_out_of_the_joint_limits_is_an_error(solved, tmp_path):
    _, path = solved
    doc = json.loads(path.read_text())
    doc["start_state"][1] = 9.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"start_state\[1\].*outside"):
        Plan.load(bad)
    for argv in (["track", str(bad), "--model-error", "0.1", "--trials", "1", "--out-dir",
                  str(tmp_path / "t")], ["export", str(bad), "--csv", str(tmp_path / "x.csv")]):
        assert main(argv) == 2


def test_the_plan_summary_names_each_clearance(capsys):
    assert main(["plan", "--planner", "rrt", "--seed", "1", "--max-nodes", "3000", "-q"]) == 0
    line = capsys.readouterr().out
    assert "obstacle clearance" in line and "sampled at every step" in line
    assert "certified clearance" in line and "obstacles and self pairs" in line
    assert "set by " in line and ("(self)" in line or "(obstacle)" in line)
