"""CPU time of the reorientation's loop search (issues 22 and 24): ``choose_loop`` from
random rest states to the goal roots, for a chain (the paper task) and a tree (two arms).

Builds the planner (default options) of each scenario, draws ``--cases`` rest states in
the planning world (joints uniform within the limits, base attitude uniform) from a fixed
seed, and times ``ReorientSteer.choose_loop`` from each to every goal root (no accept
callback: the candidates' path integrals, their self-collision screen and the secant
sizing), after one untimed call (numba loaded).  Prints one JSON line per scenario: the
median CPU ms per call (``time.process_time``, median of ``--repeat`` runs over the cases)
and the number of loops found.  Run it on two checkouts at the same time to compare
(each with its own interpreter, or ``PYTHONPATH`` on an exported source tree)::

    nice python benchmarks/bench_loop_search.py > new.jsonl &
    PYTHONPATH=/tmp/main-src nice python benchmarks/bench_loop_search.py > old.jsonl
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np


def run(name: str, cases: int, repeat: int) -> dict:
    """Median CPU ms per choose_loop call on scenario ``name``."""
    from ffplanner.planners.rrt import PlannerOptions
    from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario(name)
    rrt = KinodynamicRRT(sc, PlannerOptions.from_dict(sc.planner), np.random.default_rng(0))
    reo = rrt.reorient
    roots = rrt.goal_states()
    rng = np.random.default_rng(7)
    n1 = reo.n1
    starts = []
    while len(starts) < cases:
        q = np.concatenate(([rng.uniform(-np.pi, np.pi)], rng.uniform(reo.lo, reo.hi)))
        if rrt.world.is_valid(q):
            starts.append(q)
    reo.hot_loops()  # built once per planner (not what is timed)
    reo.choose_loop(float(starts[0][0]), starts[0][1:n1], roots[0][:n1])
    times, found = [], 0
    for _ in range(repeat):
        c0 = time.process_time()
        found = 0
        for q in starts:
            for root in roots:
                found += len(reo.choose_loop(float(q[0]), q[1:n1], root[:n1]))
        times.append(1e3 * (time.process_time() - c0) / (len(starts) * len(roots)))
    return {"scenario": name, "calls": len(starts) * len(roots), "ms_per_call":
            statistics.median(times), "loops_found": found}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", default=None)
    ap.add_argument("--cases", type=int, default=6)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    for name in args.scenario or ["paper_task", "two_arm_task"]:
        print(json.dumps(run(name, args.cases, args.repeat)), flush=True)


if __name__ == "__main__":
    main()
