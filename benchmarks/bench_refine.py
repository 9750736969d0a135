"""Refinement campaign (issue 11, item 4): plan seeded trials, refine each solved plan,
store every trial as JSON and print the table (``--write``: into BENCHMARKS.md).

    python benchmarks/bench_refine.py paper_task --trials 100 --planner birrt rrt \\
        --json benchmarks/results/refine-ours.json
    python benchmarks/bench_refine.py --report benchmarks/results/refine-*.json \\
        --write BENCHMARKS.md

A planner named ``NAME:fly`` plans the *fly-through* version of the scenario (its goal
without ``max_rate``, :func:`ffplanner.problem.scenario.fly_through`) and the refinement takes
that plan onto the scenario's own goal, at rest (``refine(plan, scenario=scenario)``):
how OMPL's control RRT, which solves no rest-to-rest task, gets rest-to-rest plans.

Per scenario and planner: trials, plans solved, plans refined into a certified plan,
median ratios after / before of the effort (integral of |tau|^2), of the largest torque
jump between consecutive controls and of the duration, and the median refinement and
planning times, wall clock and CPU.  Each process first plans and refines one untimed
trial (numba's compiled kernels are loaded then, not inside a timed trial).
"""

from __future__ import annotations

import argparse
import json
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
FLY = ":fly"
WARMUP_SEED = 10_000


def make_plan(scenario, planner: str, seed: int, max_nodes: int, time_budget: float):
    """One planning trial with a registered planner (as ``ffplanner bench`` runs it)."""
    from ffplanner.bench.campaign import _run_ompl_trial, planner_options
    from ffplanner.planners.rrt import plan

    options = planner_options(planner, max_nodes, time_budget)
    if "ompl" in options:
        return _run_ompl_trial(scenario, options, seed)
    return plan(scenario, seed=seed, options=options)


def trial(scenario, planner: str, seed: int, args: argparse.Namespace) -> dict:
    """Plan (on the fly-through task for ``NAME:fly``), then refine onto ``scenario``."""
    from ffplanner.problem.scenario import fly_through
    from ffplanner.trajopt import RefinementFailed, refine

    name = planner.removesuffix(FLY)
    task = fly_through(scenario) if planner.endswith(FLY) else scenario
    t0, c0 = time.perf_counter(), time.process_time()
    result = make_plan(task, name, seed, args.max_nodes, args.time_budget)
    row = {"scenario": scenario.name, "planner": planner, "seed": seed,
           "solved": result.solved, "plan_s": time.perf_counter() - t0,
           "plan_cpu_s": time.process_time() - c0}
    if not result.solved:
        return row
    if args.plans:
        (args.plans / f"{scenario.name}.{planner}.{seed}.plan.json").write_text(
            result.to_json())
    c0 = time.process_time()
    try:
        refined = refine(result, scenario=scenario, objective=args.objective)
    except RefinementFailed as exc:
        log.info("%s %s seed %d: not refined: %s", scenario.name, planner, seed, exc.reason)
        row.update(refined=False, reason=exc.reason, refine_s=exc.stats.get("time_s"),
                   refine_cpu_s=time.process_time() - c0)
        return row
    st = refined.stats["refine"]
    row.update(refined=True, refine_s=st["time_s"], refine_cpu_s=time.process_time() - c0,
               effort=st["effort_after"] / st["effort_before"],
               jump=(st["max_torque_jump_after"] / st["max_torque_jump_before"]
                     if st["max_torque_jump_before"] > 0 else None),
               duration=st["duration_after"] / st["duration_before"],
               final_max_rate=refined.checks.get("final_max_rate"),
               certified_clearance_m=refined.checks.get("certified_clearance_m"))
    if args.plans:
        (args.plans / f"{scenario.name}.{planner}.{seed}.refined.json").write_text(
            refined.to_json())
    log.info("%s %s seed %d: effort x %.3f, %.2f s (planning %.2f s)", scenario.name,
             planner, seed, row["effort"], row["refine_s"], row["plan_s"])
    return row


def _median(rows: list[dict], key: str, fmt: str = "{:.3f}") -> str:
    vals = [r[key] for r in rows if r.get(key) is not None]
    return fmt.format(statistics.median(vals)) if vals else "-"


def _times(rows: list[dict], what: str) -> str:
    """Median wall-clock time (median CPU time) of ``what`` = plan or refine [s]."""
    return f"{_median(rows, what + '_s', '{:.2f}')} ({_median(rows, what + '_cpu_s', '{:.2f}')})"


def table(rows: list[dict]) -> list[str]:
    """The campaign table, one line per scenario and planner (<= 100 columns)."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["scenario"], r["planner"]), []).append(r)
    lines = ["| map | planner | solved | refined | effort | jump | duration | refine [s] "
             "| plan [s] |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    maps = ["paper_task", "two_obstacles", "narrow_passage"]
    planners = ["birrt", "rrt"]

    def order(key: tuple[str, str]) -> tuple:
        (m, pl) = key
        return (maps.index(m) if m in maps else len(maps), m,
                planners.index(pl) if pl in planners else len(planners), pl)

    for (scenario, planner), rs in sorted(groups.items(), key=lambda kv: order(kv[0])):
        solved = [r for r in rs if r["solved"]]
        ok = [r for r in solved if r.get("refined")]
        lines.append(f"| {scenario} | {planner} | {len(solved)}/{len(rs)} | "
                     f"{len(ok)}/{len(solved)} | {_median(ok, 'effort')} | "
                     f"{_median(ok, 'jump')} | {_median(ok, 'duration', '{:.2f}')} | "
                     f"{_times(solved, 'refine')} | {_times(rs, 'plan')} |")
    return lines


def run(args: argparse.Namespace) -> list[dict]:
    from ffplanner.problem.scenario import load_scenario

    scenarios = [load_scenario(n) for n in args.scenario]
    rows: list[dict] = []
    trial(scenarios[0], args.planner[0], WARMUP_SEED, args)  # untimed: loads the kernels
    for scenario in scenarios:
        for planner in args.planner:
            for seed in range(args.seed0, args.seed0 + args.trials_for(scenario.name)):
                rows.append(trial(scenario, planner, seed, args))
                if args.json:
                    args.json.write_text(json.dumps({"meta": args.meta, "rows": rows},
                                                    indent=1))
    return rows


def report(paths: list[Path]) -> tuple[list[dict], list[dict]]:
    metas, rows = [], []
    for p in paths:
        doc = json.loads(Path(p).read_text())
        metas.append(doc["meta"])
        rows += doc["rows"]
    return metas, rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="*", default=["paper_task"])
    p.add_argument("--trials", type=int, default=3)
    p.add_argument("--trials-paper", dest="trials_paper", type=int,
                   help="trials on paper_task (default: --trials)")
    p.add_argument("--seed0", type=int, default=0)
    p.add_argument("--planner", nargs="+", default=["birrt"],
                   help="registered planners; NAME:fly plans the fly-through task")
    p.add_argument("--objective", choices=("effort", "time"), default="effort")
    p.add_argument("--max-nodes", dest="max_nodes", type=int, default=25000)
    p.add_argument("--time-budget", dest="time_budget", type=float, default=10.0)
    p.add_argument("--plans", type=Path, help="keep every plan and refined plan here")
    p.add_argument("--json", type=Path, help="store every trial here (JSON)")
    p.add_argument("--report", type=Path, nargs="+", help="only tabulate these JSON files")
    p.add_argument("--write", type=Path, help="put the section into this Markdown file")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    logging.getLogger("numba").setLevel(logging.WARNING)
    command = "python benchmarks/bench_refine.py " + " ".join(argv or sys.argv[1:])
    if args.report:
        metas, rows = report(args.report)
    else:
        if args.plans:
            args.plans.mkdir(parents=True, exist_ok=True)
        args.trials_for = lambda name: (args.trials_paper if name == "paper_task" and
                                        args.trials_paper else args.trials)
        args.meta = {"command": command, "machine": machine_line(),
                     "load_before": [round(v, 2) for v in os.getloadavg()]}
        metas, rows = [args.meta], run(args)
    text = "\n".join([
        BEGIN, f"## Refinement ({args.objective})", "",
        "Commands (from the repository root; each stores its trials, `--report FILES` "
        "tabulates them together):", "", "```sh", *[m["command"] for m in metas], "```", "",
        f"Machine: {metas[0]['machine']}  ",
        "Load average before: " + "; ".join(", ".join(f"{v:.2f}" for v in m["load_before"])
                                            for m in metas), "",
        *table(rows), "",
        "Medians: effort, jump (largest torque jump between consecutive controls) and "
        "duration after / before over the certified refinements; times [s] wall clock "
        "(CPU) over every solved plan (refinement, certificate included) and every trial "
        "(planning).", END])
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
