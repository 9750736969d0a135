"""The base held still by the second arm: `two_arm_hold_base` with both arms free against the
same task with arm b locked at its start angles (ffplanner.arm_lock), and without the band.

    python benchmarks/two_arm_hold.py [--seeds N] [--cpu-limit S]
    # per variant: solved / seeds, median CPU [s] (time.process_time), median nodes,
    # and the base attitude's range over the motion

Variants: *two arms, band* (the scenario); *arm b locked, band* (the same robot, arm b welded
to the base: only arm a moves); *arm b locked, no band* (how far arm a alone turns the base).
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time

import numpy as np


def _variants():
    from ffplanner.core.arm_lock import lock_arm
    from ffplanner.model.dem import compute_dem
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("two_arm_hold_base")
    locked, q0 = lock_arm(sc.model, "b3", sc.start_q)
    ldem = compute_dem(locked).with_lead(0)
    lsc = dataclasses.replace(sc, name="hold_base-b-locked", model=locked, dem=ldem,
                              start_q=q0, start_dq=None)
    free = dataclasses.replace(lsc, name="hold_base-b-locked-no-band", path_attitude=None)
    return [("two arms, band", sc), ("arm b locked, band", lsc), ("arm b locked, no band", free)]


def main(argv: list[str]) -> int:
    from ffplanner.planners.rrt import plan

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--cpu-limit", type=float, default=30.0)
    args = ap.parse_args(argv)
    print("| variant | solved | median CPU s | median nodes | base attitude range (rad; "
          "proven with the band, sampled without) |")
    print("|---|---:|---:|---:|---|")
    for label, sc in _variants():
        cpu, nodes, lo, hi, ok = [], [], [], [], 0
        for seed in range(args.seeds):
            c0 = time.process_time()
            r = plan(sc, seed=seed, options={"cpu_limit": args.cpu_limit})
            cpu.append(time.process_time() - c0)
            nodes.append(r.stats["nodes"])
            if r.solved:
                ok += 1
                th = np.asarray(r.states)[:, 0]
                rng = r.checks.get("base_attitude_range", [float(th.min()), float(th.max())])
                lo.append(rng[0])
                hi.append(rng[1])
        span = (f"[{min(lo):.3f}, {max(hi):.3f}] (median width "
                f"{statistics.median(np.subtract(hi, lo)):.3f})" if lo else "—")
        print(f"| {label} | {ok} / {args.seeds} | {statistics.median(cpu):.2f} | "
              f"{statistics.median(nodes):.0f} | {span} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
