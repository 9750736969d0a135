"""Tree memory and time per node against the number of actuated joints n = 1..6.

    python benchmarks/bench_nlinks.py [--nodes 2000] [--runs 3] [--write BENCHMARKS.md]

For each arm (random chains of :func:`ffplanner.core.chains.random_chain` for n = 1..6 with the
paper task's box and a start bent like the paper task's, at rest; and the built-in UARM-E
tasks with 2, 3 and 4 joints) a forward tree is grown with the planner's own blocks --
workspace targets as the planner draws them, Closest Neighbor, Input Sampler, Model
Integration, Collision Detection, Update Info, Add to Tree (:meth:`KinodynamicRRT.extend`)
-- until ``--nodes`` nodes, three times (seeds 0, 1, 2), and the medians are reported:

* **bytes/node**: the tree's storage for its nodes (every per-node array, used rows) plus
  the used part of the tried-input log, over the nodes; *allocated* counts the spare
  capacity of the doubling arrays too; *k^n bitmap* is what the same nodes took with the
  former layout (one bool per eq.-3 index per node instead of the log);
* **us/node**: wall time of the growth over the nodes added (one process, after warm-up);
  *all m^n* grows ``--old-nodes`` nodes once (seed 0) integrating all m^n sets per
  expansion (the former scheme, ``max_input_sets = m**n``) for comparison.

With ``--task-seeds S`` the section also lists full searches (``plan``) of seeds 0..S-1 of
the rest-to-rest tasks with 2, 3 and 4 joints.  ``--write FILE`` replaces the section
between ``<!-- bench:nlinks -->`` and ``<!-- /bench:nlinks -->``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import logging
import math
import shlex
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import machine_line  # noqa: E402

from ffplanner.collision import SATWorld  # noqa: E402
from ffplanner.core.chains import random_chain  # noqa: E402
from ffplanner.core.kinematics import end_effector  # noqa: E402
from ffplanner.model.dem import compute_dem  # noqa: E402
from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions, plan  # noqa: E402
from ffplanner.planners.rrt.kinodynamic import PointTarget  # noqa: E402
from ffplanner.problem.scenario import Scenario, load_scenario, scenario_from_dict  # noqa: E402

log = logging.getLogger("bench_nlinks")

BEGIN, END = "<!-- bench:nlinks -->", "<!-- /bench:nlinks -->"
TASKS = {2: "paper_task", 3: "uarm_e_3dof_task", 4: "uarm_e_4dof_task"}


def chain_scenario(n: int) -> Scenario:
    """Random chain n (seed n) at rest, bent as the paper task's start (1.1 rad at the
    first joint, 0.8 rad over the others), and the paper task's box."""
    model = random_chain(n, np.random.default_rng(n))
    q0 = np.r_[0.0, 1.1, np.full(n - 1, 0.8 / max(n - 1, 1))]
    goal = end_effector(compute_dem(model), np.r_[2.0, np.full(n, 0.3)])
    sc = scenario_from_dict({
        "model": model.to_dict(), "start": {"q": q0.tolist()},
        "goal": {"end_effector": goal.tolist(), "tolerance": 0.01},
        "obstacles": [{"box": {"center": [0.235, 0.367], "size": [0.087, 0.052]}}]})
    if not SATWorld(sc.model, sc.dem, sc.obstacle_polygons).is_valid(q0):
        raise RuntimeError(f"random chain n = {n}: the start collides")
    return sc


def grow(sc: Scenario, seed: int, nodes: int, **options) -> dict:
    """Grow one forward tree to ``nodes`` nodes; its bytes and time per node."""
    opts = PlannerOptions.from_dict(options)
    p = KinodynamicRRT(sc, opts, np.random.default_rng(seed))
    tree = p.new_tree(+1)
    p.add_node(tree, sc.start_state, np.zeros(p.n), -1)
    reach = p.dem.reach
    t0 = time.perf_counter()
    it = 0
    while tree.size < nodes and it < 50 * nodes:
        it += 1
        r, a = reach * math.sqrt(p.rng.random()), p.rng.uniform(-math.pi, math.pi)
        p.extend(tree, PointTarget(np.array([r * math.cos(a), r * math.sin(a)])))
    elapsed = time.perf_counter() - t0
    size = tree.size
    used = tree.nbytes()
    bitmap = used - tree.tried_log.nbytes() - 16 * size + p.n_inputs * size  # former layout
    return {"nodes": size, "us_per_node": 1e6 * elapsed / max(size - 1, 1),
            "bytes": used / size, "log_bytes": tree.tried_log.nbytes() / size,
            "alloc_bytes": tree.nbytes(used=False) / size, "bitmap_bytes": bitmap / size,
            "expansions": p.stats["expansions"] / max(size - 1, 1)}


def median_of(runs: list[dict], key: str) -> float:
    return statistics.median(r[key] for r in runs)


def arm_rows(nodes: int, old_nodes: int, runs: int) -> list[dict]:
    """One row per arm: medians of ``runs`` trees of ``nodes``, one all-m^n tree."""
    arms = [(f"random chain, n = {n}", chain_scenario(n)) for n in range(1, 7)]
    arms += [(f"{load_scenario(t).model.name} (`{t}`)", load_scenario(t)) for t in TASKS.values()]
    rows = []
    for label, sc in arms:
        n = sc.model.n_actuated
        opts = PlannerOptions()
        all_sets = opts.m**n
        grow(sc, 99, 10)  # warm-up (compiled kernels loaded, caches filled)
        new = [grow(sc, s, nodes) for s in range(runs)]
        old = [grow(sc, 0, old_nodes, max_input_sets=all_sets)]
        row = {"arm": label, "n": n, "k_n": opts.k**n, "m_n": all_sets,
               "sets": min(all_sets, opts.max_input_sets), "old_us": median_of(old, "us_per_node")}
        for key in ("nodes", "us_per_node", "bytes", "log_bytes", "alloc_bytes", "bitmap_bytes",
                    "expansions"):
            row[key] = median_of(new, key)
        rows.append(row)
        log.info("%s: %s", label, row)
    return rows


def task_rows(seeds: int) -> list[dict]:
    """Full searches of seeds 0..seeds-1 of the 2-, 3- and 4-joint tasks."""
    out = []
    for n, task in TASKS.items():
        for s in range(seeds):
            r = plan(task, seed=s)
            out.append({"task": task, "n": n, "seed": s, "status": r.status,
                        "nodes": r.stats["nodes"], "restarts": r.stats["restarts"],
                        "time_s": r.stats["time_s"], "motion_s": r.duration})
            log.info("%s seed %d: %s %d nodes %.1f s", task, s, r.status, r.stats["nodes"],
                     r.stats["time_s"])
    return out


def section(rows: list[dict], tasks: list[dict], args, command: str, run_s: float) -> str:
    lines = [BEGIN, "## Tree memory and time per node against n (issue 14, item 3)", "",
             f"Command: `{command}`  ", f"Machine: {machine_line()}  ",
             f"Date: {_dt.datetime.now(_dt.timezone.utc):%Y-%m-%d %H:%M} UTC; medians of "
             f"{args.runs} runs (seeds 0..{args.runs - 1}), one process; default options "
             f"(k = 5, m = 3, max_input_sets = 9, 80 RK4 steps per edge).", "",
             f"A forward tree grown to {args.nodes} nodes by the planner's blocks (workspace "
             "targets, `extend`).  *bytes/node*: every per-node array (used rows) plus the "
             "tried-input log; *log*: the log's share; *allocated*: with the doubling "
             "arrays' spare capacity; *k^n bitmap*: the same nodes in the former layout "
             "(a bool per input set per node).  *us/node*: wall time over the nodes added; "
             f"*all m^n*: one run of {args.old_nodes} nodes integrating every one of the m^n "
             "sampled sets per expansion (the former scheme).", "",
             "| arm | n | k^n | m^n | sets / expansion | nodes | bytes/node | log | allocated | "
             "k^n bitmap | us/node | us/node, all m^n | expansions/node |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['arm']} | {r['n']} | {r['k_n']} | {r['m_n']} | {r['sets']} | "
                     f"{r['nodes']:.0f} | {r['bytes']:.0f} | {r['log_bytes']:.0f} | "
                     f"{r['alloc_bytes']:.0f} | "
                     f"{r['bitmap_bytes']:.0f} | {r['us_per_node']:.0f} | {r['old_us']:.0f} | "
                     f"{r['expansions']:.2f} |")
    if tasks:
        lines += ["", "Full searches (`plan`, default options, 25,000-node budget) of the "
                  "rest-to-rest tasks:", "",
                  "| task | n | seed | status | nodes | restarts | time [s] | motion [s] |",
                  "|---|---:|---:|---|---:|---:|---:|---:|"]
        for t in tasks:
            lines.append(f"| `{t['task']}` | {t['n']} | {t['seed']} | {t['status']} | "
                         f"{t['nodes']} | {t['restarts']} | {t['time_s']:.1f} | "
                         f"{t['motion_s']:.1f} |")
        for task in TASKS.values():
            mine = [t for t in tasks if t["task"] == task]
            solved = [t for t in mine if t["status"] == "solved"]
            if solved:
                lines.append(f"\n`{task}`: {len(solved)}/{len(mine)} solved, median "
                             f"{statistics.median(t['nodes'] for t in solved):.0f} nodes, "
                             f"{statistics.median(t['time_s'] for t in solved):.1f} s.")
    lines += ["", f"Run time {run_s:.0f} s.", END]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nodes", type=int, default=2000, help="nodes per tree (default 2000)")
    ap.add_argument("--old-nodes", type=int, default=200,
                    help="nodes of the one tree grown with all m^n sets (default 200)")
    ap.add_argument("--runs", type=int, default=3, help="runs per arm, median (default 3)")
    ap.add_argument("--task-seeds", type=int, default=0,
                    help="also plan seeds 0..S-1 of the 2-, 3- and 4-joint tasks")
    ap.add_argument("--write", type=Path, help="replace the bench:nlinks section of this file")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    command = "python benchmarks/bench_nlinks.py " + shlex.join(argv or sys.argv[1:])
    t0 = time.perf_counter()
    rows = arm_rows(args.nodes, args.old_nodes, args.runs)
    tasks = task_rows(args.task_seeds) if args.task_seeds else []
    text = section(rows, tasks, args, command.strip(), time.perf_counter() - t0)
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
