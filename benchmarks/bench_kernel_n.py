"""ns per DEM evaluation of ``BatchPropagator`` (RK4, 9 rows x 80 steps: one expansion) for
n = 1..6 actuated joints (random chains, :func:`ffplanner.chains.random_chain`), CPU time,
median of ``--repeats``.  Usage: ``python benchmarks/bench_kernel_n.py [--repeats 7]``."""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from ffplanner.core.chains import random_chain
from ffplanner.core.integrators import BatchPropagator
from ffplanner.model.dem import compute_dem
from ffplanner.problem.scenario import load_scenario


def ns_per_eval(dem, limits, repeats: int, calls: int = 100) -> float:
    prop = BatchPropagator(dem, dt=0.005)
    rng = np.random.default_rng(0)
    taus = rng.uniform(-1, 1, (9, len(limits))) * limits
    x0 = np.zeros(2 * len(dem.W))
    prop.propagate(x0, taus, 80)
    times = []
    for _ in range(repeats):
        t = time.process_time()
        for _ in range(calls):
            prop.propagate(x0, taus, 80)
        times.append((time.process_time() - t) / (calls * 9 * 80 * 4))
    return 1e9 * statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    sc = load_scenario("paper_task")
    print(f"UARM-E (n = 2): {ns_per_eval(sc.dem, sc.model.torque_limits, args.repeats):.0f} ns")
    for n in range(1, 7):
        model = random_chain(n, np.random.default_rng(n))
        print(f"n = {n}: {ns_per_eval(compute_dem(model), model.torque_limits, args.repeats):.0f}"
              " ns")


if __name__ == "__main__":
    main()
