"""CPU per expansion: the compiled expansion against the generic path (issue 22, item 1).

Grows a paper-task tree (forward, default options) to ``--nodes`` nodes, then expands the
same random nodes towards the same random targets twice from the same generator state:
with the built-in parts (one compiled call: sampling, integration, checks, early stop) and
with the generic path (``BatchPropagator.propagate`` over every step, then the SAT world's
compiled ``valid_paths``: the same kernels, called separately, as before this change).
Prints CPU microseconds per expansion (median of ``--repeats``)::

    python benchmarks/bench_expansion.py
"""

from __future__ import annotations

import argparse
import copy
import statistics
import time

import numpy as np

from ffplanner.collision.world import SATWorld
from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions
from ffplanner.problem.scenario import load_scenario


class GenericSAT(SATWorld):
    """The SAT world under another type: the expansion takes the generic path."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=2000)
    ap.add_argument("--expansions", type=int, default=400)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    sc = load_scenario("paper_task")
    opts = PlannerOptions.from_dict(sc.planner)
    p = KinodynamicRRT(sc, opts, np.random.default_rng(0))
    tree = p.new_tree(+1)
    p.add_node(tree, sc.start_state, np.zeros(p.n), -1)
    while tree.size < args.nodes:
        p.extend(tree, p.target_features(p.sample_state()))
    world = p.world
    generic = GenericSAT(world.model, world.dem, world.obstacles, self_margin=world.self_margin,
                         limit_margin=world.limit_margin)
    rng = np.random.default_rng(1)
    nodes = rng.integers(0, tree.size, size=args.expansions)
    targets = [p.target_features(p.sample_state()) for _ in nodes]
    times: dict[str, list[float]] = {"compiled": [], "generic": []}
    for _ in range(args.repeats):
        for name, w in (("compiled", world), ("generic", generic)):
            p.rng = np.random.default_rng(2)
            p.world = w
            grown = copy.deepcopy(tree)  # the same tried logs and CVFs for both
            c0 = time.process_time()
            for i, t in zip(nodes, targets):
                p.expand_node(grown, int(i), t)
            times[name].append((time.process_time() - c0) / len(nodes) * 1e6)
    for name, v in times.items():
        print(f"{name}: {statistics.median(v):.0f} us CPU per expansion "
              f"(median of {args.repeats})")


if __name__ == "__main__":
    main()
