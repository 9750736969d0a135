"""Refinement campaign (issue 11, item 4): plan seeded trials, refine each solved plan,
print the table (and, with ``--write``, put it into BENCHMARKS.md).

    python benchmarks/bench_refine.py --trials 100 paper_task --planner birrt rrt ompl-RRT
    python benchmarks/bench_refine.py --trials 50 two_obstacles narrow_passage \\
        --planner birrt rrt ompl-RRT --write BENCHMARKS.md

Per scenario and planner: trials, plans solved, share of the solved plans refined into a
certified plan, median ratios after / before of the effort (integral of |tau|^2), of the
largest torque jump between consecutive controls and of the duration, and the median
refinement time against the median planning time.  Everything runs in this process, one
trial after another (the machine's other load shows in the times: see the load line).
``--plans DIR`` also keeps every plan and refined plan as JSON files.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import machine_line  # noqa: E402

log = logging.getLogger("bench_refine")
BEGIN, END = "<!-- bench:refine -->", "<!-- /bench:refine -->"


def make_plan(scenario, planner: str, seed: int, max_nodes: int, time_budget: float):
    """One planning trial with a registered planner (as ``ffplanner bench`` runs it)."""
    from ffplanner.bench import _run_ompl_trial, planner_options
    from ffplanner.planner import plan

    options = planner_options(planner, max_nodes, time_budget)
    if "ompl" in options:
        return _run_ompl_trial(scenario, options, seed)
    return plan(scenario, seed=seed, options=options)


def trial(scenario, planner: str, seed: int, args: argparse.Namespace) -> dict:
    from ffplanner.refine import RefinementFailed, refine

    t0 = time.perf_counter()
    result = make_plan(scenario, planner, seed, args.max_nodes, args.time_budget)
    row = {"planner": planner, "seed": seed, "solved": result.solved,
           "plan_s": float(result.stats.get("time_s", time.perf_counter() - t0))}
    if not result.solved:
        return row
    if args.plans:
        (args.plans / f"{scenario.name}.{planner}.{seed}.plan.json").write_text(
            result.to_json())
    try:
        refined = refine(result, scenario=scenario, objective=args.objective)
    except RefinementFailed as exc:
        log.info("%s %s seed %d: not refined: %s", scenario.name, planner, seed, exc.reason)
        row.update(refined=False, reason=exc.reason, refine_s=exc.stats.get("time_s"))
        return row
    st = refined.stats["refine"]
    row.update(refined=True, refine_s=st["time_s"],
               effort=st["effort_after"] / st["effort_before"],
               jump=(st["max_torque_jump_after"] / st["max_torque_jump_before"]
                     if st["max_torque_jump_before"] > 0 else None),
               duration=st["duration_after"] / st["duration_before"])
    if args.plans:
        (args.plans / f"{scenario.name}.{planner}.{seed}.refined.json").write_text(
            refined.to_json())
    log.info("%s %s seed %d: effort x %.3f, %.2f s (planning %.2f s)", scenario.name,
             planner, seed, row["effort"], row["refine_s"], row["plan_s"])
    return row


def _median(rows: list[dict], key: str) -> str:
    vals = [r[key] for r in rows if r.get(key) is not None]
    return f"{statistics.median(vals):.3g}" if vals else "-"


def table(results: dict[str, list[dict]]) -> list[str]:
    lines = ["| scenario | planner | trials | solved | refined and valid | effort after / "
             "before | largest torque jump after / before | duration after / before | "
             "refinement time [s] | planning time [s] |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for key, rows in results.items():
        scenario, planner = key.split("|")
        solved = [r for r in rows if r["solved"]]
        ok = [r for r in solved if r.get("refined")]
        share = f"{len(ok)}/{len(solved)}" if solved else "-"
        lines.append(f"| {scenario} | {planner} | {len(rows)} | {len(solved)} | {share} | "
                     f"{_median(ok, 'effort')} | {_median(ok, 'jump')} | "
                     f"{_median(ok, 'duration')} | {_median(solved, 'refine_s')} | "
                     f"{_median(solved, 'plan_s')} |")
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="*", default=["paper_task"])
    p.add_argument("--trials", type=int, default=3)
    p.add_argument("--seed0", type=int, default=0)
    p.add_argument("--planner", nargs="+", default=["birrt"])
    p.add_argument("--objective", choices=("effort", "time"), default="effort")
    p.add_argument("--max-nodes", dest="max_nodes", type=int, default=25000)
    p.add_argument("--time-budget", dest="time_budget", type=float, default=10.0)
    p.add_argument("--plans", type=Path, help="keep every plan and refined plan here")
    p.add_argument("--write", type=Path, help="put the section into this Markdown file")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    logging.getLogger("numba").setLevel(logging.WARNING)
    if args.plans:
        args.plans.mkdir(parents=True, exist_ok=True)
    from ffplanner.scenario import load_scenario

    load0 = os.getloadavg()
    results: dict[str, list[dict]] = {}
    for name in args.scenario:
        scenario = load_scenario(name)
        for planner in args.planner:
            rows = results.setdefault(f"{scenario.name}|{planner}", [])
            for seed in range(args.seed0, args.seed0 + args.trials):
                rows.append(trial(scenario, planner, seed, args))
    command = "python benchmarks/bench_refine.py " + " ".join(argv or sys.argv[1:])
    text = "\n".join([
        BEGIN, f"## Refinement ({args.objective}): {args.trials} seeds per planner", "",
        f"Command: `{command}`  ", f"Machine: {machine_line()}  ",
        f"Load average before the run: {', '.join(f'{v:.2f}' for v in load0)}", "",
        *table(results), "",
        "Ratios and times are medians over the plans refined into a certified plan "
        "(times over every solved plan); refinement time includes the certificate "
        "(re-simulation, DOP853, clearance certificate).", END])
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
