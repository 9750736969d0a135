"""``ffplanner tasks``: random tasks, solvable by construction, with their witnesses."""

from __future__ import annotations

import argparse
import time

__all__ = ["add_tasks_command"]


def _cm(value: float | None) -> str:
    return "- (no obstacles)" if value is None else f"{100 * value:.1f} cm"


def _cmd_tasks(args: argparse.Namespace) -> int:
    from ffplanner.tasks.generate import Task, TaskOptions, generate_tasks, parse_obstacle_range

    def report(t: Task) -> None:
        c = t.witness.checks
        k = len(t.blocking)
        print(f"{t.name}.yaml: {k} obstacle{'' if k == 1 else 's'}, straight path "
              f"{'blocked' if t.blocked else 'free'}, witness {t.witness.duration:g} s, "
              f"clearance {_cm(c['dense_clearance_m'])} ({t.time_s:.1f} s)",
              flush=True)

    obstacles = parse_obstacle_range(args.obstacles)
    t0 = time.perf_counter()
    tasks = generate_tasks(args.n, args.seed, model=args.model, out_dir=args.out_dir,
                           obstacles=obstacles, fly_through=args.fly_through,
                           options=TaskOptions(), progress=report)
    elapsed = time.perf_counter() - t0
    blocked = sum(t.blocked for t in tasks)
    print(f"wrote {len(tasks)} tasks and witnesses to {args.out_dir}: straight path blocked "
          f"in {blocked} of {len(tasks)}; {elapsed / len(tasks):.2f} s per task")
    return 0


def add_tasks_command(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``ffplanner tasks`` on the command line's subparsers."""
    t = subparsers.add_parser(
        "tasks", help="random tasks, solvable by construction, each with a witness plan")
    t.add_argument("--n", type=int, required=True, help="how many tasks")
    t.add_argument("--seed", type=int, default=0, help="the same seed gives the same files")
    t.add_argument("--out-dir", dest="out_dir", required=True,
                   help="folder for task_000.yaml, task_000.witness.json, ...")
    t.add_argument("--model", default="uarm-e", help="built-in model name or model file")
    t.add_argument("--obstacles", default="1-3", metavar="LOW-HIGH",
                   help="boxes per task, drawn uniformly (default 1-3)")
    t.add_argument("--fly-through", dest="fly_through", action="store_true",
                   help="goals without max_rate: any speed inside the goal disc")
    t.set_defaults(func=_cmd_tasks)
    return t
