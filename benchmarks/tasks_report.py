"""BENCHMARKS.md's *random tasks* section from finished ``ffplanner bench`` results.

    ffplanner tasks --n 100 --seed 0 --out-dir benchmarks/tasks100/
    ffplanner bench benchmarks/tasks100/task_0[0-4]?.yaml --fly-through --trials 1 \
        --planner birrt rrt birrt-paper rrt-paper ompl-RRT ompl-KPIECE1 ompl-EST \
        --cpu-limit 5 --db benchmarks/results/tasks100.sqlite -q     # and task_0[5-9]?
    python benchmarks/tasks_report.py --db benchmarks/results/tasks100.sqlite \
        --write BENCHMARKS.md

Reads the stored trials (nothing runs) and pools them over the tasks: per planner, at
rest (the tasks' own goals, ``max_rate: 0.01``) and fly-through (``task_NNN-fly``), the
tasks solved, the median wall and CPU time, the median integration steps propagated (the
work unit shared with OMPL), OMPL's share of time in Python callbacks, and how the plans
end (final rate, goal error, certified clearance).  Two tables, each under 100 columns.
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import report_main  # noqa: E402

from ffplanner.bench.campaign import campaign_stats  # noqa: E402

BEGIN, END = "<!-- bench:tasks -->", "<!-- /bench:tasks -->"

#: the tables' row order (planners not listed follow, in the database's order)
ORDER = ("birrt", "rrt", "birrt-paper", "rrt-paper", "ompl-RRT", "ompl-KPIECE1", "ompl-EST")

COMMANDS = [
    "ffplanner tasks --n 100 --seed 0 --out-dir benchmarks/tasks100/",
    "P='birrt rrt birrt-paper rrt-paper ompl-RRT ompl-KPIECE1 ompl-EST'",
    "ffplanner bench benchmarks/tasks100/task_0[0-4]?.yaml --fly-through --trials 1 \\",
    "    --planner $P --cpu-limit 5 --db benchmarks/results/tasks100.sqlite -q &",
    "ffplanner bench benchmarks/tasks100/task_0[5-9]?.yaml --fly-through --trials 1 \\",
    "    --planner $P --cpu-limit 5 --db benchmarks/results/tasks100.sqlite -q",
    "python benchmarks/tasks_report.py --db benchmarks/results/tasks100.sqlite "
    "--write BENCHMARKS.md",
]


def _f(v, k: float = 1.0, d: int = 2) -> str:
    return "—" if v is None else f"{v * k:.{d}f}"


def _median(values: list[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def _groups(rows: list[dict]):
    """(goal, planner, its trials, campaign_stats of them), at rest first, then fly."""
    for goal, fly in (("rest", False), ("fly", True)):
        pooled = [r for r in rows if r["scenario"].endswith("-fly") == fly]
        rank = {name: i for i, name in enumerate(ORDER)}
        pooled.sort(key=lambda r: rank.get(r["planner"], len(ORDER)))
        for name, st in campaign_stats(pooled).items():
            yield goal, name, [r for r in pooled if r["planner"] == name], st


def _cap(rows: list[dict]) -> str:
    caps = {json.loads(r["options"] or "{}").get("cpu_limit") for r in rows}
    return ", ".join("none" if c is None else f"{c:g} s" for c in sorted(caps, key=str))


def section(rows: list[dict]) -> str:
    tasks = sorted({r["scenario"] for r in rows if not r["scenario"].endswith("-fly")})
    out = [BEGIN, "## Random tasks nobody tuned for (`ffplanner tasks`)", "",
           "Made by (from the repository root; the two halves ran side by side, one trial "
           "per core; one seed (0) per task and planner):", "", "```sh", *COMMANDS, "```", "",
           f"{len(tasks)} tasks, each solvable by construction (a verified rest-to-rest "
           "witness, 1-3 boxes 2 cm clear of it blocking the straight joint path); *rest*: "
           "the task's goal (`max_rate: 0.01`), *fly*: the same with `max_rate` dropped.  "
           f"Every trial has the same cap: {_cap(rows)} of process CPU time "
           "(`--cpu-limit`, load-independent: the machine was shared with other jobs, and "
           f"a trial's wall time was {_load(rows)} its CPU time); ours also the "
           "25,000-node budget (5 s, not 10 s: at 10 s the 1,400 trials would not have "
           "fitted in 80 minutes of two cores on the shared machine).  Medians over all "
           "trials (an unsolved one counts at its cap) except where *solved* says so; "
           "Msteps: millions of integration steps of "
           "one state (the unit of work shared with OMPL; RK4 at 5 ms for ours and OMPL's, "
           "explicit Euler at 1 ms for the `-paper` ones).", "",
           "| planner | goal | solved | CPU s med | CPU s med solved | wall s med "
           "| Msteps med |", "|---|---|---:|---:|---:|---:|---:|"]
    for goal, name, mine, st in _groups(rows):
        solved_cpu = _median([r["cpu_s"] for r in mine if r["status"] == "solved"])
        out.append(f"| `{name}` | {goal} | {st['solved']} / {st['trials']} | "
                   f"{_f(st['cpu_s_median'])} | {_f(solved_cpu)} | {_f(st['time_s_median'])} "
                   f"| {_f(st['steps_propagated_median'], 1e-6, 2)} |")
    out += ["", "How the solved plans end, and OMPL's time in our Python callbacks (share of "
            "its search's wall time, median over trials):", "",
            "| planner | goal | callback share | final rate med [rad/s] | goal err med [mm] "
            "| cert min [mm] |", "|---|---|---:|---:|---:|---:|"]
    for goal, name, _, st in _groups(rows):
        out.append(f"| `{name}` | {goal} | {_f(st['callback_share_median'])} | "
                   f"{_f(st['final_max_rate_median'], d=4)} | "
                   f"{_f(st['goal_error_m_median'], 1e3, 2)} | "
                   f"{_f(st['certified_clearance_m_min'], 1e3, 3)} |")
    out += ["", *_coverage(rows), "", *OMPL_NOTE, "", END]
    return "\n".join(out)


OMPL_NOTE = [
    "What differs for OMPL (`ompl-*`, the fair setup of docs/ompl-fair.md): its RRT and EST "
    "draw ONE random control per expansion where ours integrate 9 input sets and keep the "
    "best (OMPL 2.0.1's Python bindings give `SimpleDirectedControlSampler` no constructor "
    "and `DirectedControlSampler` no trampoline, so k cannot be raised; compare per step "
    "with the Msteps column, or the ablation's `one-input`); its propagator, validity check, "
    "goal and projection are our Python callbacks, one state at a time (the callback share), "
    "where ours integrate in compiled batches.  The same for both: the dynamics, integrator, "
    "dt, edge length, torque limits, rate bound, collision check, goal region (goal samples "
    "from our IK roots, goals checked along edges) and the verification of the solution.  "
    "`birrt-paper` / `rrt-paper` are the paper's Algorithms 2 / 1 as written "
    "(docs/paper-preset.md), none of our extras.",
]


def _load(rows: list[dict]) -> str:
    """The median and largest wall / CPU ratio of the trials, as words."""
    ratios = sorted(r["time_s"] / r["cpu_s"] for r in rows if r.get("cpu_s"))
    if not ratios:
        return "unknown x"
    return f"{statistics.median(ratios):.1f}x (median; up to {ratios[-1]:.1f}x)"


def _coverage(rows: list[dict]) -> list[str]:
    """Tasks no planner solved, and tasks only some planners solved, per goal."""
    lines = []
    for goal, fly in (("rest", False), ("fly", True)):
        by_task: dict[str, set[str]] = {}
        for r in rows:
            if r["scenario"].endswith("-fly") == fly:
                got = by_task.setdefault(r["scenario"], set())
                if r["status"] == "solved":
                    got.add(r["planner"])
        none = sorted(t for t, got in by_task.items() if not got)
        lines.append(f"- {goal}: {len(by_task) - len(none)} of {len(by_task)} tasks solved "
                     "by at least one planner; by none: " + (", ".join(none) or "—") + ".")
    ours = [f"{r['scenario']} `{r['planner']}` ({r['nodes']} nodes, {r['cpu_s']:.1f} s CPU)"
            for r in rows if r["planner"] in ("birrt", "rrt") and r["status"] != "solved"]
    lines.append("- unsolved by ours (nodes of the 25,000 budget, CPU time): "
                 + (", ".join(ours) or "none") + ".")
    return lines


def main(argv: list[str] | None = None) -> int:
    return report_main(__doc__, Path("benchmarks/results/tasks100.sqlite"), section, BEGIN,
                       END, argv)


if __name__ == "__main__":
    raise SystemExit(main())
