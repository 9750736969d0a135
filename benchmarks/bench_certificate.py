"""Cost and tightness of the continuous-time clearance certificate on real plans.

For each built-in scenario the planner is run with a fixed seed; its plan is re-simulated
three ways from the start state under the held torques: the planner's RK4 at its dt (what
``certified_clearance`` is given), DOP853 at rtol 1e-10 on the same grid (the continuous
check's samples) and DOP853 at rtol 1e-12 every dt / 10 (the *truth*).  Reported: the number
of intervals, the certificate's cost (median of ``--repeats`` calls), the certificate, the
sampled clearance (every checked pair at the RK4 samples), the dense truth, and the samples'
error in the absolute angles / rates against the truth (what the certificate's allowance must
cover).  The last rows time the same paper plan in the 18-obstacle cluttered map of
:func:`ffplanner.collision.random_maps.cluttered_map`, with and without the bounding-box
shortcut.

Usage::

    python benchmarks/bench_certificate.py [--seed 1] [--repeats 9] [--write BENCHMARKS.md]
"""

from __future__ import annotations

import argparse
import datetime as _dt
import platform
import shlex
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import write_section  # noqa: E402

from ffplanner.collision import SATWorld, certify_clearance, pair_distances  # noqa: E402
from ffplanner.collision.random_maps import cluttered_map  # noqa: E402
from ffplanner.core.dynamics import DEMDynamics  # noqa: E402
from ffplanner.planners.rrt import plan  # noqa: E402
from ffplanner.plans.checks import resimulate  # noqa: E402
from ffplanner.problem.scenario import load_scenario  # noqa: E402

SECTION = "certificate"
BEGIN = f"<!-- bench:{SECTION} -->"
END = f"<!-- /bench:{SECTION} -->"
SCENARIOS = ("paper_task", "two_obstacles", "narrow_passage")


def dop853(dem, x0, controls, dt, rtol, factor=1):
    """DOP853 samples every dt / factor under the held torques, the start included."""
    dyn = DEMDynamics(dem)
    n1 = len(x0) // 2
    out, x = [x0[None]], np.asarray(x0, dtype=float)
    for c in controls:
        tau, T, k = np.asarray(c.tau), c.steps * dt, c.steps * factor
        sol = solve_ivp(lambda _t, s, tau=tau: np.concatenate(
            [s[n1:], dyn.forward_dynamics(s[:n1], s[n1:], tau)]), (0.0, T), x,
            method="DOP853", rtol=rtol, atol=rtol * 1e-2, t_eval=np.linspace(T / k, T, k))
        out.append(sol.y.T)
        x = sol.y[:, -1]
    return np.concatenate(out)


def timed(fn, repeats: int) -> tuple[float, object]:
    fn()  # compile / warm
    ts, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def sample_error(a, b, n1):
    d = np.cumsum(a, axis=1) - np.cumsum(b, axis=1)
    return np.abs(d[:, :n1]).max(), np.abs(d[:, n1:]).max()


def run(seed: int, repeats: int) -> str:
    rows = ["| plan | intervals | cost [ms] | certificate [mm] | sampled [mm] | dense truth [mm] "
            "| weakest pair | RK4 error [rad, rad/s] | DOP853 1e-10 error |",
            "|---|---|---|---|---|---|---|---|---|"]
    paper = None
    for name in SCENARIOS:
        sc = load_scenario(name)
        res = plan(sc, seed=seed)
        if not res.solved:
            rows.append(f"| {name} | not solved (seed {seed}) | | | | | | | |")
            continue
        dt = res.dt
        world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
        X = resimulate(sc, world, res.controls, dt, res.integrator).trajectory
        taus = np.concatenate([np.repeat(np.asarray(c.tau)[None], c.steps, 0)
                               for c in res.controls if c.steps])
        n1 = sc.model.n_bodies
        cost, cert = timed(lambda w=world, x=X, d=dt, t=taus: certify_clearance(w, x, d, t),
                           repeats)
        truth_states = dop853(sc.dem, X[0], res.controls, dt, 1e-12, factor=10)
        cont = dop853(sc.dem, X[0], res.controls, dt, 1e-10)
        truth = np.maximum(pair_distances(world, np.cumsum(truth_states[:, :n1], 1)), 0).min()
        sampled = pair_distances(world, np.cumsum(X[:, :n1], 1)).min()
        e_rk = sample_error(X, truth_states[::10], n1)
        e_dp = sample_error(cont, truth_states[::10], n1)
        rows.append(f"| {name} (seed {seed}) | {len(X) - 1} | {cost * 1e3:.1f} "
                    f"| {cert.clearance * 1e3:.3f} | {sampled * 1e3:.3f} | {truth * 1e3:.3f} "
                    f"| {cert.weakest_pair} | {e_rk[0]:.1e}, {e_rk[1]:.1e} "
                    f"| {e_dp[0]:.1e}, {e_dp[1]:.1e} |")
        if name == "paper_task":
            paper = (sc, X, taus, dt)
    if paper is not None:
        sc, X, taus, dt = paper
        clutter = SATWorld(sc.model, sc.dem, cluttered_map())
        for tight in (False, True):
            cost, cert = timed(lambda t=tight: certify_clearance(clutter, X, dt, taus,
                                                                 tight_everywhere=t), repeats)
            label = "exact everywhere" if tight else "default"
            rows.append(f"| paper plan, 18-obstacle map ({label}) | {len(X) - 1} "
                        f"| {cost * 1e3:.1f} | {cert.clearance * 1e3:.3f} | | | "
                        f"{cert.weakest_pair} | | |")
    cmd = "python benchmarks/" + " ".join(shlex.quote(a) for a in
                                         [Path(sys.argv[0]).name, *sys.argv[1:]])
    head = (f"{BEGIN}\n## Clearance certificate\n\n`{cmd}` on {platform.node()} "
            f"({platform.processor() or platform.machine()}), {_dt.date.today()}. Cost: "
            f"median of {repeats} calls of `certify_clearance` (defaults: refine 8, "
            "bounding-box shortcut). Errors: max over the samples of the absolute angles / "
            "rates against DOP853 rtol 1e-12.\n\n")
    return head + "\n".join(rows) + f"\n{END}\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--write", type=Path, default=None, help="replace the section in FILE")
    args = ap.parse_args(argv)
    text = run(args.seed, args.repeats)
    print(text)
    if args.write is not None:
        write_section(args.write, BEGIN, END, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
