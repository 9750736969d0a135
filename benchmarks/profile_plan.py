"""Where a plan's CPU goes: cProfile (CPU clock) over paper-task plans (issue 22, item 1).

Plans the scenario for each seed after a warm-up plan (numba kernels loaded) and prints
per seed the status, nodes, expansions and CPU seconds, then the profile sorted by
cumulative and by own time::

    python benchmarks/profile_plan.py --seeds 301-310 > profile.txt

cProfile inflates Python-heavy code more than compiled calls: read the shares, not the
absolute seconds.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from ffplanner.planners.rrt import plan
from ffplanner.problem.scenario import load_scenario


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper_task")
    ap.add_argument("--seeds", default="301-310")
    ap.add_argument("--max-nodes", type=int, default=25000)
    ap.add_argument("--lines", type=int, default=50)
    ap.add_argument("--dump", default=None, help="write the pstats file here")
    args = ap.parse_args()
    a, _, b = args.seeds.partition("-")
    sc = load_scenario(args.scenario)
    plan(sc, seed=0, options={"max_nodes": 200})  # warm-up
    prof = cProfile.Profile(time.process_time)
    total = 0.0
    for seed in range(int(a), int(b or a) + 1):
        c0 = time.process_time()
        prof.enable()
        r = plan(sc, seed=seed, options={"max_nodes": args.max_nodes})
        prof.disable()
        c = time.process_time() - c0
        total += c
        print(f"seed {seed}: {r.status}, {r.stats['nodes']} nodes, "
              f"{r.stats['expansions']} expansions, {c:.2f} s CPU", flush=True)
    print(f"total {total:.2f} s CPU")
    if args.dump:
        prof.dump_stats(args.dump)
    st = pstats.Stats(prof)
    st.sort_stats("cumulative").print_stats(args.lines)
    st.sort_stats("tottime").print_stats(args.lines)


if __name__ == "__main__":
    main()
