"""Closest Neighbor: the compiled pass (planner/nearest.py) against the numpy pass of b14890c
(one uniform per node), at 2,000 and 25,000 nodes, CPU time per query.

Usage: ``python benchmarks/bench_nearest.py``
"""

from __future__ import annotations

import time

import numpy as np

from ffplanner.planners.rrt.nearest import nearest_euclidean


def main() -> None:
    rng = np.random.default_rng(0)
    for N in (2000, 25000):
        F = 7
        feats = rng.normal(size=(N, F))
        alive = rng.random(N) > 0.05
        cvf = np.where(rng.random(N) < 0.5, rng.random(N) * 0.3, 0.0)
        t = rng.normal(size=F)
        nearest_euclidean(feats, t, alive, cvf, N, True, rng)
        R = 2000
        t0 = time.process_time()
        for _ in range(R):
            nearest_euclidean(feats, t, alive, cvf, N, True, rng)
        c = (time.process_time() - t0) / R
        t0 = time.process_time()
        for _ in range(200):
            d = np.sqrt(np.einsum("ij,ij->i", feats - t, feats - t))
            d = np.where((rng.random(N) < cvf) | ~alive, np.inf, d)
            int(np.argmin(d))
        o = (time.process_time() - t0) / 200
        print(f"{N} nodes: compiled {c * 1e6:.1f} us, b14890c's numpy pass {o * 1e6:.1f} us")


if __name__ == "__main__":
    main()
