"""The continuous-time clearance certificate: it never exceeds the true clearance, and is tight.

The truth is the minimum over a dense DOP853 re-simulation (rtol 1e-12) sampled at dt / 10 of
the exact signed distances of every checked pair (clipped at 0); the certificate sees only the
planner's RK4 samples at dt (or DOP853's at dt) and the held torques.  A dense minimum is
itself >= the true continuous minimum, so ``certificate <= dense truth`` is a necessary
consequence of the certificate being a proven lower bound, checked on many random fast
motions placed a few millimetres from obstacles and from self-collision.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ffplanner import compute_dem, load_model
from ffplanner.collision import SATWorld, certified_clearance, certify_clearance
from ffplanner.collision.certificate import interval_clearance_bounds, pair_seminorms
from ffplanner.collision.distance import pair_bodies, pair_distances, pair_labels
from ffplanner.collision.enclosure import (
    absolute_dynamics,
    absolute_inertia,
    accel_enclosure,
    generalized_forces,
)
from ffplanner.collision.random_maps import cluttered_map
from ffplanner.collision.sat import sat_collide
from ffplanner.collision.world import min_clearance, polygon_distance
from ffplanner.core.dynamics import DEMDynamics, bias_forces, mass_matrix
from ffplanner.core.integrators import BatchPropagator
from ffplanner.model.loading import model_from_dict

DT = 0.005
STEPS = 40  # per control: 0.2 s
N_CONTROLS = 5  # 1 s of motion, 200 intervals
DENSE = 10


@pytest.fixture(scope="module")
def uarm_world():
    model = load_model("uarm-e")
    return model, compute_dem(model)


def chain3():
    """A 3-link arm (4 bodies, self pairs (0,2), (0,3), (1,3)), one link a general polygon."""
    bodies = [{"name": "base", "mass": 6.0, "inertia": 0.08, "L": 0.0, "R": 0.16,
               "shape": {"box": [0.3, 0.26]}}]
    for i, (m, L, R) in enumerate([(1.2, 0.12, 0.1), (0.9, 0.1, 0.09), (0.6, 0.08, 0.08)]):
        shape = {"width": 0.035}
        if i == 1:  # a trapezoid off the link's axis
            shape = {"polygon": [[0.0, -0.015], [L + R, -0.01], [L + R, 0.03], [0.0, 0.02]]}
        bodies.append({"name": f"link{i + 2}", "mass": m, "inertia": 0.01 * (3 - i), "L": L,
                       "R": R, "shape": shape, "joint_limits": [-2.6, 2.6],
                       "torque_limit": 0.1})
    model = model_from_dict({"name": "chain3", "bodies": bodies})
    return model, compute_dem(model)


# ----------------------------------------------------------------------------- motions


def zero_momentum_rates(dem, q, dq_joints):
    """Full DEM rates with the base rate that gives zero angular momentum (start at rest-like)."""
    M = mass_matrix(dem, q)
    return np.concatenate([[-M[0, 1:] @ dq_joints / M[0, 0]], dq_joints])


def random_motion(model, dem, rng, speed=2.0, q0=None):
    """Start state (relative rates up to ``speed`` rad/s), torques (N_CONTROLS, n)."""
    n1 = model.n_bodies
    if q0 is None:
        q0 = np.concatenate([[rng.uniform(-math.pi, math.pi)],
                             rng.uniform(model.joint_lower, model.joint_upper) * 0.7])
    dq = zero_momentum_rates(dem, q0, rng.uniform(-speed, speed, n1 - 1))
    taus = rng.uniform(-1, 1, (N_CONTROLS, n1 - 1)) * model.torque_limits
    return np.concatenate([q0, dq]), taus


def rk4_samples(dem, x0, taus):
    """The planner's re-simulation: RK4 at DT, every step, the start included; held torques."""
    prop = BatchPropagator(dem, dt=DT, method="rk4")
    out, x = [x0[None]], x0
    for t in taus:
        tr = prop.propagate(x, t[None], STEPS)[0]
        out.append(tr)
        x = tr[-1]
    return np.concatenate(out), np.repeat(taus, STEPS, axis=0)


def dense_truth(dem, x0, taus, factor=DENSE):
    """DOP853 (rtol 1e-12) sampled every DT / factor, the start included."""
    dyn = DEMDynamics(dem)
    n1 = len(x0) // 2
    out, x = [x0[None]], x0
    T = STEPS * DT
    for t in taus:
        sol = solve_ivp(lambda _t, s, t=t: np.concatenate(
            [s[n1:], dyn.forward_dynamics(s[:n1], s[n1:], t)]), (0.0, T), x,
            method="DOP853", rtol=1e-12, atol=1e-13,
            t_eval=np.linspace(T / (STEPS * factor), T, STEPS * factor))
        assert sol.success
        out.append(sol.y.T)
        x = sol.y[:, -1]
    return np.concatenate(out)


def true_clearance(world, states):
    n1 = world.model.n_bodies
    return float(np.maximum(pair_distances(world, np.cumsum(states[:, :n1], axis=1)), 0).min())


def obstacle_near(world, states, rng, gap):
    """A small convex obstacle ``gap`` [m] (to 1e-6 relative) from the whole motion ``states``:
    started at a body vertex of a random instant and pushed outward until it clears."""
    model, dem, n1 = world.model, world.dem, world.model.n_bodies
    phi = np.cumsum(states[:, :n1], axis=1)
    i, b = int(rng.integers(len(states))), int(rng.integers(n1))
    poly = world.body_polygons(states[i, :n1])[b]
    v = poly[int(rng.integers(len(poly)))]
    u = (v - poly.mean(axis=0)) / np.linalg.norm(v - poly.mean(axis=0))
    R = rng.uniform(0.005, 0.02)
    k = int(rng.integers(3, 7))
    ang = rng.uniform(0, 2 * math.pi) + 2 * math.pi * np.arange(k) / k
    shape = R * np.stack([np.cos(ang), np.sin(ang)], axis=1) + v + R * u

    def clearance(s: float) -> float:  # exact where below 2 gap (all that decides)
        world = SATWorld(model, dem, [shape + s * u])
        return float(pair_distances(world, phi, cutoff=2 * gap)[:, :n1].min())

    lo, hi = 0.0, gap
    while clearance(hi) < gap:
        lo, hi = hi, 2 * hi
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if clearance(mid) < gap else (lo, mid)
    return shape + hi * u


def self_clear_motion(model, dem, rng, margin=3e-3):
    """A fast random motion whose dense self-clearance exceeds ``margin`` [m]."""
    probe = SATWorld(model, dem, [])
    fine = BatchPropagator(dem, dt=DT / DENSE, method="rk4")
    while True:  # screened on a cheap fine RK4 run, then confirmed on the dense truth
        x0, taus = random_motion(model, dem, rng, speed=2.0)
        x, ok = x0, True
        for t in taus:
            tr = fine.propagate(x, t[None], STEPS * DENSE)[0]
            ok, x = ok and true_clearance(probe, tr) > margin, tr[-1]
        if ok:
            dense = dense_truth(dem, x0, taus)
            if true_clearance(probe, dense) > margin:
                return x0, taus, dense


# ----------------------------------------------------------------------------- the laws used


@pytest.mark.parametrize("arm", ["uarm", "chain3"])
def test_absolute_coordinates_dynamics_equal_the_dem(arm, uarm_world):
    model, dem = uarm_world if arm == "uarm" else chain3()
    n1 = model.n_bodies
    rng = np.random.default_rng(3)
    T = np.tril(np.ones((n1, n1)))
    Ti = np.linalg.inv(T)
    mu = absolute_inertia(dem)
    lam = np.linalg.eigvalsh(mu)[0]
    dyn = DEMDynamics(dem)
    for _ in range(50):
        q, dq = rng.uniform(-3, 3, n1), rng.uniform(-3, 3, n1)
        tau = rng.uniform(-1, 1, n1 - 1)
        phi, w = np.cumsum(q), np.cumsum(dq)
        D = mu * np.cos(np.subtract.outer(phi, phi))
        np.testing.assert_allclose(Ti.T @ mass_matrix(dem, q) @ Ti, D, atol=1e-14)
        np.testing.assert_allclose(Ti.T @ bias_forces(dem, q, dq),
                                   (mu * np.sin(np.subtract.outer(phi, phi))) @ w**2,
                                   atol=1e-13)
        Q = generalized_forces(tau)
        np.testing.assert_allclose(Ti.T @ np.concatenate([[0.0], tau]), Q, atol=1e-15)
        np.testing.assert_allclose(absolute_dynamics(dem, phi, w, Q),
                                   T @ dyn.forward_dynamics(q, dq, tau), rtol=1e-9, atol=1e-9)
        assert np.linalg.eigvalsh(D)[0] >= lam * (1 - 1e-12)  # Schur's bound (B1)


def test_pair_distances_are_the_exact_polygon_distances(uarm_world):
    for model, dem in (uarm_world, chain3()):
        rng = np.random.default_rng(5)
        obstacles = cluttered_map(seed=11, n=6, radii=(0.1, 0.5))
        world = SATWorld(model, dem, obstacles)
        n1 = model.n_bodies
        q = rng.uniform(-3, 3, (60, n1))
        D = pair_distances(world, np.cumsum(q, axis=1))
        pairs = pair_bodies(world)
        assert D.shape == (60, len(pairs)) == (60, len(pair_labels(world)))
        n_overlap = 0
        for r in range(len(q)):
            polys = world.body_polygons(q[r])
            for p, (a, b) in enumerate(pairs):
                other = obstacles[-1 - b] if b < 0 else polys[b]
                if sat_collide(polys[a], other):
                    assert D[r, p] <= 0.0
                    n_overlap += 1
                else:
                    assert abs(D[r, p] - polygon_distance(polys[a], other)) < 1e-14
        assert n_overlap > 20  # both branches exercised
        # the bounding-box shortcut: never above the exact distance, exact below the cutoff
        Dc = pair_distances(world, np.cumsum(q, axis=1), cutoff=0.05)
        assert np.all(Dc <= np.maximum(D, 0.0) + 1e-15)
        assert np.array_equal(Dc[D <= 0.05], D[D <= 0.05])
        assert (Dc != D).sum() > 50  # (it was used)


@pytest.mark.parametrize("arm", ["uarm", "chain3"])
def test_seminorm_bounds_how_far_any_point_moves(arm, uarm_world):
    """(G): |d(phi + delta) - d(phi)| <= N_P(delta) for small random displacements."""
    from ffplanner.collision.certificate import _seminorm

    model, dem = uarm_world if arm == "uarm" else chain3()
    world = SATWorld(model, dem, cluttered_map(seed=2, n=10, radii=(0.15, 0.5)))
    coef, selfmask = pair_seminorms(world)
    rng = np.random.default_rng(8)
    phi = rng.uniform(-3, 3, (4000, model.n_bodies))
    delta = rng.normal(0, 0.02, phi.shape) * rng.uniform(0, 1, (len(phi), 1))
    d0 = np.maximum(pair_distances(world, phi), 0)
    d1 = np.maximum(pair_distances(world, phi + delta), 0)
    N = _seminorm(delta, coef, selfmask)
    ratio = np.abs(d1 - d0) / N
    assert ratio.max() <= 1.0 + 1e-9
    assert ratio.max() > 0.5  # the bound is not loose by an order of magnitude


def test_enclosure_bounds_the_true_accelerations(uarm_world):
    """alpha_k >= |d^2 phi / dt^2| at every dense instant of its interval, fast motions."""
    model, dem = uarm_world
    n1 = model.n_bodies
    rng = np.random.default_rng(21)
    worst = 0.0
    for _ in range(6):
        x0, taus = random_motion(model, dem, rng, speed=2.0)
        dense = dense_truth(dem, x0, taus[:2], factor=5)
        X = dense[::5]
        tau_k = np.repeat(taus[:2], STEPS, axis=0)
        alpha, ok = accel_enclosure(dem, np.cumsum(X[:-1, :n1], 1), np.cumsum(X[:-1, n1:], 1),
                                    np.abs(generalized_forces(tau_k)), DT, 1e-6, 1e-5)
        assert ok.all()
        dyn = DEMDynamics(dem)
        for j in range(1, len(dense)):
            k = (j - 1) // 5
            acc = np.cumsum(dyn.forward_dynamics(dense[j, :n1], dense[j, n1:], tau_k[k]))
            assert np.abs(acc).max() <= alpha[k]
            worst = max(worst, np.abs(acc).max() / alpha[k])
    assert worst > 0.2  # and it is not vacuous


def test_enclosure_fails_closed_on_violent_motion(uarm_world):
    model, dem = uarm_world
    world = SATWorld(model, dem, [np.array([[1.0, 1.0], [1.1, 1.0], [1.05, 1.1]])])
    X = np.zeros((3, 6))
    X[:, 3:] = [5.0, 60.0, -60.0]
    X[:, :3] = np.outer(np.arange(3) * 0.05, X[0, 3:])
    cert = certify_clearance(world, X, 0.05, np.zeros(2))
    assert np.all(cert.bounds == -np.inf) and cert.clearance == -np.inf
    assert not np.isfinite(cert.alpha).any()


# ----------------------------------------------------------------------------- the property


def _check_motion(world, X, taus, dense):
    """certificate(samples) <= dense truth, also for DOP853's own samples and no torques."""
    truth = true_clearance(world, dense)
    n1 = world.model.n_bodies
    cert = certify_clearance(world, X, DT, taus)
    assert cert.clearance <= truth, (cert.clearance, truth, cert.weakest_pair)
    assert certified_clearance(world, dense[::DENSE], DT, taus) <= truth
    assert certified_clearance(world, X, DT) <= truth  # any torques within the limits
    # per interval: each bound is below every dense distance inside its interval
    Dd = np.maximum(pair_distances(world, np.cumsum(dense[:, :n1], 1)), 0).min(axis=1)
    inside = np.minimum.reduceat(Dd[:-1], np.arange(0, len(Dd) - 1, DENSE))
    assert np.all(cert.bounds <= np.minimum(inside, Dd[DENSE::DENSE]))
    # joint-limit margin between samples
    qd = dense[:, 1:n1]
    m = np.minimum(qd - world.model.joint_lower, world.model.joint_upper - qd).min(axis=1)
    assert np.all(cert.joint_margin <= np.minimum.reduceat(m[:-1], np.arange(0, len(m) - 1,
                                                                             DENSE)))
    return cert.clearance, truth


@pytest.mark.parametrize("seed", range(12))
def test_never_above_the_truth_near_obstacles(seed, uarm_world):
    """Fast motions (rates up to 2 rad/s) with three obstacles 0.3..5 mm from the motion."""
    model, dem = uarm_world
    rng = np.random.default_rng(1000 + seed)
    x0, taus, dense = self_clear_motion(model, dem, rng)
    probe = SATWorld(model, dem, [])
    obstacles = [obstacle_near(probe, dense, rng, gap=rng.uniform(0.3e-3, 5e-3))
                 for _ in range(3)]
    world = SATWorld(model, dem, obstacles)
    X, tau_k = rk4_samples(dem, x0, taus)
    cert, truth = _check_motion(world, X, tau_k, dense)
    assert 0.0 < truth < 5.1e-3
    if truth > 1e-3:  # not vacuous: millimetres of clearance are proven
        assert cert > 0.0


@pytest.mark.parametrize("seed", range(10))
def test_never_above_the_truth_for_self_clearance(seed, uarm_world):
    """Fast motions that start with the last link a few millimetres from the base."""
    model, dem = uarm_world
    rng = np.random.default_rng(2000 + seed)
    world = SATWorld(model, dem, [])
    while True:  # fold the arm: link3 within 1..8 mm of the base
        q0 = np.array([rng.uniform(-3, 3), *rng.uniform(-2.5, 2.5, 2)])
        d = pair_distances(world, np.cumsum(q0)[None])[0, 0]
        if 1e-3 < d < 8e-3:
            break
    x0, taus = random_motion(model, dem, rng, speed=2.0, q0=q0)
    dense = dense_truth(dem, x0, taus)
    X, tau_k = rk4_samples(dem, x0, taus)
    cert, truth = _check_motion(world, X, tau_k, dense)
    if truth > 1e-3:
        assert cert > 0.0


@pytest.mark.parametrize("seed", range(6))
def test_never_above_the_truth_three_links(seed):
    model, dem = chain3()
    rng = np.random.default_rng(3000 + seed)
    x0, taus, dense = self_clear_motion(model, dem, rng, margin=1e-3)
    probe = SATWorld(model, dem, [])
    obstacles = [obstacle_near(probe, dense, rng, gap=rng.uniform(0.3e-3, 5e-3))
                 for _ in range(2)]
    world = SATWorld(model, dem, obstacles)
    assert len(world.self_pairs) == 3
    X, tau_k = rk4_samples(dem, x0, taus)
    cert, truth = _check_motion(world, X, tau_k, dense)
    assert 0.0 < truth < 5.1e-3
    if truth > 1e-3:
        assert cert > 0.0


# ----------------------------------------------------------------------------- not vacuous


def test_slow_motion_far_from_obstacles_is_tight(uarm_world):
    model, dem = uarm_world
    box = np.array([[0.19, 0.34], [0.28, 0.34], [0.28, 0.39], [0.19, 0.39]])
    world = SATWorld(model, dem, [box])
    rng = np.random.default_rng(4)
    x0 = np.concatenate([[0.0, 1.2, 0.6], zero_momentum_rates(dem, np.array([0.0, 1.2, 0.6]),
                                                              np.array([-0.05, 0.04]))])
    X, taus = rk4_samples(dem, x0, rng.uniform(-0.002, 0.002, (N_CONTROLS, 2)))
    n1 = model.n_bodies
    sampled = float(pair_distances(world, np.cumsum(X[:, :n1], 1)).min())
    assert 0.02 < sampled <= min_clearance(world, X[:, :n1])
    cert = certify_clearance(world, X, DT, taus)
    assert 0.95 * sampled <= cert.clearance <= sampled
    assert cert.weakest_pair in pair_labels(world)
    bounds = interval_clearance_bounds(world, X, DT, taus)
    assert bounds.shape == (len(X) - 1,) and bounds.min() == cert.clearance


def test_tunnelling_between_samples_is_caught(uarm_world):
    """An obstacle touched only between samples: every sample is clear, the certificate is not."""
    model, dem = uarm_world
    n1 = model.n_bodies
    rng = np.random.default_rng(6)
    for _ in range(50):
        x0, taus = random_motion(model, dem, rng, speed=2.0)
        dense = dense_truth(dem, x0, taus[:1])
        X, tau_k = rk4_samples(dem, x0, taus[:1])
        j = DENSE * int(rng.integers(1, STEPS - 1)) + DENSE // 2  # halfway between samples
        b = int(rng.integers(n1))
        v = SATWorld(model, dem, []).body_polygons(dense[j, :n1])[b]
        corner = v[int(rng.integers(len(v)))]
        tiny = corner + 2e-4 * np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
        world = SATWorld(model, dem, [tiny])
        if min_clearance(world, X[:, :n1]) > 0 and np.all(world.valid(X[:, :n1])):
            break
    else:  # pragma: no cover - the search always finds one
        pytest.fail("no tunnelling case found")
    assert true_clearance(world, dense) == 0.0
    cert = certify_clearance(world, X, DT, tau_k)
    assert cert.clearance <= 0.0
    assert cert.bounds[(j - DENSE // 2) // DENSE] <= 0.0  # the interval where it happens
    assert cert.weakest_pair.endswith("obstacle 0")


def test_a_collision_at_a_sample_is_not_certified(uarm_world):
    model, dem = uarm_world
    X, taus = rk4_samples(dem, np.array([0.0, 1.2, 0.6, 0, 0, 0]), np.zeros((N_CONTROLS, 2)))
    poly = SATWorld(model, dem, []).body_polygons(X[100, :3])[2]
    world = SATWorld(model, dem, [poly.mean(axis=0) + 0.3 * (poly - poly.mean(axis=0))])
    assert certified_clearance(world, X, DT, taus) <= 0.0


def test_refinement_and_shortcut_keep_the_certificate_valid_and_tighter(uarm_world):
    model, dem = uarm_world
    rng = np.random.default_rng(9)
    far = cluttered_map(seed=3, n=12, radii=(0.62, 0.8))  # beyond the arm's reach
    x0, taus, dense = self_clear_motion(model, dem, rng)
    world = SATWorld(model, dem, far + [obstacle_near(SATWorld(model, dem, []), dense, rng,
                                                      gap=1.5e-3)])
    truth = true_clearance(world, dense)
    X, tau_k = rk4_samples(dem, x0, taus)
    plain = certify_clearance(world, X, DT, tau_k, refine=1)
    default = certify_clearance(world, X, DT, tau_k)
    exact = certify_clearance(world, X, DT, tau_k, tight_everywhere=True)
    finer = certify_clearance(world, X, DT, tau_k, subdivisions=4, refine=1)
    assert default.clearance == exact.clearance  # the bounding-box shortcut costs nothing
    assert np.all(default.bounds <= exact.bounds)
    assert plain.clearance < finer.clearance <= truth
    assert plain.clearance < default.clearance <= truth
    assert truth - default.clearance < 0.5 * (truth - plain.clearance)
    assert 0 < default.clearance


def test_bad_inputs(uarm_world):
    model, dem = uarm_world
    world = SATWorld(model, dem, [])
    X = np.zeros((5, 6))
    with pytest.raises(ValueError, match="trajectory"):
        certified_clearance(world, X[:, :5], DT)
    with pytest.raises(ValueError, match="trajectory"):
        certified_clearance(world, X[:1], DT)
    with pytest.raises(ValueError, match="taus"):
        certified_clearance(world, X, DT, np.zeros((5, 2)))
    with pytest.raises(ValueError, match="dt"):
        certified_clearance(world, X, 0.0)
    X[2, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        certified_clearance(world, X, DT)
    # a constant torque may be given once
    Y = np.zeros((5, 6))
    Y[:, 1] = 1.0
    assert certified_clearance(world, Y, DT, np.zeros(2)) == certified_clearance(
        world, Y, DT, np.zeros((4, 2)))
