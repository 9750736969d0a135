"""The compiled tracking loop (planners/rrt/arrive_kernels.py) is the Python loop it replaces.

Property tests over random chains, states and references: the compiled passive inverse
dynamics equals :func:`ffplanner.core.dynamics.passive_inverse_dynamics` (and reproduces the
asked accelerations through the forward dynamics, the law it inverts), and
:func:`~ffplanner.planners.rrt.arrive.track_reference` gives the same controls and states
compiled and in Python, with a settle predicate that refuses the first rate-settled state.
"""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.core.chains import random_chain
from ffplanner.core.dynamics import DEMDynamics, fd_work, passive_inverse_dynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.model.dem import compute_dem
from ffplanner.planners.rrt.arrive import track_reference
from ffplanner.planners.rrt.arrive_kernels import compiled_tracking, passive_torques
from ffplanner.planners.rrt.reorient import min_jerk


def _chain(n: int):
    model = random_chain(n, np.random.default_rng(10 + n))
    return model, compute_dem(model)


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_passive_torques_match_numpy_and_invert_the_dynamics(n):
    _, dem = _chain(n)
    rng = np.random.default_rng(n)
    dyn = DEMDynamics(dem)
    for _ in range(5):
        x = np.concatenate([rng.uniform(-2, 2, n + 1), rng.uniform(-1, 1, n + 1)])
        dda = rng.uniform(-3, 3, n)
        tau = np.empty(n)
        passive_torques(x, dda, dem.W, dem.lc, dem.mass, dem.inertia, fd_work(n + 1), tau)
        want, _ = passive_inverse_dynamics(dem, x[: n + 1], x[n + 1:], dda)
        assert np.allclose(tau, want, rtol=1e-12, atol=1e-13)
        acc = dyn.forward_dynamics(x[: n + 1], x[n + 1:], tau)
        assert np.allclose(acc[1:], dda, rtol=1e-9, atol=1e-10)


@pytest.mark.parametrize("n,seed", [(2, 0), (2, 1), (3, 2)])
def test_compiled_tracking_equals_the_python_loop(n, seed):
    model, dem = _chain(n)
    n1 = n + 1
    rng = np.random.default_rng(seed)
    a0, a1 = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    T = float(rng.uniform(1.0, 3.0))

    def references(ts):
        sg, d, dd = min_jerk(np.minimum(ts / T, 1.0))
        return (a0 + sg[:, None] * (a1 - a0), d[:, None] * (a1 - a0) / T,
                dd[:, None] * (a1 - a0) / T**2)

    def reference(t):
        a, b, c = references(np.array([t]))
        return a[0], b[0], c[0]

    calls = []

    def settled(x):  # refuses the first rate-settled state: the loop must resume
        calls.append(1)
        return bool(np.abs(x[n1:]).max() <= 0.02) and len(calls) > 1

    x0 = np.concatenate([[0.1], a0, rng.uniform(-0.3, 0.3, n1)])
    runs = []
    for kw in ({}, {"references": references, "rate_settled": 0.02}):
        prop = BatchPropagator(dem, dt=0.001)
        assert compiled_tracking(prop, dem)
        calls.clear()
        out = track_reference(dem, prop, x0, reference, int(np.ceil(T / 0.05)), 60, 50, 0.05,
                              model.torque_limits, 8.0, settled, **kw)
        runs.append((out, prop.steps_propagated))
    ((c1, t1, x1), s1), ((c2, t2, x2), s2) = runs
    assert len(c1) == len(c2) and s1 == s2 == 50 * len(c1)
    assert t1.shape == t2.shape == (1 + 50 * len(c1), 2 * n1)
    assert np.abs(np.array([c.tau for c in c1]) - np.array([c.tau for c in c2])).max() < 1e-12
    assert np.abs(t1 - t2).max() < 1e-12 and np.array_equal(x2, t2[-1])
