"""CPU time per plan of two checkouts of ffplanner, side by side (the cost of the
CPU-independent search path, docs/determinism.md).

After an untimed warm-up (each checkout compiles into its own numba cache), each round
plans the same (scenario, seed) list once with each checkout, in a fresh
subprocess per checkout (its directory first on ``sys.path``), alternating
which goes first.  Prints, per plan, the median CPU time (``time.process_time``) of each
checkout and the nodes; plans whose counts differ between the checkouts did different
search work and are marked.

    python benchmarks/determinism_cost.py --before ../main --after . --rounds 3
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

PLANS = [("paper_task", s) for s in range(4)] + [("narrow_passage", s) for s in range(2)] \
    + [("two_obstacles", s) for s in range(2)]

_CHILD = """
import json, sys, time
# this checkout's ffplanner, not the one an editable install points at
sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in repr(f).lower()]
sys.path[:] = [sys.argv[2]] + [p for p in sys.path if "__editable__" not in p]
from ffplanner.planners.rrt import plan
plan("paper_task", seed=0, options={"max_nodes": 50})  # load the kernels
out = []
for name, seed in json.loads(sys.argv[1]):
    t = time.process_time()
    r = plan(name, seed=seed, options={"max_nodes": 3000})
    out.append([time.process_time() - t, r.stats["nodes"], r.status])
print(json.dumps(out))
"""


def run(checkout: str, plans, cache: str) -> list:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache}
    res = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(plans),
                          os.path.abspath(checkout)], env=env,
                         capture_output=True, text=True, check=True, cwd="/")
    return json.loads(res.stdout.splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="checkout of the reference version")
    ap.add_argument("--after", required=True, help="checkout of the new version")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    times: dict[str, list] = {"before": [], "after": []}
    nodes: dict[str, list] = {}
    tmp = tempfile.mkdtemp(prefix="ffplanner-cost-")  # each checkout's own numba cache
    for which in ("before", "after"):  # warm-up (compiles), not timed
        run(getattr(a, which), PLANS[:1], os.path.join(tmp, which))
    for k in range(a.rounds):
        order = ["before", "after"] if k % 2 == 0 else ["after", "before"]
        for which in order:
            got = run(getattr(a, which), PLANS, os.path.join(tmp, which))
            times[which].append([g[0] for g in got])
            nodes[which] = [(g[1], g[2]) for g in got]
    print(f"{'plan':22s} {'before s':>9s} {'after s':>9s}  nodes before/after")
    tb, ta = [], []
    for i, (name, seed) in enumerate(PLANS):
        b = statistics.median(r[i] for r in times["before"])
        f = statistics.median(r[i] for r in times["after"])
        same = nodes["before"][i][0] == nodes["after"][i][0]
        if same:
            tb.append(b)
            ta.append(f)
        print(f"{name + ' ' + str(seed):22s} {b:9.3f} {f:9.3f}  {nodes['before'][i][0]}/"
              f"{nodes['after'][i][0]}{'' if same else '  (other search: not compared)'}")
    print(f"same-search plans: {len(tb)}; total CPU {sum(tb):.2f} s before, {sum(ta):.2f} s "
          f"after ({100 * (sum(ta) / sum(tb) - 1):+.1f} %); median ratio "
          f"{statistics.median(x / y for x, y in zip(ta, tb)):.3f}")


if __name__ == "__main__":
    main()
