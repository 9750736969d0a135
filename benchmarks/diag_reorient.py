"""Where the CPU goes and why loops are refused, per task of bench_reorient (issue 20).

    python benchmarks/diag_reorient.py --target boxes --tasks 14 [--first 0] [--cpu-limit 30]

One search per task (seed 0, default options) with the reorientation instrumented: CPU time
[s] and calls of the steering (steer, nested: choose_loop's candidate sizing, _try's
execution and arrival, hot_loops), the forward nodes' arrivals (try_arrive) and the
verification; and for every loop refused by its poses, the kind of segment of its first
invalid pose (stop, line, loop, line out) and why (collision_report of the planner's world;
"valid" there: only a margin is broken).  Prints one JSON line per task.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_reorient import make_task  # noqa: E402

from ffplanner.collision.world import collision_report  # noqa: E402
from ffplanner.errors import InputError  # noqa: E402
from ffplanner.planners.rrt import kinodynamic, plan, reorient  # noqa: E402
from ffplanner.problem.scenario import scenario_from_dict  # noqa: E402

CPU: Counter = Counter()
WHY: Counter = Counter()
CALLS: Counter = Counter()


def timed(cls, name):
    fn = getattr(cls, name)

    def wrapper(*a, **k):
        t0 = time.process_time()
        try:
            return fn(*a, **k)
        finally:
            CPU[name] += time.process_time() - t0
            CALLS[name] += 1
    setattr(cls, name, wrapper)


def explain_poses(self, theta0, segs, a_end=None):
    """poses_valid, and on failure the first invalid pose's segment and reason."""
    parts = [seg.eval(np.linspace(0.0, 1.0, seg.samples()))[0] for seg in segs]
    kinds = []
    for seg, p in zip(segs, parts):
        kind = ("stop" if seg.v0 is not None else
                "loop" if seg.geom.__name__ == "geom" and seg.geom.__qualname__.startswith(
                    "_loop_geom") else "line")
        kinds += [kind] * len(p)
    A = np.concatenate(parts)
    if a_end is not None:
        A = np.concatenate([A, A[-1] + reorient._LINE * (a_end - A[-1])])
        kinds += ["line out"] * len(reorient._LINE)
    Q = np.column_stack([reorient.attitude_along(self.dem, theta0, A), A])
    ok = self.world.valid(Q)
    if np.all(ok):
        return True
    i = int(np.flatnonzero(~ok)[0])
    why = collision_report(self.world, Q[i])
    why = why.split(" (")[0] if "joint" in why else why
    WHY[f"{kinds[i]}: {why[:60]}"] += 1
    return False


def run(target: str, i: int, cpu: float) -> dict:
    CPU.clear(), WHY.clear(), CALLS.clear()
    d = make_task(target, i)
    t0 = time.process_time()
    try:
        r = plan(scenario_from_dict(d), seed=0, options={"cpu_limit": cpu})
    except InputError as exc:
        return {"task": i, "status": "unreachable", "why": str(exc)[:120]}
    st = r.stats
    return {"task": i, "status": "solved" if r.solved else "gave up",
            "cpu": round(time.process_time() - t0, 1), "nodes": st.get("nodes"),
            "swing": st.get("direct_swing"), "attempts": st.get("reorient_attempts"),
            "duration": r.duration if r.solved else None,
            "cpu_parts": {k: round(v, 1) for k, v in CPU.items()},
            "calls": dict(CALLS), "failures": st.get("reorient_failures"),
            "refused": dict(WHY.most_common(8)),
            "boxes": [o["box"] for o in d["obstacles"]]}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--target", default="boxes")
    ap.add_argument("--tasks", type=int, default=14)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--cpu-limit", type=float, default=30.0)
    args = ap.parse_args()
    reorient.ReorientSteer.poses_valid = explain_poses
    for name in ("steer", "choose_loop", "_try", "hot_loops"):
        timed(reorient.ReorientSteer, name)
    timed(kinodynamic.KinodynamicRRT, "verify")
    timed(kinodynamic.KinodynamicRRT, "try_arrive")
    for i in range(args.first, args.first + args.tasks):
        print(json.dumps(run(args.target, i, args.cpu_limit)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
