"""Refinement and tracking on trees (two arms on one base).

The tree's optimiser step and DDP model are checked against the chain's on the same robot
written as a tree (a chain is a tree with one arm: ``compute_tree_dem``), their derivatives
against finite differences of their own values, and a two-arm plan is refined and tracked
end to end: certified like a planned plan, the path band kept and proven.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.model.treedem import compute_tree_dem
from ffplanner.planners.rrt import plan
from ffplanner.problem.scenario import load_scenario, scenario_from_dict
from ffplanner.trajopt.clearance import ClearanceTerms
from ffplanner.trajopt.problem import ProblemSpec, StepModel, step_cost, terminal_residuals
from ffplanner.trajopt.tree_step import TreeStepModel

START = [0.0, 1.2, 0.6, -1.2, -0.6]


def _spec(sc, **kw) -> ProblemSpec:
    base = dict(scenario=sc, dt=0.025, integrator="rk4", substeps=4, nodes=10, samples=20,
                margin=0.03, self_margin=0.03, max_speed=1.0, softness=0.001, band=0.05)
    return ProblemSpec(**{**base, **kw})


def _chain_and_tree_steps():
    sc = load_scenario("paper_task")
    spec = _spec(sc)
    terms = ClearanceTerms(sc.model, sc.dem, sc.obstacle_polygons)
    tsc = dataclasses.replace(sc, dem=compute_tree_dem(sc.model))
    tspec = dataclasses.replace(spec, scenario=tsc)
    world = TreeSATWorld(sc.model, tsc.dem, sc.obstacle_polygons)
    tree = TreeStepModel(tspec, world, step_cost(tspec, terms.n_obstacle_pairs, terms.n_terms))
    return sc, StepModel(spec, terms), tree


def _near_states(sc, rng, k):
    for _ in range(k):
        yield (np.concatenate([sc.start_q + rng.uniform(-0.3, 0.3, sc.model.n_bodies),
                               rng.uniform(-0.1, 0.1, sc.model.n_bodies)]),
               rng.uniform(-0.05, 0.05, sc.model.n_actuated))


def test_the_tree_step_on_a_chain_is_the_chains_step():
    """Same next state, cost and derivatives as the chain's compiled step (paper task, near
    the obstacle so that the clearance terms are live)."""
    sc, chain, tree = _chain_and_tree_steps()
    rng = np.random.default_rng(0)
    live = 0
    for x, u in _near_states(sc, rng, 6):
        dc, dt_ = chain.createData(), tree.createData()
        for m, d in ((chain, dc), (tree, dt_)):
            m.calc(d, x, u)
            m.calcDiff(d, x, u)
        np.testing.assert_allclose(dt_.xnext, dc.xnext, atol=1e-12)
        assert dt_.cost == pytest.approx(dc.cost, rel=1e-9, abs=1e-12)
        np.testing.assert_allclose(dt_.Fx, dc.Fx, atol=1e-6)
        np.testing.assert_allclose(dt_.Fu, dc.Fu, atol=1e-6)
        for a, b in ((dt_.Lx, dc.Lx), (dt_.Lu, dc.Lu), (dt_.Lxx, dc.Lxx), (dt_.Luu, dc.Luu),
                     (dt_.Lxu, dc.Lxu)):  # the distance gradients: forward differences
            np.testing.assert_allclose(a, b, atol=1e-6 * max(1.0, np.abs(b).max()))
        live += tree._clearance_cost(x, np.asarray(dt_.xnext)) > 0
    assert live >= 1  # the clearance terms were compared where they are not zero


def test_the_tree_steps_gradient_is_the_derivative_of_its_cost():
    """Two arms near a box: Lx, Lu against central differences of calc's cost."""
    sc = scenario_from_dict({"model": "uarm-e-2arm", "start": {"q": START},
                             "goal": {"end_effector": {"a3": [0.4, -0.1]}},
                             "obstacles": [{"box": {"center": [0.43, 0.16],
                                                    "size": [0.07, 0.05]}}]})
    spec = _spec(sc, margin=0.05, self_margin=0.05, softness=0.01, band=0.1)
    world = TreeSATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    n_obs = sc.model.n_bodies * len(sc.obstacle_polygons)
    model = TreeStepModel(spec, world, step_cost(spec, n_obs, n_obs + len(world.self_pairs)))
    rng = np.random.default_rng(1)
    for x, u in _near_states(sc, rng, 3):
        d = model.createData()
        model.calc(d, x, u)
        model.calcDiff(d, x, u)
        z = np.concatenate([x, u])
        g = np.empty_like(z)
        for i in range(z.size):
            h = 1e-6 * (1.0 if i < x.size else sc.model.torque_limits[i - x.size])
            vals = []
            for s in (1, -1):
                zz = z.copy()
                zz[i] += s * h
                dd = model.createData()
                model.calc(dd, zz[: x.size], zz[x.size:])
                vals.append(dd.cost)
            g[i] = (vals[0] - vals[1]) / (2 * h)
        np.testing.assert_allclose(np.concatenate([d.Lx, d.Lu]), g,
                                   atol=1e-4 * max(1.0, np.abs(g).max()))


def test_the_terminal_residuals_name_every_leaf():
    sc = scenario_from_dict({"model": "uarm-e-2arm", "start": {"q": START},
                             "goal": {"end_effector": {"a3": [0.4, -0.1], "b3": [-0.3, -0.2]},
                                      "tolerance": 0.01, "max_rate": 0.01}})
    spec = _spec(sc)
    x = np.concatenate([START, np.zeros(5)]) + np.random.default_rng(2).uniform(-0.2, 0.2, 10)
    r, J = terminal_residuals(spec, x)
    assert r.shape == (4 + 5,) and J.shape == (9, 10)
    for j in range(10):
        e = np.zeros(10)
        e[j] = 1e-6
        fd = (terminal_residuals(spec, x + e)[0] - terminal_residuals(spec, x - e)[0]) / 2e-6
        np.testing.assert_allclose(J[:, j], fd, atol=1e-5)


def test_tree_ddp_gains_on_a_chain_are_the_chains():
    """The tree's DDP model (its own dynamics, finite differences) gives the gains of the
    chain's Crocoddyl multibody problem on the same robot."""
    from ffplanner.tracking.ddp import DDPWeights, _path_weights, _state_weights, ddp_gains
    from ffplanner.tracking.reference import HarmonicPath, make_reference, rest_to_rest_plan
    from ffplanner.tracking.tree_ddp import tree_ddp_gains

    sc = scenario_from_dict({"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
                             "goal": {"end_effector": [0.30, 0.30], "tolerance": 0.5,
                                      "max_rate": 0.5}})
    path = HarmonicPath(np.array([1.2, 0.6]), np.array([0.9, 0.3]), np.zeros((1, 2)))
    p = rest_to_rest_plan(sc, path, duration=1.0)
    ref = make_reference(p, settle=0.2)
    K = ddp_gains(ref)
    w = DDPWeights()
    n1 = 3
    run_w = _state_weights(n1, (w.base, w.joint), (w.base_rate, w.joint_rate))
    end_w = _state_weights(n1, (np.inf, np.inf), (w.rate, w.rate))
    tref = dataclasses.replace(ref, scenario=dataclasses.replace(
        ref.scenario, dem=compute_tree_dem(sc.model)))
    Kt = tree_ddp_gains(tref, run_w, end_w, _path_weights(ref, ref.x[ref.tick_starts, :n1], w),
                        w)
    assert Kt.shape == K.shape
    np.testing.assert_allclose(Kt, K, rtol=1e-3, atol=1e-3 * np.abs(K).max())


@pytest.fixture(scope="module")
def hold_plan():
    """A short two-arm plan of two_arm_hold_base (base held within +-0.05 rad)."""
    result = plan("two_arm_hold_base", seed=48)
    assert result.solved
    return result


def test_a_two_arm_plan_refines_into_a_certified_plan_in_its_band(hold_plan):
    import ffplanner

    refined = ffplanner.refine(hold_plan)
    assert refined.solved
    c = refined.checks
    assert c["certified_clearance_m"] >= hold_plan.options.get("clearance", 0.01)
    lo, hi = c["base_attitude_range"]  # proven between the samples
    assert -0.05 <= lo <= hi <= 0.05
    assert c["reached_goal"] and c["final_max_rate"] <= 0.01
    st = refined.stats["refine"]
    assert st["effort_after"] < st["effort_before"]
    assert refined.verify().ok  # read back like any plan file


@pytest.mark.parametrize("controller", ["open-loop", "pd", "ddp"])
def test_two_arm_plans_are_tracked_by_every_controller(hold_plan, controller):
    from ffplanner.tracking.perturbation import sample_perturbation
    from ffplanner.tracking.simulate import track

    nominal = track(hold_plan, None, controller)
    assert nominal.success, nominal.report.missed()
    pert = sample_perturbation(np.random.default_rng(1), 5, 0.05, 0.002)
    trial = track(hold_plan, pert, controller)
    if controller != "open-loop":  # feedback brings the end-effector to its point
        assert trial.success, trial.report.missed()
        assert trial.final_error < 0.005
    doc = trial.to_plan()
    assert doc["scenario"]["goal"]["end_effector"].keys() == {"a3"}


def test_a_tracked_motion_that_leaves_the_band_fails_and_says_so(hold_plan):
    from ffplanner.tracking.perturbation import Perturbation
    from ffplanner.tracking.simulate import track

    # the base starts turned to near the band's upper edge; the plan turns it further up
    err = np.zeros(10)
    err[0] = 0.049
    p = dataclasses.replace(Perturbation.none(5), start_error=err)
    trial = track(hold_plan, p, "open-loop")
    lo, hi = trial.scenario.path_attitude
    th = trial.trajectory[: trial.judged_step + 1, 0]
    assert hold_plan.checks["base_attitude_range"][1] > 0.001  # the plan turns it up
    assert th.max() > hi and not trial.collision_free and not trial.success
    first = round(trial.first_collision_s / trial.dt)
    assert th[first] > hi and th[:first].max() <= hi  # the first step outside is named
    assert "outside the band" in trial.to_plan()["message"]


def test_refine_and_track_a_two_arm_plan_file_from_the_command_line(hold_plan, tmp_path):
    from ffplanner import cli
    from ffplanner.plans.plan import Plan

    path = tmp_path / "p.json"
    hold_plan.save(path)
    assert cli.main(["refine", str(path), "--out", str(tmp_path / "r.json")]) == 0
    refined = Plan.load(tmp_path / "r.json")
    assert refined.solved and refined.verify().ok
    assert cli.main(["track", str(path), "--model-error", "0.05", "--trials", "2",
                     "--controller", "pd", "--out-dir", str(tmp_path / "t")]) == 0
    assert len(list((tmp_path / "t").glob("*.json"))) >= 2


def test_an_ompl_planner_plans_two_arms_in_a_band():
    """OMPL's RRT on the tree: its plan passes our verification (the tree certificate, the
    band proven between the samples)."""
    import ffplanner

    sc = scenario_from_dict({"model": "uarm-e-2arm", "start": {"q": START},
                             "goal": {"end_effector": {"a3": [0.40, 0.30]}, "tolerance": 0.03},
                             "path": {"base_attitude": [-0.3, 0.3]}}, source="ompl tree test")
    r = ffplanner.plan(sc, planner="ompl-RRT", seed=0, budget=ffplanner.Budget(cpu_limit=30))
    assert r.solved, r.message
    assert r.checks["certified_clearance_m"] > 0
    lo, hi = r.checks["base_attitude_range"]
    assert -0.3 <= lo <= hi <= 0.3
    assert r.verify().ok
