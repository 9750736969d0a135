"""Zero momentum: the base attitude is a path integral over the joint path (timing-free)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.momentum import attitude_along, base_rate

few = settings(max_examples=25, derandomize=True, deadline=None, database=None)


@few
@given(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-np.pi, np.pi))
def test_attitude_along_the_simulated_joint_path_equals_the_simulated_attitude(uarm_dem, t2, t3,
                                                                                 th0):
    """Integrate the dynamics from rest (RK4, 1 ms), then rebuild the attitude from the
    joint samples alone: they agree to the quadrature error."""
    prop = BatchPropagator(uarm_dem, dt=0.001)
    x0 = np.array([th0, 0.3, -0.4, 0, 0, 0])
    traj = prop.propagate(x0, np.array([[t2, t3]]), 1500)[0]
    Qa = np.vstack([x0[1:3], traj[:, 1:3]])
    th = attitude_along(uarm_dem, th0, Qa)
    assert abs(th[-1] - traj[-1, 0]) < 1e-5 + 1e-4 * abs(traj[-1, 0] - th0)
    # the rates obey the momentum constraint along the way
    np.testing.assert_allclose(base_rate(uarm_dem, traj[:, :3], traj[:, 4:]), traj[:, 3],
                               rtol=0, atol=1e-9)


def test_attitude_depends_on_the_path_not_its_timing(uarm_dem):
    """Same joint path sampled at two speeds: the same attitude; a different path
    between the same endpoints: a different attitude (the nonholonomy)."""
    s = np.linspace(0, 1, 2001)[:, None]
    a, b = np.array([0.2, 0.3]), np.array([-1.0, 1.5])
    straight = a + s * (b - a)
    slow = a + (s ** 3) * (b - a)  # same curve, other parameterisation
    th_straight = attitude_along(uarm_dem, 0.0, straight)[-1]
    th_slow = attitude_along(uarm_dem, 0.0, slow)[-1]
    assert abs(th_straight - th_slow) < 1e-6
    bump = straight + np.sin(np.pi * s) ** 2 * np.array([0.0, 1.5])
    assert abs(attitude_along(uarm_dem, 0.0, bump)[-1] - th_straight) > 1e-2
    # the base turns against the arm: a positive swing of joint 2 turns the base negative
    swing = np.array([0.0, 0.0]) + s * np.array([1.0, 0.0])
    assert attitude_along(uarm_dem, 0.0, swing)[-1] < 0
