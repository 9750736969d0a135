"""DEM integration steps per second for UARM-E: Pinocchio per call vs the compiled paths.

Measured side by side in one run, on the same start state (the paper task's, at rest) and
torques (uniform within the limits, fixed seed):

1. Pinocchio ABA per call: ``simulate(PinocchioDEM(model), ...)`` (one Python call per
   dynamics evaluation);
2. the closed-form numba kernel per call: ``simulate(DEMDynamics(dem), ...)``;
3. ``BatchPropagator.propagate`` with 9 inputs (the planner's m^n) and 100 inputs;
4. ``pin.abaInParallel`` over the batch, the integrator in vectorized numpy.

A *step* is one integrator step of one state (RK4: 4 dynamics evaluations, Euler: 1).
Each figure is the median of ``--repeats`` timed repeats, interleaved across the paths
(each repeat runs its workload enough times to last about ``--min-time`` seconds).
Ratios are against Pinocchio per call with the same integrator, in the same run.  Every
path's final states are compared with ``BatchPropagator`` on the same inputs (column
``max |dx|``).

Usage::

    python benchmarks/bench_propagation.py [--repeats 7] [--write BENCHMARKS.md]

Prints a Markdown table; ``--write FILE`` replaces (or appends) the section between
``<!-- bench:propagation -->`` and ``<!-- /bench:propagation -->`` in FILE, leaving the
rest of the file untouched.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import logging
import os
import platform
import shlex
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import write_section  # noqa: E402

log = logging.getLogger("bench_propagation")

SECTION = "propagation"
BEGIN = f"<!-- bench:{SECTION} -->"
END = f"<!-- /bench:{SECTION} -->"
TARGET_RATIO = 10.0
EVALS_PER_STEP = {"rk4": 4, "euler": 1}


@dataclass
class Row:
    """One measured path: throughput in steps/s (one integrator step of one state)."""

    path: str
    method: str
    batch: int
    steps_per_call: int
    seconds_per_step: float  # median over repeats
    spread: float  # (max - min) / median of the repeats
    max_dx: float  # final-state difference vs BatchPropagator on the same inputs

    @property
    def steps_per_s(self) -> float:
        return 1.0 / self.seconds_per_step

    @property
    def evals_per_s(self) -> float:
        return EVALS_PER_STEP[self.method] * self.steps_per_s


# ----------------------------------------------------------------------------- machine


def cpu_model() -> str:
    """CPU model name from /proc/cpuinfo (or platform.processor())."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def physical_cores() -> int | None:
    """Physical cores (distinct (physical id, core id) pairs in /proc/cpuinfo)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return None
    cores = set()
    for block in text.strip().split("\n\n"):
        fields = dict(
            (k.strip(), v.strip()) for k, _, v in (ln.partition(":") for ln in block.splitlines())
        )
        if "core id" in fields:
            cores.add((fields.get("physical id", "0"), fields["core id"]))
    return len(cores) or None


def machine_line() -> str:
    """One line: CPU, cores, OS, Python and library versions."""
    import numba
    import pinocchio

    phys = physical_cores()
    logical = os.cpu_count()
    cores = f"{phys} cores / {logical} logical CPUs" if phys else f"{logical} logical CPUs"
    return (f"{cpu_model()}, {cores}; {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {np.__version__}, "
            f"numba {numba.__version__}, pin {pinocchio.__version__}")


# ----------------------------------------------------------------------------- timing


def calibrate(fn: Callable[[], object], min_time: float) -> int:
    """Calls of ``fn`` that last about ``min_time`` seconds (after a warm-up call)."""
    fn()  # warm-up (numba compile / load, caches)
    t0 = time.perf_counter()
    fn()
    one = max(time.perf_counter() - t0, 1e-7)
    return max(1, int(round(min_time / one)))


def time_interleaved(fns: list[Callable[[], object]], repeats: int, min_time: float
                     ) -> list[tuple[float, float]]:
    """Median seconds per call of each ``fns[i]`` and the relative spread of its repeats.

    Repeats are interleaved (repeat r of every workload, then repeat r + 1, ...), so a
    change in the machine's load during the run affects all workloads alike and the ratios
    stay fair.  A repeat of workload i calls it a calibrated number of times, ~min_time s.
    """
    reps = [calibrate(fn, min_time) for fn in fns]
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            for _ in range(reps[i]):
                fn()
            times[i].append((time.perf_counter() - t0) / reps[i])
    out = []
    for ts in times:
        med = statistics.median(ts)
        out.append((med, (max(ts) - min(ts)) / med))
    return out


def aba_parallel_integrate(pool, threads: int, X0: np.ndarray, tau_full: np.ndarray, dt: float,
                           steps: int, method: str) -> np.ndarray:
    """Integrate a batch with ``pin.abaInParallel``; X0 (B, 2(n+1)), tau_full (n+1, B).

    The state is kept column-wise, (2(n+1), B); the stages are vectorized numpy as in
    :func:`ffplanner.core.integrators.step`.  Returns the final states (B, 2(n+1)).
    """
    import pinocchio as pin

    n1 = tau_full.shape[0]
    X = np.ascontiguousarray(X0.T)

    def f(S: np.ndarray) -> np.ndarray:
        return np.concatenate([S[n1:], pin.abaInParallel(threads, pool, S[:n1], S[n1:],
                                                          tau_full)])

    for _ in range(steps):
        if method == "euler":
            X = X + dt * f(X)
        else:
            k1 = f(X)
            k2 = f(X + 0.5 * dt * k1)
            k3 = f(X + 0.5 * dt * k2)
            k4 = f(X + dt * k3)
            X = X + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    return X.T


def run(repeats: int = 7, min_time: float = 0.2, dt: float = 0.001) -> list[Row]:
    """Measure every path; returns the rows in table order."""
    import pinocchio as pin

    from ffplanner.core.dynamics import DEMDynamics, PinocchioDEM
    from ffplanner.core.integrators import BatchPropagator, simulate
    from ffplanner.core.pinocchio_models import dem_pin_model
    from ffplanner.model.dem import compute_dem
    from ffplanner.model.loading import load_model

    model = load_model("uarm-e")
    dem = compute_dem(model)
    n1 = model.n_bodies
    x0 = np.concatenate([[0.0, 1.2, 0.6], np.zeros(n1)])  # the paper task's start, at rest
    rng = np.random.default_rng(0)
    limits = np.array([b.torque_limit for b in model.bodies[1:]])
    taus = rng.uniform(-limits, limits, size=(100, n1 - 1))
    pin_dem = PinocchioDEM(model, dem)
    kernel = DEMDynamics(dem)
    pin_model = dem_pin_model(model, dem)
    threads_all = os.cpu_count() or 1

    S1 = 500  # steps per per-call run
    cases: list[tuple[str, str, int, int, Callable[[], np.ndarray], float]] = []

    def add(path: str, method: str, batch: int, steps: int, fn: Callable[[], np.ndarray],
            reference: np.ndarray) -> None:
        dx = float(np.abs(np.asarray(fn()) - reference).max())
        cases.append((path, method, batch, steps, fn, dx))

    for method in ("rk4", "euler"):
        prop = BatchPropagator(dem, dt=dt, method=method)

        def batched(B: int, S: int, prop=prop) -> np.ndarray:
            return prop.propagate(x0, taus[:B], S)[:, -1]

        ref1 = batched(1, S1)[0]
        add("Pinocchio `aba` per call (`simulate`)", method, 1, S1,
            lambda m=method: simulate(pin_dem, x0, taus[0], dt, S1, m)[-1], ref1)
        add("numba kernel per call (`simulate`)", method, 1, S1,
            lambda m=method: simulate(kernel, x0, taus[0], dt, S1, m)[-1], ref1)
        for B, S in ((9, 20), (9, 1000), (100, 20)):
            add("`BatchPropagator.propagate`", method, B, S,
                lambda B=B, S=S, f=batched: f(B, S), batched(B, S))
        if method == "rk4":
            for B, threads in ((9, 1), (100, 1), (100, threads_all)):
                if threads == 1 and B == 100 and threads_all == 1:
                    continue
                pool = pin.ModelPool(pin_model, threads)
                X0 = np.repeat(x0[None], B, axis=0)
                full = np.zeros((n1, B))
                full[1:] = taus[:B].T
                S = 20
                add(f"`pin.abaInParallel` ({threads} thread{'s' if threads > 1 else ''})",
                    method, B, S,
                    lambda pool=pool, t=threads, X0=X0, full=full, S=S:
                        aba_parallel_integrate(pool, t, X0, full, dt, S, "rk4"),
                    batched(B, S))

    log.info("timing %d workloads, %d interleaved repeats of ~%g s", len(cases), repeats,
             min_time)
    timed = time_interleaved([c[4] for c in cases], repeats, min_time)
    rows: list[Row] = []
    for (path, method, batch, steps, _fn, dx), (sec, spread) in zip(cases, timed):
        row = Row(path, method, batch, steps, sec / (batch * steps), spread, dx)
        rows.append(row)
        log.info("%-38s %-5s B=%-3d %4d steps/call: %10.0f steps/s (spread %.0f %%, "
                 "max |dx| %.1e)", path, method, batch, steps, row.steps_per_s,
                 100 * spread, dx)
    return rows


# ----------------------------------------------------------------------------- report


def _fmt_rate(x: float) -> str:
    if x >= 1e6:
        return f"{x / 1e6:.2f} M"
    if x >= 1e3:
        return f"{x / 1e3:.1f} k"
    return f"{x:.0f}"


def markdown_table(rows: list[Row]) -> str:
    """The results as a Markdown table (ratios vs Pinocchio per call, same integrator)."""
    base = {r.method: r.steps_per_s for r in rows if r.path.startswith("Pinocchio")}
    head = ("| path | integrator | batch | steps/call | steps/s | evaluations/s | ns/evaluation "
            "| vs Pinocchio per call | spread | max \\|dx\\| |")
    sep = "|" + "|".join(["---"] * 3 + ["---:"] * 7) + "|"
    lines = [head, sep]
    for r in rows:
        ns = 1e9 / r.evals_per_s
        lines.append(
            f"| {r.path} | {r.method.upper() if r.method == 'rk4' else 'Euler'} | {r.batch} "
            f"| {r.steps_per_call} | {_fmt_rate(r.steps_per_s)} | {_fmt_rate(r.evals_per_s)} "
            f"| {ns:.0f} | {r.steps_per_s / base[r.method]:.1f}x | {100 * r.spread:.0f} % "
            f"| {r.max_dx:.0e} |"
        )
    return "\n".join(lines)


def target_line(rows: list[Row]) -> str:
    """Whether every BatchPropagator row reaches the target ratio."""
    base = {r.method: r.steps_per_s for r in rows if r.path.startswith("Pinocchio")}
    batched = [r for r in rows if "BatchPropagator" in r.path]
    worst = min(batched, key=lambda r: r.steps_per_s / base[r.method])
    ratio = worst.steps_per_s / base[worst.method]
    verdict = "met" if ratio >= TARGET_RATIO else "NOT met"
    return (f"Target (batched >= {TARGET_RATIO:.0f}x per-call Pinocchio): **{verdict}** — "
            f"the slowest `BatchPropagator` row ({worst.method}, batch {worst.batch}, "
            f"{worst.steps_per_call} steps/call) is {ratio:.0f}x.")


def section(rows: list[Row], command: str, repeats: int, min_time: float) -> str:
    """The whole Markdown section, markers included."""
    when = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "?"
    return "\n".join([
        BEGIN,
        "## DEM propagation (UARM-E, 3 DEM joints)",
        "",
        f"- Machine: {machine_line()}",
        f"- Command: `{command}`",
        f"- Run: {when}; load average before the run {load}; median of {repeats} repeats of "
        f"~{min_time:g} s each, interleaved across the paths; dt = 0.001 s.",
        "- A *step* is one integrator step of one state (RK4 = 4 dynamics evaluations, "
        "Euler = 1). Ratios are steps/s against Pinocchio `aba` per call with the same "
        "integrator, in the same run. `max |dx|` is the largest final-state difference "
        "from `BatchPropagator` on the same inputs. `spread` = (max - min) / median of the "
        "repeats. Batch 9 with 20 steps/call is one planner expansion (m^n = 9 inputs, "
        "`steps` = 20), call overhead included. Multi-threaded rows need idle cores: with "
        "other jobs on the machine (see the load average) OpenMP threads wait on each other "
        "and such a row can collapse.",
        "",
        markdown_table(rows),
        "",
        target_line(rows),
        END,
    ])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=7, help="timed repeats (median; >= 5)")
    p.add_argument("--min-time", type=float, default=0.2, help="seconds per repeat")
    p.add_argument("--write", metavar="FILE", help="replace our section of this Markdown file")
    p.add_argument("-v", "--verbose", action="store_true")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(name)s: %(message)s")
    if args.repeats < 5:
        p.error("--repeats must be >= 5")
    command = shlex.join([sys.executable, *sys.argv]) if argv is None else shlex.join(
        ["bench_propagation.py", *argv])
    rows = run(repeats=args.repeats, min_time=args.min_time)
    text = section(rows, command, args.repeats, args.min_time)
    print(markdown_table(rows))
    print()
    print(target_line(rows))
    if args.write:
        write_section(Path(args.write), BEGIN, END, text)
        log.info("wrote section %r of %s", SECTION, args.write)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
