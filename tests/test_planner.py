"""The planner of the paper's Fig. 5, block by block, and end to end on the paper task.

Each block is tested as a named piece (Input Sampler and Table 1 / eq. 3, Update Info and
the CVF, Closest Neighbor, the metric of eq. 4-5, IK Solver / goal roots, Random Sampler,
Model Integration backwards, Build Path, Check Connection / goal steering, Reset), then the
whole planner: solved plans are re-simulated independently of the planner (its own
integrator with our own loop, and DOP853), runs are reproducible, and the direct motion
that the planner exists to avoid is shown to hit the box.

The end-to-end searches run seeds in a two-process pool (the planner is deterministic in
its seed, so the pool changes nothing but the wall time); the multi-seed search with the
paper's 25000-node budget is marked ``slow``, a small one always runs.
"""

from __future__ import annotations

import itertools
import json
import math
import multiprocessing as mp

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_state
from test_parts import NoEdgeValid, with_parts

from ffplanner.collision import SATWorld
from ffplanner.collision.world import min_clearance
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector, solve_ik
from ffplanner.core.pinocchio_models import dem_pin_model
from ffplanner.errors import InputError
from ffplanner.planners.rrt import Control, KinodynamicRRT, Plan, PlannerOptions, plan
from ffplanner.planners.rrt.inputs import input_index, input_indices, input_table, sample_input_sets
from ffplanner.planners.rrt.kinodynamic import collision_report
from ffplanner.planners.rrt.metric import make_metric, paper_weights
from ffplanner.planners.rrt.tree import Tree
from ffplanner.plans.checks import continuous_check, goal_error, in_goal, resimulate
from ffplanner.plans.plan import PLAN_FORMAT, read_json
from ffplanner.problem.scenario import BUILTIN_SCENARIOS, load_scenario, scenario_from_dict

# ----------------------------------------------------------------------------- helpers


@pytest.fixture(scope="module")
def paper():
    return load_scenario(None)


def make_planner(scenario, seed: int = 0, parts=None, **options) -> KinodynamicRRT:
    opts = PlannerOptions.from_dict({**scenario.planner, **options})
    return KinodynamicRRT(scenario, opts, np.random.default_rng(seed),
                          parts=None if parts is None else with_parts(scenario, opts, **parts))


def rooted_tree(p: KinodynamicRRT, state: np.ndarray, direction: int = +1) -> Tree:
    t = p.new_tree(direction)
    p.add_node(t, state, np.zeros(p.n), -1)
    return t


def grow_chain(p: KinodynamicRRT, tree: Tree, length: int) -> list[int]:
    """Expand the newest node ``length`` times (a hand-grown path), each time towards a
    nearby configuration at rest (far random targets soon break the joint-rate bound)."""
    nodes = [tree.size - 1]
    while len(nodes) <= length:
        for _ in range(5):
            x = tree.states[nodes[-1]].copy()
            x[: p.n1] += p.rng.uniform(-0.3, 0.3, p.n1)
            x[p.n1:] = 0.0
            k = p.expand_node(tree, nodes[-1], p.target_features(x, np.zeros(p.n)))
            if k >= 0:
                break
        assert k >= 0, "expansions in free space near the start or the goal should succeed"
        nodes.append(k)
    return nodes


class RecordingPropagator:
    """Wraps a BatchPropagator and records the torques of every propagate() call."""

    def __init__(self, prop: BatchPropagator):
        self.prop = prop
        self.calls: list[np.ndarray] = []

    def propagate(self, x0, taus, steps, dt=None):
        self.calls.append(np.array(taus, dtype=float))
        return self.prop.propagate(x0, taus, steps, dt=dt)


def _run_seed(job):
    scenario, seed, options = job
    return plan(scenario, seed=seed, options=options)


def search_seeds(seeds, options, want, scenario=None):
    """Plan the seeds in order, two at a time, until ``want`` are solved.

    Returns (solved results, [(seed, status, nodes), ...] of every seed looked at).
    """
    solved, tried = [], []
    with mp.get_context("fork").Pool(2) as pool:  # leaving the block terminates the workers
        jobs = [(scenario, s, options) for s in seeds]
        for s, r in zip(seeds, pool.imap(_run_seed, jobs)):
            tried.append((s, r.status, r.stats["nodes"]))
            if r.solved:
                solved.append(r)
                if len(solved) >= want:
                    break
    return solved, tried


# ----------------------------------------------------------------------------- Input Sampler


def test_input_table_spans_tau_minus_delta_to_tau_plus_delta():
    tau = np.array([0.01, -0.02])
    delta = np.array([0.03, 0.02])
    lim = np.array([0.1, 0.1])
    for k in (2, 3, 5, 7):
        t = input_table(tau, delta, lim, k)
        assert t.shape == (2, k)
        np.testing.assert_allclose(t[:, 0], tau - delta, atol=1e-15)
        np.testing.assert_allclose(t[:, -1], tau + delta, atol=1e-15)
        np.testing.assert_allclose(np.diff(t, axis=1),
                                   np.repeat((2 * delta / (k - 1))[:, None], k - 1, axis=1),
                                   atol=1e-15)
        if k % 2:
            np.testing.assert_allclose(t[:, k // 2], tau, atol=1e-15)


def test_input_table_is_clipped_to_the_torque_limits():
    t = input_table(np.array([0.09, -0.045]), np.array([0.03, 0.02]), np.array([0.1, 0.05]), 5)
    np.testing.assert_allclose(t[0], [0.06, 0.075, 0.09, 0.1, 0.1], atol=1e-15)
    np.testing.assert_allclose(t[1], [-0.05, -0.05, -0.045, -0.035, -0.025], atol=1e-15)


def paper_L(i: tuple[int, ...], k: int) -> int:
    """Eq. (3) as printed: L = 1 + sum_{j=2}^{n} (i_j - 1) k^(n-j), 1-based i_j.

    The paper's n counts the bodies (tau_1 = 0 is the passive base), so the actuated
    joints are j = 2..n and ``i`` holds i_2..i_n.
    """
    n = len(i) + 1
    return 1 + sum((i[j - 2] - 1) * k ** (n - j) for j in range(2, n + 1))


@pytest.mark.parametrize("k, n", [(5, 2), (3, 3)])
def test_eq3_index_is_the_papers_L_minus_one(k, n):
    combos = list(itertools.product(range(k), repeat=n))  # 0-based columns
    Ls = []
    for cols in combos:
        L = paper_L(tuple(c + 1 for c in cols), k)
        assert input_index(np.array(cols), k) + 1 == L
        Ls.append(L)
    np.testing.assert_array_equal(input_indices(np.array(combos), k) + 1, Ls)
    assert sorted(Ls) == list(range(1, k**n + 1))  # one bit per input set, none shared


@pytest.mark.parametrize("n, k, m", [(2, 5, 3), (3, 4, 2), (2, 3, 1), (1, 5, 4), (2, 7, 6)])
def test_sample_input_sets_gives_m_pow_n_distinct_sets(n, k, m):
    rng = np.random.default_rng(7)
    seen_cols = [set() for _ in range(n)]
    selections = set()
    for _ in range(30):
        s = sample_input_sets(rng, n, k, m)
        assert s.shape == (m**n, n)
        assert s.min() >= 0 and s.max() < k
        rows = {tuple(r) for r in s}
        assert len(rows) == m**n
        per_joint = [np.unique(s[:, j]) for j in range(n)]
        assert all(len(p) == m for p in per_joint)  # m values per joint
        assert rows == set(itertools.product(*per_joint))  # all their combinations
        for j, p in enumerate(per_joint):
            seen_cols[j].update(p.tolist())
        selections.add(tuple(map(tuple, per_joint)))
    assert all(c == set(range(k)) for c in seen_cols)  # every column gets sampled
    assert len(selections) > 1  # and the selection is random


def _columns_of(p: KinodynamicRRT, tree: Tree, i: int, taus: np.ndarray) -> np.ndarray:
    """Map integrated torques back to Table 1 columns of node i."""
    table = input_table(tree.taus[i], p.delta, p.limits, p.opts.k)
    cols = np.array([[int(np.argmin(np.abs(table[j] - t[j]))) for j in range(p.n)]
                     for t in taus])
    np.testing.assert_allclose(table[np.arange(p.n)[None, :], cols], taus, atol=1e-15)
    return cols


def test_expand_node_marks_tried_sets_and_never_retries_until_exhausted(paper):
    p = make_planner(paper, seed=11)
    rec = RecordingPropagator(p.prop)
    p.prop = rec
    tree = rooted_tree(p, paper.start_state)
    target = p.target_features(random_state(p))
    # at rest with tau = 0 the Table 1 columns are distinct (no clipping): torques <-> columns
    table = input_table(tree.taus[0], p.delta, p.limits, p.opts.k)
    assert all(len(np.unique(row)) == p.opts.k for row in table)
    tried: set[int] = set()
    expansions = 0
    while tree.n_tried[0] < p.n_inputs:
        before = tree.tried_indices(0)
        size = tree.size
        k = p.expand_node(tree, 0, target)
        expansions += 1
        assert len(rec.calls) == expansions  # one batched integration per expansion
        taus = rec.calls[-1]
        idx = input_indices(_columns_of(p, tree, 0, taus), p.opts.k)
        assert len(set(idx.tolist())) == len(idx)
        assert not (set(idx.tolist()) & tried)  # never an input set tried before
        assert not np.isin(idx, before).any()
        tried |= set(idx.tolist())
        np.testing.assert_array_equal(tree.tried_indices(0), sorted(tried))
        assert tree.n_tried[0] == len(tried) and tree.is_tried(0, idx).all()
        if expansions == 1:
            assert len(idx) == p.opts.m**p.n  # a fresh node integrates all m**n sets
        # Select Best Set / Add to Tree: the new node is the valid candidate closest to
        # the target, a child of node 0 reached by one of the integrated torques
        assert k == size and tree.parent[k] == 0 and tree.steps[k] == p.opts.steps
        ends = rec.prop.propagate(tree.states[0], taus, p.opts.steps)[:, -1]
        d = p.metric.distance(p.metric.features(ends, taus), target)
        b = int(np.argmin(d))
        np.testing.assert_array_equal(tree.taus[k], taus[b])
        np.testing.assert_allclose(tree.states[k], ends[b], atol=1e-15)
        assert tree.alive[0]
        assert expansions <= p.n_inputs
    assert len(tried) == p.n_inputs == p.opts.k**p.n
    assert sum(len(c) for c in rec.calls) == p.n_inputs  # each set integrated exactly once
    # exhausted: no integration, the node is dead and never picked again
    calls = len(rec.calls)
    assert p.expand_node(tree, 0, target) == -1
    assert len(rec.calls) == calls
    assert not tree.alive[0]
    for _ in range(50):
        assert p.nearest(tree, target) != 0


# ----------------------------------------------------------------------------- CVF / Update Info


def _chain(n_nodes: int, n_inputs: int = 25) -> Tree:
    t = Tree(6, 2, n_inputs, 4, +1, capacity=2)  # tiny capacity: grows on the way
    for i in range(n_nodes):
        t.add(np.full(6, float(i)), np.zeros(2), i - 1, np.zeros(4), np.zeros(2), 20)
    return t


def test_tree_grows_and_walks_to_the_root():
    t = _chain(9)
    assert t.size == 9 and t.states.shape[0] >= 9
    np.testing.assert_array_equal(t.states[:9, 0], np.arange(9.0))
    assert t.path_to_root(8) == list(range(8, -1, -1))
    assert list(t.depth[:9]) == list(range(9))
    assert t.alive[:9].all() and not t.n_tried[:9].any() and np.all(t.cvf[:9] == 0)
    assert all(t.tried_indices(i).size == 0 for i in range(9))


def test_add_cvf_adds_c_over_N_powers_up_the_ancestors_capped_at_one():
    t = _chain(5)
    sib = t.add(np.zeros(6), np.zeros(2), 2, np.zeros(4), np.zeros(2), 20)  # child of 2
    c, N = 3, 9
    t.add_cvf(4, c, N)
    for m, node in enumerate([4, 3, 2, 1, 0]):  # node, parent, grandparent, ...
        assert t.cvf[node] == pytest.approx(c / N ** (m + 1), rel=1e-12)
    assert t.cvf[sib] == 0.0  # only the ancestors
    t.add_cvf(4, 0, N)  # no failure, no change
    assert t.cvf[4] == pytest.approx(c / N)
    t.add_cvf(4, 9, 9)  # all failed: +1, capped
    assert t.cvf[4] == 1.0
    assert t.cvf[3] == pytest.approx(3 / 81 + 9 / 81)
    assert t.cvf[2] == pytest.approx(3 / 729 + 9 / 729)
    for _ in range(20):
        t.add_cvf(3, 9, 9)
    assert t.cvf[3] == 1.0 and np.all(t.cvf[: t.size] <= 1.0)
    assert t.cvf[sib] == 0.0


def test_nearest_rejects_cvf_one_always_and_never_returns_dead_nodes(paper):
    p = make_planner(paper, seed=5)
    tree = rooted_tree(p, paper.start_state)
    base = paper.start_state
    for dq2 in (0.01, 0.02, 0.04, 0.08, 0.16):  # nodes at growing distance from the root
        s = base.copy()
        s[1] += dq2
        p.add_node(tree, s, np.zeros(2), 0)
    target = p.target_features(base, np.zeros(2))
    assert p.nearest(tree, target) == 0
    tree.cvf[0] = 1.0
    tree.alive[1] = False
    picks = [p.nearest(tree, target) for _ in range(300)]
    assert 0 not in picks and 1 not in picks
    assert set(picks) == {2}  # the closest node that may be picked
    # CVF is the probability of rejection
    tree.cvf[0] = 0.5
    picks = np.array([p.nearest(tree, target) for _ in range(2000)])
    assert 0.44 < np.mean(picks == 0) < 0.56
    assert set(picks.tolist()) <= {0, 2}
    # use_cvf=False: the plain argmin (the connection check's nearest)
    assert p.nearest(tree, target, use_cvf=False) == 0
    # nothing left to pick
    tree.cvf[: tree.size] = 1.0
    assert p.nearest(tree, target) == -1
    assert p.extend(tree, target) == -1


@pytest.mark.parametrize("share", [0.3, 0.5, 1.0])
def test_node_with_all_tried_inputs_failed_dies(paper, share):
    p = make_planner(paper, seed=2, cvf_exhausted_share=share,
                     parts={"validity": NoEdgeValid})
    tree = rooted_tree(p, paper.start_state)
    target = p.target_features(random_state(p))
    rounds = 0
    while tree.alive[0]:
        assert p.expand_node(tree, 0, target) == -1
        rounds += 1
        n_tried = int(tree.n_tried[0])
        assert n_tried == tree.tried_indices(0).size
        assert tree.n_failed[0] == n_tried  # Update Info: every tried set failed
        assert tree.cvf[0] == 1.0  # c = N on the first expansion
        assert tree.alive[0] == (n_tried < share * p.n_inputs)
        assert rounds <= p.n_inputs
    assert tree.size == 1  # nothing was added
    assert int(tree.n_tried[0]) >= share * p.n_inputs
    assert p.nearest(tree, target) == -1


def test_node_heading_into_an_obstacle_dies(paper):
    """The real situation: the arm swings into a box 5 mm away faster than any input of
    Table 1 can stop it, so every expansion collides and the node is given up (margins
    off: the box is closer than the default 1 cm clearance, which is not what this tests)."""
    q = paper.start_q
    p0 = make_planner(paper)
    ee = end_effector(paper.dem, q)
    d = {"model": "uarm-e", "start": {"q": q.tolist(), "dq": [0.0, -1.5, 0.0]},
         "goal": {"end_effector": paper.goal.end_effector.tolist(), "tolerance": 0.01},
         "obstacles": [{"box": {"center": [float(ee[0]) + 0.05, float(ee[1]) - 0.01],
                                "size": [0.03, 0.06]}}]}
    sc = scenario_from_dict(d)
    p = make_planner(sc, seed=3, clearance=0.0, limit_margin=0.0)
    assert p.world.is_valid(q) and p.world.clearance(q) > 0.003
    assert p0.world.is_valid(q)
    # every one of the k**n input sets collides within one edge
    table = input_table(np.zeros(p.n), p.delta, p.limits, p.opts.k)
    cols = np.array(list(itertools.product(range(p.opts.k), repeat=p.n)))
    taus = table[np.arange(p.n)[None, :], cols]
    traj = p.prop.propagate(sc.start_state, taus, p.opts.steps, dt=p.opts.dt)
    assert not p.world.valid_paths(traj[..., : p.n1]).any()
    tree = rooted_tree(p, sc.start_state)
    target = p.target_features(random_state(p))
    while tree.alive[0]:
        assert p.expand_node(tree, 0, target) == -1
    assert tree.size == 1 and tree.cvf[0] == 1.0
    assert tree.n_failed[0] == tree.n_tried[0] >= p.opts.cvf_exhausted_share * p.n_inputs
    assert tree.n_tried[0] < p.n_inputs  # given up before every input was tried


# ----------------------------------------------------------------------------- metric


def test_paper_weights_are_eq5():
    def eq5(x):
        return (0.8 - 0.1 / (1 + math.exp(-5 - 100 * x)),
                1.5e-3 / (1 + math.exp(-6 - 50 * x)),
                5e-6 / (1 + math.exp(-5 - 120 * x)))

    xs = np.array([0.0, -0.001, -0.01, -0.05, -0.1, -0.3, -1.0])
    k1, k2, k3 = paper_weights(xs)
    for i, x in enumerate(xs):
        e = eq5(float(x))
        assert (k1[i], k2[i], k3[i]) == pytest.approx(e, rel=1e-12)
    # landmarks computed by hand: the sigmoids' midpoints and limits
    assert paper_weights(np.array([-0.05]))[0][0] == pytest.approx(0.75)
    assert paper_weights(np.array([-0.12]))[1][0] == pytest.approx(0.75e-3)
    assert paper_weights(np.array([-5 / 120]))[2][0] == pytest.approx(2.5e-6)
    k1, k2, k3 = paper_weights(np.array([0.0]))
    assert k1[0] == pytest.approx(0.700669, abs=1e-6)
    assert k2[0] == pytest.approx(1.496292e-3, rel=1e-6)
    assert k3[0] == pytest.approx(4.966536e-6, rel=1e-6)
    k1, k2, k3 = paper_weights(np.array([-50.0]))  # far apart: position only
    assert k1[0] == pytest.approx(0.8) and k2[0] < 1e-30 and k3[0] < 1e-30
    # torques and rates weigh more as configurations get closer
    k = paper_weights(np.linspace(-0.5, 0.0, 51))
    assert np.all(np.diff(k[1]) > 0) and np.all(np.diff(k[2]) > 0)


def test_paper_metric_zero_at_identity_and_growing_with_joint_distance(paper):
    m = make_metric("paper", paper.dem)
    x = np.array([0.3, 1.2, 0.6, 0.1, -0.2, 0.3])
    tau = np.array([0.02, -0.01])
    f = m.features(x, tau)
    assert m.distance(f[None], f)[0] == 0.0
    direction = np.array([0.3, -1.0, 0.7, 0, 0, 0])
    d = [m.distance(m.features(x + s * direction, tau)[None], f)[0]
         for s in np.linspace(0.0, 0.5, 26)]
    assert d[0] == 0.0 and np.all(np.diff(d) > 0)
    # eq. (4) by hand: |x| over the DEM joint positions, then torques and rates
    from ffplanner.core.kinematics import dem_joint_positions

    y = x + 0.1 * direction
    y[3:] += [0.5, 0.0, -0.25]
    tau_b = tau + [0.01, 0.02]
    pa = dem_joint_positions(paper.dem, x[:3])[1:]
    pb = dem_joint_positions(paper.dem, y[:3])[1:]
    xx = -np.hypot(*(pa - pb).T).sum()
    k1, k2, k3 = paper_weights(np.array([xx]))
    expect = k1[0] * abs(xx) + k2[0] * 0.03 + k3[0] * 0.75
    assert m.distance(m.features(y, tau_b)[None], f)[0] == pytest.approx(expect, rel=1e-12)
    # the base attitude moves every joint position: it counts
    z = x.copy()
    z[0] += 0.2
    assert m.distance(m.features(z, tau)[None], f)[0] > 0.01


def test_default_metric_wraps_the_base_attitude(paper):
    m = make_metric("default", paper.dem, velocity_weight=0.25, attitude_weight=0.3)
    tau = np.zeros(2)
    for th in (-3.0, -0.4, 0.0, 1.0, 3.1):
        a = np.array([th, 0.5, -0.7, 0.1, 0.2, -0.3])
        b = a.copy()
        b[0] += 2 * math.pi
        fa = m.features(a, tau)
        assert m.distance(m.features(b, tau)[None], fa)[0] == pytest.approx(0.0, abs=1e-12)
        c = a.copy()
        c[0] += math.pi  # opposite attitude: the chord, 2 * attitude_weight
        assert m.distance(m.features(c, tau)[None], fa)[0] == pytest.approx(0.6, rel=1e-12)
        e = a.copy()
        e[1] += 0.3
        e[5] += 0.4
        assert m.distance(m.features(e, tau)[None], fa)[0] == pytest.approx(
            math.hypot(0.3, 0.25 * 0.4), rel=1e-12)
    with pytest.raises(ValueError):
        make_metric("foo", paper.dem)


# ----------------------------------------------------------------------------- IK, sampler


@pytest.mark.parametrize("name", BUILTIN_SCENARIOS)
def test_goal_roots_are_at_rest_collision_free_and_on_the_goal(name):
    sc = load_scenario(name)
    p = make_planner(sc, seed=3, goal_roots=6)
    p.check_start()  # the start is collision-free
    G = p.goal_states()
    assert G.shape == (6, 2 * p.n1)
    assert np.all(G[:, p.n1:] == 0.0)
    assert p.world.valid(G[:, : p.n1]).all()
    assert np.all(np.abs(G[:, 1: p.n1]) <= 2.5)
    err = np.hypot(*(end_effector(sc.dem, G[:, : p.n1]) - sc.goal.end_effector).T)
    assert err.max() < 1e-9
    assert len({tuple(np.round(g, 9)) for g in G}) == 6
    # the IK solver's accept= filter is what keeps them collision-free
    qs = solve_ik(sc.model, sc.dem, sc.goal.end_effector, np.random.default_rng(1), count=50,
                  accept=p.world.is_valid)
    assert p.world.valid(qs).all()


def test_goal_ik_needs_the_collision_filter_on_the_narrow_passage():
    sc = load_scenario("narrow_passage")
    world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    free = SATWorld(sc.model, sc.dem, [])
    qs = solve_ik(sc.model, sc.dem, sc.goal.end_effector, np.random.default_rng(0), count=200,
                  accept=free.is_valid)
    assert not world.valid(qs).all()  # some IK solutions hit the boxes ...
    assert world.valid(qs).any()  # ... some do not


def test_random_sampler_gives_valid_states_within_limits(paper):
    p = make_planner(paper, seed=8)
    S = np.array([random_state(p) for _ in range(400)])
    assert S.shape == (400, 6)
    assert np.all(S[:, :3] >= p.lo) and np.all(S[:, :3] <= p.hi)
    assert p.world.valid(S[:, :3]).all()
    assert np.all(np.abs(S[:, 3:]) <= p.opts.sample_speed)
    # and it spreads over the space (not stuck near one configuration)
    assert np.all(S[:, :3].std(axis=0) > 0.5)
    assert S[:, 0].min() < -2.5 and S[:, 0].max() > 2.5


# ----------------------------------------------------------------------------- Model Integration


def test_backward_tree_children_resimulate_forward_onto_their_parents(paper):
    p = make_planner(paper, seed=4)
    goal = p.goal_states()[0]
    bwd = rooted_tree(p, goal, direction=-1)
    grow_chain(p, bwd, 6)
    for i in range(1, 4):  # some siblings too
        p.expand_node(bwd, i, p.target_features(random_state(p)))
    fwd_prop = BatchPropagator(paper.dem, dt=p.opts.dt, method="rk4")
    moved = 0
    for c in range(1, bwd.size):
        par = int(bwd.parent[c])
        x = fwd_prop.propagate(bwd.states[c], bwd.taus[c][None], int(bwd.steps[c]))[0, -1]
        np.testing.assert_allclose(x, bwd.states[par], atol=1e-9, rtol=0)
        if np.abs(bwd.states[c] - bwd.states[par]).max() > 1e-4:
            moved += 1
            # integrating the wrong way (dt' = +dt for the goal tree) would not be the same
            wrong = fwd_prop.propagate(bwd.states[par], bwd.taus[c][None],
                                       int(bwd.steps[c]))[0, -1]
            assert np.abs(wrong - bwd.states[c]).max() > 1e-5
    assert moved >= bwd.size // 2  # the test is not about standing still


# ----------------------------------------------------------------------------- Build Path


def test_build_path_controls_resimulate_through_the_tree_nodes(paper):
    p = make_planner(paper, seed=6, steps=30)  # short edges: a 7-edge chain stays slow
    fwd = rooted_tree(p, paper.start_state, +1)
    bwd = rooted_tree(p, p.goal_states()[0], -1)
    fnodes = grow_chain(p, fwd, 7)
    bnodes = grow_chain(p, bwd, 7)
    i, j = fnodes[-1], bnodes[-1]
    fc = p.forward_controls(fwd, i)
    bc = p.backward_controls(bwd, j)
    assert len(fc) == fwd.depth[i] == 7 and len(bc) == bwd.depth[j] == 7
    assert all(isinstance(c, Control) for c in fc + bc)
    world = p.world
    sim = resimulate(paper, world, fc, p.opts.dt, p.opts.integrator)
    np.testing.assert_allclose(sim.states, fwd.states[fnodes[1:]], atol=1e-12, rtol=0)
    assert sim.valid
    # the backward half, forward in time from node j, passes through j's ancestors to the root
    sim_b = resimulate(paper, world, bc, p.opts.dt, p.opts.integrator,
                       start_state=bwd.states[j])
    np.testing.assert_allclose(sim_b.states, bwd.states[bnodes[-2::-1]], atol=1e-9, rtol=0)
    np.testing.assert_allclose(sim_b.states[-1], bwd.states[0], atol=1e-9, rtol=0)
    assert sim_b.valid
    # Build Path joins the two halves in forward time
    def flat(controls):
        return [(tuple(c.tau.tolist()), c.steps) for c in controls]

    assert flat(p.build_controls(fwd, i, bwd, j)) == flat(fc + bc)
    assert flat(p.build_controls(fwd, i, None, -1)) == flat(fc)


# ----------------------------------------------------------------------------- Check Connection


def test_steer_to_goal_from_a_few_millimetres(paper):
    p = make_planner(paper, seed=1)
    tol = paper.goal.tolerance
    for k, dq3 in enumerate((0.01, 0.02, -0.02)):
        x0 = p.goal_states()[k % 4].copy()
        x0[2] += dq3  # a few mm from the goal point, at rest
        assert 0.001 < goal_error(paper, x0) < 0.006
        R = 3
        out = p.steering.steer_to_goal(x0, np.zeros((R, p.n)), [p.opts.steps] * R)
        assert out is not None
        assert [c.steps for c in out] == [p.opts.steps] * R
        taus = np.array([c.tau for c in out])
        assert np.all(np.abs(taus) <= p.limits)
        sim = resimulate(paper, p.world, out, p.opts.dt, p.opts.integrator, start_state=x0)
        assert sim.goal_error <= tol / 10
        assert sim.valid


@pytest.mark.parametrize("attitude", [False])
def test_bridge_closes_a_reachable_actuated_joint_gap(paper, attitude):
    """The bridge lands on the target's joint angles and rates, and with
    ``bridge_attitude`` on its base attitude too; without, the attitude is left free."""
    p = make_planner(paper, seed=9, steps=30, bridge_attitude=attitude)
    rng = np.random.default_rng(0)
    x_from = paper.start_state.copy()
    x = x_from
    for _ in range(p.opts.bridge_segments):
        tau = rng.uniform(-0.5, 0.5, p.n) * p.limits
        x = p.prop.propagate(x, tau[None], p.opts.steps)[0, -1]
    x_to = x.copy()
    if not attitude:
        x_to[0] += 0.3  # left free by the bridge
    out = p.steering.bridge(x_from, x_to, np.zeros(p.n))
    assert out is not None and len(out) == p.opts.bridge_segments
    assert np.all(np.abs(np.array([c.tau for c in out])) <= p.limits)
    sim = resimulate(paper, p.world, out, p.opts.dt, p.opts.integrator, start_state=x_from)
    end = sim.states[-1]
    matched = [0, 1, 2, 4, 5] if attitude else [1, 2, 4, 5]
    np.testing.assert_allclose(end[matched], x_to[matched], atol=1e-6)
    if not attitude:
        assert abs(end[0] - x_to[0]) > 0.2


# ----------------------------------------------------------------------------- Reset


@pytest.fixture
def recorded_trees(monkeypatch) -> list[Tree]:
    """Every tree the planner creates during the test, in creation order."""
    trees: list[Tree] = []
    new_tree = KinodynamicRRT.new_tree

    def recording_new_tree(self, direction):
        t = new_tree(self, direction)
        trees.append(t)
        return t

    monkeypatch.setattr(KinodynamicRRT, "new_tree", recording_new_tree)
    return trees


def test_reset_restarts_and_counts_nodes_across_restarts(paper, recorded_trees):
    trees = recorded_trees
    r = plan(paper, seed=0, options={"reset_iterations": 5, "reset_distance": 1e-6,
                                     "max_nodes": 400})
    st = r.stats
    assert r.status == "failed"
    assert st["restarts"] > 0
    fwd = [t for t in trees if t.direction > 0]
    bwd = [t for t in trees if t.direction < 0]
    assert len(fwd) == len(bwd) == st["restarts"] + 1  # a fresh pair of trees per attempt
    assert st["nodes"] == sum(t.size for t in trees)  # every node grown, restarts included
    assert st["nodes"] >= 400
    assert st["tree_nodes"] == [fwd[-1].size, bwd[-1].size]
    assert st["iterations"] <= 5 * (st["restarts"] + 1)
    # without the Reset block firing, one pair of trees
    trees.clear()
    r = plan(paper, seed=0, options={"reset_iterations": 5, "reset_distance": 10.0,
                                     "reset_min_growth": 1, "max_nodes": 400})
    assert r.stats["restarts"] == 0 and len(trees) == 2
    assert r.stats["nodes"] == sum(t.size for t in trees)


def test_reset_restarts_a_stalled_forward_tree(paper, recorded_trees):
    """A forward tree that grows fewer than reset_min_growth nodes per reset_iterations is
    restarted even when the trees look close (the end-effector gap criterion alone would
    keep a tree whose every node is too fast to expand, as happened on seed 3)."""
    trees = recorded_trees
    opts = {"reset_iterations": 20, "reset_distance": 10.0, "max_nodes": 600}
    r = plan(paper, seed=0, options={**opts, "reset_min_growth": 1000})
    fwd = [t for t in trees if t.direction > 0]
    assert r.stats["restarts"] > 0 and len(fwd) == r.stats["restarts"] + 1
    assert r.stats["iterations"] <= 20 * (r.stats["restarts"] + 1)  # each judged after 20
    trees.clear()
    r = plan(paper, seed=0, options={**opts, "reset_min_growth": 1})
    assert r.stats["restarts"] == 0


def test_restarts_counts_only_restarts_that_happened(paper, recorded_trees):
    """When the node budget runs out in the iteration that fires the Reset block, no new
    attempt follows: stats["restarts"] must still be the number of fresh tree pairs - 1."""
    trees = recorded_trees
    wrong = []
    for budget in range(100, 250, 3):
        trees.clear()
        r = plan(paper, seed=0, options={"reset_iterations": 5, "reset_distance": 1e-6,
                                         "max_nodes": budget})
        attempts = sum(t.direction > 0 for t in trees)
        if r.stats["restarts"] != attempts - 1:
            wrong.append((budget, attempts, r.stats["restarts"]))
    assert not wrong, f"(max_nodes, attempts, stats['restarts']): {wrong}"


# ----------------------------------------------------------------------------- end to end


def check_solved_plan(result: Plan, scenario) -> None:
    """Everything a solved plan promises, checked without the planner."""
    assert result.status == "solved" and result.solved
    # plans of the default options record the default integration (which the
    # re-simulations below use)
    assert (result.integrator, result.dt) == (PlannerOptions().integrator,
                                              PlannerOptions().dt)
    model, dem = scenario.model, scenario.dem
    n1 = model.n_bodies
    world = SATWorld(model, dem, scenario.obstacle_polygons)
    np.testing.assert_array_equal(result.start_state, scenario.start_state)
    controls = result.controls
    assert controls and all(c.steps >= 1 for c in controls)
    taus = np.array([c.tau for c in controls])
    assert np.all(np.abs(taus) <= model.torque_limits)  # torque limits
    # 1. checks.resimulate, independently of the trees
    sim = resimulate(scenario, world, controls, result.dt, result.integrator)
    assert sim.valid and sim.reached and sim.first_invalid_step == -1
    # 2. our own loop: BatchPropagator step by step, SATWorld on every step
    prop = BatchPropagator(dem, dt=result.dt, method=result.integrator)
    x = np.array(result.start_state, dtype=float)
    pieces = [x[None]]
    for i, c in enumerate(controls):
        traj = prop.propagate(x, np.asarray(c.tau)[None], c.steps)[0]
        pieces.append(traj)
        x = traj[-1]
        np.testing.assert_allclose(x, result.states[i], atol=1e-12, rtol=0)
    traj = np.concatenate(pieces)
    assert len(traj) == 1 + sum(c.steps for c in controls)
    np.testing.assert_allclose(traj, sim.trajectory, atol=1e-12, rtol=0)
    Q = traj[:, :n1]
    assert world.valid(Q).all()  # collision-free (and within limits) at every step
    assert np.all(np.abs(Q[:, 1:]) <= model.joint_upper)  # joint limits
    assert np.all(Q[:, 1:] >= model.joint_lower)
    err = float(np.hypot(*(end_effector(dem, x[:n1]) - scenario.goal.end_effector)))
    assert err <= scenario.goal.tolerance and in_goal(scenario, x)
    # 3. the plan's checks come from that re-simulation
    ch = result.checks
    assert ch["collision_free"] is True and ch["reached_goal"] is True
    assert ch["goal_error_m"] == pytest.approx(err, abs=1e-12)
    assert ch["min_clearance_m"] == pytest.approx(min_clearance(world, Q), abs=1e-12)
    assert ch["min_clearance_m"] > 0
    # 4. the continuous-time arm (DOP853) passes too
    cc = continuous_check(scenario, world, controls, result.dt)
    assert cc["ok"], cc
    # 5. the JSON form is the same plan
    d = json.loads(result.to_json())
    assert d["format"] == PLAN_FORMAT and d["status"] == "solved"
    assert [c["steps"] for c in d["controls"]] == [c.steps for c in controls]
    np.testing.assert_array_equal([c["tau"] for c in d["controls"]], taus)
    assert d["checks"]["goal_error_m"] == ch["goal_error_m"]
    assert result.stats["nodes"] <= result.options["max_nodes"]
    assert sum(result.stats["tree_nodes"]) <= result.stats["nodes"]


QUICK_BUDGET = 6000


@pytest.fixture(scope="module")
def quick_plan():
    """The first seed of 0..15 that solves the paper task within a small node budget."""
    solved, tried = search_seeds(range(16), {"max_nodes": QUICK_BUDGET}, want=1)
    print(f"paper task, {QUICK_BUDGET} nodes:", tried)
    if not solved:
        pytest.fail(f"no seed solved the paper task within {QUICK_BUDGET} nodes: {tried}")
    return solved[0]


def test_quick_plan_on_the_paper_task_passes_every_check(paper, quick_plan):
    check_solved_plan(quick_plan, paper)


def test_plans_are_reproducible(paper, quick_plan):
    def blank(r: Plan) -> str:
        d = json.loads(r.to_json())
        d["stats"]["time_s"] = None
        return json.dumps(d)

    opts = {"max_nodes": 300}
    a, b = plan(paper, seed=3, options=opts), plan(paper, seed=3, options=opts)
    assert blank(a) == blank(b)
    c = plan(paper, seed=4, options=opts)
    assert blank(c) != blank(a)
    assert not np.array_equal(c.trees["forward"], a.trees["forward"])
    # the solved plan found in a worker process is reproduced here, byte for byte
    again = plan(paper, seed=quick_plan.seed, options={"max_nodes": QUICK_BUDGET})
    assert blank(again) == blank(quick_plan)


@pytest.mark.slow
def test_paper_task_multi_seed_search(paper):
    solved, tried = search_seeds(range(8), {"max_nodes": 25000}, want=2)
    print("paper task, 25000 nodes:", tried)
    assert len(solved) == 2, f"fewer than 2 of 8 seeds solved the paper task: {tried}"
    for r in solved:
        check_solved_plan(r, paper)


def test_failed_result_is_the_same_type(paper, tmp_path, quick_plan):
    r = plan(paper, seed=0, options={"max_nodes": 50})
    assert isinstance(r, Plan) and type(r) is type(quick_plan)
    assert r.status == "failed" and not r.solved
    assert r.controls == [] and r.states is None and r.duration == 0.0
    assert r.checks == {}
    st = r.stats
    assert st["nodes"] >= 50 and st["iterations"] > 0 and st["restarts"] == 0
    assert len(st["tree_nodes"]) == 2
    # every node but the start and the 4 goal roots came from an expansion of >= 1 input
    # set of 80 steps (bridges and arrivals propagate more)
    assert st["steps_propagated"] >= 80 * (st["nodes"] - 5)
    assert sum(st["tree_nodes"]) == st["nodes"]
    assert r.message and r.seed == 0
    path = tmp_path / "failed.json"
    path.write_text(r.to_json())
    d = read_json(path)
    assert d["format"] == PLAN_FORMAT and d["status"] == "failed"
    assert d["controls"] == [] and d["states"] == [] and d["stats"]["nodes"] == st["nodes"]
    assert d["start_state"] == paper.start_state.tolist()
    assert set(d) >= {"scenario", "integrator", "dt", "start_state", "controls", "states",
                      "stats", "checks"}


def test_bad_start_and_unreachable_goal_raise_input_errors(paper):
    d = {"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
         "goal": {"end_effector": [0.9, 0.0]}}
    with pytest.raises(InputError, match="out of reach"):
        plan(scenario_from_dict(d), options={"max_nodes": 50})
    d = {"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
         "goal": {"end_effector": [0.3766, 0.1142]},
         "obstacles": [{"box": {"center": [0.0, 0.0], "size": [0.05, 0.05]}}]}
    with pytest.raises(InputError, match="start"):
        plan(scenario_from_dict(d), options={"max_nodes": 50})
    assert "obstacle" in collision_report(
        SATWorld(paper.model, paper.dem, [np.array([[-.1, -.1], [.1, -.1], [.1, .1],
                                                    [-.1, .1]])]), paper.start_q)


# ----------------------------------------------------------------------------- direct motion


def _straight_joint_path(pm, data, q0, qg, samples=401):
    """Both actuated joints straight from q0 to qg, the base reacting.

    With zero angular momentum about the CoM (a rest-to-rest motion from rest), the
    first row of the DEM's inertia matrix gives d theta_1 = -(M12 dq2 + M13 dq3) / M11:
    the base path depends on the joint path only, not on the timing profile.
    """
    s = np.linspace(0.0, 1.0, samples)
    dqa = qg[1:] - q0[1:]
    Qa = q0[1:] + s[:, None] * dqa
    rate = np.empty(samples)
    for i, qa in enumerate(Qa):
        M = pin.crba(pm, data, np.concatenate(([0.0], qa)))
        rate[i] = -(M[0, 1:] @ dqa) / M[0, 0]
    th = q0[0] + np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s))))
    return np.column_stack([th, Qa])


def test_base_reaction_is_conservation_of_angular_momentum(paper):
    """The relation used below holds for the planner's own integration."""
    pm = dem_pin_model(paper.model, paper.dem)
    data = pm.createData()
    prop = BatchPropagator(paper.dem, dt=0.001, method="rk4")
    traj = prop.propagate(paper.start_state, np.array([[0.06, -0.05]]), 1500)[0]
    for x in traj[::300]:
        M = pin.crba(pm, data, x[:3])
        assert abs(M[0] @ x[3:]) < 1e-9  # zero angular momentum about the CoM
    # and integrating the base reaction along the simulated joint path (piecewise
    # straight, step by step) reproduces the simulated base attitude
    th = paper.start_q[0]
    for a, b in zip(traj[:-1], traj[1:]):
        th = _straight_joint_path(pm, data, np.r_[th, a[1:3]], np.r_[0.0, b[1:3]], 2)[-1, 0]
    assert th == pytest.approx(traj[-1, 0], abs=1e-6)
    assert abs(traj[-1, 0] - paper.start_q[0]) > 0.05  # the base did turn


def test_direct_motion_hits_the_box(paper):
    """Both joints straight to an IK goal solution, the base reacting (DESIGN.md): for every
    solution tried, the motion hits the box (never a joint limit or self-collision) or, when
    the joints barely move, the base's reaction leaves the end-effector far from the goal.
    Start and goals are collision-free; without the box every one of these paths is free."""
    world = SATWorld(paper.model, paper.dem, paper.obstacle_polygons)
    free = SATWorld(paper.model, paper.dem, [])
    pm = dem_pin_model(paper.model, paper.dem)
    data = pm.createData()
    q0 = paper.start_q
    assert world.is_valid(q0)
    goals = solve_ik(paper.model, paper.dem, paper.goal.end_effector,
                     np.random.default_rng(2024), count=20, accept=world.is_valid)
    hits = 0
    for qg in goals:
        assert world.is_valid(qg)
        Q = _straight_joint_path(pm, data, q0, qg)
        assert free.valid(Q).all()
        ok = world.valid(Q)
        if not ok.all():
            hits += 1
            first = Q[np.flatnonzero(~ok)[0]]
            assert "obstacle 0" in collision_report(world, first)
        else:
            miss = np.hypot(*(end_effector(paper.dem, Q[-1]) - paper.goal.end_effector))
            assert miss > 10 * paper.goal.tolerance
    assert hits >= len(goals) // 2


def test_reset_patience_restarts_a_stagnating_attempt(paper, recorded_trees):
    """An attempt whose best goal distance has not improved for reset_patience iterations is
    restarted; 0 switches the rule off."""
    trees = recorded_trees
    opts = {"reset_iterations": 10**6, "reset_min_growth": 1, "max_nodes": 800}
    r = plan(paper, seed=0, options={**opts, "reset_patience": 3})
    fwd = [t for t in trees if t.direction > 0]
    assert r.stats["restarts"] > 0 and len(fwd) == r.stats["restarts"] + 1
    trees.clear()
    r = plan(paper, seed=0, options={**opts, "reset_patience": 0})
    assert r.stats["restarts"] == 0 and sum(t.direction > 0 for t in trees) == 1
    with pytest.raises(InputError, match="reset_patience"):
        PlannerOptions.from_dict({"reset_patience": -1})
