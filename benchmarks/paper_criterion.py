"""The paper's own success criterion on the paper task (issue 22, item 8).

Runs ``--preset paper`` (Algorithm 2 as written) with ``connect_ends_search: true``: the
first pair of nodes with rho < delta ends the search, as the paper counts a run solved.
One JSON line per seed (status by our re-simulated criterion, the paper's event and the
state jump at the joint, CPU seconds), then ``--summary`` over the files::

    python benchmarks/paper_criterion.py --seeds 0-49 > a.jsonl &
    python benchmarks/paper_criterion.py --seeds 50-99 > b.jsonl
    python benchmarks/paper_criterion.py --summary a.jsonl b.jsonl

The paper (Sec. 5) reports 89 of 100 runs solved and a mean of 3,827 nodes (1,604-16,445).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from ffplanner.planners.rrt import plan
from ffplanner.planners.rrt.presets import preset_options
from ffplanner.problem.scenario import load_scenario


def run(scenario: str, seeds: range, max_nodes: int, cpu_limit: float) -> None:
    """One JSON line per seed on stdout."""
    sc = load_scenario(scenario)
    opts = {**preset_options("paper"), "connect_ends_search": True, "max_nodes": max_nodes,
            "cpu_limit": cpu_limit}
    plan(sc, seed=10**6, options={**opts, "max_nodes": 100})  # warm-up (numba kernels)
    for seed in seeds:
        c0 = time.process_time()
        r = plan(sc, seed=seed, options=opts)
        cpu = time.process_time() - c0
        print(json.dumps({"seed": seed, "status": r.status, "nodes": r.stats["nodes"],
                          "paper_connection": r.stats.get("paper_connection"),
                          "cpu_s": round(cpu, 3)}), flush=True)


def summary(paths: list[str], max_nodes: int) -> None:
    """The paper's count, ours, and the jumps, as Markdown."""
    rows = [json.loads(line) for p in paths for line in open(p) if line.strip()]
    hit = [r for r in rows if r["paper_connection"] and r["paper_connection"]["nodes"]
           <= max_nodes]
    nodes = [r["paper_connection"]["nodes"] for r in hit]
    ours = sum(r["status"] == "solved" for r in rows)
    print(f"runs {len(rows)}; the paper's criterion (rho < delta within {max_nodes} nodes): "
          f"{len(hit)}; re-simulated (ours): {ours}")
    if nodes:
        print(f"nodes at the connection: mean {statistics.mean(nodes):.0f}, median "
              f"{statistics.median(nodes):.0f}, min-max {min(nodes)}-{max(nodes)}")
        for key in ("rho", "angle_jump_rad", "rate_jump_rad_s", "ee_gap_m", "impulse_Nms",
                    "base_impulse_Nms"):
            v = [r["paper_connection"][key] for r in hit]
            print(f"{key}: median {statistics.median(v):.4g}, min-max {min(v):.4g}-"
                  f"{max(v):.4g}")
    cpu = [r["cpu_s"] for r in rows]
    print(f"CPU s per run: median {statistics.median(cpu):.2f}, total {sum(cpu):.0f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper_task")
    ap.add_argument("--seeds", default="0-99")
    ap.add_argument("--max-nodes", type=int, default=25000)
    ap.add_argument("--cpu-limit", type=float, default=60.0)
    ap.add_argument("--summary", nargs="+", default=None)
    args = ap.parse_args()
    if args.summary:
        summary(args.summary, args.max_nodes)
        return
    a, _, b = args.seeds.partition("-")
    run(args.scenario, range(int(a), int(b or a) + 1), args.max_nodes, args.cpu_limit)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
