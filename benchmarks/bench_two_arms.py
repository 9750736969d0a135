"""Two-arm campaigns: scenarios x seeds, one JSON line per trial (resumable), then a table.

    nice python benchmarks/bench_two_arms.py two_arm_task two_arm_hold_base --seeds 50 \
        --cpu-limit 60 --out benchmarks/results/two_arms.jsonl
    nice python benchmarks/bench_two_arms.py benchmarks/tasks2arm/task_0??.yaml --seeds 1 \
        --cpu-limit 60 --out benchmarks/results/tasks2arm.jsonl
    nice python benchmarks/bench_two_arms.py hold-locked --seeds 10 --cpu-limit 10 \
        --out benchmarks/results/hold_locked.jsonl
    python benchmarks/bench_two_arms.py --report benchmarks/results/two_arms.jsonl ...

An untimed warm-up plan first (``--no-warm-up`` skips it): numba's kernels are loaded or
compiled before the first trial, whose CPU would otherwise include the compilation.
Each trial: ``planners.rrt.plan`` with the scenario's own options and a process-CPU cap
(``cpu_limit``); recorded: status, CPU [s] (``time.process_time``), nodes, the certified
clearance [m], the base attitude's range [rad] (the proven enclosure
``checks.base_attitude_range`` when the scenario has a band, else the sampled min/max of
theta_1), the worst final rate [rad/s] and the goal error [m]; a failed trial keeps its
reason.  ``hold-locked`` / ``hold-locked-free`` are ``two_arm_hold_base`` with arm b welded
to the base at its start angles (with / without the band; benchmarks/two_arm_hold.py).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np


def load(name: str):
    """The scenario ``name`` (a built-in name, a YAML file, or ``hold-locked[-free]``)."""
    from ffplanner.problem.scenario import load_scenario

    if name.startswith("hold-locked"):
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from two_arm_hold import _variants  # noqa: PLC0415

        variants = dict(_variants())
        return variants["arm b locked, no band" if name.endswith("free")
                        else "arm b locked, band"]
    return load_scenario(name)


def trial(name: str, seed: int, cpu_limit: float) -> dict:
    """One planned trial of scenario ``name`` as a JSON-able row."""
    from ffplanner.planners.rrt import plan

    sc = load(name)
    c0 = time.process_time()
    r = plan(sc, seed=seed, options={"cpu_limit": cpu_limit})
    cpu = time.process_time() - c0
    row = {"scenario": name, "seed": seed, "status": r.status, "cpu_s": cpu,
           "nodes": int(r.stats.get("nodes", 0)), "reason": r.message[:300]}
    if r.solved:
        th = np.asarray(r.states)[:, 0]
        rng = r.checks.get("base_attitude_range") or [float(th.min()), float(th.max())]
        row.update(cert_m=float(r.checks["certified_clearance_m"]),
                   att_lo=float(rng[0]), att_hi=float(rng[1]),
                   proven_band=r.checks.get("base_attitude_range") is not None,
                   rate=float(r.checks.get("final_max_rate", float("nan"))),
                   goal_m=float(r.checks.get("goal_error_m", float("nan"))),
                   motion_s=float(r.duration))
    return row


def report(paths: list[str]) -> None:
    """One markdown row per scenario of the JSON-line files ``paths``."""
    rows: dict[str, list[dict]] = {}
    for p in paths:
        for line in Path(p).read_text().splitlines():
            r = json.loads(line)
            key = "random two-arm tasks" if "tasks2arm" in r["scenario"] else r["scenario"]
            rows.setdefault(key, []).append(r)
    print("| task | solved | CPU s median (max) | nodes median | cert mm median (min) | "
          "base attitude range rad | worst rate rad/s | worst goal mm |")
    print("|---|---:|---:|---:|---:|---|---:|---:|")
    failed: list[dict] = []
    for key, rs in rows.items():
        ok = [r for r in rs if r["status"] == "solved"]
        cpu = [r["cpu_s"] for r in rs]
        cell = "—"
        if ok:
            cert = [1e3 * r["cert_m"] for r in ok]
            cell = (f"{statistics.median(r['nodes'] for r in ok):.0f} | "
                    f"{statistics.median(cert):.1f} ({min(cert):.1f}) | "
                    f"[{min(r['att_lo'] for r in ok):.3f}, {max(r['att_hi'] for r in ok):.3f}]"
                    f"{' (proven)' if ok[0]['proven_band'] else ' (sampled)'} | "
                    f"{max(r['rate'] for r in ok):.4f} | "
                    f"{1e3 * max(r['goal_m'] for r in ok):.2f}")
        else:
            cell = "— | — | — | — | —"
        print(f"| `{key}` | {len(ok)} / {len(rs)} | {statistics.median(cpu):.1f} "
              f"({max(cpu):.1f}) | {cell} |")
        failed += [r for r in rs if r["status"] != "solved"]
    print()
    for r in failed:  # the reason up to the closest node's goal error
        why = "; ".join(r["reason"].split("; ")[:2])
        print(f"* {Path(r['scenario']).stem} seed {r['seed']}: {why} ({r['nodes']} nodes)")


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="*")
    ap.add_argument("--seeds", type=int, default=50)
    ap.add_argument("--seed0", type=int, default=0)
    ap.add_argument("--cpu-limit", type=float, default=60.0)
    ap.add_argument("--out", default="two_arms.jsonl")
    ap.add_argument("--report", nargs="+", metavar="JSONL")
    ap.add_argument("--no-warm-up", action="store_true",
                    help="skip the untimed warm-up plan (two_arm_hold_base seed 1)")
    args = ap.parse_args(argv)
    if args.report:
        report(args.report)
        return 0
    if not args.no_warm_up:  # numba's kernels loaded (or compiled) outside the timed trials
        from ffplanner.planners.rrt import plan

        plan(load("two_arm_hold_base"), seed=1)
    out = Path(args.out)
    done = set()
    if out.exists():
        done = {(r["scenario"], r["seed"]) for r in map(json.loads, out.read_text().splitlines())}
    for name in args.scenario:
        for seed in range(args.seed0, args.seed0 + args.seeds):
            if (name, seed) in done:
                continue
            row = trial(name, seed, args.cpu_limit)
            with out.open("a") as f:
                f.write(json.dumps(row) + "\n")
            print(f"{name} seed {seed}: {row['status']} {row['cpu_s']:.1f} s CPU "
                  f"{row['nodes']} nodes", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
