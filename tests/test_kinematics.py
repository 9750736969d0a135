"""DEM forward kinematics, Build SM and the IK solver."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplanner.core.kinematics import (
    build_sm,
    dem_joint_positions,
    end_effector,
    sm_body_frames,
    solve_ik,
    workspace_radii,
)
from ffplanner.errors import InputError

angles = st.tuples(st.floats(-np.pi, np.pi), st.floats(-2.5, 2.5), st.floats(-2.5, 2.5))


@given(angles)
def test_build_sm_consistent(uarm, uarm_dem, q):
    q = np.array(q)
    pose = build_sm(uarm, uarm_dem, q)
    # the system CoM is the inertial origin
    com = (uarm.masses[:, None] * pose.coms).sum(0) / uarm.total_mass
    assert np.abs(com).max() < 1e-14
    # consecutive SM joints are L + R apart along each link's absolute direction
    joints = pose.joint_positions
    for i, body in enumerate(uarm.bodies[1:]):
        d = joints[i + 1] - joints[i]
        assert np.hypot(*d) == pytest.approx(body.length, abs=1e-14)
        assert np.arctan2(d[1], d[0]) == pytest.approx(
            np.angle(np.exp(1j * pose.body_angles[i + 1])), abs=1e-12)
    # base CoM -> joint 2 is R_1 along the base attitude
    d = pose.body_origins[1] - pose.base_position
    np.testing.assert_allclose(d, uarm.R[0] * np.array([np.cos(q[0]), np.sin(q[0])]),
                               atol=1e-14)
    # SM and DEM share the end-effector
    np.testing.assert_allclose(pose.end_effector, dem_joint_positions(uarm_dem, q)[-1],
                               atol=1e-14)


def test_batched_frames_match_single(uarm, uarm_dem, rng):
    Q = rng.uniform(-2.5, 2.5, size=(7, 5, 3))
    origins, phi = sm_body_frames(uarm, uarm_dem, Q)
    assert origins.shape == (7, 5, 3, 2)
    one = build_sm(uarm, uarm_dem, Q[3, 2])
    np.testing.assert_allclose(origins[3, 2], one.body_origins, atol=1e-15)
    np.testing.assert_allclose(end_effector(uarm_dem, Q)[3, 2], one.end_effector)


def test_ik_fk_roundtrip(uarm, uarm_dem):
    rng = np.random.default_rng(7)
    r_min, r_max = workspace_radii(uarm_dem)
    for _ in range(200):
        r = rng.uniform(r_min + 0.05, r_max - 0.02)
        a = rng.uniform(-np.pi, np.pi)
        goal = r * np.array([np.cos(a), np.sin(a)])
        sols = solve_ik(uarm, uarm_dem, goal, rng, count=3)
        assert sols.shape == (3, 3)
        np.testing.assert_allclose(end_effector(uarm_dem, sols), np.tile(goal, (3, 1)),
                                   atol=1e-9)
        assert np.all(sols[:, 1:] >= uarm.joint_lower) and np.all(sols[:, 1:] <= uarm.joint_upper)
        assert np.all(np.abs(sols[:, 0]) <= np.pi)


def test_ik_samples_the_redundancy(uarm, uarm_dem):
    sols = solve_ik(uarm, uarm_dem, np.array([0.3766, 0.1142]), np.random.default_rng(1),
                    count=50)
    assert np.ptp(sols[:, 0]) > 0.5  # the base attitude is spread, not one answer


def test_ik_seeded_reproducible(uarm, uarm_dem):
    g = np.array([0.3766, 0.1142])
    a = solve_ik(uarm, uarm_dem, g, np.random.default_rng(3), count=4)
    b = solve_ik(uarm, uarm_dem, g, np.random.default_rng(3), count=4)
    np.testing.assert_array_equal(a, b)


def test_ik_accept_filter(uarm, uarm_dem):
    g = np.array([0.3766, 0.1142])
    sols = solve_ik(uarm, uarm_dem, g, np.random.default_rng(3), count=5,
                    accept=lambda q: q[2] > 0)
    assert np.all(sols[:, 2] > 0)


@pytest.mark.parametrize("goal", [[0.6, 0.0], [0.0, -0.9], [0.0, 0.0]])
def test_ik_unreachable_is_clear(uarm, uarm_dem, goal):
    # the reach is 0.492 m; the origin is reachable geometrically but not within
    # the +-2.5 rad limits
    with pytest.raises(InputError, match="out of reach|no inverse-kinematics"):
        solve_ik(uarm, uarm_dem, np.array(goal), np.random.default_rng(0), max_tries=2000)


def test_ik_rejects_nan(uarm, uarm_dem):
    with pytest.raises(InputError, match="finite"):
        solve_ik(uarm, uarm_dem, np.array([np.nan, 0.1]), np.random.default_rng(0))
