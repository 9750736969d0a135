"""Planner design choices side by side: edge duration, goal steering, the stalled-tree Reset.

    python benchmarks/bench_tuning.py --seeds 20 --write BENCHMARKS.md

Every variant is the default planner (``birrt``, default metric) with the options shown
changed, on the same seeds of the paper task, in one run (``--workers`` searches at a
time).  Nodes are over the solved seeds; times over all seeds.  This is the evidence for
the defaults in :class:`ffplanner.planners.rrt.PlannerOptions` (steps = 80, goal_steer = none,
reset_min_growth = 50, reset_patience = 500).
"""

from __future__ import annotations

import argparse
import logging
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import machine_line  # noqa: E402

BEGIN, END = "<!-- bench:tuning -->", "<!-- /bench:tuning -->"

#: (label, option changes); the first is the session-1 default for reference
VARIANTS: list[tuple[str, dict]] = [
    ("session-1 defaults (0.15 s edges, repair steering, paper's Reset only)",
     {"steps": 30, "goal_steer": "repair", "repair_controls": 20, "reset_min_growth": 1,
      "reset_patience": 0}),
    ("0.15 s edges", {"steps": 30}),
    ("0.25 s edges", {"steps": 50}),
    ("0.4 s edges (default)", {}),
    ("0.5 s edges", {"steps": 100}),
    ("0.6 s edges", {"steps": 120}),
    ("goal steering: tail", {"goal_steer": "tail"}),
    ("goal steering: repair", {"goal_steer": "repair"}),
    ("no stalled-tree reset", {"reset_min_growth": 1}),
    ("no stagnation reset", {"reset_patience": 0}),
    ("paper's Reset only", {"reset_min_growth": 1, "reset_patience": 0}),
    ("forward tree only (rrt)", {"algorithm": "rrt"}),
]


def one(job: tuple[str | None, int, dict]) -> dict:
    from ffplanner.planners.rrt import plan

    scenario, seed, options = job
    r = plan(scenario, seed=seed, options=options)
    return {"seed": seed, "solved": r.solved, "nodes": r.stats["nodes"],
            "time_s": r.stats["time_s"], "restarts": r.stats["restarts"]}


def row(label: str, options: dict, results: list[dict]) -> str:
    solved = [r for r in results if r["solved"]]
    nodes = [r["nodes"] for r in solved]
    times = [r["time_s"] for r in results]
    med = f"{statistics.median(nodes):.0f}" if nodes else "—"
    mean = f"{statistics.fmean(nodes):.0f}" if nodes else "—"
    opts = ", ".join(f"`{k}={v}`" for k, v in options.items()) or "—"
    failed = [r["seed"] for r in results if not r["solved"]]
    return (f"| {label} | {opts} | {len(solved)}/{len(results)} | {med} | {mean} | "
            f"{statistics.median(times):.2f} | {sum(r['restarts'] for r in results)} | "
            f"{', '.join(map(str, failed)) or '—'} |")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default=None)
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--max-nodes", type=int, default=25000)
    p.add_argument("--write", type=Path)
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    t0 = time.time()
    lines = [BEGIN, f"## Planner tuning: {args.seeds} seeds of "
             f"`{args.scenario or 'paper_task'}` per variant", "",
             "Command: `python benchmarks/bench_tuning.py "
             + " ".join(argv if argv is not None else sys.argv[1:]) + "`  ",
             f"Machine: {machine_line()}  ",
             f"Date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
             f"{args.workers} searches at a time; node budget {args.max_nodes}.", "",
             "| variant | options | solved | nodes median | nodes mean | time s median "
             "| restarts | failed seeds |", "|---|---|---:|---:|---:|---:|---:|---|"]
    with ProcessPoolExecutor(args.workers) as ex:
        for label, changes in VARIANTS:
            options = {**changes, "max_nodes": args.max_nodes}
            jobs = [(args.scenario, s, options) for s in range(args.seeds)]
            results = list(ex.map(one, jobs))
            lines.append(row(label, changes, results))
            logging.info("%s", lines[-1])
    lines += ["", f"Run time {time.time() - t0:.0f} s.", END]
    text = "\n".join(lines)
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
