"""CPU time per plan of one checkout, for a side-by-side run against another (issue 22).

Runs the given scenario for each seed (default metric and options, the node budget and a
CPU cap), after one warm-up plan (numba kernels loaded, scipy imported), and prints one
JSON line per seed: status, nodes, CPU seconds (``time.process_time``) and wall seconds.
Run it with each checkout's own interpreter at the same time (one process per core), e.g.::

    /work/venv-base/bin/python benchmarks/speed_side_by_side.py --seeds 301-320 > base.jsonl &
    /work/venv-speed/bin/python benchmarks/speed_side_by_side.py --seeds 301-320 > new.jsonl
    python benchmarks/speed_side_by_side.py --summary base.jsonl new.jsonl

(``--fly`` drops the goal's rest condition; ``--scenario`` takes files too, repeatable.)
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time


def _seeds(text: str) -> list[int]:
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def run(args: argparse.Namespace) -> None:
    try:  # the layered layout, or (for the baseline checkout) the flat one before it
        from ffplanner.planners.rrt import plan
        from ffplanner.problem.scenario import fly_through, load_scenario
    except ImportError:
        from ffplanner.planner import plan
        from ffplanner.scenario import fly_through, load_scenario

    scenarios = []
    for name in args.scenario:
        sc = load_scenario(name)
        scenarios.append((name, fly_through(sc) if args.fly else sc))
    plan(scenarios[0][1], seed=0, options={"max_nodes": 200})  # warm-up
    opts = {"max_nodes": args.max_nodes, "cpu_limit": args.cpu_limit}
    for name, sc in scenarios:
        for seed in _seeds(args.seeds):
            c0, w0 = time.process_time(), time.perf_counter()
            r = plan(sc, seed=seed, options=opts)
            print(json.dumps({"scenario": os.path.basename(str(name)), "fly": args.fly,
                              "seed": seed, "status": r.status, "nodes": r.stats["nodes"],
                              "cpu_s": time.process_time() - c0,
                              "wall_s": time.perf_counter() - w0,
                              "load": os.getloadavg()[0]}), flush=True)


def summary(paths: list[str]) -> None:
    for p in paths:
        rows = [json.loads(line) for line in open(p)]
        cpu = [r["cpu_s"] for r in rows]
        ok = sum(r["status"] == "solved" for r in rows)
        print(f"{p}: {ok}/{len(rows)} solved, CPU s median {statistics.median(cpu):.3f}, "
              f"mean {statistics.fmean(cpu):.3f}, nodes median "
              f"{statistics.median(r['nodes'] for r in rows):.0f}, load median "
              f"{statistics.median(r['load'] for r in rows):.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", default=None)
    ap.add_argument("--seeds", default="301-320")
    ap.add_argument("--fly", action="store_true")
    ap.add_argument("--max-nodes", type=int, default=25000)
    ap.add_argument("--cpu-limit", type=float, default=10.0)
    ap.add_argument("--summary", nargs="+", metavar="JSONL")
    args = ap.parse_args()
    if args.summary:
        summary(args.summary)
        return
    args.scenario = args.scenario or ["paper_task"]
    run(args)


if __name__ == "__main__":
    sys.exit(main())
