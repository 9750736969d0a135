"""Issue 21's smaller items, each with its test: words that count right, budgets that are
not overstated, the paper's row only under the paper's task, progress lines that name the
map (the CSV's shortest floats and docs/cli.md's defaults are in test_free_space.py and
test_cli_defaults.py; the README's Notebooks section here)."""

from __future__ import annotations

import logging
from pathlib import Path

from ffplanner.cli import main
from ffplanner.cli.support import plural
from ffplanner.planners.rrt import plan

ROOT = Path(__file__).resolve().parents[1]


def test_plural():
    assert [plural(k, "restart") for k in (0, 1, 2)] == ["0 restarts", "1 restart",
                                                         "2 restarts"]


def test_a_failed_search_says_when_its_last_iteration_went_past_the_budget():
    r = plan("narrow_passage", seed=0, options={"max_nodes": 60})
    assert r.status == "failed"
    nodes = r.stats["nodes"]
    assert nodes >= 60
    if nodes > 60:  # never "5001 nodes ... no path within 5000 nodes" without a word
        assert f"the budget of 60 nodes (the last iteration ended at {nodes})" in r.message
    else:
        assert "the budget of 60 nodes" in r.message and "last iteration" not in r.message


def test_bench_shows_the_papers_row_only_under_the_papers_task(capsys, caplog, tmp_path):
    with caplog.at_level(logging.INFO, logger="ffplanner"):
        assert main(["bench", "paper_task", "two_obstacles", "--trials", "1",
                     "--max-nodes", "300"]) == 0
    out = capsys.readouterr().out
    paper_part, other_part = out.split("two_obstacles: ", 1)
    assert "paper (Sec. 5)" in paper_part and "paper (Sec. 5)" not in other_part
    # off a terminal, the progress lines name the map they count
    lines = [r.getMessage() for r in caplog.records if "trials," in r.getMessage()]
    assert any(m.startswith("bench paper_task: ") for m in lines)
    assert any(m.startswith("bench two_obstacles: ") for m in lines)


def test_the_readme_and_docs_index_name_the_notebooks():
    notebooks = sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb"))
    assert notebooks
    readme = (ROOT / "README.md").read_text()
    index = (ROOT / "docs" / "index.md").read_text()
    assert "## Notebooks" in readme and "## Notebooks" in index
    for name in notebooks:
        assert name in readme and name in index, name
    # docs/index.md is the table of the docs: every page of docs/ is linked from it
    pages = sorted(p.name for p in (ROOT / "docs").glob("*.md") if p.name != "index.md")
    missing = [p for p in pages if f"]({p})" not in index]
    assert missing == []


def test_a_first_run_logs_only_our_lines(tmp_path):
    """matplotlib's "generated new fontManager" (its cache, built on a first run) is not
    ours to print; the command's own INFO lines stay."""
    import os
    import subprocess
    import sys

    from test_viewer import write_hand_plan

    plan_file = write_hand_plan(tmp_path / "plan.json")
    env = {**os.environ, "MPLCONFIGDIR": str(tmp_path / "mpl")}  # an empty font cache
    p = subprocess.run([sys.executable, "-m", "ffplanner.cli", "plot", str(plan_file),
                        "--out", str(tmp_path / "figs")], capture_output=True, text=True,
                       env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "mpl").is_dir()  # matplotlib did build its cache here
    assert "font_manager" not in p.stderr and "matplotlib" not in p.stderr
    assert "INFO ffplanner" in p.stderr  # "wrote .../trees.png"
