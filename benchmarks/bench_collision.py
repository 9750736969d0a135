"""Benchmark: full-arm validity checks per second, SAT vs Coal vs Pinocchio, side by side.

One check = the arm's whole world check for one DEM configuration: joint limits, every SM
body against every obstacle, the non-adjacent body pairs.  Configurations are drawn
uniformly *within* the joint limits (so no check is cut short by the limits), base attitude
in [-pi, pi].  Two maps: the paper task's single box, and 20 seeded obstacles (boxes and
convex polygons) around the arm (0.28..0.60 m from the system CoM).  Each figure is the
median of ``--repeats`` timed runs after a warm-up run (numba compilation excluded).  All
checkers run in this one process on one thread (the numba kernels are serial).

Usage::

    python benchmarks/bench_collision.py                       # print the Markdown table
    python benchmarks/bench_collision.py --write BENCHMARKS.md # and update that section

``--write`` replaces the text between ``<!-- bench:collision -->`` and
``<!-- /bench:collision -->`` in the file (appending the section, or creating the file, if
absent); other sections are left alone.
"""

from __future__ import annotations

import argparse
import datetime as dt
import logging
import math
import os
import platform
import shlex
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import write_section  # noqa: E402

from ffplanner.collision.random_maps import cluttered_map  # noqa: E402

log = logging.getLogger("bench_collision")

BEGIN = "<!-- bench:collision -->"
END = "<!-- /bench:collision -->"
TARGET_SAT_1_OBSTACLE = 200_000  # checks/s, one obstacle, one core, SAT


def machine() -> str:
    """CPU model (``/proc/cpuinfo``), core counts and library versions, one line."""
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        usable = os.cpu_count()
    import coal
    import numba
    import pinocchio

    return (f"{cpu}, {os.cpu_count()} logical cores ({usable} usable); Python "
            f"{platform.python_version()}, numpy {np.__version__}, numba {numba.__version__}, "
            f"pin {pinocchio.__version__}, coal {getattr(coal, '__version__', '?')}")


def rate(fn: Callable[[np.ndarray], object], Q: np.ndarray, repeats: int
         ) -> tuple[float, float]:
    """Median checks per second of ``fn(Q)`` over ``repeats`` timed runs (after a warm-up),
    and the spread (max - min) / median of the per-run rates."""
    fn(Q[: min(len(Q), 100)])
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(Q)
        rates.append(len(Q) / (time.perf_counter() - t0))
    med = statistics.median(rates)
    return med, (max(rates) - min(rates)) / med


def per_call(world) -> Callable[[np.ndarray], list[bool]]:
    """A loop of single-configuration ``is_valid`` calls, as a planner without batching."""
    def run(Q: np.ndarray) -> list[bool]:
        return [world.is_valid(q) for q in Q]
    return run


def run(args: argparse.Namespace) -> str:
    """Measure every checker on both maps; return the Markdown section (markers included)."""
    from ffplanner.collision import CoalWorld, PinocchioCollisionWorld, SATWorld
    from ffplanner.problem.scenario import load_scenario

    try:
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover
        load = "unknown"
    paper = load_scenario("paper_task")
    model, dem = paper.model, paper.dem
    maps = {"1 obstacle (paper task)": paper.obstacle_polygons,
            "20 obstacles": cluttered_map(n=20)}
    rng = np.random.default_rng(args.seed)
    lo, hi = model.joint_lower, model.joint_upper

    def configs(k: int) -> np.ndarray:
        return np.column_stack([rng.uniform(-math.pi, math.pi, k),
                                rng.uniform(lo, hi, (k, len(lo)))])

    Q_big = configs(args.n_sat)
    # (row label, factory(obstacles) -> world, call(world) -> fn(Q), number of configs)
    rows: list[tuple[str, Callable, Callable, int]] = [
        (f"SATWorld.valid, batched ({args.n_sat:,} configs per call)",
         lambda ob: SATWorld(model, dem, ob), lambda w: w.valid, args.n_sat),
        ("SATWorld.is_valid, one call per config",
         lambda ob: SATWorld(model, dem, ob), per_call, args.n_call),
        ("CoalWorld.valid, pair by pair",
         lambda ob: CoalWorld(model, dem, ob, broad_phase=False), lambda w: w.valid,
         args.n_coal),
        ("CoalWorld.valid, broad phase (DynamicAABBTree)",
         lambda ob: CoalWorld(model, dem, ob, broad_phase=True), lambda w: w.valid,
         args.n_coal),
        ("PinocchioCollisionWorld.valid, pair list",
         lambda ob: PinocchioCollisionWorld(model, dem, ob), lambda w: w.valid, args.n_pin),
        ("PinocchioCollisionWorld.valid, broad phase",
         lambda ob: PinocchioCollisionWorld(model, dem, ob, broad_phase=True),
         lambda w: w.valid, args.n_pin),
        ("PinocchioCollisionWorld.is_valid, one call per config (sm_state_from_dem)",
         lambda ob: PinocchioCollisionWorld(model, dem, ob), per_call, args.n_call),
    ]
    table: dict[str, dict[str, tuple[float, float]]] = {label: {} for label, *_ in rows}
    notes = []
    for map_name, obstacles in maps.items():
        ref = SATWorld(model, dem, obstacles).valid(Q_big)
        notes.append(f"{map_name}: {100 * ref.mean():.1f} % of the configurations are valid")
        for label, make, call, k in rows:
            world = make(obstacles)
            Q = Q_big[:k]
            r, spread = rate(call(world), Q, args.repeats)
            got = np.asarray(call(world)(Q), dtype=bool)
            n_dis = int((got != ref[:k]).sum())
            if n_dis:
                notes.append(f"{label} / {map_name}: {n_dis} answers differ from SAT")
            table[label][map_name] = (r, spread)
            log.info("%-75s %-24s %12.0f checks/s", label, map_name, r)

    sat_1 = table[rows[0][0]][next(iter(maps))][0]
    met = "met" if sat_1 >= TARGET_SAT_1_OBSTACLE else "NOT met"
    cmd = shlex.join(["python", *sys.argv])
    lines = [
        BEGIN,
        "## Collision: full-arm validity checks per second",
        "",
        f"Command: `{cmd}`  ",
        f"Machine: {machine()}  ",
        f"Date: {dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}; "
        f"median of {args.repeats} repeats; one thread; configurations uniform within the "
        f"joint limits (seed {args.seed}); load average before the run {load}.",
        "",
        "One check = joint limits, every SM body vs every obstacle, the non-adjacent body pair. "
        "`spread` = (max - min) / median of the repeats' rates (the machine is shared: other "
        "jobs inflate it).",
        "",
        "| checker | " + " | ".join(f"{m}: checks/s | spread" for m in maps) + " |",
        "|---|" + "---:|---:|" * len(maps),
    ]
    for label, *_ in rows:
        cells = " | ".join(f"{table[label][m][0]:,.0f} | {100 * table[label][m][1]:.0f} %"
                           for m in maps)
        lines.append(f"| {label} | {cells} |")
    lines += [
        "",
        f"Target (SAT, 1 obstacle, one core): >= {TARGET_SAT_1_OBSTACLE:,} checks/s: "
        f"**{met}** ({sat_1:,.0f} /s, batched).",
        "",
        *[f"- {n}" for n in notes],
        END,
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--write", type=Path, help="update this Markdown file's collision section")
    p.add_argument("--repeats", type=int, default=5, help="timed runs per figure (median)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--n-sat", type=int, default=100_000, help="configs per batched SAT call")
    p.add_argument("--n-call", type=int, default=20_000, help="configs for per-call loops")
    p.add_argument("--n-coal", type=int, default=5_000, help="configs for CoalWorld")
    p.add_argument("--n-pin", type=int, default=20_000, help="configs for Pinocchio")
    args = p.parse_args(argv)
    if args.repeats < 5:
        p.error("--repeats must be >= 5")
    logging.basicConfig(level=logging.INFO, format="%(message)s", stream=sys.stderr)
    section = run(args)
    print(section, end="")
    if args.write is not None:
        write_section(args.write, BEGIN, END, section)
        log.info("wrote %s", args.write)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
