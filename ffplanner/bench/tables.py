"""The tables of a benchmark campaign (:func:`ffplanner.bench.campaign.campaign_stats`), in
Markdown.

Two tables that each fit a 100-column terminal (with all eight planners and up to four time
budgets): *outcomes* (budget, trials, solved, the trials solved within each time budget,
the fixed-base outcomes) and *effort* (nodes, path,
motion and planning time), then a legend and, when there is a fixed-base row without any
path, a note saying why.  Columns are padded so the Markdown reads as a table in a terminal.
"""

from __future__ import annotations

import textwrap
from typing import Any

__all__ = ["format_table", "outcome_table", "effort_table", "arrival_table", "work_table",
           "table_notes", "WIDTH"]

#: the terminal width the tables are made for (characters)
WIDTH = 100

_LEGEND = ("≤B s: trials solved within B seconds of planning; "
           "nodes: over solved trials (mean, median, min–max), both trees and restarts "
           "included; path: controls of the plan (median, min–max); motion s: its duration "
           "(median); time s: planning time over all trials (median, 90th percentile); rate: the "
           "largest DEM rate at the end [rad/s]; goal / att: final goal and base attitude "
           "errors; cert: the certified continuous-time clearance; cpu s: CPU time per trial "
           "(median); Msteps: integration steps of one state propagated by the search per trial "
           "(median, millions), the unit of work common to ours and OMPL's; callbacks: the "
           "share of an OMPL search's wall time spent in our Python callbacks (median).")

#: the paper's own figures (Section 5): 100 runs, 25,000-node budget, time not reported
PAPER: dict[str, Any] = {
    "planner": "paper (Sec. 5)", "trials": 100, "solved": 89, "success_rate": 0.89,
    "nodes_mean": 3827.0, "nodes_median": None, "nodes_min": 1604, "nodes_max": 16445,
    "path_nodes_median": None, "path_nodes_min": 89, "path_nodes_max": 111,
    "motion_s_median": None, "time_s_median": None, "time_s_p90": None,
    "max_nodes": 25000,
}



def _fmt(value: Any, digits: int = 0) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def _range(lo: Any, hi: Any) -> str:
    return "—" if lo is None else f"{lo}–{hi}"


def _outcomes(s: dict[str, Any]) -> str:
    """``collided / missed`` of a stats row, ``—`` when it has none of either."""
    collided, missed = s.get("collided") or 0, s.get("missed") or 0
    return "—" if not (collided or missed) else f"{collided} / {missed}"


def _budget(s: dict[str, Any]) -> str:
    if s.get("max_nodes") is not None:
        return f"{s['max_nodes']} nodes"
    if s.get("time_budget") is not None:
        return f"{s['time_budget']:g} s"
    return "—"


def _markdown(header: list[str], rows: list[list[str]], right: set[int]) -> str:
    """A Markdown table padded to its column widths (columns in ``right`` right-aligned)."""
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]

    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.rjust(w) if i in right else c.ljust(w)
                                 for i, (c, w) in enumerate(zip(cells, widths))) + " |"

    rule = "|" + "|".join("-" * (w + 1) + ":" if i in right else "-" * (w + 2)
                          for i, w in enumerate(widths)) + "|"
    return "\n".join([line(header), rule, *(line(r) for r in rows)])


def _rows(stats: dict[str, dict[str, Any]], include_paper: bool) -> list[dict[str, Any]]:
    return ([PAPER] if include_paper else []) + list(stats.values())


def outcome_table(stats: dict[str, dict[str, Any]], include_paper: bool = True) -> str:
    """Budget, trials, solved, *solved ≤ B s* for each counted budget, collided / missed
    (counts of trials)."""
    rows = _rows(stats, include_paper)
    budgets = list(next(iter(stats.values()), {}).get("solved_within") or {})
    header = (["planner", "budget", "trials", "solved"] + [f"≤{b} s" for b in budgets]
              + ["collided / missed"])
    body = []
    for s in rows:
        within = [(s.get("solved_within") or {}).get(b) for b in budgets]
        body.append([str(s["planner"]), _budget(s), str(s["trials"]), str(s["solved"])]
                    + ["—" if n is None else str(n) for n in within] + [_outcomes(s)])
    return _markdown(header, body, right=set(range(2, len(header))))


def effort_table(stats: dict[str, dict[str, Any]], include_paper: bool = True) -> str:
    """Nodes (mean, median, min–max), path (median, min–max), motion and planning time."""
    header = ["planner", "nodes mean", "median", "min–max", "path", "min–max", "motion s",
              "time s", "p90 s"]
    body = [[str(s["planner"]), _fmt(s["nodes_mean"]), _fmt(s["nodes_median"]),
             _range(s["nodes_min"], s["nodes_max"]), _fmt(s["path_nodes_median"]),
             _range(s["path_nodes_min"], s["path_nodes_max"]), _fmt(s["motion_s_median"], 1),
             _fmt(s["time_s_median"], 2), _fmt(s["time_s_p90"], 2)]
            for s in _rows(stats, include_paper)]
    return _markdown(header, body, right=set(range(1, len(header))))


def arrival_table(stats: dict[str, dict[str, Any]]) -> str:
    """How the solved plans end (medians over solved trials): final largest rate [rad/s]
    (median and max), goal error [mm], base attitude error [mrad], certified clearance [mm]
    (median and min), and the median CPU time per trial [s]."""
    header = ["planner", "rate med", "rate max", "goal mm", "att mrad", "cert mm", "cert min",
              "cpu s"]

    def scaled(v: Any, k: float, digits: int) -> str:
        return "—" if v is None else f"{v * k:.{digits}f}"

    body = [[str(s["planner"]), scaled(s.get("final_max_rate_median"), 1, 4),
             scaled(s.get("final_max_rate_max"), 1, 4), scaled(s.get("goal_error_m_median"),
                                                                1e3, 2),
             scaled(s.get("attitude_error_rad_median"), 1e3, 1),
             scaled(s.get("certified_clearance_m_median"), 1e3, 2),
             scaled(s.get("certified_clearance_m_min"), 1e3, 2),
             _fmt(s.get("cpu_s_median"), 2)] for s in stats.values()]
    return _markdown(header, body, right=set(range(1, len(header))))


def work_table(stats: dict[str, dict[str, Any]]) -> str:
    """The work per trial (medians over all trials): wall and CPU time [s], integration
    steps propagated [millions] and, for OMPL, the share of time in Python callbacks."""
    header = ["planner", "time s", "cpu s", "Msteps", "callbacks"]

    def share(v: Any) -> str:
        return "—" if v is None else f"{100 * v:.0f} %"

    body = [[str(s["planner"]), _fmt(s.get("time_s_median"), 2), _fmt(s.get("cpu_s_median"), 2),
             "—" if s.get("steps_propagated_median") is None
             else f"{s['steps_propagated_median'] / 1e6:.2f}",
             share(s.get("callback_share_median"))] for s in stats.values()]
    return _markdown(header, body, right=set(range(1, len(header))))


def table_notes(stats: dict[str, dict[str, Any]]) -> list[str]:
    """Notes under the tables: what a fixed-base row's outcomes mean, and why it has no path
    figures when none of its trials solved the task."""
    notes = []
    for s in stats.values():
        if not str(s["planner"]).startswith("fixed-base"):
            continue
        collided, missed = s.get("collided") or 0, s.get("missed") or 0
        none = s["trials"] - s["solved"] - collided - missed
        words = [f"{s['planner']}: OMPL's RRTConnect plans in joint space with the base held "
                 f"fixed at its start attitude ({_budget(s)} per trial), then the joint path is "
                 "executed on the free-floating arm, whose base turns as the arm moves."]
        if collided or missed:
            words.append(f"Executed, {collided} of its paths collided and {missed} missed the "
                         "goal (collided / missed).")
        if none > 0:
            words.append(f"{none} of {s['trials']} trials found no path at all, not even for "
                         "the fixed base (there may be none: the obstacles can block every "
                         "fixed-base route to the goal configurations).")
        if s["solved"] == 0:
            words.append("No trial solved the task, hence no node, path or motion figures.")
        notes.append(" ".join(words))
    return notes


def format_table(stats: dict[str, dict[str, Any]], include_paper: bool = True) -> str:
    """The campaign's tables (the paper's own row first), legend and notes, as Markdown."""
    parts = [outcome_table(stats, include_paper), "", effort_table(stats, include_paper), "",
             arrival_table(stats), "", work_table(stats), "", *textwrap.wrap(_LEGEND, WIDTH)]
    for note in table_notes(stats):
        parts += ["", *textwrap.wrap(note, WIDTH)]
    return "\n".join(parts)
