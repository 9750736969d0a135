"""The compiled kinematics core (ffplanner.core.kincore) on random chains of 1..6 actuated joints.

Its Jacobians are the derivatives of its positions (finite differences), Build SM keeps the
system CoM at the origin, and its users agree with it: the fd kernel solves
``M ddq + h = tau`` with M and h made from the core's CoM Jacobians, the SAT world and the
signed distances see the bodies where the core places them, the refinement's clearance
and the certificate's distances are the same numbers, and the zero-momentum base motion
(the arrival steering's attitude gradient) conserves the angular momentum of the core's
moving CoMs.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplanner.collision.distance import pair_distances
from ffplanner.collision.sat import sat_collide
from ffplanner.collision.world import SATWorld, polygon_distance
from ffplanner.core.chains import random_chain
from ffplanner.core.dynamics import DEMDynamics, mass_matrix
from ffplanner.core.kincore import (
    dem_com_jacobians_batch,
    dem_com_positions_batch,
    sm_frames_batch,
    sm_lengths,
    sm_point_jacobian,
)
from ffplanner.core.kinematics import (
    build_sm,
    dem_joint_positions,
    end_effector,
    end_effector_jacobian,
    sm_body_polygons,
)
from ffplanner.core.momentum import attitude_gradient
from ffplanner.model.dem import compute_dem
from ffplanner.trajopt.clearance import ClearanceTerms

H = 1e-6  # central-difference step [rad]

chains = st.tuples(st.integers(1, 6), st.integers(0, 2**32 - 1))


def _chain(n: int, seed: int):
    rng = np.random.default_rng(seed)
    model = random_chain(n, rng)
    q = np.concatenate([[rng.uniform(-math.pi, math.pi)],
                        rng.uniform(model.joint_lower, model.joint_upper)])
    return model, compute_dem(model), q, rng


def _com_positions(dem, Q):
    Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
    P = np.empty(Q.shape + (2,))
    dem_com_positions_batch(Q, dem.W, dem.lc, P)
    return P


def _com_jacobians(dem, Q):
    Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
    K, n1 = Q.shape
    J = np.empty((K, n1, 2, n1))
    dem_com_jacobians_batch(Q, dem.W, dem.lc, J, np.empty((K, n1)), np.empty((K, n1)))
    return J


def _central(f, q: np.ndarray) -> np.ndarray:
    """d f / d q by central differences: (..., n+1) on the last axis."""
    cols = []
    for j in range(len(q)):
        e = np.zeros_like(q)
        e[j] = H
        cols.append((f(q + e) - f(q - e)) / (2 * H))
    return np.stack(cols, axis=-1)


@settings(max_examples=30)
@given(chains)
def test_com_jacobian_is_the_derivative_of_the_com_positions(case):
    model, dem, q, _ = _chain(*case)
    J = _com_jacobians(dem, q)[0]  # (n+1 links, 2, n+1 joints)
    fd = _central(lambda x: _com_positions(dem, x)[0], q)
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8)
    # a CoM moves only with the joints before it
    assert np.all(J[np.triu_indices(len(q), 1)[0], :, np.triu_indices(len(q), 1)[1]] == 0)


@settings(max_examples=30)
@given(chains)
def test_dem_joints_are_links_apart_and_end_at_the_end_effector(case):
    """Joint i+1 is W_i from joint i along link i, CoM i is lc_i from joint i along it,
    the last joint is the end-effector; batched rows are the single rows, bit for bit."""
    model, dem, q, rng = _chain(*case)
    Q = np.vstack([q, rng.uniform(-math.pi, math.pi, (3, len(q)))])
    P = dem_joint_positions(dem, Q)  # (4, n+2, 2)
    phi = np.cumsum(Q, axis=-1)
    e = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    np.testing.assert_allclose(np.diff(P, axis=1), dem.W[:, None] * e, rtol=0, atol=1e-14)
    np.testing.assert_allclose(_com_positions(dem, Q) - P[:, :-1],
                               dem.lc[:, None] * e, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(P[:, 0], 0.0)
    np.testing.assert_array_equal(end_effector(dem, Q), P[:, -1])
    for r in range(len(Q)):
        np.testing.assert_array_equal(dem_joint_positions(dem, Q[r]), P[r])


@settings(max_examples=30)
@given(chains)
def test_end_effector_jacobian_is_the_derivative_of_the_end_effector(case):
    model, dem, q, rng = _chain(*case)
    J = end_effector_jacobian(dem, q)  # (2, n+1)
    np.testing.assert_allclose(J, _central(lambda x: end_effector(dem, x), q), rtol=0,
                               atol=1e-8)
    # joint j turns the end-effector about joint j: column j = perp(p_ee - p_j)
    P = dem_joint_positions(dem, q)
    r = P[-1] - P[:-1]
    np.testing.assert_allclose(J, np.stack([-r[:, 1], r[:, 0]]), rtol=0, atol=1e-14)
    Q = np.stack([q, rng.uniform(-math.pi, math.pi, len(q))])
    np.testing.assert_array_equal(end_effector_jacobian(dem, Q)[0], J)


@settings(max_examples=30)
@given(chains)
def test_attitude_gradient_keeps_the_angular_momentum_of_the_moving_coms_zero(case):
    """Joint rates dq_a with the base rate g(q_a) . dq_a: the angular momentum about the
    CoM, sum_i m_i c_i x dc_i/dt + I_i dphi_i/dt with dc_i/dt by central differences of
    the core's CoM positions, is zero; a wrong base rate leaves the momentum of turning the
    whole chain.  The gradient is the mass matrix's -M_1a / M_11."""
    model, dem, q, rng = _chain(*case)
    n1 = model.n_bodies
    dqa = rng.uniform(-1.0, 1.0, n1 - 1)
    g = attitude_gradient(dem, q[1:])

    def momentum(dq):
        eps = 1e-6
        dc = (_com_positions(dem, q + eps * dq)[0] - _com_positions(dem, q - eps * dq)[0]) / (
            2 * eps)
        c = _com_positions(dem, q)[0]
        cross = c[:, 0] * dc[:, 1] - c[:, 1] * dc[:, 0]
        return float(dem.mass @ cross + dem.inertia @ np.cumsum(dq))

    scale = float(np.sum(dem.mass * dem.W.sum() ** 2) + dem.inertia.sum())
    assert abs(momentum(np.concatenate([[g @ dqa], dqa]))) <= 1e-8 * scale
    # 0.1 rad/s more of base rate: the momentum of turning the whole chain, 0.1 M_11
    M = mass_matrix(dem, q)
    wrong = momentum(np.concatenate([[g @ dqa + 0.1], dqa]))
    assert abs(wrong - 0.1 * M[0, 0]) <= 1e-8 * scale and M[0, 0] > 0
    np.testing.assert_allclose(g, -M[0, 1:] / M[0, 0], rtol=1e-12, atol=1e-12)
    batch = np.stack([rng.uniform(-math.pi, math.pi, n1 - 1), q[1:]])  # rows alone
    np.testing.assert_array_equal(attitude_gradient(dem, batch)[1], g)


@settings(max_examples=30)
@given(chains)
def test_sm_point_jacobian_is_the_derivative_of_the_placed_vertices(case):
    model, dem, q, rng = _chain(*case)
    n1 = model.n_bodies
    i = int(rng.integers(n1))
    v = int(rng.integers(len(model.bodies[i].shape)))
    fd = _central(lambda x: sm_body_polygons(model, dem, x)[i][v], q)  # (2, n+1)
    O = np.empty((1, n1, 2))
    C, S = np.empty((1, n1)), np.empty((1, n1))
    W, lengths = np.asarray(dem.W, dtype=np.float64), sm_lengths(model)
    sm_frames_batch(q[None], W, lengths, O, C, S)
    p = sm_body_polygons(model, dem, q)[i][v]
    J = np.zeros((2, n1))
    for axis in range(2):
        nx, ny = (1.0, 0.0) if axis == 0 else (0.0, 1.0)
        sm_point_jacobian(i, p[0], p[1], 1.0, nx, ny, W, lengths, O[0, :, 0].copy(),
                          O[0, :, 1].copy(), C[0], S[0], J[axis])
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8)


@settings(max_examples=30)
@given(chains)
def test_build_sm_keeps_the_system_com_at_the_origin_and_ends_on_the_dem(case):
    model, dem, q, _ = _chain(*case)
    pose = build_sm(model, dem, q)
    np.testing.assert_allclose(model.masses @ pose.coms, 0.0, atol=1e-14)
    last = pose.body_origins[-1] + model.bodies[-1].length * np.array(
        [math.cos(pose.body_angles[-1]), math.sin(pose.body_angles[-1])])
    np.testing.assert_allclose(last, end_effector(dem, q), atol=1e-14)


@settings(max_examples=25)
@given(chains)
def test_fd_kernel_solves_the_equations_of_the_core_jacobians(case):
    """M = sum m_i J_i^T J_i + I_i a_i a_i^T and h = sum m_i J_i^T (dJ_i/dt dq) from the
    core's CoM Jacobians (dJ/dt by central differences along dq): the compiled forward
    dynamics returns the ddq of M ddq + h = tau."""
    model, dem, q, rng = _chain(*case)
    n1 = model.n_bodies
    dq = rng.uniform(-2.0, 2.0, n1)
    tau = rng.uniform(-1.0, 1.0, n1 - 1) * model.torque_limits
    J = _com_jacobians(dem, q)[0]
    A = np.tril(np.ones((n1, n1)))  # body i turns with joints j <= i
    M = np.einsum("i,iaj,iak->jk", dem.mass, J, J) + np.einsum("i,ij,ik->jk", dem.inertia,
                                                             A, A)
    eps = 1e-6
    Jdot = (_com_jacobians(dem, q + eps * dq)[0] - _com_jacobians(dem, q - eps * dq)[0]) / (
        2 * eps)
    h = np.einsum("i,iaj,iak,k->j", dem.mass, J, Jdot, dq)
    ddq = DEMDynamics(dem).forward_dynamics(q, dq, tau)
    np.testing.assert_allclose(M @ ddq + h, np.concatenate([[0.0], tau]), rtol=0,
                               atol=1e-7 * (1 + np.abs(tau).max()))


def _obstacles(model, dem, q, rng, k=3):
    """Boxes near the arm's bodies (some overlapping them), CCW."""
    polys = sm_body_polygons(model, dem, q)
    out = []
    for _ in range(k):
        c = polys[int(rng.integers(len(polys)))].mean(axis=0) + rng.normal(0, 0.05, 2)
        w, h = rng.uniform(0.01, 0.05, 2)
        out.append(c + np.array([[-w, -h], [w, -h], [w, h], [-w, h]]))
    return out


@settings(max_examples=25)
@given(chains)
def test_the_collision_users_see_the_bodies_where_the_core_places_them(case):
    model, dem, q, rng = _chain(*case)
    obstacles = _obstacles(model, dem, q, rng)
    world = SATWorld(model, dem, obstacles)
    polys = [p for p in sm_body_polygons(model, dem, q)]
    for got, want in zip(world.body_polygons(q), polys):
        np.testing.assert_array_equal(got, want)
    hit = any(sat_collide(p, o) for p in polys for o in obstacles) or any(
        sat_collide(polys[a], polys[b]) for a, b in world.self_pairs)
    assert world.is_valid(q) == (not hit)  # (q is within the joint limits)
    d = pair_distances(world, np.cumsum(q)[None])[0]
    n_obs = len(obstacles)
    for i, p in enumerate(polys):
        for o, poly in enumerate(obstacles):
            want = polygon_distance(p, poly)
            if want > 0:  # apart: the exact distance
                assert abs(d[i * n_obs + o] - want) <= 1e-12
            else:
                assert d[i * n_obs + o] <= 1e-12
    # the refinement's clearance terms are the certificate's distances, bit for bit
    np.testing.assert_array_equal(ClearanceTerms(model, dem, obstacles).distances(q), d)
