"""The compiled DOP853 re-simulation (ffplanner.core.dop853) is scipy's solve_ivp DOP853.

The verification's independent re-simulation moved from ``scipy.integrate.solve_ivp`` (one
Python call per right-hand side) into one numba call; these tests hold it to scipy's
samples on random chains, torques, durations and moving starts, and to the ODE itself
(a law that holds for any correct integrator: zero angular momentum is conserved).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ffplanner.core.chains import random_chain
from ffplanner.core.dop853 import dop853_controls
from ffplanner.core.dynamics import DEMDynamics, mass_matrix
from ffplanner.model.dem import compute_dem
from ffplanner.problem.scenario import load_scenario


def _scipy_motion(dem, x0, taus, steps, dt, rtol=1e-10, atol=1e-12):
    """The loop continuous_check ran before: one solve_ivp per control."""
    dyn = DEMDynamics(dem)
    n1 = len(x0) // 2
    x, samples = np.asarray(x0, float).copy(), [np.asarray(x0, float)[None]]
    for tau, k in zip(taus, steps):
        def rhs(_t, s, tau=tau):
            return np.concatenate([s[n1:], dyn.forward_dynamics(s[:n1], s[n1:], tau)])
        T = k * dt
        sol = solve_ivp(rhs, (0.0, T), x, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=np.linspace(dt, T, int(k)))
        assert sol.success
        samples.append(sol.y.T)
        x = sol.y[:, -1]
    return np.concatenate(samples)


def _case(n: int, seed: int):
    rng = np.random.default_rng(seed)
    if n == 2 and seed % 2 == 0:
        sc = load_scenario("paper_task")
        dem, limits = sc.dem, sc.model.torque_limits
    else:
        model = random_chain(n, rng)
        dem, limits = compute_dem(model), model.torque_limits
    C = int(rng.integers(1, 8))
    taus = rng.uniform(-1.0, 1.0, (C, n)) * limits
    steps = rng.integers(1, 90, C)
    x0 = np.concatenate([rng.uniform(-1.0, 1.0, n + 1), rng.uniform(-0.8, 0.8, n + 1)])
    return dem, x0, taus, steps


@pytest.mark.parametrize("n,seed", [(1, 0), (2, 0), (2, 1), (3, 2), (4, 3)])
def test_compiled_dop853_matches_scipy(n, seed):
    """Every sample of the compiled motion equals scipy's to rounding (1e-11)."""
    dem, x0, taus, steps = _case(n, seed)
    dt = 1e-3
    got = dop853_controls(dem, x0, taus, steps, dt)
    want = _scipy_motion(dem, x0, taus, steps, dt)
    assert got.shape == want.shape == (1 + steps.sum(), 2 * (n + 1))
    assert np.abs(got - want).max() < 1e-11


def test_compiled_dop853_conserves_zero_momentum():
    """From rest under internal torques the angular momentum (first row of M dq) stays
    zero along the compiled motion (to the tolerances), and the motion is not trivial."""
    dem, _, taus, steps = _case(3, 5)
    x0 = np.zeros(8)
    x0[:4] = [0.3, 0.5, -0.4, 0.2]
    traj = dop853_controls(dem, x0, taus, steps, 1e-3)
    n1 = 4
    M = mass_matrix(dem, traj[:, :n1])
    L = np.einsum("kj,kj->k", M[:, 0, :], traj[:, n1:])
    assert np.abs(traj[-1, n1:]).max() > 1e-3
    assert np.abs(L).max() < 1e-9
