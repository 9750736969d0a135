"""The DEM is dynamically and kinematically equivalent to the free-floating SM (Section 2).

Property tests over random DEM states (base attitude any, joint angles within the limits,
rates in +-2 rad/s) and random torques within the limits, comparing the two Pinocchio
models built from the generated URDFs, and the DEM kinematics of ffplanner.core.kinematics.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplanner.core.dynamics import PinocchioDEM
from ffplanner.core.integrators import simulate
from ffplanner.core.kinematics import build_sm, end_effector
from ffplanner.core.pinocchio_models import (
    dem_aba,
    dem_angular_momentum,
    dem_pin_model,
    sm_aba,
    sm_centroidal_angular_momentum,
    sm_com,
    sm_pin_model,
    sm_state_from_dem,
)

EXAMPLES = 250
many = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None)
few = settings(max_examples=40, derandomize=True, deadline=None, database=None)

# UARM-E: 2 actuated joints, limits +-2.5 rad, torque limits 0.1 N m (checked below).
N_ACT = 2
LIMIT = 2.5
TAU_MAX = 0.1

_f = dict(allow_nan=False, allow_infinity=False)
states = st.tuples(
    st.tuples(
        st.floats(-4 * np.pi, 4 * np.pi, **_f),
        *[st.floats(-LIMIT, LIMIT, **_f) for _ in range(N_ACT)],
    ),
    st.tuples(*[st.floats(-2.0, 2.0, **_f) for _ in range(N_ACT + 1)]),
    st.tuples(*[st.floats(-TAU_MAX, TAU_MAX, **_f) for _ in range(N_ACT)]),
).map(lambda t: tuple(np.array(x, dtype=float) for x in t))


class Env:
    """Both Pinocchio models (and their data) for UARM-E."""

    def __init__(self, model, dem):
        self.model, self.dem = model, dem
        self.sm = sm_pin_model(model)
        self.sd = self.sm.createData()
        self.dm = dem_pin_model(model, dem)
        self.dd = self.dm.createData()
        self.sm_ee = self.sm.getFrameId("end_effector")
        self.dm_ee = self.dm.getFrameId("end_effector")


@pytest.fixture(scope="module")
def env(uarm, uarm_dem):
    assert uarm.n_actuated == N_ACT
    np.testing.assert_array_equal(uarm.joint_upper, LIMIT)
    np.testing.assert_array_equal(uarm.joint_lower, -LIMIT)
    np.testing.assert_array_equal(uarm.torque_limits, TAU_MAX)
    return Env(uarm, uarm_dem)


def _yaw(R: np.ndarray) -> float:
    return float(np.arctan2(R[1, 0], R[0, 0]))


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@many
@given(s=states)
def test_joint_accelerations_equal(env, s):
    q, dq, tau = s
    qp, vp = sm_state_from_dem(env.model, env.dem, q, dq)
    sm_dd, a = sm_aba(env.sm, env.sd, qp, vp, tau, full=True)
    dem_dd = dem_aba(env.dm, env.dd, q, dq, tau)
    assert a.shape == (3 + N_ACT,)
    np.testing.assert_array_equal(sm_dd, a[2:])
    # base yaw acceleration == DEM first (passive) joint; the joints == the joints
    np.testing.assert_allclose(sm_dd, dem_dd, rtol=0, atol=1e-9)
    # ... and the torques do act (a zero-torque run differs unless tau is ~0)
    if np.abs(tau).max() > 1e-3:
        free = dem_aba(env.dm, env.dd, q, dq, np.zeros(N_ACT))
        assert np.abs(free - dem_dd).max() > 1e-6


@many
@given(s=states)
def test_end_effectors_equal(env, s):
    q, dq, _ = s
    qp, vp = sm_state_from_dem(env.model, env.dem, q, dq)
    pin.forwardKinematics(env.sm, env.sd, qp, vp)
    pin.updateFramePlacements(env.sm, env.sd)
    pin.forwardKinematics(env.dm, env.dd, q, dq)
    pin.updateFramePlacements(env.dm, env.dd)
    p_sm = env.sd.oMf[env.sm_ee].translation
    p_dem = env.dd.oMf[env.dm_ee].translation
    p_kin = end_effector(env.dem, q)
    np.testing.assert_allclose(p_sm[:2], p_kin, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p_dem[:2], p_kin, rtol=0, atol=1e-12)
    assert abs(p_sm[2]) < 1e-15 and abs(p_dem[2]) < 1e-15
    # end-effector velocities agree too (checks the base velocity and its frame)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    v_sm = pin.getFrameVelocity(env.sm, env.sd, env.sm_ee, lwa).linear
    v_dem = pin.getFrameVelocity(env.dm, env.dd, env.dm_ee, lwa).linear
    np.testing.assert_allclose(v_sm, v_dem, rtol=0, atol=1e-12)
    # ... and the end-effector orientation is the last link's absolute angle
    phi = np.cumsum(q)[-1]
    assert abs(_wrap(_yaw(env.sd.oMf[env.sm_ee].rotation) - phi)) < 1e-12
    assert abs(_wrap(_yaw(env.dd.oMf[env.dm_ee].rotation) - phi)) < 1e-12


@many
@given(s=states)
def test_build_sm_equals_pinocchio_kinematics(env, s):
    q, dq, _ = s
    pose = build_sm(env.model, env.dem, q)
    qp, _ = sm_state_from_dem(env.model, env.dem, q, dq)
    np.testing.assert_array_equal(qp[:2], pose.base_position)
    pin.forwardKinematics(env.sm, env.sd, qp)
    for i in range(env.model.n_bodies):
        M = env.sd.oMi[i + 1]  # joint 1 = the planar root = the base frame
        np.testing.assert_allclose(M.translation[:2], pose.body_origins[i], rtol=0, atol=1e-12)
        assert abs(_wrap(_yaw(M.rotation) - pose.body_angles[i])) < 1e-12
        com = M.act(env.sm.inertias[i + 1].lever)
        np.testing.assert_allclose(com[:2], pose.coms[i], rtol=0, atol=1e-12)
    assert abs(_wrap(_yaw(env.sd.oMi[1].rotation) - q[0])) < 1e-12
    np.testing.assert_allclose(env.sd.oMi[1].translation[:2], pose.base_position, atol=1e-12)


@many
@given(s=states)
def test_system_com_fixed_at_origin(env, s):
    q, dq, tau = s
    qp, vp = sm_state_from_dem(env.model, env.dem, q, dq)
    np.testing.assert_allclose(sm_com(env.sm, env.sd, qp), 0.0, rtol=0, atol=1e-12)
    pin.centerOfMass(env.sm, env.sd, qp, vp)
    np.testing.assert_allclose(env.sd.vcom[0], 0.0, rtol=0, atol=1e-12)
    _, a = sm_aba(env.sm, env.sd, qp, vp, tau, full=True)
    pin.centerOfMass(env.sm, env.sd, qp, vp, a)
    np.testing.assert_allclose(env.sd.acom[0], 0.0, rtol=0, atol=1e-12)
    # the base really moves: the CoM stays put only because the base compensates
    if np.abs(dq[1:]).max() > 0.1:
        qbad = qp.copy()
        qbad[:2] = 0.0  # base at the origin instead of where Build SM puts it
        assert np.linalg.norm(sm_com(env.sm, env.sd, qbad)) > 1e-3


@many
@given(s=states)
def test_momentum_and_energy_equal(env, s):
    q, dq, _ = s
    qp, vp = sm_state_from_dem(env.model, env.dem, q, dq)
    h_sm = sm_centroidal_angular_momentum(env.sm, env.sd, qp, vp)
    h_dem = dem_angular_momentum(env.dm, env.dd, q, dq)
    # the momentum conjugate to the passive joint is the angular momentum about the origin
    p1 = float((pin.crba(env.dm, env.dd, q) @ dq)[0])
    assert h_sm == pytest.approx(h_dem, rel=1e-12, abs=1e-14)
    assert h_dem == pytest.approx(p1, rel=1e-12, abs=1e-14)
    T_sm = pin.computeKineticEnergy(env.sm, env.sd, qp, vp)
    T_dem = pin.computeKineticEnergy(env.dm, env.dd, q, dq)
    assert T_sm == pytest.approx(T_dem, rel=1e-12, abs=1e-15)


# ----------------------------------------------------------------------------- along a motion

DT = 0.001
STEPS = 1000  # 1 s
# Measured over this file's 40 derandomized examples per method (pin 4.1.0), 1 s, dt 1 ms:
#   euler: max relative drift 3.42e-3 (|dh| <= 1.9e-3 kg m^2/s), O(dt);
#   rk4:   max relative drift 3.93e-12 (|dh| <= 7.1e-13 kg m^2/s).  Bounds ~10x above.
DRIFT_BOUND = {"euler": 3e-2, "rk4": 4e-11}


def _momentum_along(env, X: np.ndarray) -> np.ndarray:
    n1 = env.model.n_bodies
    return np.array(
        [
            sm_centroidal_angular_momentum(
                env.sm, env.sd, *sm_state_from_dem(env.model, env.dem, x[:n1], x[n1:])
            )
            for x in X
        ]
    )


def _drift(env, X: np.ndarray, h: np.ndarray) -> float:
    """max |h(t) - h(0)| relative to max(|h(0)|, h_1), h_1 = the momentum of the whole
    system turning rigidly at 1 rad/s about its CoM (M_11 of the DEM at the start)."""
    n1 = env.model.n_bodies
    h1 = float(pin.crba(env.dm, env.dd, X[0, :n1])[0, 0]) * 1.0
    return float(np.abs(h - h[0]).max() / max(abs(h[0]), h1))


@pytest.fixture(scope="module")
def dynamics(uarm, uarm_dem):
    return PinocchioDEM(uarm, uarm_dem)


# torques of at least 10 % of the limit, either sign, so that every example is a motion
_tau_mag = st.floats(0.1 * TAU_MAX, TAU_MAX, **_f)
_torques = st.tuples(*[st.tuples(_tau_mag, st.booleans()) for _ in range(N_ACT)]).map(
    lambda t: np.array([m if pos else -m for m, pos in t])
)
motions = st.tuples(states, _torques).map(lambda t: (t[0][0], t[0][1], t[1]))


@pytest.mark.parametrize("method", ["euler", "rk4"])
@few
@given(s=motions)
def test_angular_momentum_conserved_along_motion(env, dynamics, method, s):
    q, dq, tau = s
    X = simulate(dynamics, np.concatenate([q, dq]), tau, DT, STEPS, method=method)
    assert X.shape == (STEPS + 1, 2 * env.model.n_bodies)
    assert np.all(np.isfinite(X))
    h = _momentum_along(env, X)
    assert _drift(env, X, h) < DRIFT_BOUND[method]
    # DEM momentum about its fixed origin == SM centroidal momentum, all along the motion
    n1 = env.model.n_bodies
    for x, hx in zip(X[::100], h[::100], strict=True):
        assert dem_angular_momentum(env.dm, env.dd, x[:n1], x[n1:]) == pytest.approx(
            hx, rel=1e-12, abs=1e-14
        )
    # it is a motion: the joints moved
    assert np.abs(X[-1, :n1] - X[0, :n1]).max() > 1e-3


def test_euler_drift_is_first_order(env, dynamics):
    """Euler's momentum drift halves with dt (O(dt)); RK4's is far smaller."""
    q = np.array([0.3, 1.0, -0.7])
    dq = np.array([0.5, -1.5, 1.8])
    tau = np.array([0.08, -0.05])
    x0 = np.concatenate([q, dq])
    d = {}
    for name, method, dt, steps in [
        ("euler", "euler", DT, STEPS),
        ("euler/2", "euler", DT / 2, 2 * STEPS),
        ("rk4", "rk4", DT, STEPS),
    ]:
        X = simulate(dynamics, x0, tau, dt, steps, method)
        d[name] = _drift(env, X, _momentum_along(env, X))
    d1, d2, d4 = d["euler"], d["euler/2"], d["rk4"]
    assert 1.6 < d1 / d2 < 2.4
    assert d4 < 1e-6 * d1
