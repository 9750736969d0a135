"""BENCHMARKS.md's *random tasks* section from finished ``ffplanner bench`` results.

    ffplanner tasks --n 20 --seed 0 --out-dir tasks/
    ffplanner bench tasks/task_0*.yaml --fly-through --trials 1 --planner birrt rrt \
        --time-limit 30 --workers 2 --db benchmarks/results/tasks.sqlite -q > /dev/null
    python benchmarks/tasks_report.py --db benchmarks/results/tasks.sqlite \
        --write BENCHMARKS.md

Reads the stored trials (nothing runs) and pools them over the tasks: per planner, at
rest (the tasks' own goals, ``max_rate: 0.01``) and fly-through (``task_NNN-fly``), the
tasks solved, the median planning and CPU time, the nodes, and how the plans end.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import report_main  # noqa: E402

from ffplanner.bench import campaign_stats  # noqa: E402

BEGIN, END = "<!-- bench:tasks -->", "<!-- /bench:tasks -->"


def section(rows: list[dict]) -> str:
    tasks = sorted({r["scenario"] for r in rows if not r["scenario"].endswith("-fly")})
    out = [BEGIN, "## Random tasks nobody tuned for (`ffplanner tasks`)", "",
           "Made by (from the repository root; 2 trials at a time, node budget 25,000 and a "
           "30 s wall-clock cap per trial; one seed per task):", "", "```sh",
           "ffplanner tasks --n 20 --seed 0 --out-dir tasks/",
           "ffplanner bench tasks/task_0*.yaml --fly-through --trials 1 --planner birrt rrt \\",
           "    --time-limit 30 --workers 2 --db benchmarks/results/tasks.sqlite -q",
           "python benchmarks/tasks_report.py --db benchmarks/results/tasks.sqlite "
           "--write BENCHMARKS.md", "```", "",
           f"{len(tasks)} tasks, each solvable by construction (a verified rest-to-rest "
           "witness, 1-3 boxes 2 cm clear of it blocking the straight joint path); *rest*: "
           "the task's goal (`max_rate: 0.01`), *fly*: the same with `max_rate` dropped.  "
           "Pooled over the tasks.", "",
           "| planner | goal | solved | median s | CPU s median | nodes median | "
           "final rate median [rad/s] | cert min [mm] |", "|---" * 8 + "|"]
    for goal, pick in (("rest", lambda s: not s.endswith("-fly")),
                       ("fly", lambda s: s.endswith("-fly"))):
        pooled = [{**r, "planner": r["planner"]} for r in rows if pick(r["scenario"])]
        for name, st in campaign_stats(pooled).items():
            def f(v, k=1.0, d=2):
                return "—" if v is None else f"{v * k:.{d}f}"
            out.append(f"| `{name}` | {goal} | {st['solved']} / {st['trials']} | "
                       f"{f(st['time_s_median'])} | {f(st['cpu_s_median'])} | "
                       f"{f(st['nodes_median'], d=0)} | {f(st['final_max_rate_median'], d=4)} "
                       f"| {f(st['certified_clearance_m_min'], 1e3, 3)} |")
    unsolved = sorted(r["scenario"] + f" ({r['planner']})" for r in rows
                      if r["status"] != "solved")
    out += ["", "Unsolved: " + (", ".join(unsolved) if unsolved else "none") + ".", "", END]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    return report_main(__doc__, Path("benchmarks/results/tasks.sqlite"), section, BEGIN, END,
                       argv)


if __name__ == "__main__":
    raise SystemExit(main())
