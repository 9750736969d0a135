"""Goals anywhere in the workspace and base attitudes over their range: the reorientation.

    python benchmarks/bench_reorient.py [--tasks 20] [--cpu-limit 30] [--procs 2]
        [--targets free,boxes,paper] [--planner birrt|ompl-RRT] [--fly-through]
        [--write BENCHMARKS.md]

Three targets (issue 20), each ``--tasks`` tasks made from seed i (task i), one search
each (seed 0, ``--cpu-limit`` s of CPU, the default options), ``--procs`` processes:

* **free**: UARM-E in free space, a random rest start (base attitude uniform, joints
  uniform within the limits, keeping the default margins) and a rest goal (tolerance 0.01 m, rates
  <= 0.01 rad/s) at the end-effector of another random collision-free configuration;
* **boxes**: the same with 1-3 random boxes (sides 0.03-0.10 m, centres 0.15-0.55 m from
  the CoM, any angle) kept when the start keeps the default margins and the goal has an
  IK solution that keeps them (goals a user would pick, not a witness's);
* **paper**: the paper task with a final base attitude (tolerance 0.05 rad) drawn
  uniformly over the circle and kept when the goal has an IK solution with it that keeps
  the default margins (the feasible range at the goal).

A failure says ``unreachable`` (no collision-free goal configuration: the planner's
set-up error) or ``gave up`` (the budget ran out; with the reorientation's failed loops
by reason, e.g. ``collision``).  ``--planner ompl-RRT`` runs OMPL's control RRT on the
same tasks (its constant-torque edges do not stop at rest: ``--fly-through`` drops the
goals' ``max_rate`` for it and for ours alike).  Reported: solved / tasks, median
CPU time of the search [s], median motion duration [s], the median number of loop
turns of the reorienting plans and how many plans reoriented.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import multiprocessing as mp
import shlex
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import emit  # noqa: E402
from bench_propagation import cpu_model  # noqa: E402

from ffplanner.collision import SATWorld  # noqa: E402
from ffplanner.core.kinematics import end_effector, solve_ik  # noqa: E402
from ffplanner.errors import InputError  # noqa: E402
from ffplanner.planners.parts import planning_worlds  # noqa: E402
from ffplanner.planners.registry import Budget, solve  # noqa: E402
from ffplanner.planners.rrt import plan  # noqa: E402
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT  # noqa: E402
from ffplanner.planners.rrt.reorient import direct_swing  # noqa: E402
from ffplanner.problem.options import PlannerOptions  # noqa: E402
from ffplanner.problem.scenario import load_scenario, scenario_from_dict  # noqa: E402

BEGIN, END = "<!-- bench:reorient -->", "<!-- /bench:reorient -->"
TARGETS = ("free", "boxes", "paper")
#: built-in scenarios as targets: task i is the scenario searched with seed i
SCENARIOS = ("paper_task", "two_obstacles", "narrow_passage")
REST = {"tolerance": 0.01, "max_rate": 0.01}
FLY = ", goals flown through (no max_rate)"


def _random_q(model, world, rng) -> np.ndarray:
    while True:
        q = np.concatenate(([rng.uniform(-np.pi, np.pi)],
                            rng.uniform(model.joint_lower, model.joint_upper)))
        if world.is_valid(q):
            return q


def _boxes(rng) -> list[dict]:
    out = []
    for _ in range(int(rng.integers(1, 4))):
        r, a = rng.uniform(0.15, 0.55), rng.uniform(-np.pi, np.pi)
        out.append({"box": {"center": [float(r * np.cos(a)), float(r * np.sin(a))],
                            "size": [float(x) for x in rng.uniform(0.03, 0.10, 2)],
                            "angle": float(rng.uniform(0, np.pi))}})
    return out


def margin_world(sc):
    """The validity checker of the default margins (clearance from obstacles and between
    the arm's bodies, joints inside their limits by limit_margin): starts and goal
    configurations that keep them.  (Until reorient3's last commits the tasks were checked
    without the margins, and the planner refused a few as unreachable; the tasks that keep
    the margins are the same as then.)"""
    opts = PlannerOptions()
    return planning_worlds(sc, opts.clearance, limit_margin=opts.limit_margin)[0]


def _goal_free(sc, world, rng) -> bool:
    """A collision-free IK solution of the scenario's goal exists."""
    g = sc.goal
    att = None if g.base_attitude is None else (g.base_attitude, 0.8 * g.attitude_tolerance)
    try:
        solve_ik(sc.model, sc.dem, g.end_effector, rng, accept=world.is_valid,
                 base_attitude=att)
    except InputError:
        return False
    return True


def make_task(target: str, i: int) -> dict:
    """Scenario dict of task ``i`` of ``target`` (deterministic in i)."""
    if target in SCENARIOS:
        return load_scenario(target).to_dict()
    rng = np.random.default_rng(1000 * (TARGETS.index(target) + 1) + i)
    paper = load_scenario("paper_task")
    model, dem = paper.model, paper.dem
    while True:
        if target == "paper":
            d = paper.to_dict()
            d["goal"] = {**d["goal"], "base_attitude": float(rng.uniform(-np.pi, np.pi)),
                         "attitude_tolerance": 0.05}
            sc = scenario_from_dict(d)
            if _goal_free(sc, margin_world(sc), rng):
                return d
            continue
        obstacles = _boxes(rng) if target == "boxes" else []
        d = {"model": "uarm-e", "obstacles": obstacles}
        world = margin_world(scenario_from_dict({**d, "start": {"q": [0, 1, 1]},
                                                 "goal": {"q": [0, 1, 1]}}))
        start = _random_q(model, world, rng)
        goal_q = _random_q(model, SATWorld(model, dem, []), rng)
        ee = end_effector(dem, goal_q)
        d.update(start={"q": [float(x) for x in start]},
                 goal={"end_effector": [float(x) for x in ee], **REST})
        sc = scenario_from_dict(d)
        if _goal_free(sc, world, rng):
            return d


def machine_line() -> str:
    """CPU, logical CPUs, OS, Python and numpy (no optional libraries needed)."""
    import os
    import platform

    return (f"{cpu_model()}, {os.cpu_count()} logical CPUs; {platform.system()} "
            f"{platform.release()}; Python {platform.python_version()}, numpy {np.__version__}")


def nearest_box(d: dict) -> float:
    """The smallest distance [m] from the system CoM (the origin) to a box corner's
    circle: centre distance minus half the diagonal (UARM-E's base corners are 0.21 m
    from its centre, so a base turn sweeps boxes nearer than about that)."""
    return min((float(np.hypot(*o["box"]["center"]) - 0.5 * np.hypot(*o["box"]["size"]))
                for o in d["obstacles"] if "box" in o), default=float("inf"))


def fly_through(d: dict) -> dict:
    """The task without the rest conditions (a goal passed through: what OMPL's RRT,
    whose edges are constant torques, can solve)."""
    goal = {k: v for k, v in d["goal"].items() if k != "max_rate"}
    return {**d, "goal": goal}


def parse_sets(items: list[str]) -> dict:
    """``key=value`` planner options (values read as JSON when they parse, else text)."""
    out = {}
    for item in items:
        key, _, text = item.partition("=")
        try:
            out[key] = json.loads(text)
        except json.JSONDecodeError:
            out[key] = text
    return out


def start_swing(d: dict, sets: dict) -> str:
    """The start's direct swing onto the goal (:func:`~ffplanner.planners.rrt.reorient.
    direct_swing`): "valid", "collides" or "no shape" ("moving" for a moving start)."""
    sc = scenario_from_dict(d)
    if np.any(sc.start_state[len(sc.start_q):] != 0.0):
        return "moving"
    opts = PlannerOptions.from_dict({**sc.planner, **sets})
    return direct_swing(KinodynamicRRT(sc, opts, np.random.default_rng(0)).arrival,
                        sc.start_state)


def run_task(args: tuple) -> dict:
    target, i, cpu, planner, fly, sets, swing = args
    d = make_task(target, i)
    if fly:
        d = fly_through(d)
    if swing and start_swing(d, sets) != swing:
        return {"target": target, "task": i, "status": "skipped"}
    seed = i if target in SCENARIOS else 0
    t0 = time.process_time()
    try:
        if planner == "birrt":
            r = plan(scenario_from_dict(d), seed=seed, options={"cpu_limit": cpu, **sets})
        else:
            r = solve(scenario_from_dict(d), planner, seed=seed, budget=Budget(cpu_limit=cpu))
    except InputError as exc:
        return {"target": target, "task": i, "status": "unreachable", "why": str(exc),
                "cpu": time.process_time() - t0}
    st = r.stats
    why = {k: v for k, v in st.get("reorient_failures", {}).items() if v}
    if d["obstacles"] and not r.solved:
        why["nearest box corner [m from the CoM]"] = round(nearest_box(d), 2)
    return {"target": target, "task": i,
            "status": "solved" if r.solved else "gave up",
            "cpu": time.process_time() - t0, "duration": r.duration,
            "reoriented": st.get("reorient_successes", 0) > 0,
            "turns": st.get("reorient_turns", 0), "nodes": st.get("nodes", 0),
            "swing": st.get("direct_swing", ""),
            "why": ", ".join(f"{k} {v}" for k, v in why.items())}


def summary(rows: list[dict]) -> list[str]:
    lines = ["| target | solved | median CPU [s] | max CPU [s] | median motion [s] | "
             "reoriented | median loop turns | failures |",
             "|---|---|---|---|---|---|---|---|"]
    for target in TARGETS + SCENARIOS:
        rs = [r for r in rows if r["target"] == target]
        if not rs:
            continue
        ok = [r for r in rs if r["status"] == "solved"]
        reo = [r for r in ok if r["reoriented"]]
        fails = [f"task {r['task']}: {r['status']}"
                 + (f" (failed loops: {r['why']})" if r.get("why") else "")
                 for r in sorted(rs, key=lambda r: r["task"]) if r["status"] != "solved"]

        def med(xs):
            return f"{statistics.median(xs):.1f}" if xs else "-"
        lines.append(f"| {target} | {len(ok)}/{len(rs)} | {med([r['cpu'] for r in rs])} | "
                     f"{max(r['cpu'] for r in rs):.1f} | {med([r['duration'] for r in ok])} | "
                     f"{len(reo)} | {med([r['turns'] for r in reo])} | "
                     f"{', '.join(fails) or 'none'} |")
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", type=int, default=20)
    ap.add_argument("--cpu-limit", type=float, default=30.0)
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--targets", default=",".join(TARGETS))
    ap.add_argument("--planner", default="birrt", help="birrt (ours) or a registered "
                    "planner, e.g. ompl-RRT")
    ap.add_argument("--fly-through", action="store_true",
                    help="drop the goals' rest conditions (max_rate)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a planner option (ours), e.g. reorient_after=1000; repeatable")
    ap.add_argument("--swing", default="", help="only the tasks whose start's direct "
                    "swing is this (valid, collides, no shape): the others do not depend on "
                    "option reorient_start")
    ap.add_argument("--first", type=int, default=0, help="first task index")
    ap.add_argument("--rows", type=Path, help="also write the rows here (JSON lines)")
    ap.add_argument("--write", type=Path)
    args = ap.parse_args(argv)
    targets = [t for t in args.targets.split(",") if t]
    sets = parse_sets(args.set)
    jobs = [(t, i, args.cpu_limit, args.planner, args.fly_through, sets, args.swing)
            for t in targets for i in range(args.first, args.first + args.tasks)]
    t0 = time.perf_counter()
    with mp.get_context("fork").Pool(args.procs) as pool:
        rows = []
        for r in pool.imap_unordered(run_task, jobs):
            if r["status"] == "skipped":
                continue
            rows.append(r)
            if args.rows:
                with args.rows.open("a") as fh:
                    fh.write(json.dumps(r) + "\n")
            print(f"{r['target']} {r['task']}: {r['status']} {r['cpu']:.1f} s CPU "
                  f"{r.get('duration', 0):.1f} s motion turns {r.get('turns', 0)} "
                  f"nodes {r.get('nodes', 0)} {r.get('why', '')}",
                  file=sys.stderr, flush=True)
    wall = time.perf_counter() - t0
    cmd = "python benchmarks/bench_reorient.py " + shlex.join(argv or sys.argv[1:])
    text = "\n".join([
        BEGIN, "## Reorientation: goals anywhere, base attitudes over their range "
        "(bench:reorient)", "", f"`{cmd}` -- {_dt.date.today()}, {machine_line()}; "
        f"{args.procs} processes, {wall:.0f} s wall.", "",
        f"Planner {args.planner}{FLY if args.fly_through else ''}"
        f"{(', options ' + ', '.join(args.set)) if args.set else ''}. "
        f"One search per task (seed 0, default options, {args.cpu_limit:g} s CPU cap; "
        "CPU time of the search process). See the script's docstring for the tasks.", "",
        *summary(rows), "", END])
    return emit(text, args.write, BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
