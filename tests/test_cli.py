"""The ``ffplanner`` command line, run as a subprocess (``python -m ffplanner.cli``).

Exit statuses (docs/cli.md): 0 solved / done, 1 searched and found no path, 2 bad input with
a one-line message on stderr, no traceback and nothing written.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector
from ffplanner.model.loading import models_dir
from ffplanner.planners.rrt import plan
from ffplanner.plans.plan import PLAN_FORMAT
from ffplanner.problem.scenario import load_scenario

PAPER_TASK = """\
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}
"""


def run_cli(*args, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ffplanner.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def assert_bad_input(p: subprocess.CompletedProcess, *not_written: Path) -> str:
    """Exit 2, exactly one line on stderr, no traceback, nothing written."""
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout
    lines = p.stderr.splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("ffplanner") and "error" in lines[0]
    assert p.stdout == ""
    for f in not_written:
        assert not f.exists(), f"{f} was written"
    return lines[0]


def scenario_file(tmp_path: Path, text: str, name: str = "scenario.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# ----------------------------------------------------------------------------- bad input

BAD_SCENARIOS = {
    "unreachable goal": (
        "model: uarm-e\nstart: {q: [0.0, 1.2, 0.6]}\n"
        "goal: {end_effector: [0.9, 0], tolerance: 0.01}\n", "out of reach"),
    "start in collision": (
        PAPER_TASK + "  - box: {center: [0.0, 0.0], size: [0.05, 0.05]}\n", "start"),
    "goal point inside an obstacle": (
        PAPER_TASK + "  - box: {center: [0.3766, 0.1142], size: [0.05, 0.05]}\n",
        "goal"),
    "goal configuration in collision": (
        "model: uarm-e\nstart: {q: [0.0, 1.2, 0.6]}\n"
        "goal: {q: [0.0, -1.2, -0.6], q_tolerance: 0.05}\n"
        "obstacles:\n  - box: {center: [0.1238, -0.3736], size: [0.04, 0.04]}\n", "goal"),
    "malformed YAML": (
        "model: uarm-e\nstart: {q: [0.0, 1.2, 0.6]\ngoal: [unclosed\n", "YAML"),
    "NaN in start.q": (
        "model: uarm-e\nstart: {q: [.nan, 1.2, 0.6]}\n"
        "goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}\n", "start.q"),
    "unknown model": (
        "model: no_such_model.yaml\nstart: {q: [0.0, 1.2, 0.6]}\n"
        "goal: {end_effector: [0.3766, 0.1142]}\n", "model"),
}


@pytest.mark.parametrize("case", list(BAD_SCENARIOS))
def test_plan_bad_scenario_exits_2(tmp_path, case):
    text, word = BAD_SCENARIOS[case]
    scen = scenario_file(tmp_path, text)
    out, png = tmp_path / "p.json", tmp_path / "p.png"
    p = run_cli("plan", scen, "--max-nodes", 200, "-q", "--out", out, "--plot", png,
                cwd=tmp_path)
    line = assert_bad_input(p, out, png)
    assert word in line and str(scen) in line


BAD_OPTIONS = {
    "k < 2": (["--set", "k=1"], "k"),
    "m >= k": (["--set", "m=5"], "m"),
    "dt = 0": (["--dt", "0"], "dt"),
    "dt < 0": (["--dt", "-0.001"], "dt"),
    "unknown metric": (["--metric", "foo"], "metric"),
    "unknown planner option": (["--set", "foo=1"], "foo"),
    "option of the wrong type": (["--set", "steps=abc"], "steps"),
    "not KEY=VALUE": (["--set", "k"], "KEY=VALUE"),
    "not a number": (["--dt", "abc"], "dt"),
    "max-nodes 0": (["--max-nodes", "0"], "max_nodes"),
}


@pytest.mark.parametrize("case", list(BAD_OPTIONS))
def test_plan_bad_option_exits_2(tmp_path, case):
    args, word = BAD_OPTIONS[case]
    out = tmp_path / "p.json"
    p = run_cli("plan", "-q", "--out", out, *args, cwd=tmp_path)
    line = assert_bad_input(p, out)
    assert word in line


def test_plan_out_folder_missing_exits_2(tmp_path):
    out = tmp_path / "nope" / "p.json"
    p = run_cli("plan", "-q", "--max-nodes", 50, "--out", out, cwd=tmp_path)
    assert "--out" in assert_bad_input(p, out, out.parent)
    png = tmp_path / "nope" / "p.png"
    p = run_cli("plan", "-q", "--max-nodes", 50, "--plot", png, cwd=tmp_path)
    assert "--plot" in assert_bad_input(p, png, png.parent)


def test_plan_missing_scenario_file_exits_2(tmp_path):
    p = run_cli("plan", tmp_path / "missing.yaml", "-q", cwd=tmp_path)
    assert "missing.yaml" in assert_bad_input(p)


BAD_PLANS = {
    "not JSON": "{ this is not json",
    "not a plan": json.dumps({"format": "something/else", "status": "solved"}),
    "a JSON list": "[1, 2, 3]",
    "plan without controls": json.dumps({"format": PLAN_FORMAT, "status": "solved"}),
    "plan with an empty scenario": json.dumps({
        "format": PLAN_FORMAT, "status": "solved", "scenario": {}, "integrator": "rk4",
        "dt": 0.005, "start_state": [0.0] * 6, "controls": []}),
}


@pytest.mark.parametrize("case", [*BAD_PLANS, "missing file"])
@pytest.mark.parametrize("command", ["plot", "view"])
def test_plot_and_view_bad_plan_file_exit_2(tmp_path, command, case):
    bad = tmp_path / "bad.json"
    if case != "missing file":
        bad.write_text(BAD_PLANS[case])
    if command == "plot":
        out = tmp_path / "figs"
        p = run_cli("plot", bad, "--out", out, cwd=tmp_path)
    else:
        out = tmp_path / "view.html"
        p = run_cli("view", bad, "--html", out, "--no-block", cwd=tmp_path)
    line = assert_bad_input(p, out)
    assert "bad.json" in line


# ----------------------------------------------------------------------------- no path: exit 1


def test_plan_without_a_path_exits_1_and_writes_a_failed_plan(tmp_path):
    out = tmp_path / "failed.json"
    p = run_cli("plan", "--max-nodes", 50, "-q", "--out", out, cwd=tmp_path)
    assert p.returncode == 1, (p.stdout, p.stderr)
    assert "Traceback" not in p.stderr
    assert p.stdout.startswith("failed")
    # exit 1 is "searched and found no path", not bad input: the plan file records it
    d = json.loads(out.read_text())
    assert d["format"] == PLAN_FORMAT and d["status"] == "failed"
    assert d["controls"] == [] and d["states"] == []
    assert d["stats"]["nodes"] >= 50 and d["stats"]["iterations"] > 0
    assert d["scenario"]["goal"]["end_effector"] == [0.3766, 0.1142]


# ----------------------------------------------------------------------------- dem, urdf


def test_dem_prints_table_3(tmp_path):
    p = run_cli("dem", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    rows = {}
    for line in p.stdout.splitlines():
        m = re.match(r"^(base|link2|link3)\s+([-\d.\s]+)$", line)
        if m:
            rows[m.group(1)] = [float(v) for v in m.group(2).split()]
    # Table 3 of the paper (m, I, W, l_c), which prints W_3 and l_c3 rounded up
    table3 = {"base": [4.780, 0.0404, 0.100, 0.0], "link2": [2.410, 0.0182, 0.191, 0.096],
              "link3": [1.177, 0.0115, 0.201, 0.089]}
    assert set(rows) == set(table3)
    for body, expect in table3.items():
        assert rows[body] == pytest.approx(expect, abs=6e-4), body
    assert rows["link3"][2:] == [0.2005, 0.0885]  # W_3 = 0.20048, l_c3 = 0.08848


def test_urdf_writes_the_two_model_urdfs(tmp_path):
    out = tmp_path / "urdf"
    p = run_cli("urdf", "--out-dir", out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    files = sorted(out.iterdir())
    assert [f.name for f in files] == ["uarm_e_dem.urdf", "uarm_e_sm.urdf"]
    for f in files:
        assert f.read_bytes() == (models_dir() / f.name).read_bytes()
    assert sorted(Path(line).name for line in p.stdout.split()) == [f.name for f in files]


def test_urdf_out_dir_is_a_file_exits_2(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    assert_bad_input(run_cli("urdf", "--out-dir", f, cwd=tmp_path))
    assert f.read_text() == "x"


# ----------------------------------------------------------------------------- a solved plan

QUICK_BUDGET = 3000
#: seeds that solve the paper task within QUICK_BUDGET nodes (3: 663 nodes on an AMD EPYC;
#: the others in case another CPU's last-ulp differences change the search)
QUICK_SEEDS = (3, 1, 0)


@pytest.fixture(scope="module")
def quick_seed():
    """A seed that solves the paper task within a small budget, found with the API (the
    first of QUICK_SEEDS that does: usually one plan)."""
    tried = []
    for s in QUICK_SEEDS:
        r = plan(None, seed=s, options={"max_nodes": QUICK_BUDGET})
        tried.append((s, r.status, r.stats["nodes"]))
        if r.solved:
            return s, r
    pytest.fail(f"no seed solved the paper task within {QUICK_BUDGET} nodes: {tried}")


def test_plan_writes_a_solved_plan_and_its_figure(tmp_path, quick_seed):
    seed, api_result = quick_seed
    out, png = tmp_path / "p.json", tmp_path / "p.png"
    p = run_cli("plan", "--seed", seed, "--max-nodes", QUICK_BUDGET, "-q", "--out", out,
                "--plot", png, cwd=tmp_path)
    assert p.returncode == 0, (p.stdout, p.stderr)
    assert p.stdout.startswith("solved") and "DOP853 check passed" in p.stdout
    assert "Traceback" not in p.stderr
    d = json.loads(out.read_text())
    assert d["format"] == PLAN_FORMAT and d["status"] == "solved"
    assert d["seed"] == seed and d["controls"]
    assert len(d["states"]) == len(d["controls"])
    for key in ("scenario", "integrator", "dt", "start_state", "stats", "checks"):
        assert key in d
    # the file's controls, re-simulated here, end in its last state and inside the goal
    sc = load_scenario("paper_task")
    prop = BatchPropagator(sc.dem, dt=d["dt"], method=d["integrator"])
    x = np.array(d["start_state"])
    for c in d["controls"]:
        x = prop.propagate(x, np.array(c["tau"])[None], c["steps"])[0, -1]
    np.testing.assert_allclose(x, d["states"][-1], rtol=0, atol=1e-9)
    err = float(np.hypot(*(end_effector(sc.dem, x[:3]) - d["scenario"]["goal"]["end_effector"])))
    assert err == pytest.approx(d["checks"]["goal_error_m"], abs=1e-9)
    assert err <= d["scenario"]["goal"]["tolerance"]
    assert d["checks"]["continuous"]["ok"] is True
    # the command line and the API plan the same thing
    assert d["controls"] == [c.to_dict() for c in api_result.controls]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    # the plan file is good input for the other commands
    figs = tmp_path / "figs"
    p = run_cli("plot", out, "--out", figs, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert sorted(f.name for f in figs.iterdir()) == ["path.png", "timeseries.png", "trees.png"]
    html = tmp_path / "view.html"
    p = run_cli("view", out, "--html", html, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert html.stat().st_size > 10_000
