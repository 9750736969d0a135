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
