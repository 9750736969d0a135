"""Nodes and planning time of N seeds of the planner on one scenario (default: the paper task).

    python benchmarks/bench_planner_seeds.py --seeds 20 --write BENCHMARKS.md

Each seed runs in its own process slot (``--workers``), one search per core; the table
gives every seed's status, nodes (both trees, restarts included), iterations, restarts,
planning time and the re-simulation checks, then the medians.
"""

from __future__ import annotations

import argparse
import logging
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import machine_line  # noqa: E402

log = logging.getLogger("bench_planner_seeds")


def markers(tag: str) -> tuple[str, str]:
    name = "planner-seeds" + (f"-{tag}" if tag else "")
    return f"<!-- bench:{name} -->", f"<!-- /bench:{name} -->"


def one(args: tuple[str | None, int, dict]) -> dict:
    from ffplanner.planners.rrt import plan

    scenario, seed, options = args
    r = plan(scenario, seed=seed, options=options)
    return {"seed": seed, "status": r.status, "nodes": r.stats["nodes"],
            "iterations": r.stats["iterations"], "restarts": r.stats["restarts"],
            "time_s": r.stats["time_s"], "controls": len(r.controls), "motion_s": r.duration,
            "goal_error_m": r.checks.get("goal_error_m"),
            "clearance_m": r.checks.get("min_clearance_m")}


def section(rows: list[dict], command: str, scenario: str, options: dict, tag: str) -> str:
    BEGIN, END = markers(tag)
    title = f"## Planner: {len(rows)} seeds on `{scenario}`"
    if options:
        title += " with " + ", ".join(f"`{k}={v}`" for k, v in options.items())
    lines = [BEGIN, title, "",
             f"Command: `{command}`  ", f"Machine: {machine_line()}", "",
             "| seed | status | nodes | iterations | restarts | time [s] | controls | "
             "motion [s] | goal error [mm] | clearance [mm] |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        ge = f"{r['goal_error_m'] * 1e3:.2f}" if r["goal_error_m"] is not None else "-"
        cl = f"{r['clearance_m'] * 1e3:.1f}" if r["clearance_m"] is not None else "-"
        lines.append(f"| {r['seed']} | {r['status']} | {r['nodes']} | {r['iterations']} | "
                     f"{r['restarts']} | {r['time_s']:.2f} | {r['controls']} | "
                     f"{r['motion_s']:.1f} | {ge} | {cl} |")
    solved = [r for r in rows if r["status"] == "solved"]
    nodes = np.array([r["nodes"] for r in solved]) if solved else np.array([np.nan])
    times = np.array([r["time_s"] for r in solved]) if solved else np.array([np.nan])
    lines += ["", f"Solved {len(solved)} of {len(rows)} within the node budget; over the solved "
              f"seeds: median {np.median(nodes):.0f} nodes (mean {np.mean(nodes):.0f}, min "
              f"{np.min(nodes):.0f}, max {np.max(nodes):.0f}), median planning time "
              f"{np.median(times):.2f} s.  Times are wall-clock with `--workers` searches "
              "sharing the machine.", END]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default=None)
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--write", type=Path)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="planner option (repeatable)")
    p.add_argument("--tag", default="", help="section name suffix in BENCHMARKS.md")
    args = p.parse_args(argv)
    import yaml

    options = {k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in args.set)}
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    jobs = [(args.scenario, s, options) for s in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as ex:
        rows = list(ex.map(one, jobs))
    cmd = "python benchmarks/bench_planner_seeds.py " + " ".join(argv or sys.argv[1:])
    text = section(rows, cmd, args.scenario or "paper_task", options, args.tag)
    BEGIN, END = markers(args.tag)
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
