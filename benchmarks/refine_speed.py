"""Refinement CPU time on given plan files (compare two versions of the code side by side).

    python benchmarks/refine_speed.py [--objective time] PLAN.json ...
    # prints the median CPU [s], the effort ratio and (time) the durations found

Run it once per version (e.g. a checkout of an older commit on PYTHONPATH) on the same plan
files; the first refinement (kernel loading) is not timed.
"""

from __future__ import annotations

import statistics
import sys
import time


def main(argv: list[str]) -> int:
    import ffplanner

    objective = "effort"
    if argv[:1] == ["--objective"]:
        objective, argv = argv[1], argv[2:]
    ffplanner.refine(argv[0])  # untimed warm-up
    cpu, ratio, durations = [], [], []
    for path in argv:
        c0 = time.process_time()
        r = ffplanner.refine(path, objective=objective)
        cpu.append(time.process_time() - c0)
        st = r.stats["refine"]
        ratio.append(st["effort_after"] / st["effort_before"])
        durations.append(r.duration)
    print(f"{ffplanner.__file__}: {objective}, {len(cpu)} plans, median CPU "
          f"{statistics.median(cpu):.2f} s (each: {', '.join(f'{c:.1f}' for c in cpu)}), "
          f"median effort after/before {statistics.median(ratio):.3f}, durations "
          f"{', '.join(f'{d:.2f}' for d in durations)} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
