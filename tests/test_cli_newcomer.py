"""A newcomer's first hour (issue 15): usage, version, one-line errors that say what to do,
``ffplanner check`` and ``ffplanner new``, the compile notice and the progress line."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import ffplanner
from ffplanner import cli
from ffplanner.cli.support import PlanProgress, compile_notice, planner_overrides
from ffplanner.errors import InputError
from ffplanner.model.loading import BUILTIN_MODELS, MODEL_NAMES, builtin_model_path
from ffplanner.problem.scenario import BUILTIN_SCENARIOS, load_scenario

ROOT = Path(__file__).resolve().parents[1]
PAPER_TASK = (ROOT / "models" / "scenarios" / "paper_task.yaml").read_text()


def run_cli(*args, cwd: Path) -> subprocess.CompletedProcess:
    """``ffplanner ARGS`` in a new process, on this checkout's package."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    return subprocess.run([sys.executable, "-m", "ffplanner.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300, env=env)


def one_error_line(rc: int, err: str, out: str = "") -> str:
    """Exit 2, one line on stderr (no traceback), nothing on stdout: that line."""
    assert rc == 2, (rc, out, err)
    assert "Traceback" not in err and out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ffplanner") and "error" in lines[0]
    return lines[0]


def error_line(capsys, *args) -> str:
    """The one error line of ``ffplanner ARGS`` (in this process), which must exit 2."""
    rc, out, err = main(capsys, *args)
    return one_error_line(rc, err, out)


def main(capsys, *args) -> tuple[int, str, str]:
    """``ffplanner ARGS`` in this process: (exit status, stdout, stderr)."""
    try:
        rc = cli.main([str(a) for a in args])
    except SystemExit as exc:  # argparse
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


# ----------------------------------------------------------------------------- usage, version


def test_bare_ffplanner_prints_the_help_and_exits_0(tmp_path):
    """What a user typing ``ffplanner`` asked for: the commands, on stdout (pipe it to a
    pager), status 0 -- as ``ffplanner -h``."""
    p = run_cli(cwd=tmp_path)
    assert p.returncode == 0 and p.stderr == "" and "Traceback" not in p.stdout
    assert p.stdout.startswith("usage: ffplanner")
    for command in ("plan", "check", "new", "bench", "dem", "urdf", "plot", "view"):
        assert re.search(rf"^\s+{command}\s+\S", p.stdout, re.M), command
    # the help names the built-ins
    assert all(name in " ".join(p.stdout.split()) for name in (*MODEL_NAMES, *BUILTIN_SCENARIOS))
    assert p.stdout == run_cli("-h", cwd=tmp_path).stdout


def test_version_is_the_package_version(tmp_path):
    p = run_cli("--version", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    (version,) = re.findall(r'^version = "(.+)"$', (ROOT / "pyproject.toml").read_text(), re.M)
    assert p.stdout.strip() == f"ffplanner {version}" == f"ffplanner {ffplanner.__version__}"


# ----------------------------------------------------------------------------- one-line errors


@pytest.mark.parametrize("args, flag", [
    (["plan", "--seed", "-1"], "--seed"),
    (["plan", "--seed", "1.5"], "--seed"),
    (["check", "paper_task", "--seed", "-3"], "--seed"),
    (["bench", "--trials", "1", "--seed0", "-1"], "--seed0"),
])
def test_a_negative_or_fractional_seed_is_bad_input(capsys, args, flag):
    assert f"argument {flag}: must be an integer" in error_line(capsys, *args)


def test_a_binary_or_non_utf8_file_is_one_line_naming_it(tmp_path):
    """The real command (no traceback from the decoder): scenario files, and a model file
    that a scenario refers to."""
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"model: uarm-e\n\x00\x01\x02\xff\xfe")
    latin1 = tmp_path / "latin1.yaml"
    latin1.write_bytes(PAPER_TASK.encode() + "# café, façade\n".encode("latin-1"))
    model_ref = tmp_path / "uses_binary_model.yaml"
    model_ref.write_text(PAPER_TASK.replace("model: uarm-e", "model: binary.yaml"))
    out = tmp_path / "p.json"
    for scen, named, words in ((binary, binary, "binary file"),
                               (latin1, latin1, "not a UTF-8 text file (byte 0xe9"),
                               (model_ref, binary, "binary file")):
        p = run_cli("plan", scen, "-q", "--out", out, cwd=tmp_path)
        line = one_error_line(p.returncode, p.stderr, p.stdout)
        assert str(named) in line and words in line, line
        assert not out.exists()
    p = run_cli("dem", binary, cwd=tmp_path)
    assert str(binary) in one_error_line(p.returncode, p.stderr, p.stdout)


@pytest.mark.parametrize("command", ["plot", "view"])
def test_a_binary_plan_file_is_one_line_naming_it(capsys, tmp_path, command):
    bad = tmp_path / "plan.json"
    bad.write_bytes(b'{"format": "ffplanner.plan/1", "status": "\xd2\xff"}')
    out = tmp_path / "out.html"
    args = ["--html", out] if command == "view" else ["--out", tmp_path / "figs"]
    line = error_line(capsys, command, bad, *args)
    assert str(bad) in line and "not a UTF-8 text file" in line
    assert not out.exists() and not (tmp_path / "figs").exists()


def test_a_set_typo_blames_set_and_suggests_the_option(capsys, tmp_path):
    line = error_line(capsys, "plan", "-q", "--set", "goal_bais=0.1")
    assert line == ("ffplanner: error: --set: goal_bais: unknown planner option; did you mean "
                    "'goal_bias'? (every option: docs/options.md)")
    # a bad value given with --set blames --set too, not the scenario file
    line = error_line(capsys, "plan", "-q", "--set", "k=1")
    assert line.startswith("ffplanner: error: --set: k:") and "paper_task" not in line


def test_a_typo_in_the_scenario_planner_block_blames_the_file(capsys, tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text(PAPER_TASK + "planner: {max_node: 100}\n")
    line = error_line(capsys, "check", scen)
    assert f"{scen}: planner: max_node: unknown planner option; did you mean 'max_nodes'?" \
        in line


def test_layers_validate_on_their_own():
    """Scenario block, then --set, then the flags: m < k holds with the scenario's k = 7."""
    sc = load_scenario("paper_task")
    sc = type(sc)(**{**sc.__dict__, "planner": {"k": 7}})
    overrides, opts = planner_overrides(sc, ["m=6", "clearance=0.01"], {"dt": 0.01,
                                                                        "metric": None})
    assert overrides == {"m": 6, "clearance": 0.01, "dt": 0.01}
    assert (opts.k, opts.m, opts.clearance, opts.dt) == (7, 6, 0.01, 0.01)
    with pytest.raises(InputError, match=r"^command line: dt: must be finite and > 0"):
        planner_overrides(sc, [], {"dt": -1.0})
    with pytest.raises(InputError, match=r"^--set: m: must satisfy 1 <= m < k"):
        planner_overrides(sc, ["m=7"], {})


@pytest.mark.parametrize("args, kind, names", [
    (["plan", "-q", "paper_tsk"], "scenario", BUILTIN_SCENARIOS),
    (["check", "narow_passage"], "scenario", BUILTIN_SCENARIOS),
    (["dem", "uarm"], "model", MODEL_NAMES),
    (["urdf", "uarm-f", "--out-dir", "."], "model", MODEL_NAMES),
])
def test_a_mistyped_builtin_name_lists_the_builtins(capsys, tmp_path, monkeypatch, args,
                                                    kind, names):
    monkeypatch.chdir(tmp_path)
    line = error_line(capsys, *args)
    assert f"not a built-in {kind} (built-in {kind}s: {', '.join(names)}); did you mean" in line
    assert list(tmp_path.iterdir()) == []


def test_a_mistyped_model_in_a_scenario_lists_the_builtin_models(capsys, tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text(PAPER_TASK.replace("model: uarm-e", "model: uarm_ee"))
    line = error_line(capsys, "check", scen)
    assert f"{scen}: model:" in line and f"(built-in models: {', '.join(MODEL_NAMES)})" in line


def test_model_names_cover_every_builtin_model_file_once():
    assert sorted({builtin_model_path(n) for n in MODEL_NAMES}) == \
        sorted({builtin_model_path(n) for n in BUILTIN_MODELS})
    assert len(MODEL_NAMES) == len(set(BUILTIN_MODELS.values()))


# ----------------------------------------------------------------------------- check


def test_check_summarises_a_valid_scenario(capsys):
    rc, out, err = main(capsys, "check", "paper_task_attitude", "--set", "clearance=0.02")
    assert rc == 0, err
    lines = out.splitlines()
    assert lines[0].endswith("paper_task_attitude.yaml): valid, ready to plan")
    text = " ".join(out.split())
    assert "uarm-e: base + 2 links" in text
    assert "q = [0, 1.2, 0.6] rad at rest: valid, 0.039 m from the nearest obstacle" in text
    assert ("end-effector within 0.01 m of [0.3766, 0.1142] m, at rest (every rate <= 0.01 "
            "rad/s), base attitude 1.55 +- 0.05 rad") in text
    assert "4 collision-free inverse-kinematics solutions" in text
    assert "not default: clearance=0.02" in text


def test_check_agrees_with_plan_on_bad_scenarios(capsys, tmp_path):
    """The checks ``plan`` makes before it searches, made by ``check``: same one line."""
    from test_cli import BAD_SCENARIOS

    for case, (text, word) in BAD_SCENARIOS.items():
        scen = tmp_path / f"{case.replace(' ', '_')}.yaml"
        scen.write_text(text)
        check = error_line(capsys, "check", scen)
        plan = error_line(capsys, "plan", "-q", "--max-nodes", "50",
                                                scen)
        assert check == plan and word in check and str(scen) in check, case


def test_check_clearance_too_large_for_the_start(capsys):
    line = error_line(capsys, "check", "paper_task", "--set",
                                            "clearance=0.05")
    assert "start.q" in line and "clearance margin of 50 mm" in line
    assert "short by" in line and "--set clearance=0.032 or less" in line


# ----------------------------------------------------------------------------- new


@pytest.mark.parametrize("origin", BUILTIN_SCENARIOS)
def test_new_writes_a_commented_copy_that_loads_anywhere(capsys, tmp_path, origin):
    path = tmp_path / "deep" / "mine.yaml"
    path.parent.mkdir()
    rc, out, err = main(capsys, "new", path, "--from", origin)
    assert rc == 0, err
    assert str(path) in out
    text = path.read_text()
    comments = [line for line in text.splitlines() if line.lstrip().startswith("#")]
    assert len(comments) > 20
    for field in ("model:", "start:", "goal:", "obstacles:", "planner:", "max_rate",
                  "base_attitude", "attitude_tolerance", "q_tolerance", "box:", "polygon:"):
        assert field in text, field
    assert "DESIGN.md" not in text
    copy, original = load_scenario(path), load_scenario(origin)
    assert copy.name == "mine" and copy.model_ref == original.model_ref
    assert copy.model.to_dict() == original.model.to_dict()
    assert copy.goal.to_dict() == original.goal.to_dict()
    np.testing.assert_array_equal(copy.start_state, original.start_state)
    assert len(copy.obstacles) == len(original.obstacles)
    for a, b in zip(copy.obstacles, original.obstacles):
        np.testing.assert_allclose(a.polygon, b.polygon, atol=1e-15)
    assert copy.planner == original.planner


def test_new_from_a_file_with_a_relative_model_path(capsys, tmp_path):
    """A scenario whose model is a file next to it: the copy elsewhere still finds it."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "arm.yaml").write_text(builtin_model_path("uarm-e").read_text())
    (src / "task.yaml").write_text(PAPER_TASK.replace("model: uarm-e", "model: arm.yaml")
                                   + "planner: {k: 7, m: 4}\n")
    dest = tmp_path / "elsewhere" / "copy.yaml"
    dest.parent.mkdir()
    rc, _, err = main(capsys, "new", dest, "--from", src / "task.yaml")
    assert rc == 0, err
    data = yaml.safe_load(dest.read_text())
    assert Path(data["model"]).is_absolute() and data["planner"] == {"k": 7, "m": 4}
    assert load_scenario(dest).model.to_dict() == load_scenario("paper_task").model.to_dict()


def test_new_writes_an_inline_model_out_in_full(capsys, tmp_path):
    """An inline model named like a built-in but heavier stays itself (not the built-in)."""
    model = load_scenario("paper_task").model.to_dict()
    model["bodies"][0]["mass"] = 9.0
    src = tmp_path / "inline.yaml"
    src.write_text(yaml.safe_dump({**yaml.safe_load(PAPER_TASK), "model": model}))
    dest = tmp_path / "copy.yaml"
    rc, _, err = main(capsys, "new", dest, "--from", src)
    assert rc == 0, err
    copy = load_scenario(dest)
    assert copy.model.name == "uarm-e" and copy.model.bodies[0].mass == 9.0
    assert copy.model.to_dict() == load_scenario(src).model.to_dict()


def test_new_never_overwrites(capsys, tmp_path):
    path = tmp_path / "taken.yaml"
    path.write_text("mine\n")
    line = error_line(capsys, "new", path)
    assert str(path) in line and "not overwritten" in line
    assert path.read_text() == "mine\n"
    missing = tmp_path / "no" / "such" / "folder.yaml"
    error_line(capsys, "new", missing)
    assert not missing.parent.exists()


# ----------------------------------------------------------------------------- compile, progress

KERNEL = """
import numba

@numba.njit(cache=True)
def twice(x):
    return 2 * x
"""


def test_compile_notice_only_while_the_cache_is_cold(tmp_path):
    """A cached kernel in a fresh module: cold (notice) until compiled once, then warm, in
    this process and in a new one (numba's cache next to the module)."""
    (tmp_path / "tinykernel.py").write_text(KERNEL)
    script = f"""
import io, sys
sys.path.insert(0, {str(tmp_path)!r})
from ffplanner.cli.support import compile_notice
from tinykernel import twice
s = io.StringIO()
before = compile_notice(stream=s, kernels={{"twice": twice}})
twice(3.0)
after = compile_notice(stream=io.StringIO(), kernels={{"twice": twice}})
print(before, after, s.getvalue().strip())
"""
    runs = [subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True,
                           text=True, timeout=120,
                           env={**os.environ, "PYTHONPATH": str(ROOT)}) for _ in range(2)]
    for r in runs:
        assert r.returncode == 0, r.stderr
    assert runs[0].stdout.split(" ", 2) == \
        ["True", "False", "ffplanner: compiling the numba kernels (first run only, about 20 "
         "s) ...\n"]
    assert runs[1].stdout.strip() == "False False"
    assert not compile_notice(enabled=False, stream=io.StringIO())


def test_every_numba_kernel_of_the_package_is_cached():
    """Each compiled kernel writes numba's on-disk cache (cache=True): no 20 s compile on
    every run."""
    import importlib
    import pkgutil

    from numba.core.registry import CPUDispatcher

    kernels = {}
    for mod in pkgutil.walk_packages(ffplanner.__path__, "ffplanner."):
        if mod.name.endswith("__main__"):
            continue
        module = importlib.import_module(mod.name)
        for name, obj in vars(module).items():
            if isinstance(obj, CPUDispatcher) and obj.__module__ == mod.name:
                kernels[f"{mod.name}.{name}"] = obj
    assert "ffplanner.core.integrators._propagate" in kernels
    assert "ffplanner.collision.world._world_kernel" in kernels
    assert len(kernels) >= 8
    uncached = [k for k, d in kernels.items() if type(d._cache).__name__ != "FunctionCache"]
    assert uncached == []


def test_progress_line_off_a_terminal():
    s = io.StringIO()
    p = PlanProgress(25000, stream=s, tty=False)
    p({"nodes": 1000, "iterations": 900, "restarts": 0, "best_goal_m": 0.2, "elapsed_s": 1.0})
    p({"nodes": 6000, "iterations": 5000, "restarts": 1, "best_goal_m": 0.05,
       "elapsed_s": 3.0})
    first, second = s.getvalue().splitlines()
    # the node rate is unknown at the first report: no bound, not "?"
    assert "1000 nodes (4 % of 25000)" in first and "left" not in first and "?" not in first
    assert "0 restarts" in first
    # 5000 nodes in 2 s since the first report: 19000 left take at most 7.6 s
    assert "6000 nodes (24 % of 25000)" in second and "at most 8 s left" in second
    assert "1 restart " in second and "closest to goal 0.050 m" in second
    p.close()
    assert s.getvalue().count("\n") == 2  # nothing to end off a terminal


def test_long_times_left_read_in_minutes_and_hours():
    s = io.StringIO()
    p = PlanProgress(10_000_000, stream=s, tty=False)
    p({"nodes": 100, "iterations": 90, "restarts": 2, "best_goal_m": 0.3, "elapsed_s": 1.0})
    p({"nodes": 2100, "iterations": 1800, "restarts": 2, "best_goal_m": 0.3, "elapsed_s": 2.0})
    # 9,997,900 nodes at 2000 nodes/s: 4999 s
    assert s.getvalue().splitlines()[1].endswith("at most 1 h 23 min left")


def test_progress_bar_on_a_terminal_and_the_time_limit():
    s = io.StringIO()
    p = PlanProgress(1000, stream=s, tty=True, time_limit=4.0)
    p({"nodes": 100, "iterations": 90, "restarts": 0, "best_goal_m": 0.3, "elapsed_s": 1.0})
    p({"nodes": 200, "iterations": 180, "restarts": 0, "best_goal_m": 0.1, "elapsed_s": 2.0})
    text = s.getvalue()
    assert "\n" not in text and text.count("\r") == 2
    last = text.split("\r")[-1]
    # 800 nodes at 100 nodes/s would take 8 s, but the time limit leaves 2 s
    assert last.startswith("[###.............]  20 % of 1000 nodes, 2 s, at most 2 s left")
    p.close()
    assert s.getvalue().endswith("\r\x1b[K") and "\n" not in s.getvalue()
