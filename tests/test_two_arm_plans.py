"""Plans on two arms: solved plans replayed on Pinocchio's SM (an independent dynamics),
the base-attitude band, the tree certificate's proofs against dense re-simulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplanner import cli
from ffplanner.collision.certificate import ANGLE_ERROR, certify_clearance
from ffplanner.collision.distance import pair_distances
from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.core.dynamics import DEMDynamics
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.pinocchio_tree import tree_sm
from ffplanner.core.treekin import tree_absolute_angles, tree_absolute_rates, tree_end_effectors
from ffplanner.errors import InputError
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model
from ffplanner.planners.rrt import plan
from ffplanner.plans.band import attitude_enclosure
from ffplanner.problem.scenario import scenario_from_dict

START = [0.0, 1.2, 0.6, -1.2, -0.6]


def _scenario(goal: dict, rest: float | None = 0.01, **extra):
    d = {"model": "uarm-e-2arm", "start": {"q": START},
         "goal": {"end_effector": goal, "tolerance": 0.01, "max_rate": rest}, **extra}
    return scenario_from_dict(d, source="two-arm test")


def _pinocchio_replay(sc, controls, dt: float, sub: int = 4) -> np.ndarray:
    """Every state after each control step, RK4 at dt / sub on Pinocchio's SM ABA."""
    sm = tree_sm(sc.model, sc.dem)
    data = sm.pin_model.createData()
    n1 = sc.model.n_bodies

    def f(x, tau):
        return np.concatenate([x[n1:], sm.aba(*sm.state(x[:n1], x[n1:]), tau, data)])

    x = sc.start_state.copy()
    h = dt / sub
    out = [x]
    for c in controls:
        tau = np.asarray(c.tau, dtype=float)
        for _ in range(int(c.steps) * sub):
            k1 = f(x, tau)
            k2 = f(x + 0.5 * h * k1, tau)
            k3 = f(x + 0.5 * h * k2, tau)
            k4 = f(x + h * k3, tau)
            x = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x)
    return np.array(out)


@pytest.mark.parametrize("goal", [{"a3": [0.30, 0.30]},
                                  {"a3": [0.30, 0.30], "b3": [-0.25, 0.35]}],
                         ids=["one-leaf", "both-leaves"])
def test_a_solved_two_arm_plan_stops_on_its_goals_on_pinocchios_arm(goal):
    sc = _scenario(goal)
    result = plan(sc, seed=0)
    assert result.solved and result.checks["certified_clearance_m"] > 0
    X = _pinocchio_replay(sc, result.controls, result.dt)
    ee = tree_end_effectors(sc.dem, X[-1, :5])
    for name, point in goal.items():
        assert np.hypot(*(ee[sc.model.leaf_names.index(name)] - point)) <= 0.0101
    assert np.abs(X[-1, 5:]).max() <= 0.0101  # at rest, the base included
    np.testing.assert_allclose(X[1:, :5], result.states[:, :5], atol=1e-5)
    if len(goal) == 1:  # b3 free: it moved only with the base's reaction
        assert result.scenario.to_dict()["goal"]["end_effector"] == {"a3": [0.3, 0.3]}


def test_goals_that_name_no_leaf_or_a_list_on_two_arms_are_bad_input():
    with pytest.raises(InputError, match="2 end-effectors"):
        _scenario([0.3, 0.3])
    with pytest.raises(InputError, match="not an end-effector"):
        _scenario({"b2": [0.3, 0.3]})
    with pytest.raises(InputError, match="names no end-effector"):
        _scenario({})
    chain = scenario_from_dict({"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
                                "goal": {"end_effector": {"link3": [0.3766, 0.1142]}}})
    assert chain.goal.points is None and chain.goal.end_effector.tolist() == [0.3766, 0.1142]


def test_the_band_is_checked_in_the_scenario(tmp_path, capsys):
    with pytest.raises(InputError, match="outside the band"):
        _scenario({"a3": [0.3, 0.3]}, path={"base_attitude": [0.1, 0.2]})
    with pytest.raises(InputError, match="lower must be < upper"):
        _scenario({"a3": [0.3, 0.3]}, path={"base_attitude": [0.2, 0.1]})
    with pytest.raises(InputError, match="path.where"):
        _scenario({"a3": [0.3, 0.3]}, path={"where": 1})
    f = tmp_path / "band.yaml"
    f.write_text("model: uarm-e-2arm\nstart: {q: [0.3, 1.2, 0.6, -1.2, -0.6]}\n"
                 "goal: {end_effector: {a3: [0.3, 0.3]}}\npath: {base_attitude: [-0.05, 0.05]}\n")
    assert cli.main(["check", str(f)]) == 2
    err = capsys.readouterr().err
    assert "path.base_attitude" in err and len(err.strip().splitlines()) == 1


def test_a_plan_in_a_band_keeps_it_between_samples_and_says_so():
    sc = _scenario({"a3": [0.30, 0.30]}, path={"base_attitude": [-0.05, 0.05]})
    result = plan(sc, seed=0)
    assert result.solved
    lo, hi = result.checks["base_attitude_range"]
    assert -0.05 <= lo <= hi <= 0.05
    X = _pinocchio_replay(sc, result.controls, result.dt, sub=8)
    assert lo - 1e-6 <= X[:, 0].min() and X[:, 0].max() <= hi + 1e-6
    assert sc.to_dict()["path"] == {"base_attitude": [-0.05, 0.05]}


def _random_motion(model, dem, rng, K: int = 400, dt: float = 0.005):
    taus = rng.uniform(-1, 1, (8, model.n_actuated)) * model.torque_limits
    x = np.concatenate([START, np.zeros(5)])
    prop = BatchPropagator(dem, dt=dt)
    traj = [x[None]]
    for tau in taus:
        seg = prop.propagate(traj[-1][-1], tau[None], K // 8)[0]
        traj.append(seg)
    return np.concatenate(traj), np.repeat(taus, K // 8, axis=0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_tree_certificate_bounds_the_dense_motion(seed):
    """Every interval's proven clearance is below the distances of a 20x denser DOP853
    re-simulation, and the acceleration bound above the accelerations met there."""
    from scipy.integrate import solve_ivp

    model = load_model("uarm-e-2arm")
    dem = compute_dem(model)
    rng = np.random.default_rng(seed)
    world = TreeSATWorld(model, dem, [np.array([[0.35, 0.35], [0.45, 0.35], [0.45, 0.45],
                                                 [0.35, 0.45]])])
    X, taus = _random_motion(model, dem, rng)
    dt = 0.005
    cert = certify_clearance(world, X, dt, taus)
    assert np.isfinite(cert.alpha).all()
    dyn = DEMDynamics(dem)
    worst_gap = math.inf
    for k in rng.choice(len(X) - 1, 25, replace=False):
        def rhs(_t, s, tau=taus[k]):
            return np.concatenate([s[5:], dyn.forward_dynamics(s[:5], s[5:], tau)])
        t = np.linspace(0, dt, 21)
        sol = solve_ivp(rhs, (0, dt), X[k], method="DOP853", rtol=1e-11, atol=1e-12, t_eval=t)
        phi = tree_absolute_angles(dem, sol.y.T[:, :5])
        d = pair_distances(world, phi).min()
        worst_gap = min(worst_gap, d - cert.bounds[k])
        assert cert.bounds[k] <= d + 1e-12
        acc = np.array([rhs(0, s)[5:] for s in sol.y.T])
        dw = tree_absolute_rates(dem, acc)
        assert np.abs(dw).max() <= cert.alpha[k] * (1 + 1e-9)
        low, high = attitude_enclosure(X[k:k + 2, 0], cert.alpha[k:k + 1], dt, ANGLE_ERROR)
        assert low[0] <= sol.y[0].min() and sol.y[0].max() <= high[0]
    assert worst_gap < 0.01  # and not a vacuous bound


def test_a_locked_arm_is_the_two_arm_robot_with_those_joints_held():
    from ffplanner.core.arm_lock import lock_arm
    from ffplanner.core.dynamics import bias_forces, mass_matrix

    model = load_model("uarm-e-2arm")
    dem = compute_dem(model)
    rng = np.random.default_rng(4)
    q = np.array(START)
    locked, qL = lock_arm(model, "b3", q)
    ldem = compute_dem(locked)
    assert locked.n_actuated == 2 and locked.total_mass == pytest.approx(model.total_mass)
    keep = [0, 1, 2]
    for _ in range(10):
        qa = rng.uniform(-2, 2, 3)
        full = q.copy()
        full[keep] = qa
        dqa = rng.uniform(-1, 1, 3)
        dfull = np.zeros(5)
        dfull[keep] = dqa
        M = mass_matrix(dem, full)[np.ix_(keep, keep)]
        np.testing.assert_allclose(mass_matrix(ldem, qa), M, atol=1e-12)
        np.testing.assert_allclose(bias_forces(ldem, qa, dqa), bias_forces(dem, full, dfull)[keep],
                                   atol=1e-12)
        np.testing.assert_allclose(tree_end_effectors(ldem, qa)[0],
                                   tree_end_effectors(dem, full)[0], atol=1e-12)
    with pytest.raises(ValueError):
        lock_arm(model, "nobody", q)


def test_random_two_arm_tasks_come_with_a_witness_that_meets_both_goals(tmp_path, capsys):
    from ffplanner.plans.checks import resimulate
    from ffplanner.plans.plan import Control
    from ffplanner.plans.plan import read_json as load_plan_json
    from ffplanner.problem.scenario import load_scenario

    assert cli.main(["tasks", "--n", "1", "--seed", "5", "--model", "uarm_e_2arm",
                     "--out-dir", str(tmp_path)]) == 0
    sc = load_scenario(tmp_path / "task_000.yaml")
    assert sc.goal.leaves == ("a3", "b3") and sc.model.is_tree and sc.obstacles
    w = load_plan_json(tmp_path / "task_000.witness.json")
    assert w["status"] == "solved"
    controls = [Control(tau=c["tau"], steps=c["steps"]) for c in w["controls"]]
    world = TreeSATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    sim = resimulate(sc, world, controls, w["dt"], w["integrator"])
    assert sim.valid and sim.reached
    X = _pinocchio_replay(sc, controls, w["dt"], sub=2)  # and on Pinocchio's arm
    ee = tree_end_effectors(sc.dem, X[-1, :5])
    assert np.hypot(*(ee - sc.goal.points).T).max() <= sc.goal.tolerance


def test_what_trees_do_not_support_yet_is_a_one_line_error(capsys):
    # refinement, tracking and the OMPL planners on trees: tests/test_tree_refine_track.py
    for args, words in ((["plan", "two_arm_task", "--planner", "fixed-base", "-q"],
                         "serial chains only"),
                        (["plan", "two_arm_task", "--set", "metric=paper", "-q"],
                         "the paper's metric needs")):
        assert cli.main(args) == 2, args
        out, err = capsys.readouterr()
        assert words in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
