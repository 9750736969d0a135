"""The compiled DEM kernel and batched propagator against per-call Pinocchio ABA."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplanner.core.dynamics import DEMDynamics, PinocchioDEM
from ffplanner.core.integrators import BatchPropagator, simulate, step


@pytest.fixture(scope="module")
def pin_dem(uarm, uarm_dem):
    return PinocchioDEM(uarm, uarm_dem)


@pytest.fixture(scope="module")
def kernel(uarm_dem):
    return DEMDynamics(uarm_dem)


state = st.tuples(
    st.floats(-np.pi, np.pi), st.floats(-2.5, 2.5), st.floats(-2.5, 2.5),
    st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2),
    st.floats(-0.1, 0.1), st.floats(-0.1, 0.1),
)


@given(state)
def test_kernel_equals_pinocchio_aba(pin_dem, kernel, s):
    s = np.array(s)
    q, dq, tau = s[:3], s[3:6], s[6:]
    np.testing.assert_allclose(kernel.forward_dynamics(q, dq, tau),
                               pin_dem.forward_dynamics(q, dq, tau), rtol=0, atol=1e-10)


@pytest.mark.parametrize("method", ["euler", "rk4"])
@pytest.mark.parametrize("dt", [0.001, -0.001])
def test_batched_propagator_equals_per_call_pinocchio(uarm_dem, pin_dem, method, dt):
    rng = np.random.default_rng(11)
    x0 = np.r_[rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 3)]
    taus = rng.uniform(-0.1, 0.1, size=(9, 2))
    out = BatchPropagator(uarm_dem, dt=dt, method=method).propagate(x0, taus, 200)
    assert out.shape == (9, 200, 6)
    for b in range(9):
        ref = simulate(pin_dem, x0, taus[b], dt, 200, method)
        np.testing.assert_allclose(out[b], ref[1:], rtol=0, atol=1e-10)


def test_per_row_start_states(uarm_dem, kernel):
    rng = np.random.default_rng(2)
    X0 = rng.uniform(-1, 1, size=(4, 6))
    taus = rng.uniform(-0.1, 0.1, size=(4, 2))
    out = BatchPropagator(uarm_dem).propagate(X0, taus, 10)
    for b in range(4):
        ref = simulate(kernel, X0[b], taus[b], 0.001, 10)
        np.testing.assert_allclose(out[b, -1], ref[-1], atol=1e-13)


def test_backward_undoes_forward(uarm_dem):
    rng = np.random.default_rng(5)
    x0 = np.r_[rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 3)]
    tau = np.array([[0.07, -0.04]])
    errs = {}
    for method in ("euler", "rk4"):
        fwd = BatchPropagator(uarm_dem, 0.001, method).propagate(x0, tau, 500)[0, -1]
        back = BatchPropagator(uarm_dem, -0.001, method).propagate(fwd, tau, 500)[0, -1]
        errs[method] = np.abs(back - x0).max()
    assert errs["rk4"] < 1e-10          # O(dt^4) local error: RK4 is almost reversible
    assert errs["euler"] > errs["rk4"]  # explicit Euler is not
    assert errs["euler"] < 1e-2


def test_rk4_converges_fourth_order(uarm_dem, kernel):
    x0 = np.array([0.1, 1.2, 0.6, 0.0, 0.3, -0.2])
    tau = np.array([0.05, -0.02])
    ref = simulate(kernel, x0, tau, 1e-4, 10000)[-1]
    e1 = np.abs(simulate(kernel, x0, tau, 0.02, 50)[-1] - ref).max()
    e2 = np.abs(simulate(kernel, x0, tau, 0.01, 100)[-1] - ref).max()
    assert 10 < e1 / e2 < 22  # ~16 for a 4th-order method


def test_step_rejects_unknown_method(kernel):
    with pytest.raises(ValueError, match="unknown integrator"):
        step(kernel, np.zeros(6), np.zeros(2), 0.001, "midpoint")
    with pytest.raises(ValueError, match="dt"):
        BatchPropagator(kernel.dem, dt=0.0)


# ----------------------------------------------------------------------------- batched numpy
@given(state)
def test_mass_matrix_and_bias_equal_pinocchio(pin_dem, uarm_dem, s):
    """M(q) = pin.crba, h(q, dq) = pin.nonLinearEffects on the DEM URDF (zero gravity)."""
    import pinocchio as pin

    from ffplanner.core.dynamics import bias_forces, mass_matrix

    s = np.array(s)
    q, dq = s[:3], s[3:6]
    model, data = pin_dem.pin_model, pin_dem.pin_data
    M_pin = pin.crba(model, data, q)
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    np.testing.assert_allclose(mass_matrix(uarm_dem, q), M_pin, rtol=0, atol=1e-12)
    np.testing.assert_allclose(bias_forces(uarm_dem, q, dq),
                               pin.nonLinearEffects(model, data, q, dq), rtol=0, atol=1e-12)


@given(state)
def test_passive_inverse_dynamics_inverts_forward_dynamics(kernel, uarm_dem, s):
    from ffplanner.core.dynamics import passive_inverse_dynamics

    s = np.array(s)
    q, dq, tau = s[:3], s[3:6], s[6:]
    ddq = kernel.forward_dynamics(q, dq, tau)
    tau_back, dd_passive = passive_inverse_dynamics(uarm_dem, q, dq, ddq[1:])
    np.testing.assert_allclose(tau_back, tau, rtol=0, atol=1e-12)
    assert abs(dd_passive - ddq[0]) < 1e-12


def test_mass_matrix_batches(uarm_dem):
    from ffplanner.core.dynamics import mass_matrix

    Q = np.random.default_rng(0).uniform(-2, 2, size=(4, 5, 3))
    M = mass_matrix(uarm_dem, Q)
    assert M.shape == (4, 5, 3, 3)
    np.testing.assert_allclose(M[2, 3], mass_matrix(uarm_dem, Q[2, 3]), rtol=0, atol=0)
    assert np.all(np.linalg.eigvalsh(M) > 0)
