"""The public API: ``__all__`` complete and importable, a light import, and docs/api.md's
examples run as they are (small node budgets)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import ffplanner

ROOT = Path(__file__).resolve().parents[1]


def test_every_name_of_all_resolves_and_matches_the_command_line():
    for name in ffplanner.__all__:
        assert getattr(ffplanner, name) is not None, name
    for command in ("plan", "verify", "refine", "track", "load_model", "load_scenario"):
        assert callable(getattr(ffplanner, command))
    assert {"Plan", "Budget", "PlannerOptions", "default_parts", "Verdict"} <= set(
        ffplanner.__all__)
    assert not hasattr(ffplanner, "execute") and not hasattr(ffplanner, "solve")
    with pytest.raises(AttributeError):
        _ = ffplanner.no_such_name


def test_import_is_light():
    """``import ffplanner`` loads no planner, collision, numba or scipy module."""
    code = ("import sys, time; t = time.process_time(); import ffplanner; "
            "print(time.process_time() - t); "
            "print(sorted(m for m in sys.modules if m.startswith(('numba', 'scipy', "
            "'ffplanner.planners', 'ffplanner.collision', 'matplotlib'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert float(out[0]) < 0.5
    assert out[1] == "[]"


def _blocks() -> list[str]:
    text = (ROOT / "docs" / "api.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_api_page_runs(tmp_path, capsys):
    """Every ```python block of docs/api.md, in order, in one namespace (as a reader
    pastes them), in a scratch directory."""
    blocks = _blocks()
    assert len(blocks) >= 3
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        env: dict = {}
        for code in blocks:
            exec(compile(code, "docs/api.md", "exec"), env)
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "valid {" in out and "INVALID: " in out and "tracked: True" in out
    assert (tmp_path / "plan.json").is_file()


def test_all_names_every_lazy_name():
    from ffplanner import _LAZY

    assert set(_LAZY) <= set(ffplanner.__all__)
