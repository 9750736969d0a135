"""n = 1..6 actuated joints: the DEM, the URDFs, Pinocchio's SM vs DEM, the compiled
dynamics, the collision world, the IK and the zero-momentum gradient on random chains.

Every model is a random serial chain (:func:`ffplanner.core.chains.random_chain`: masses,
inertias, lengths, CoM positions, widths and joint limits drawn per link, built through
:func:`ffplanner.model.loading.model_from_dict`), two per n; states are random (base attitude
any, joints within the limits, rates +-2 rad/s, torques within the limits).  The SM side
is always Pinocchio on the generated SM URDF under a planar floating root; nothing here
assumes two links.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from test_collision_world import margins
from test_equivalence import Env, _wrap, _yaw

from ffplanner.collision import COAL_TOUCH_BAND, CoalWorld, SATWorld
from ffplanner.core.chains import random_chain
from ffplanner.core.dynamics import DEMDynamics, PinocchioDEM, mass_matrix
from ffplanner.core.integrators import BatchPropagator, simulate
from ffplanner.core.kinematics import build_sm, end_effector, solve_ik
from ffplanner.core.momentum import attitude_gradient, base_rate
from ffplanner.core.pinocchio_models import (
    dem_aba,
    dem_angular_momentum,
    sm_aba,
    sm_centroidal_angular_momentum,
    sm_com,
    sm_geometry_models,
    sm_state_from_dem,
)
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import ArmModel, load_model
from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions, plan
from ffplanner.planners.rrt.arrive import ArrivalSteer
from ffplanner.plans.checks import goal_report
from ffplanner.problem.scenario import box_polygon, load_scenario

NS = (1, 2, 3, 4, 5, 6)
CASES = [(n, s) for n in NS for s in (0, 1)]
N_STATES = 25


def random_model(n: int, seed: int) -> ArmModel:
    """A random chain with ``n`` actuated joints (:func:`ffplanner.core.chains.random_chain`)."""
    return random_chain(n, np.random.default_rng(1000 * n + seed))


def random_states(model: ArmModel, rng: np.random.Generator, k: int = N_STATES):
    """(q, dq, tau) triples: base attitude in +-2 pi, joints within their limits."""
    for _ in range(k):
        q = np.concatenate([[rng.uniform(-2 * math.pi, 2 * math.pi)],
                            rng.uniform(model.joint_lower, model.joint_upper)])
        dq = rng.uniform(-2.0, 2.0, model.n_bodies)
        tau = rng.uniform(-model.torque_limits, model.torque_limits)
        yield q, dq, tau


@pytest.fixture(scope="module", params=CASES, ids=[f"n{n}-{s}" for n, s in CASES])
def case(request):
    n, seed = request.param
    model = random_model(n, seed)
    assert model.n_actuated == n
    return model, compute_dem(model), np.random.default_rng(seed)


def test_random_chains_have_the_asked_accelerations(case):
    """Each joint alone at its torque limit (the others and the base free, arm straight,
    at rest) accelerates at 3..6 rad/s^2: the DEM's forward dynamics says so."""
    model, dem, _ = case
    n = model.n_actuated
    assert 0.35 <= sum(b.length for b in model.bodies[1:]) <= 0.6
    for j in range(n):
        tau = np.zeros(n)
        tau[j] = model.torque_limits[j]
        ddq = DEMDynamics(dem).forward_dynamics(np.zeros(n + 1), np.zeros(n + 1), tau)
        assert 3.0 * 0.99 <= ddq[j + 1] <= 6.0 * 1.01


# ----------------------------------------------------------------------------- DEM, eq. (1)


def sm_points(model: ArmModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The SM's body CoMs (n+1, 2) and end-effector (2,) with the base CoM at the origin,
    walked joint by joint from the model (independent of the DEM)."""
    phi = np.cumsum(q)
    e = np.column_stack([np.cos(phi), np.sin(phi)])
    coms = [np.zeros(2)]
    p = model.bodies[0].R * e[0]  # joint 2
    for i, b in enumerate(model.bodies[1:], start=1):
        coms.append(p + b.L * e[i])
        p = p + (b.L + b.R) * e[i]
    return np.array(coms), p


def test_dem_end_effector_is_the_sm_end_effector_about_the_system_com(case):
    """Eq. (1)'s W: for every configuration, the SM end-effector seen from the system CoM
    is sum_i W_i e(phi_i); with the e(phi_i) free, this fixes every W_i."""
    model, dem, rng = case
    assert dem.W.shape == dem.lc.shape == dem.mass.shape == (model.n_bodies,)
    assert np.all(dem.W > 0) and np.all((0 <= dem.lc) & (dem.lc < dem.W)) and dem.lc[0] == 0
    for q, _, _ in random_states(model, rng):
        coms, ee = sm_points(model, q)
        com = model.masses @ coms / model.total_mass
        np.testing.assert_allclose(end_effector(dem, q), ee - com, rtol=0, atol=1e-13)
        pose = build_sm(model, dem, q)  # Build SM puts the system CoM at the origin
        np.testing.assert_allclose(model.masses @ pose.coms / model.total_mass, 0.0,
                                   atol=1e-13)
        np.testing.assert_allclose(pose.coms - pose.coms[0], coms, rtol=0, atol=1e-13)


def test_dem_first_mass_does_not_change_the_dynamics(case):
    """m'_1 sits on the fixed joint (lc_1 = 0): any value gives the same M(q)."""
    model, dem, rng = case
    other = compute_dem(model, first_mass=100.0 * dem.mass[0])
    for q, _, _ in random_states(model, rng, 5):
        M = mass_matrix(dem, q)
        np.testing.assert_allclose(mass_matrix(other, q), M, rtol=1e-12, atol=1e-15)
        assert np.all(np.linalg.eigvalsh(M) > 0)  # symmetric positive definite
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())


# ----------------------------------------------------------------------------- URDF


def test_urdfs_load_in_pinocchio_with_the_models_numbers(case):
    model, dem, _ = case
    n = model.n_actuated
    env = Env(model, dem)
    assert (env.sm.nq, env.sm.nv, env.sm.njoints) == (4 + n, 3 + n, n + 2)
    assert (env.dm.nq, env.dm.nv, env.dm.njoints) == (n + 1, n + 1, n + 2)
    assert pin.computeTotalMass(env.sm) == pytest.approx(model.total_mass, rel=1e-14)
    for i, b in enumerate(model.bodies):
        sm_in, dem_in = env.sm.inertias[i + 1], env.dm.inertias[i + 1]
        exact = dict(rtol=1e-14, atol=1e-17)  # the URDF writes round-trip floats
        np.testing.assert_allclose([sm_in.mass, dem_in.mass], [b.mass, dem.mass[i]], **exact)
        np.testing.assert_allclose(sm_in.lever, [0.0 if i == 0 else b.L, 0.0, 0.0], **exact)
        np.testing.assert_allclose(dem_in.lever, [dem.lc[i], 0.0, 0.0], **exact)
        np.testing.assert_allclose([sm_in.inertia[2, 2], dem_in.inertia[2, 2]], b.inertia,
                                   **exact)
    np.testing.assert_array_equal(env.sm.lowerPositionLimit[4:], model.joint_lower)
    np.testing.assert_array_equal(env.dm.upperPositionLimit[1:], model.joint_upper)
    np.testing.assert_array_equal(env.sm.effortLimit[3:], model.torque_limits)
    assert env.dm.effortLimit[0] == 0.0  # the DEM's passive first joint
    _, collision = sm_geometry_models(model, env.sm)
    assert collision.ngeoms == model.n_bodies


# ----------------------------------------------------------------------------- SM vs DEM


def test_pinocchio_sm_and_dem_are_equivalent(case):
    """ABA on the free-floating SM and on the fixed-base DEM give the same accelerations,
    end-effector, angular momentum and kinetic energy; the system CoM stays put."""
    model, dem, rng = case
    env = Env(model, dem)
    for q, dq, tau in random_states(model, rng):
        qp, vp = sm_state_from_dem(model, dem, q, dq)
        sm_dd, a = sm_aba(env.sm, env.sd, qp, vp, tau, full=True)
        dem_dd = dem_aba(env.dm, env.dd, q, dq, tau)
        np.testing.assert_allclose(sm_dd, dem_dd, rtol=1e-9, atol=1e-9)
        free = dem_aba(env.dm, env.dd, q, dq, np.zeros(model.n_actuated))
        assert np.abs(free - dem_dd).max() > 1e-6  # the torques act
        pin.centerOfMass(env.sm, env.sd, qp, vp, a)
        np.testing.assert_allclose(env.sd.com[0][:2], 0.0, atol=1e-12)
        np.testing.assert_allclose(env.sd.vcom[0], 0.0, atol=1e-12)
        np.testing.assert_allclose(env.sd.acom[0], 0.0, atol=1e-9)
        pin.forwardKinematics(env.sm, env.sd, qp, vp)
        pin.updateFramePlacements(env.sm, env.sd)
        pin.forwardKinematics(env.dm, env.dd, q, dq)
        pin.updateFramePlacements(env.dm, env.dd)
        p_kin = end_effector(dem, q)
        np.testing.assert_allclose(env.sd.oMf[env.sm_ee].translation[:2], p_kin, atol=1e-12)
        np.testing.assert_allclose(env.dd.oMf[env.dm_ee].translation[:2], p_kin, atol=1e-12)
        assert abs(_wrap(_yaw(env.sd.oMf[env.sm_ee].rotation) - np.sum(q))) < 1e-12
        h_sm = sm_centroidal_angular_momentum(env.sm, env.sd, qp, vp)
        assert h_sm == pytest.approx(dem_angular_momentum(env.dm, env.dd, q, dq),
                                     rel=1e-11, abs=1e-14)
        assert pin.computeKineticEnergy(env.sm, env.sd, qp, vp) == pytest.approx(
            pin.computeKineticEnergy(env.dm, env.dd, q, dq), rel=1e-11, abs=1e-15)
        assert np.linalg.norm(sm_com(env.sm, env.sd, qp)) < 1e-12


# ----------------------------------------------------------------------------- compiled dynamics


def test_compiled_forward_dynamics_and_batch_propagator_match_pinocchio_aba(case):
    model, dem, rng = case
    fast, ref = DEMDynamics(dem), PinocchioDEM(model, dem)
    states = list(random_states(model, rng, 8))
    for q, dq, tau in states:
        np.testing.assert_allclose(fast.forward_dynamics(q, dq, tau),
                                   ref.forward_dynamics(q, dq, tau), rtol=1e-9, atol=1e-9)
    # batched: every (start, torque) pair, 20 RK4 steps, forward and backward in time
    X0 = np.array([np.concatenate([q, dq]) for q, dq, _ in states])
    T = np.array([tau for _, _, tau in states])
    prop = BatchPropagator(dem, dt=0.005, method="rk4")
    for dt in (0.005, -0.005):
        out = prop.propagate(X0, T, 20, dt=dt)  # one start per torque row
        assert out.shape == (len(X0), 20, 2 * model.n_bodies)
        for b in range(len(X0)):
            want = simulate(ref, X0[b], T[b], dt, 20, method="rk4")[1:]
            np.testing.assert_allclose(out[b], want, rtol=1e-9, atol=1e-10)
    batch = prop.propagate(X0[0], T, 20)  # one start, many torques
    for b in range(len(T)):
        np.testing.assert_allclose(batch[b], simulate(ref, X0[0], T[b], 0.005, 20)[1:],
                                   rtol=1e-9, atol=1e-10)


# ----------------------------------------------------------------------------- collision


def test_sat_world_agrees_with_coal_on_random_configurations(case):
    """Limits, obstacle and self-collision from SATWorld and CoalWorld agree on 1000
    random configurations (outside Coal's 1e-7 m touching band), and the sample holds
    valid ones, obstacle hits and (n >= 2) self-collisions."""
    model, dem, rng = case
    reach = float(dem.W.sum())
    obstacles = [box_polygon(np.array([0.5 * reach, 0.1]), np.array([0.12, 0.06]), 0.3),
                 box_polygon(np.array([-0.2, -0.6 * reach]), np.array([0.05, 0.15]), -0.7)]
    sat, coal_world = SATWorld(model, dem, obstacles), CoalWorld(model, dem, obstacles)
    span = 1.1 * model.joint_upper
    Q = np.column_stack([rng.uniform(-math.pi, math.pi, 1000),
                         rng.uniform(-span, span, (1000, model.n_actuated))])
    limits = sat.within_limits(Q)
    obst, selfm = margins(model, dem, obstacles, Q)
    margin = np.minimum(obst, selfm)
    v_sat, v_coal = sat.valid(Q), coal_world.valid(Q)
    sure = ~limits | (np.abs(margin) > 1e-12)
    np.testing.assert_array_equal(v_sat[sure], (limits & (margin > 0))[sure])
    outside = ~limits | (np.abs(margin) > COAL_TOUCH_BAND)
    np.testing.assert_array_equal(v_coal[outside], v_sat[outside])
    assert v_sat.sum() > 50 and (limits & (obst <= 0)).sum() > 20
    if model.n_actuated >= 2:
        assert (limits & (selfm <= 0)).sum() > (0 if model.n_actuated == 2 else 20)
    # paths: all steps valid, as the planner asks
    paths = Q[:1000 // 10 * 10].reshape(-1, 10, model.n_bodies)
    np.testing.assert_array_equal(sat.valid_paths(paths), v_sat.reshape(-1, 10).all(axis=1))


# ----------------------------------------------------------------------------- IK


def test_ik_round_trip(case):
    """Goals at the end-effector of random collision-free configurations are solved: the
    solutions put the end-effector there, within the joint limits and self-collision-free."""
    model, dem, rng = case
    free = SATWorld(model, dem, [])
    goals = 0
    for q, _, _ in random_states(model, rng, 60):
        if goals == 4 or not free.is_valid(q):
            continue
        goal = end_effector(dem, q)
        qs = solve_ik(model, dem, goal, rng, count=3, accept=free.is_valid)
        assert qs.shape == (3, model.n_bodies)
        np.testing.assert_allclose(end_effector(dem, qs), np.tile(goal, (3, 1)), atol=1e-9)
        assert np.all((qs[:, 1:] >= model.joint_lower) & (qs[:, 1:] <= model.joint_upper))
        assert free.valid(qs).all()
        goals += 1
    assert goals == 4


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_ik_reaches_goals_near_the_workspace_rim(n):
    """Goals of a nearly straight arm (within 0.3 % of the reach): the free angles are
    drawn so that the last two links can still reach (uniform draws of them almost never
    could for n >= 4)."""
    model = random_model(n, 0)
    dem = compute_dem(model)
    free = SATWorld(model, dem, [])
    rng = np.random.default_rng(n)
    for _ in range(5):
        q = np.concatenate([[rng.uniform(-3.0, 3.0)], rng.uniform(-0.05, 0.05, n)])
        goal = end_effector(dem, q)
        assert np.hypot(*goal) > 0.997 * dem.reach
        qs = solve_ik(model, dem, goal, rng, count=4, accept=free.is_valid, max_tries=2000)
        np.testing.assert_allclose(end_effector(dem, qs), np.tile(goal, (4, 1)), atol=1e-9)
        assert free.valid(qs).all()
        att = solve_ik(model, dem, goal, rng, count=2, base_attitude=(q[0], 0.05))
        assert np.all(np.abs(_wrap(att[:, 0] - q[0])) <= 0.05)


# ----------------------------------------------------------------------------- zero momentum


def test_zero_momentum_gradient_is_the_mass_matrix_row(case):
    """d theta_1 / d q_a = -M_1a / M_11 (the compiled kernel against the DEM mass matrix
    and Pinocchio's CRBA), and the base rate it gives makes the SM's momentum zero."""
    model, dem, rng = case
    env = Env(model, dem)
    states = list(random_states(model, rng, 10))
    Qa = np.array([q[1:] for q, _, _ in states])
    g = attitude_gradient(dem, Qa)
    assert g.shape == Qa.shape
    for (q, dq, _), gi in zip(states, g):
        M = mass_matrix(dem, q)
        np.testing.assert_allclose(gi, -M[0, 1:] / M[0, 0], rtol=1e-12, atol=1e-14)
        Mp = pin.crba(env.dm, env.dd, q)
        np.testing.assert_allclose(M, np.triu(Mp) + np.triu(Mp, 1).T, rtol=1e-12, atol=1e-14)
        full = np.concatenate([[base_rate(dem, q, dq[1:])], dq[1:]])
        assert full[0] == pytest.approx(gi @ dq[1:], rel=1e-12, abs=1e-14)
        qp, vp = sm_state_from_dem(model, dem, q, full)
        assert abs(sm_centroidal_angular_momentum(env.sm, env.sd, qp, vp)) < 1e-13
        # the rate that was given (dq[0]) carries the momentum M_11 (dq_0 - dtheta_1)
        h = sm_centroidal_angular_momentum(env.sm, env.sd, *sm_state_from_dem(model, dem, q, dq))
        assert h == pytest.approx(M[0, 0] * (dq[0] - full[0]), rel=1e-10, abs=1e-14)


# ----------------------------------------------------------------------------- planning

TASKS = {3: "uarm_e_3dof_task", 4: "uarm_e_4dof_task"}


@pytest.mark.parametrize("n", sorted(TASKS))
def test_builtin_models_and_tasks_with_more_joints(n):
    """uarm-e-3dof / -4dof: the UARM-E base, n links of about the same reach, the task's
    start valid at rest and its goal reachable with collision-free IK roots."""
    sc = load_scenario(TASKS[n])
    base = load_model("uarm-e")
    assert sc.model.n_actuated == n and sc.model_ref == f"uarm-e-{n}dof"
    assert sc.model.to_dict()["bodies"][0] == base.to_dict()["bodies"][0]
    assert abs(sc.dem.reach - compute_dem(base).reach) < 0.01
    p = KinodynamicRRT(sc, PlannerOptions(), np.random.default_rng(0))
    p.check_start()
    # the planning world grows the obstacles (and the self pairs) by the clearance margin
    assert p.world.clearance(sc.start_q) > 0.015
    assert not sc.start_state[sc.model.n_bodies:].any()
    roots = p.goal_states()
    assert roots.shape == (p.opts.goal_roots, 2 * (n + 1)) and p.world.valid(roots[:, :n + 1]).all()
    np.testing.assert_allclose(end_effector(sc.dem, roots[:, :n + 1]),
                               np.tile(sc.goal.end_effector, (len(roots), 1)), atol=1e-9)


@pytest.mark.parametrize("n", sorted(TASKS))
def test_arrival_steering_with_more_joints(n):
    """The steering to rest (planner/arrive.py) for n = 3, 4: the initial ends keep the
    first n - 2 joints of the state and put the end-effector on the goal when the last two
    links can reach it from there (closed-form IK); the shape solve then frees every
    joint, and an arrival from near the goal ends at rest on it."""
    sc = load_scenario(TASKS[n])
    world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    opts = PlannerOptions()
    steer = ArrivalSteer(sc, world, opts, opts.max_speed)
    rng = np.random.default_rng(0)
    roots = solve_ik(sc.model, sc.dem, sc.goal.end_effector, rng, count=12, accept=world.is_valid)
    arrived = []
    for q in roots:
        x0 = np.concatenate([q + rng.uniform(-0.08, 0.08, n + 1), rng.uniform(-0.1, 0.1, n + 1)])
        if not world.is_valid(x0[:n + 1]):
            continue
        ends = steer._initial_ends(x0)
        assert len(ends) == 2
        # the goal as seen from joint n - 1 (the last two links' base) is within their reach?
        W = sc.dem.W
        elbow = end_effector(sc.dem, x0[:n + 1]) - sum(
            W[j] * np.array([np.cos(a), np.sin(a)])
            for j, a in list(enumerate(np.cumsum(x0[:n + 1])))[-2:])
        d = float(np.hypot(*(sc.goal.end_effector - elbow)))
        reachable = abs(W[-2] - W[-1]) <= d <= W[-2] + W[-1]
        for a1 in ends:
            np.testing.assert_array_equal(a1[:n - 2], x0[1:n - 1])
            err = np.hypot(*(end_effector(sc.dem, np.r_[x0[0], a1]) - sc.goal.end_effector))
            assert err < 1e-9 if reachable else err > 0  # clipped guess when out of reach
        a = steer.steer(x0, rng, tries=2) if len(arrived) < 2 else None
        if a is not None:
            arrived.append((x0, a))
    assert arrived, dict(steer.failures)
    for _, a in arrived:
        report = goal_report(sc, a.final_state)
        assert report.met and np.abs(a.final_state[n + 1:]).max() <= sc.goal.max_rate
    # the base turned while the arm moved (zero momentum), so the first joints moved too
    # the shape solve frees the first joints too (they move, if only by a few mrad)
    assert max(np.abs(a.final_state[1:n - 1] - x0[1:n - 1]).max() for x0, a in arrived) > 1e-3


#: seeds that solve quickly on today's planner (0.5 s and 3.5 s of CPU, 278 and 1,201 nodes;
#: measured 2026-12-18: with the deferred loops, n = 4 seeds 3-6 find no path within 20 s)
QUICK_SEEDS = {3: 3, 4: 0}


@pytest.mark.parametrize("n", sorted(TASKS))
def test_planner_solves_rest_to_rest_with_more_joints(n):
    sc = load_scenario(TASKS[n])
    r = plan(sc, seed=QUICK_SEEDS[n], options={"max_nodes": 8000})
    assert r.solved, r.message
    # re-simulated here, independently of the planner's checks
    prop = BatchPropagator(sc.dem, dt=r.dt, method=r.integrator)
    world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    x = sc.start_state.copy()
    for c in r.controls:
        assert c.tau.shape == (n,) and np.all(np.abs(c.tau) <= sc.model.torque_limits + 1e-12)
        traj = prop.propagate(x, c.tau[None], c.steps)[0]
        assert world.valid(traj[:, :n + 1]).all()
        x = traj[-1]
    report = goal_report(sc, x)
    assert report.met and np.abs(x[n + 1:]).max() <= sc.goal.max_rate
    assert r.checks["continuous"]["ok"]


@pytest.mark.slow
@pytest.mark.parametrize("n", sorted(TASKS))
def test_planner_solves_more_joints_on_most_seeds(n):
    solved = [plan(TASKS[n], seed=s).solved for s in range(6)]
    assert sum(solved) >= 5, solved
