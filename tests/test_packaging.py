"""Packaging: every sub-package ships in a (non-editable) wheel, with the model data."""

from __future__ import annotations

import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent


def test_every_subpackage_is_listed():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(cfg["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for p in (ROOT / "ffplanner").rglob("__init__.py")}
    missing = sorted(found - listed)
    assert not missing, f"sub-packages missing from pyproject [tool.setuptools] packages: {missing}"
    assert cfg["package-dir"]["ffplanner._data"] == "models"
    assert {"ffplanner._data", "ffplanner._data.scenarios"} <= listed


def test_the_planner_does_not_load_coal_until_it_is_used():
    """Coal is a cross-check: importing the planner must not load it."""
    import subprocess

    code = ("import sys, ffplanner.planners.rrt, ffplanner.collision as c; "
            "assert 'coal' not in sys.modules, 'coal loaded by the planner import'; "
            "c.coal_collide; assert 'coal' in sys.modules")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=str(ROOT))
    assert out.returncode == 0, out.stderr
