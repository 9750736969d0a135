"""The curvature of the momentum form: Stokes over joint loops, through the dynamics too."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplanner.core.curvature import (
    area_integral,
    circle_loop,
    connection,
    curvature,
    curvature_12,
    loop_rotation,
)
from ffplanner.core.dynamics import mass_matrix, passive_inverse_dynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model

few = settings(max_examples=20, derandomize=True, deadline=None, database=None)


def test_connection_is_the_mass_matrix_row_and_curvature_its_antisymmetric_derivative(
        uarm_dem):
    """A = -M_1a / M_11 of the dynamics' own mass matrix; F from central differences of
    that independent formula agrees with curvature(); F is antisymmetric."""
    rng = np.random.default_rng(3)
    Qa = rng.uniform(-2.4, 2.4, (6, 2))
    M = mass_matrix(uarm_dem, np.column_stack([np.zeros(6), Qa]))
    np.testing.assert_allclose(connection(uarm_dem, Qa), -M[:, 0, 1:] / M[:, :1, 0],
                               atol=1e-12)
    h = 1e-4

    def a_of(q):
        Mq = mass_matrix(uarm_dem, np.concatenate([[0.0], q]))
        return -Mq[0, 1:] / Mq[0, 0]

    for q in Qa:
        d12 = (a_of(q + [h, 0])[1] - a_of(q - [h, 0])[1]) / (2 * h)
        d21 = (a_of(q + [0, h])[0] - a_of(q - [0, h])[0]) / (2 * h)
        assert abs(curvature_12(uarm_dem, q) - (d12 - d21)) < 1e-7
    F = curvature(uarm_dem, Qa)
    np.testing.assert_allclose(F, -np.swapaxes(F, -1, -2), atol=0)
    assert np.abs(F).max() > 0.01  # the form is not exact: loops turn the base


@few
@given(st.floats(-1.6, 1.6), st.floats(-1.6, 1.6), st.floats(0.02, 0.7),
       st.floats(0, 2 * np.pi))
def test_stokes_loop_rotation_equals_area_integral_of_curvature(uarm_dem, q2, q3, r, ang):
    """The path integral of A around a circle equals the integral of F over its disc."""
    base = np.array([q2, q3])
    u = np.array([np.cos(ang), np.sin(ang)])
    v = np.array([-u[1], u[0]])
    loop = circle_loop(base, u, v, r, np.linspace(0, 2 * np.pi, 4001))
    np.testing.assert_allclose(loop[-1], loop[0], atol=1e-12)
    rot = loop_rotation(uarm_dem, loop)
    area = area_integral(uarm_dem, base, u, v, r)
    assert abs(rot - area) <= 1e-7 + 1e-5 * abs(area)
    # the reversed loop turns the base the other way
    assert abs(loop_rotation(uarm_dem, loop[::-1]) + rot) < 1e-12 + 1e-9 * abs(rot)


@few
@given(st.integers(0, 2), st.integers(0, 2), st.floats(0.05, 0.5))
def test_stokes_in_every_plane_of_a_three_joint_arm(i, j, r):
    """Three actuated joints: the loop in the plane of joints (i, j) integrates F_ij."""
    dem = compute_dem(load_model("uarm-e-3dof"))
    if i == j:
        j = (i + 1) % 3
    E = np.eye(3)
    base = np.array([0.4, -0.7, 1.0])
    loop = circle_loop(base, E[i], E[j], r, np.linspace(0, 2 * np.pi, 4001))
    rot = loop_rotation(dem, loop)
    area = area_integral(dem, base, E[i], E[j], r)
    assert abs(rot - area) <= 1e-7 + 1e-5 * abs(area)


@settings(max_examples=6, derandomize=True, deadline=None, database=None)
@given(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2), st.floats(0.3, 0.9))
def test_a_joint_loop_through_the_dynamics_turns_the_base_by_the_area_integral(
        uarm_dem, q2, q3, r):
    """Drive one smooth rest-to-rest loop through the DEM dynamics (RK4, 2 ms, computed
    torque from the simulated state each step): the joints return where they started
    and the simulated base rotation equals the area integral of F."""
    base = np.array([q2, q3])
    u, v = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    T, dt = 6.0, 0.002
    prop = BatchPropagator(uarm_dem, dt=dt)
    x = np.array([0.3, q2, q3, 0.0, 0.0, 0.0])
    for k in range(int(T / dt)):
        t = k / (T / dt)
        sg = t**3 * (10 - 15 * t + 6 * t * t)
        dsg = 30 * t * t * (1 - t) ** 2 / T
        ddsg = 60 * t * (1 - t) * (1 - 2 * t) / T**2
        ph = 2 * np.pi * sg
        dph, ddph = 2 * np.pi * dsg, 2 * np.pi * ddsg
        a = base + r * ((np.cos(ph) - 1) * u + np.sin(ph) * v)
        da = r * dph * (-np.sin(ph) * u + np.cos(ph) * v)
        dda = (r * ddph * (-np.sin(ph) * u + np.cos(ph) * v)
               - r * dph**2 * (np.cos(ph) * u + np.sin(ph) * v))
        acc = dda + 40.0 * (da - x[4:]) + 400.0 * (a - x[1:3])
        tau, _ = passive_inverse_dynamics(uarm_dem, x[:3], x[3:], acc)
        x = prop.propagate(x, tau[None], 1)[0, -1]
    np.testing.assert_allclose(x[1:3], base, atol=1e-4)
    assert np.abs(x[3:]).max() < 1e-3
    area = area_integral(uarm_dem, base, u, v, r)
    assert abs(area) > 5e-4
    assert abs((x[0] - 0.3) - area) < 5e-6 + 1e-3 * abs(area)
