"""Refinement CPU time on given plan files (compare two versions of the code side by side).

    python benchmarks/refine_speed.py PLAN.json ...   # prints median CPU [s] and effort ratio

Run it once per version (e.g. a checkout of an older commit on PYTHONPATH) on the same plan
files; the first refinement (kernel loading) is not timed.
"""

from __future__ import annotations

import statistics
import sys
import time


def main(argv: list[str]) -> int:
    import ffplanner

    ffplanner.refine(argv[0])  # untimed warm-up
    cpu, ratio = [], []
    for path in argv:
        c0 = time.process_time()
        r = ffplanner.refine(path)
        cpu.append(time.process_time() - c0)
        st = r.stats["refine"]
        ratio.append(st["effort_after"] / st["effort_before"])
    print(f"{ffplanner.__file__}: {len(cpu)} plans, median CPU {statistics.median(cpu):.2f} s, "
          f"total {sum(cpu):.1f} s, median effort after/before {statistics.median(ratio):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
