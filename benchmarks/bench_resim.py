"""The verification's DOP853 re-simulation and the tracking loop: compiled vs Python (issue 22).

Plans ``paper_task`` seed 1 (a reorientation plan: loops, then the arrival), then times,
in CPU seconds (median of ``--repeats``, after a warm-up), the DOP853 re-simulation of its
controls through scipy's ``solve_ivp`` (one call per control, as before) and through
:func:`ffplanner.core.dop853.dop853_controls`, and one computed-torque tracking of a
3 s minimum-jerk reference (60 + 40 controls of 50 steps) by the Python loop and by the
compiled one (:mod:`ffplanner.planners.rrt.arrive_kernels`)::

    python benchmarks/bench_resim.py
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from ffplanner.core.dop853 import dop853_controls
from ffplanner.core.dynamics import DEMDynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.planners.rrt import plan
from ffplanner.planners.rrt.arrive import track_reference
from ffplanner.planners.rrt.reorient import min_jerk
from ffplanner.plans.controls import as_arrays
from ffplanner.problem.scenario import load_scenario


def _cpu(fn, repeats: int) -> float:
    fn()
    out = []
    for _ in range(repeats):
        c0 = time.process_time()
        fn()
        out.append(time.process_time() - c0)
    return statistics.median(out)


def _scipy(dem, x0, taus, steps, dt):
    dyn = DEMDynamics(dem)
    n1 = len(x0) // 2
    x, samples = x0.copy(), [x0[None]]
    for tau, k in zip(taus, steps):
        def rhs(_t, s, tau=tau):
            return np.concatenate([s[n1:], dyn.forward_dynamics(s[:n1], s[n1:], tau)])
        sol = solve_ivp(rhs, (0.0, k * dt), x, method="DOP853", rtol=1e-10, atol=1e-12,
                        t_eval=np.linspace(dt, k * dt, int(k)))
        samples.append(sol.y.T)
        x = sol.y[:, -1]
    return np.concatenate(samples)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    sc = load_scenario("paper_task")
    r = plan(sc, seed=1)
    taus, steps = as_arrays(r.controls, sc.model.n_actuated)
    x0, dt = sc.start_state.copy(), r.dt
    print(f"plan: {r.status}, {len(steps)} controls, {int(steps.sum())} steps")
    a = _cpu(lambda: _scipy(sc.dem, x0, taus, steps, dt), args.repeats)
    b = _cpu(lambda: dop853_controls(sc.dem, x0, taus, steps, dt), args.repeats)
    print(f"DOP853 re-simulation: scipy {a * 1e3:.1f} ms, compiled {b * 1e3:.2f} ms "
          f"({a / b:.0f}x)")
    n1, lim = sc.model.n_bodies, sc.model.torque_limits
    a0, a1, T = np.array([0.3, -0.5]), np.array([-0.6, 0.8]), 3.0

    def refs(ts):
        sg, d, dd = min_jerk(np.minimum(ts / T, 1.0))
        return a0 + sg[:, None] * (a1 - a0), d[:, None] * (a1 - a0) / T, \
            dd[:, None] * (a1 - a0) / T**2

    def ref(t):
        p, v, acc = refs(np.array([t]))
        return p[0], v[0], acc[0]

    start = np.concatenate([[0.2], a0, np.zeros(n1)])

    def track(**kw):
        return track_reference(sc.dem, BatchPropagator(sc.dem), start, ref, 60, 40, 50, 0.05,
                               lim, 8.0, lambda x: bool(np.abs(x[n1:]).max() <= 0.01), **kw)

    a = _cpu(track, args.repeats)
    b = _cpu(lambda: track(references=refs, rate_settled=0.01), args.repeats)
    print(f"tracking ({len(track()[0])} controls): Python {a * 1e3:.1f} ms, compiled "
          f"{b * 1e3:.2f} ms ({a / b:.1f}x)")


if __name__ == "__main__":
    main()
