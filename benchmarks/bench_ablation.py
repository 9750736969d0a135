"""Ablation: our default planner with each of its extras switched off in turn.

    python benchmarks/bench_ablation.py --trials 20 --n-tasks 20 --task-trials 1 \\
        --workers 2 --tasks-dir benchmarks/tasks100 --cpu-limit 5 \\
        --db benchmarks/results/ablation.sqlite --write BENCHMARKS.md
    python benchmarks/bench_ablation.py --trials 3 --n-tasks 2      # a smoke run

Every variant runs on the paper task (and, with ``--fly-through``, its fly-through twin)
and on random tasks of ``ffplanner tasks`` (``--tasks-dir DIR`` takes the first
``--n-tasks`` ``task_*.yaml`` of DIR; without it they are made with ``--task-seed`` in a
temporary folder).  The trials run through :func:`ffplanner.bench.campaign.run_campaign` (resumable
with ``--db``; planner names ``ablate-<variant>``), one search per worker process.  The
tables give, per variant: solved trials, median nodes over solved trials, median wall and
CPU time over all trials [s] and the median integration steps propagated [millions].
"""

from __future__ import annotations

import argparse
import logging
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402

log = logging.getLogger("bench_ablation")

BEGIN, END = "<!-- bench:ablation -->", "<!-- /bench:ablation -->"

#: every extra of our default planner, off
NO_EXTRAS: dict[str, Any] = {"goal_dive": 0, "goal_stop": False, "sampling": "state",
                             "bridge": False, "repair": False, "reset_patience": 0,
                             "reset_min_growth": 0, "connect_bias": 0.0, "arrive": False}

#: variant -> (options over the default planner's, what it switches off)
VARIANTS: dict[str, tuple[dict[str, Any], str]] = {
    "default": ({}, "nothing off: our default planner (birrt)"),
    "no-dive": ({"goal_dive": 0}, "the goal dive off (greedy edges after a goal-biased one)"),
    "no-goal-stop": ({"goal_stop": False}, "the mid-edge goal stop off (goals at edge ends only)"),
    "state-sampling": ({"sampling": "state"},
                       "workspace sampling off (random states instead of end-effector points)"),
    "no-bridge": ({"bridge": False}, "the bridge off (connections join the halves as they are)"),
    "no-repair": ({"repair": False}, "the final repair of a joined path off"),
    "no-patience": ({"reset_patience": 0}, "the reset after 500 iterations without progress off"),
    "no-min-growth": ({"reset_min_growth": 0}, "the reset of a stalled forward tree off"),
    "no-connect-bias": ({"connect_bias": 0.0},
                        "the connect bias off (aiming at the other tree's newest node)"),
    "euler": ({"integrator": "euler", "dt": 0.001, "steps": 400},
              "explicit Euler at 1 ms instead of RK4 at 5 ms (the same 0.4 s edges)"),
    "no-arrive": ({"arrive": False}, "the arrival steering off (goals at rest)"),
    "one-input": ({"m": 1}, "one input set per expansion instead of 9 (as OMPL's one control)"),
    "no-extras": (NO_EXTRAS, "every extra above off (RK4 and the 9 input sets kept)"),
}


def scenarios(args: argparse.Namespace, tmp: Path) -> tuple[list, list]:
    """(the paper task [and its fly-through twin], the random tasks)."""
    from ffplanner.problem.scenario import fly_through, load_scenario

    paper = [load_scenario("paper_task")]
    if args.tasks_dir is not None:
        files = sorted(Path(args.tasks_dir).glob("task_*.yaml"))[: args.n_tasks]
    else:
        from ffplanner.tasks.generate import generate_tasks

        generate_tasks(args.n_tasks, args.task_seed, out_dir=tmp)
        files = sorted(tmp.glob("task_*.yaml"))
    tasks = [load_scenario(str(f)) for f in files]
    if args.fly_through:
        paper.append(fly_through(paper[0]))
        tasks += [fly_through(t) for t in tasks]
    return paper, tasks


def run(scenario_list: list, names: list[str], args: argparse.Namespace, trials: int
        ) -> list[dict]:
    from ffplanner.bench.campaign import run_campaign

    rows: list[dict] = []
    for sc in scenario_list:
        log.info("%s: %d variants x %d trials", sc.name, len(names), trials)
        rows += run_campaign(sc, names, trials, db_path=args.db, workers=args.workers,
                             max_nodes=args.max_nodes, seed0=args.seed0, progress=False,
                             time_limit=args.time_limit, cpu_limit=args.cpu_limit)
    return rows


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def table(rows: list[dict], names: list[str]) -> str:
    """One Markdown row per variant (aggregated over the scenarios and seeds of ``rows``)."""
    def fmt(v: float | None, digits: int) -> str:
        return "—" if v is None else f"{v:.{digits}f}"

    lines = ["| variant | solved | nodes med | time s med | cpu s med | Msteps med |",
             "|---|---:|---:|---:|---:|---:|"]
    for name in names:
        mine = [r for r in rows if r["planner"] == name]
        solved = [r for r in mine if r["status"] == "solved"]
        steps = [r["steps_propagated"] / 1e6 for r in mine if r.get("steps_propagated")]
        lines.append(
            f"| {name.removeprefix('ablate-')} | {len(solved)}/{len(mine)} | "
            f"{fmt(_median([r['nodes'] for r in solved]), 0)} | "
            f"{fmt(_median([r['time_s'] for r in mine]), 2)} | "
            f"{fmt(_median([r['cpu_s'] for r in mine if r.get('cpu_s') is not None]), 2)} | "
            f"{fmt(_median(steps), 2)} |")
    return "\n".join(lines)


def report(paper_rows: list[dict], task_rows: list[dict], names: list[str],
           args: argparse.Namespace, command: str) -> str:
    from bench_propagation import machine_line

    tasks = sorted({r["scenario"] for r in task_rows})
    paper = sorted({r["scenario"] for r in paper_rows})
    legend = [f"- `{k}`: {what}" for k, (_, what) in VARIANTS.items()
              if f"ablate-{k}" in names]
    return "\n".join([
        BEGIN, "## Ablation: each extra of our planner switched off", "",
        f"Command: `{command}`  ", f"Machine: {machine_line()}  ",
        f"{args.trials} seeds per variant on the paper task, "
        f"{args.task_trials or args.trials} per random task (from {args.seed0}); budget "
        f"{args.max_nodes} nodes" + (f", {args.time_limit:g} s" if args.time_limit else "")
        + (f", {args.cpu_limit:g} s of CPU time" if args.cpu_limit else "")
        + "; nodes over solved trials, times and steps over all trials.", "",
        f"### The paper task ({', '.join(paper)})", "", table(paper_rows, names), "",
        f"### Random tasks ({len(tasks)} from `ffplanner tasks`)", "",
        table(task_rows, names), "", "Variants:", "", *legend, END])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=3, help="seeds per variant and scenario")
    p.add_argument("--task-trials", dest="task_trials", type=int, default=None,
                   help="seeds per variant and random task (default: --trials)")
    p.add_argument("--seed0", type=int, default=0)
    p.add_argument("--n-tasks", dest="n_tasks", type=int, default=2)
    p.add_argument("--tasks-dir", dest="tasks_dir", help="existing tasks (task_*.yaml)")
    p.add_argument("--task-seed", dest="task_seed", type=int, default=0)
    p.add_argument("--fly-through", dest="fly_through", action="store_true",
                   help="each scenario beside its fly-through twin")
    p.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    p.add_argument("--max-nodes", dest="max_nodes", type=int, default=25000)
    p.add_argument("--time-limit", dest="time_limit", type=float, default=None)
    p.add_argument("--cpu-limit", dest="cpu_limit", type=float, default=None,
                   help="process CPU-time cap per trial [s] (load-independent)")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--db", help="SQLite results file (resumable)")
    p.add_argument("--write", type=Path, help="replace the ablation section of this file")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")

    from ffplanner.planners.registry import PlannerEntry, register_planner

    names = [f"ablate-{v}" for v in args.variants]
    for k, (opts, why) in VARIANTS.items():
        register_planner(PlannerEntry(f"ablate-{k}", "ffplanner", opts, why), replace=True)
    with tempfile.TemporaryDirectory() as tmp:
        paper, tasks = scenarios(args, Path(tmp))
        paper_rows = run(paper, names, args, args.trials)
        task_rows = run(tasks, names, args, args.task_trials or args.trials)
    command = "python benchmarks/bench_ablation.py " + " ".join(argv or sys.argv[1:])
    return emit(report(paper_rows, task_rows, names, args, command), args.write, BEGIN, END)


if __name__ == "__main__":
    sys.exit(main())
