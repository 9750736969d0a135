"""BENCHMARKS.md's campaign section from finished ``ffplanner bench`` results.

    ffplanner bench paper_task --trials 100 --planner birrt rrt birrt-paper rrt-paper \
        ompl-RRT ompl-KPIECE1 ompl-EST fixed-base --time-budget 5 --within 1 2 --workers 2 \
        --db benchmarks/results/campaign.sqlite
    ffplanner bench two_obstacles narrow_passage --trials 50 --planner ... (the same)
    python benchmarks/campaign_report.py --db benchmarks/results/campaign.sqlite \
        --write BENCHMARKS.md

The campaign is read back through :func:`ffplanner.bench.campaign.run_campaign` (every trial is
already stored, so nothing runs; the trial count of each map is what the database holds):
one table per map, then issue 5's targets on the paper task, measured against the table.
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

from ffplanner.bench.campaign import PLANNERS, campaign_stats, format_table, run_campaign  # noqa: E402

BEGIN, END = "<!-- bench:campaign -->", "<!-- /bench:campaign -->"
SCENARIOS = ("paper_task", "two_obstacles", "narrow_passage")


def targets(stats: dict, trials: int, budgets: list[float],
            ours: tuple[str, ...] = ("birrt", "rrt")) -> list[str]:
    """Issue 5's targets on the paper task, measured for each of ``ours``."""
    ours = tuple(name for name in ours if name in stats)
    need = round(0.99 * trials)
    ompl = {k: v for k, v in stats.items() if k.startswith("ompl-")}

    def cell(ok: bool, text: str) -> str:
        return f"{text} (**{'met' if ok else 'missed'}**)"

    rows = [("solved within 25,000 nodes", f">= {need} of {trials}",
             [cell(stats[o]["solved"] >= need, f"{stats[o]['solved']} of {trials}")
              for o in ours]),
            ("median nodes to a solution", "<= 1,500",
             [cell(stats[o]["nodes_median"] <= 1500, f"{stats[o]['nodes_median']:.0f}")
              for o in ours]),
            ("median planning time (one search per core)", "<= 1 s",
             [cell(stats[o]["time_s_median"] <= 1.0, f"{stats[o]['time_s_median']:.2f} s")
              for o in ours])]
    for budget in budgets:
        key = f"{budget:g}"
        best_name, best = max(ompl.items(), key=lambda kv: kv[1]["solved_within"][key])
        rows.append((f"success within {key} s, against every OMPL planner",
                     f"> best OMPL ({best_name}: {best['solved_within'][key]} of {trials})",
                     [cell(stats[o]["solved_within"][key] > best["solved_within"][key],
                           f"{stats[o]['solved_within'][key]} of {trials}") for o in ours]))
    out = ["| target (paper task) | wanted | " + " | ".join(f"`{o}`" for o in ours) + " |",
           "|---|---|" + "---|" * len(ours)]
    out += [f"| {a} | {w} | " + " | ".join(m) + " |" for a, w, m in rows]
    return out


def best_line(stats: dict, budgets: list[float]) -> str:
    """Who solves most within each time budget (ties listed together)."""
    parts = []
    for budget in budgets:
        key = f"{budget:g}"
        top = max(s["solved_within"][key] for s in stats.values())
        names = [f"`{k}`" for k, s in stats.items() if s["solved_within"][key] == top]
        parts.append(f"within {key} s: {' and '.join(names)} ({top})")
    return "Most solved " + "; ".join(parts) + "."


def stored(db: Path) -> tuple[int, dict[str, int]]:
    """Trials stored, and the trials per planner of each map (the fewest any planner has,
    so that reading the campaign back never runs a trial)."""
    conn = sqlite3.connect(str(db))
    try:
        n = conn.execute("SELECT COUNT(*) FROM trials").fetchone()[0]
        counts = conn.execute("SELECT scenario, planner, COUNT(*) FROM trials "
                              "GROUP BY scenario, planner").fetchall()
    finally:
        conn.close()
    per: dict[str, int] = {}
    for scenario, _planner, k in counts:
        per[scenario] = min(per.get(scenario, k), k)  # complete campaigns only: nothing runs
    return n, per


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--db", type=Path, required=True)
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
    total, per_map = stored(args.db)
    within = " ".join(f"{b:g}" for b in args.within)
    rest = (f"--planner {' '.join(args.planner)} --time-budget {args.time_budget:g} "
            f"--within {within} --workers {args.workers} --db {args.db.as_posix()}")
    groups: dict[int, list[str]] = {}
    for name in args.scenario:
        groups.setdefault(per_map.get(name, 0), []).append(name)
    commands = [f"`ffplanner bench {' '.join(names)} --trials {n} {rest}`"
                for n, names in groups.items()]
    lines = [BEGIN, "## The campaign: every planner on three maps", "",
             "Commands (with `OMP_NUM_THREADS=1`): " + "; then ".join(commands)
             + f"; then `python benchmarks/campaign_report.py --db {args.db.as_posix()} "
             f"--write BENCHMARKS.md`  ",
             f"Machine: {machine_line()}  ",
             f"Report made {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} from "
             f"`{args.db.as_posix()}` ({total} trials stored; committed with this file, "
             "with the OMPL benchmark logs of `--ompl-log` beside it).  ",
             f"{args.workers} trials at a time, one search per process (one core each). "
             f"Our planners (`birrt`, `rrt` and their `-paper` variants with the paper's "
             f"metric eq. 4-5) have a {args.max_nodes}-node budget; OMPL's control planners "
             f"and the fixed-base baseline have {args.time_budget:g} s of wall time per "
             "trial. *solved ≤ B s* puts everyone on that time budget. Nodes and path "
             "figures are over solved trials, times over all trials; *path nodes* = "
             "controls of the plan; *motion s* = its duration.", ""]
    all_stats = {}
    for name in args.scenario:
        n = per_map.get(name, 0)
        if not n:
            continue
        trials = run_campaign(name, args.planner, n, db_path=args.db,
                              max_nodes=args.max_nodes, time_budget=args.time_budget,
                              progress=False)
        stats = campaign_stats(trials, within=sorted({*args.within, args.time_budget}))
        all_stats[name] = stats
        lines += [f"### {name} ({n} trials per planner)", "",
                  format_table(stats, include_paper=name == "paper_task"), "",
                  best_line(stats, sorted({*args.within, args.time_budget})), ""]
    if "paper_task" in all_stats and "ompl-RRT" in all_stats["paper_task"]:
        lines += ["### Issue 5's targets", "",
                  *targets(all_stats["paper_task"], per_map["paper_task"],
                           sorted({*args.within, args.time_budget})), ""]
    lines.append(END)
    text = "\n".join(lines)
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
