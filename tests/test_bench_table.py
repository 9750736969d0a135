"""The benchmark tables: readable in a 100-column terminal, the paper's row, the notes."""

from __future__ import annotations

import pytest

from ffplanner.bench.campaign import PLANNERS, format_table
from ffplanner.bench.tables import WIDTH, effort_table, outcome_table, table_notes


def _row(name: str, trials: int = 100, solved: int = 100, collided: int = 0, missed: int = 0,
         budget: dict | None = None) -> dict:
    """A stats row as campaign_stats makes it, with wide (worst-case) numbers."""
    ours = budget is None
    return {
        "planner": name, "trials": trials, "solved": solved, "success_rate": solved / trials,
        "nodes_mean": 12345.6 if solved else None, "nodes_median": 10000.0 if solved else None,
        "nodes_min": 1000 if solved else None, "nodes_max": 24999 if solved else None,
        "path_nodes_median": 120.0 if solved else None, "path_nodes_min": 10 if solved else None,
        "path_nodes_max": 999 if solved else None, "motion_s_median": 123.4 if solved else None,
        "time_s_median": 123.45, "time_s_p90": 999.99,
        "max_nodes": 25000 if ours else None, "time_budget": None if ours else 10.0,
        "solved_within": {"1": solved // 2, "2": max(solved - 1, 0), "5": solved, "10": solved},
        "collided": collided, "missed": missed,
    }


@pytest.fixture
def stats() -> dict:
    rows = {name: _row(name) for name in PLANNERS if name != "fixed-base"}
    rows["fixed-base"] = _row("fixed-base", solved=0, collided=81, missed=9, budget={})
    return rows


def test_every_line_fits_a_100_column_terminal(stats):
    """All eight planners, four time budgets, wide numbers: no line over 100 columns."""
    table = format_table(stats)
    assert max(len(line) for line in table.splitlines()) <= WIDTH
    outcome, effort = (block.splitlines() for block in table.split("\n\n")[:2])
    assert [line.split("|")[1].strip() for line in outcome[2:]] == \
        ["paper (Sec. 5)", *PLANNERS]
    assert [line.split("|")[1].strip() for line in effort[2:]] == ["paper (Sec. 5)", *PLANNERS]
    for lines in (outcome, effort):  # aligned: every line as long as the header
        assert {len(line) for line in lines} == {len(lines[0])}


def test_outcome_and_effort_cells(stats):
    outcome = outcome_table(stats).splitlines()
    header = [c.strip() for c in outcome[0].split("|")[1:-1]]
    assert header == ["planner", "budget", "trials", "solved", "≤1 s", "≤2 s", "≤5 s",
                      "≤10 s", "collided / missed"]
    paper = [c.strip() for c in outcome[2].split("|")[1:-1]]
    assert paper == ["paper (Sec. 5)", "25000 nodes", "100", "89", "—", "—", "—", "—", "—"]
    fixed = [c.strip() for c in outcome[-1].split("|")[1:-1]]
    assert fixed == ["fixed-base", "10 s", "100", "0", "0", "0", "0", "0", "81 / 9"]
    effort = effort_table(stats).splitlines()
    paper = [c.strip() for c in effort[2].split("|")[1:-1]]
    assert paper == ["paper (Sec. 5)", "3827", "—", "1604–16445", "—", "89–111", "—", "—",
                     "—"]


def test_fixed_base_note_explains_the_empty_row(stats):
    """90 paths collided or missed, 10 trials found no path at all: the note says both."""
    (note,) = table_notes(stats)
    assert "81 of its paths collided and 9 missed" in note
    assert "10 of 100 trials found no path at all" in note
    assert "No trial solved" in note
    assert note.split(":")[0] == "fixed-base"
    # every note is in the formatted output, wrapped to the width
    assert " ".join(format_table(stats).split()).endswith(" ".join(note.split()))


def test_no_note_without_a_fixed_base_row(stats):
    del stats["fixed-base"]
    assert table_notes(stats) == []
    stats["fixed-base"] = _row("fixed-base", solved=3, collided=97, budget={})
    (note,) = table_notes(stats)
    assert "no path at all" not in note and "No trial solved" not in note
