"""BENCHMARKS.md's campaign section from a finished ``ffplanner bench`` results database.

    ffplanner bench paper_task two_obstacles narrow_passage --trials 100 \\
        --planner birrt rrt birrt-paper rrt-paper ompl-RRT ompl-KPIECE1 ompl-EST fixed-base \\
        --time-budget 5 --workers 2 --db benchmarks/results/campaign.sqlite
    python benchmarks/campaign_report.py --db benchmarks/results/campaign.sqlite \\
        --trials 100 --time-budget 5 --write BENCHMARKS.md

The campaign is read back through :func:`ffplanner.bench.run_campaign` (every trial is
already stored, so nothing runs): one table per scenario, then issue 5's targets on the
paper task, measured against the table.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import machine_line  # noqa: E402

from ffplanner.bench import PLANNERS, campaign_stats, format_table, run_campaign  # noqa: E402

BEGIN, END = "<!-- bench:campaign -->", "<!-- /bench:campaign -->"
SCENARIOS = ("paper_task", "two_obstacles", "narrow_passage")


def targets(stats: dict, trials: int, budgets: list[float]) -> list[str]:
    """Issue 5's targets for our ``birrt`` on the paper task, measured."""
    b = stats["birrt"]
    need = round(0.99 * trials)

    def verdict(ok: bool) -> str:
        return "**met**" if ok else "**missed**"

    rows = [
        ("solved within 25,000 nodes", f">= {need} of {trials}",
         f"{b['solved']} of {trials}", verdict(b["solved"] >= need)),
        ("median nodes to a solution", "<= 1,500", f"{b['nodes_median']:.0f}",
         verdict(b["nodes_median"] <= 1500)),
        ("median planning time (one search per core)", "<= 1 s",
         f"{b['time_s_median']:.2f} s", verdict(b["time_s_median"] <= 1.0)),
    ]
    ompl = {k: v for k, v in stats.items() if k.startswith("ompl-")}
    for budget in budgets:
        key = f"{budget:g}"
        best_name, best = max(ompl.items(), key=lambda kv: kv[1]["solved_within"][key])
        rows.append((f"success within {key} s, against every OMPL planner",
                     f"> best OMPL ({best_name}: {best['solved_within'][key]} of {trials})",
                     f"{b['solved_within'][key]} of {trials}",
                     verdict(b["solved_within"][key] > best["solved_within"][key])))
    out = ["| target (paper task, `birrt`) | wanted | measured | |", "|---|---|---|---|"]
    out += [f"| {a} | {w} | {m} | {v} |" for a, w, m, v in rows]
    return out


def created(db: Path) -> str:
    conn = sqlite3.connect(str(db))
    try:
        n = conn.execute("SELECT COUNT(*) FROM trials").fetchone()[0]
    finally:
        conn.close()
    return f"{n} trials stored"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--db", type=Path, required=True)
    p.add_argument("--trials", type=int, default=100)
    p.add_argument("--time-budget", type=float, default=5.0)
    p.add_argument("--max-nodes", type=int, default=25000)
    p.add_argument("--within", type=float, nargs="+", default=[1.0, 2.0])
    p.add_argument("--workers", type=int, default=2, help="as given to the campaign")
    p.add_argument("--scenario", nargs="+", default=list(SCENARIOS))
    p.add_argument("--planner", nargs="+", default=list(PLANNERS))
    p.add_argument("--write", type=Path)
    args = p.parse_args(argv)
    if not args.db.exists():
        p.error(f"{args.db}: no such results database")
    cmd = (f"ffplanner bench {' '.join(args.scenario)} --trials {args.trials} --planner "
           f"{' '.join(args.planner)} --time-budget {args.time_budget:g} --workers "
           f"{args.workers} --db {args.db.as_posix()}")
    lines = [BEGIN, f"## The campaign: {args.trials} trials per planner and map", "",
             f"Command: `{cmd}` (with `OMP_NUM_THREADS=1`), then "
             f"`python benchmarks/campaign_report.py --db {args.db.as_posix()} --trials "
             f"{args.trials} --time-budget {args.time_budget:g} --write BENCHMARKS.md`  ",
             f"Machine: {machine_line()}  ",
             f"Report made {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} from "
             f"`{args.db.as_posix()}` ({created(args.db)}; committed with this file).  ",
             f"{args.workers} trials at a time, one search per process (one core each). "
             f"Our planners (`birrt`, `rrt` and their `-paper` variants with the paper's "
             f"metric eq. 4-5) have a {args.max_nodes}-node budget; OMPL's control planners "
             f"and the fixed-base baseline have {args.time_budget:g} s of wall time per "
             "trial. *solved ≤ B s* puts everyone on that time budget. Nodes and path "
             "figures are over solved trials, times over all trials; *path nodes* = "
             "controls of the plan; *motion s* = its duration.", ""]
    all_stats = {}
    for name in args.scenario:
        trials = run_campaign(name, args.planner, args.trials, db_path=args.db,
                              max_nodes=args.max_nodes, time_budget=args.time_budget,
                              progress=False)
        stats = campaign_stats(trials, within=sorted({*args.within, args.time_budget}))
        all_stats[name] = stats
        lines += [f"### {name}", "", format_table(stats, include_paper=name == "paper_task"),
                  ""]
    if "paper_task" in all_stats and "birrt" in all_stats["paper_task"]:
        lines += ["### Issue 5's targets", "",
                  *targets(all_stats["paper_task"], args.trials,
                           sorted({*args.within, args.time_budget})), ""]
    lines.append(END)
    text = "\n".join(lines)
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
