"""The documentation stands alone and follows the code: docs/ pages exist and link to
files that exist, options.md is the generated one, cli.md names every command and option,
the README's commands parse, and .gitignore covers what they write."""

from __future__ import annotations

import argparse
import dataclasses
import re
import shlex
from pathlib import Path

import pytest

from ffplanner import cli
from ffplanner.cli.docs_options import _split_unit, option_docs, options_markdown
from ffplanner.planners.rrt import PlannerOptions

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = ["scenario-format.md", "model-format.md", "plan-format.md", "cli.md", "options.md",
         "design.md"]
README = (ROOT / "README.md").read_text()


def test_options_md_is_generated_from_the_dataclass():
    """``python -m ffplanner.cli.docs_options > docs/options.md`` has been run."""
    assert (DOCS / "options.md").read_text() == options_markdown(), \
        "docs/options.md is stale: python -m ffplanner.cli.docs_options > docs/options.md"


def test_every_option_has_its_default_and_a_meaning():
    docs = option_docs()
    fields = dataclasses.fields(PlannerOptions)
    assert [d.name for d in docs] == [f.name for f in fields]
    for d, f in zip(docs, fields):
        assert d.default == f.default and len(d.meaning) > 5, d
    by_name = {d.name: d for d in docs}
    assert (by_name["dt"].unit, by_name["dt"].meaning) == \
        ("s", "integration step (also the collision-check resolution)")
    assert by_name["max_speed"].unit == "rad/s" and by_name["clearance"].unit == "m"
    assert by_name["velocity_weight"].unit == "s"  # a trailing [s]
    assert by_name["k"].unit == ""
    # continuation comment lines are part of the meaning
    assert by_name["reset_patience"].meaning.endswith("(0: never)")


@pytest.mark.parametrize("comment, unit, meaning", [
    ("s, integration step", "s", "integration step"),
    ("m: restart if far", "m", "restart if far"),
    ("s between progress callbacks", "s", "s between progress callbacks"),
    ("weight of rates [s]", "s", "weight of rates"),
    ("discrete torques per joint", "", "discrete torques per joint"),
    ("steps per edge", "", "steps per edge"),  # "steps" is no unit
])
def test_unit_split(comment, unit, meaning):
    assert _split_unit(comment) == (unit, meaning)


def test_docs_pages_exist_and_their_links_resolve():
    for page in PAGES:
        assert (DOCS / page).is_file(), page
    for path in [ROOT / "README.md", *(DOCS / p for p in PAGES)]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
            if "://" not in target:
                assert (path.parent / target).exists(), f"{path.name}: {target}"


def test_user_facing_files_do_not_point_outside_the_project():
    files = [ROOT / "README.md", *DOCS.glob("*.md"), *(ROOT / "models").rglob("*.yaml")]
    for path in files:
        assert "DESIGN.md" not in path.read_text(), path


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def test_cli_md_names_every_command_and_option():
    text = (DOCS / "cli.md").read_text()
    for name, sub in _subparsers(cli.build_parser()).items():
        assert f"### `ffplanner {name}" in text, name
        for action in sub._actions:
            for flag in action.option_strings:
                if flag.startswith("--") and flag != "--help":
                    assert f"`{flag}" in text, f"docs/cli.md: ffplanner {name} {flag}"
    for status in ("| 0 |", "| 1 |", "| 2 |"):
        assert status in text


def _quick_start() -> list[str]:
    block = README.split("## Quick start", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    lines, joined = [], ""
    for line in block.splitlines():
        code = line.split("  #", 1)[0].rstrip() if "  #" in line else line.rstrip()
        if code.lstrip().startswith("#") or not code.strip():
            continue
        joined += " " + code.rstrip("\\").strip()
        if not code.endswith("\\"):
            lines.append(joined.strip())
            joined = ""
    return lines


def test_quick_start_activates_the_venv_and_every_command_parses():
    lines = _quick_start()
    assert lines[0] == "source .venv/bin/activate"
    assert "source .venv/bin/activate" in README.split("## Quick start")[0]
    parser = cli.build_parser()
    commands = [shlex.split(line) for line in lines[1:]]
    assert all(c[0] == "ffplanner" for c in commands)
    for argv in commands:
        if len(argv) == 1:  # bare ffplanner: the usage
            continue
        args = parser.parse_args(argv[1:])  # exits (fails the test) on a bad flag
        assert callable(args.func)
    used = {argv[1] for argv in commands if len(argv) > 1}
    assert {"plan", "check", "new", "bench", "plot", "view", "dem", "urdf"} <= used


def test_set_up_lines_are_the_ci_lines():
    """CI runs the README's second set-up line verbatim."""
    setup = README.split("```sh", 1)[1].split("```", 1)[0].strip().splitlines()
    assert len(setup) == 2
    assert setup[0].startswith("python3 -m venv .venv && .venv/bin/pip install -e . && ")
    assert setup[1] in (ROOT / ".ci" / "run").read_text().splitlines()


def _ignored(path: str, patterns: list[str]) -> bool:
    """Whether git would ignore ``path`` (relative to the project folder; a folder ends
    with ``/``) by ``patterns``, in the part of .gitignore's syntax this project uses:
    ``/anchored``, ``folder/`` and globs."""
    from fnmatch import fnmatch

    parts = Path(path).parts
    for pattern in patterns:
        components = parts[:1] if pattern.startswith("/") else parts
        for i, component in enumerate(components):
            if pattern.endswith("/") and i == len(parts) - 1 and not path.endswith("/"):
                continue  # a folder pattern never matches a file
            if fnmatch(component, pattern.strip("/")):
                return True
    return False


def test_gitignore_covers_what_the_readme_writes():
    patterns = [line.strip() for line in (ROOT / ".gitignore").read_text().splitlines()
                if line.strip() and not line.startswith("#")]
    written = set()
    for argv in (shlex.split(line) for line in _quick_start()):
        for flag, value in zip(argv, argv[1:]):
            if flag in ("--out", "--plot", "--html", "--db", "--ompl-log", "--out-dir"):
                written.add(value)
            if flag == "new":
                written.add(value)
    written |= {"plan.json", "plan.png", "play.html"}  # the first set-up line
    assert {"plan.json", "plan.png", "play.html", "figures/", "runs.sqlite", "out/",
            "mine.yaml"} <= written
    for path in written:
        assert _ignored(path, patterns), path
    for kept in ("ffplanner/cli.py", "docs/path.png", "models/scenarios/paper_task.yaml",
                 "figures.md", "benchmarks/results/plan.json"):
        assert not _ignored(kept, patterns), kept
