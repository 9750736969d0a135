"""docs/cli.md against the parser: every default the page states for an option is the one
``ffplanner COMMAND -h`` states (and the one the code uses, where the parser has it)."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from ffplanner import cli

CLI_MD = (Path(__file__).resolve().parents[1] / "docs" / "cli.md").read_text()
_DEFAULT = re.compile(r"\(default:? ([^;()]+?)\)|default:? ([-+0-9.e]+)")


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def _section(name: str) -> str:
    start = CLI_MD.index(f"### `ffplanner {name}")
    end = CLI_MD.find("\n### ", start + 1)
    return CLI_MD[start:end if end > 0 else None]


def _default(text: str) -> str | None:
    m = _DEFAULT.search(text or "")
    if m is None:
        return None
    value = (m.group(1) or m.group(2)).strip().strip("`").rstrip(".")
    return value.split()[0].strip("`,") if value[:1].isdigit() or value[:1] in "-+." else value


def _numbers_equal(a: str, b: str) -> bool:
    try:
        return float(a) == float(b)
    except ValueError:
        return a.split()[0] == b.split()[0]


def _rows():
    for name, sub in _subparsers(cli.build_parser()).items():
        section = _section(name)
        for action in sub._actions:
            for flag in action.option_strings:
                if not flag.startswith("--") or flag == "--help":
                    continue
                row = next((line for line in section.splitlines()
                            if line.startswith(f"| `{flag}")), None)
                if row is not None:
                    yield name, flag, action, row


ROWS = list(_rows())


def test_the_rows_are_found():
    assert len(ROWS) > 40
    assert any(flag == "--step" and name == "refine" for name, flag, _, _ in ROWS)


@pytest.mark.parametrize("name,flag,action,row", ROWS,
                         ids=[f"{n} {f}" for n, f, _, _ in ROWS])
def test_docs_state_the_parsers_default(name, flag, action, row):
    doc = _default(row.split("|")[2])
    helped = _default(action.help)
    if doc is None:
        return
    if helped is not None:
        assert _numbers_equal(doc, helped), (f"docs/cli.md says {flag} default {doc!r}, "
                                             f"-h says {helped!r}")
    if isinstance(action.default, (int, float)) and not isinstance(action.default, bool) \
            and doc[:1].isdigit():
        assert float(doc) == float(action.default), (flag, doc, action.default)


def test_refine_defaults_are_the_optimisers():
    """``refine -h`` and docs/cli.md state the optimiser's own defaults."""
    from ffplanner.trajopt.solver import RefineOptions

    helps = {f: a.help for n, f, a, _ in ROWS if n == "refine"}
    assert _default(helps["--step"]) == f"{RefineOptions.step:g}"
    assert _default(helps["--margin"]) == f"{RefineOptions.margin:g}"
