"""The Input Sampler and the tried-input records for any n (planner/inputs.py, tree.py).

An expansion integrates all ``m**n`` sampled sets only while there are at most
``max_input_sets`` of them (two joints, m = 3: the nine of the paper), else that many drawn
at random; the tried sets are kept in memory proportional to what was tried, not as a
``k**n`` bitmap per node (15,625 bytes per node at six joints).  The dead-node rule counts
tried sets in the Python-int index space ``k**n``.  With two joints the planner makes the
same random draws and choices as before the change: plans recorded on main reproduce
(the records: tests/plan_records.py).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from conftest import random_state
from plan_records import RECORDS, plan_record
from test_nlinks import random_model
from test_parts import NoEdgeValid, with_parts

from ffplanner.core.kinematics import end_effector
from ffplanner.errors import InputError
from ffplanner.model.dem import compute_dem
from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions
from ffplanner.planners.rrt.inputs import (
    ENUMERATE_LIMIT,
    draw_untried,
    input_indices,
    input_table,
    sample_input_sets,
)
from ffplanner.planners.rrt.tree import Tree
from ffplanner.problem.scenario import scenario_from_dict

# ----------------------------------------------------------------------------- Input Sampler


@pytest.mark.parametrize("n, k, m", [(2, 5, 3), (1, 5, 4), (2, 3, 1), (3, 4, 2)])
def test_grids_within_the_cap_are_the_full_grid_with_the_same_draws(n, k, m):
    """m**n <= max_input_sets: the output and the generator's state are those of the
    uncapped sampler (the old one), so the planner's random stream is unchanged."""
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    for _ in range(20):
        full = sample_input_sets(a, n, k, m)
        capped = sample_input_sets(b, n, k, m, max_sets=max(9, m**n))
        np.testing.assert_array_equal(capped, full)
        assert full.shape == (m**n, n)
    assert a.bit_generator.state == b.bit_generator.state


@pytest.mark.parametrize("n, k, m, cap", [(6, 5, 3, 9), (4, 5, 3, 9), (3, 7, 4, 20),
                                          (5, 4, 2, 1)])
def test_large_grids_are_sampled_down_to_the_cap(n, k, m, cap):
    rng, replay = np.random.default_rng(5), np.random.default_rng(5)
    used = [set() for _ in range(n)]
    seen = set()
    for _ in range(200):
        s = sample_input_sets(rng, n, k, m, max_sets=cap)
        # replay the draws: one integer whose base-C(k, m) digits (joint 0 first) are
        # the lexicographic ranks of the joints' m-subsets, then Floyd's cap draws
        subsets = list(itertools.combinations(range(k), m))
        r = int(replay.integers(0, len(subsets)**n))
        picks = [np.array(subsets[(r // len(subsets)**(n - 1 - j)) % len(subsets)])
                 for j in range(n)]
        cells: list[int] = []
        for j in range(m**n - cap, m**n):
            v = int(replay.integers(0, j + 1))
            cells.append(j if v in cells else v)
        expect = np.array([[picks[j][(c // m**(n - 1 - j)) % m] for j in range(n)]
                           for c in sorted(cells)])
        np.testing.assert_array_equal(s, expect)
        assert s.shape == (cap, n)
        assert all(np.isin(s[:, j], picks[j]).all() for j in range(n))
        idx = input_indices(s, k)
        assert len(set(idx.tolist())) == cap  # distinct sets ...
        assert np.all(np.diff(idx) > 0)  # ... in eq. 3 order
        for j in range(n):
            used[j].update(s[:, j].tolist())
        seen.update(idx.tolist())
    assert rng.bit_generator.state == replay.bit_generator.state
    assert all(u == set(range(k)) for u in used)  # every column of Table 1 gets used
    assert len(seen) > min(k**n, 200 * cap) // 4  # and the sets spread over the space


def test_draw_untried_small_space_is_the_old_draw():
    """Enumerated spaces: rng.choice over the untried indices in increasing order, which
    is what the k**n bitmap gave (np.flatnonzero(~tried))."""
    for seed in range(20):
        rng = np.random.default_rng(seed)
        N = int(rng.integers(1, 200))
        bitmap = rng.random(N) < rng.random()
        size = int(rng.integers(1, 12))
        a, b = np.random.default_rng(seed + 100), np.random.default_rng(seed + 100)
        got = draw_untried(a, np.flatnonzero(bitmap), N, size)
        untried = np.flatnonzero(~bitmap)
        if untried.size == 0:
            assert got.size == 0
            continue
        want = b.choice(untried, size=min(size, untried.size), replace=False)
        np.testing.assert_array_equal(got, want)
        assert a.bit_generator.state == b.bit_generator.state
        assert not np.isin(got, np.flatnonzero(bitmap)).any()


def test_draw_untried_large_space_rejects_the_tried_ones():
    rng = np.random.default_rng(1)
    N = 9**19  # > ENUMERATE_LIMIT and > 2**32 (< 2**63): never enumerated
    assert N > ENUMERATE_LIMIT
    tried = np.unique(rng.integers(0, N, size=5000, dtype=np.int64))
    tried = np.concatenate([tried, np.arange(100, dtype=np.int64)])
    for _ in range(20):
        got = draw_untried(rng, tried, N, 9)
        assert got.shape == (9,) and got.dtype == np.int64
        assert len(set(got.tolist())) == 9 and got.min() >= 0 and got.max() < N
        assert not np.isin(got, tried).any()
    # a small space fully tried: nothing left
    assert draw_untried(rng, np.arange(25), 25, 9).size == 0


# ----------------------------------------------------------------------------- tried records


def test_tried_log_matches_a_set_per_node_and_grows_in_proportion():
    n_inputs = 5**6
    t = Tree(14, 6, n_inputs, 4, +1, capacity=2)  # tiny capacity: everything grows
    rng = np.random.default_rng(0)
    ref: dict[int, set[int]] = {}
    for i in range(300):
        t.add(np.zeros(14), np.zeros(6), i - 1, np.zeros(4), np.zeros(2), 80)
        ref[i] = set()
    chunks = 0
    for _ in range(400):  # expansions of random nodes, interleaved
        i = int(rng.integers(0, 40))
        cand = rng.choice(n_inputs, size=9, replace=False)
        fresh = ~t.is_tried(i, cand)
        np.testing.assert_array_equal(fresh, [c not in ref[i] for c in cand])
        t.mark_tried(i, cand[fresh])
        chunks += bool(fresh.any())
        ref[i].update(cand[fresh].tolist())
    for i in range(300):
        np.testing.assert_array_equal(t.tried_indices(i), sorted(ref[i]))
        assert t.n_tried[i] == len(ref[i])
    total = sum(len(s) for s in ref.values())
    assert t.tried_log.n_values == total and t.tried_log.n_chunks == chunks
    assert t.tried_log.nbytes() == 8 * (total + 2 * chunks + 1)
    # per node: the fixed rows, then 8 bytes per tried set; the bitmap was k**n bytes
    per_node = t.nbytes() / t.size
    assert per_node < 400 < n_inputs
    assert t.nbytes(used=False) >= t.nbytes()


# ----------------------------------------------------------------------------- six joints


def six_joint_scenario(**planner):
    model = random_model(6, 0)
    q0 = np.zeros(7)  # the arm straight: no self-collision
    goal = end_effector(compute_dem(model), np.array([0.3, 0.4, -0.3, 0.2, 0.3, -0.2, 0.1]))
    return scenario_from_dict({"model": model.to_dict(), "start": {"q": q0.tolist()},
                               "goal": {"end_effector": goal.tolist(), "tolerance": 0.01},
                               "planner": planner})


class RecordingPropagator:
    def __init__(self, prop):
        self.prop, self.calls = prop, []

    def propagate(self, x0, taus, steps, dt=None):
        self.calls.append(np.array(taus))
        return self.prop.propagate(x0, taus, steps, dt=dt)


def _planner(sc, seed=0, parts=None, **opts) -> KinodynamicRRT:
    options = PlannerOptions.from_dict({**sc.planner, **opts})
    return KinodynamicRRT(sc, options, np.random.default_rng(seed),
                          parts=None if parts is None else with_parts(sc, options, **parts))


def test_six_joint_expansions_integrate_max_input_sets_and_never_retry():
    sc = six_joint_scenario()
    p = _planner(sc)
    assert p.n_inputs == 5**6 and p.opts.max_input_sets == 9
    rec = RecordingPropagator(p.prop)
    p.prop = rec
    tree = p.new_tree(+1)
    p.add_node(tree, sc.start_state, np.zeros(6), -1)
    target = p.target_features(random_state(p))
    table = input_table(tree.taus[0], p.delta, p.limits, p.opts.k)
    seen: set[int] = set()
    for e in range(40):
        p.expand_node(tree, 0, target)
        taus = rec.calls[-1]
        # 9 of the 729 sampled combinations; later, those of them not tried before
        assert taus.shape[1] == 6 and (taus.shape[0] == 9 if e == 0 else 1 <= len(taus) <= 9)
        cols = np.array([[int(np.argmin(np.abs(table[j] - t[j]))) for j in range(6)]
                         for t in taus])
        idx = set(input_indices(cols, p.opts.k).tolist())
        assert len(idx) == len(taus) and not idx & seen  # never an input set tried before
        seen |= idx
        assert tree.n_tried[0] == len(seen)
    assert len(rec.calls) == 40 and len(seen) > 300
    np.testing.assert_array_equal(tree.tried_indices(0), sorted(seen))
    assert tree.tried_log.nbytes() == 8 * (len(seen) + 2 * 40 + 1)


@pytest.mark.parametrize("share", [0.004, 0.01])
def test_dead_node_rule_in_the_six_joint_index_space(share):
    """All tried sets failed: the node dies once share * 5**6 sets were tried, not before."""
    sc = six_joint_scenario()
    p = _planner(sc, seed=2, cvf_exhausted_share=share, parts={"validity": NoEdgeValid})
    tree = p.new_tree(+1)
    p.add_node(tree, sc.start_state, np.zeros(6), -1)
    target = p.target_features(random_state(p))
    rounds, before = 0, 0
    while tree.alive[0]:
        assert p.expand_node(tree, 0, target) == -1
        rounds += 1
        n_tried = int(tree.n_tried[0])
        assert 1 <= n_tried - before <= 9  # the fresh ones of the sampled sets
        before = n_tried
        assert tree.n_failed[0] == n_tried == tree.tried_indices(0).size
        assert tree.alive[0] == (n_tried < share * p.n_inputs)
    assert n_tried < share * p.n_inputs + 9 and rounds >= share * p.n_inputs / 9
    assert p.nearest(tree, target) == -1


def test_tree_storage_per_node_does_not_grow_as_k_pow_n():
    """Trees grown by the planner's own extend: bytes per node at six joints stay within a
    small factor of two joints' (the old bitmap alone was 5**6 = 15,625 bytes per node)."""
    per_node = {}
    for n in (2, 6):
        sc = six_joint_scenario() if n == 6 else scenario_from_dict({
            "model": random_model(2, 0).to_dict(), "start": {"q": [0.0, 0.0, 0.0]},
            "goal": {"end_effector": [0.2, 0.1], "tolerance": 0.01}})
        p = _planner(sc, seed=1)
        tree = p.new_tree(+1)
        p.add_node(tree, sc.start_state, np.zeros(n), -1)
        for _ in range(2000):
            p.extend(tree, p.target_features(random_state(p)))
            if tree.size >= 150:
                break
        assert tree.size >= 150
        per_node[n] = tree.nbytes() / tree.size
    assert per_node[6] < 3 * per_node[2] and per_node[6] < 1000


def test_index_space_overflow_and_bad_cap_are_input_errors():
    with pytest.raises(InputError, match="max_input_sets"):
        PlannerOptions.from_dict({"max_input_sets": 0})
    sc = six_joint_scenario()
    with pytest.raises(InputError, match=r"k.*overflow"):
        _planner(sc, k=1500, m=3)  # 1500**6 > 2**63


# ----------------------------------------------------------------------------- same plans, n = 2

#: The plan records (tests/plan_records.py: their table, history and how to re-record):
#: with two joints the planner makes the same draws and choices as before the input scheme
#: (the counts recorded on main at fcb4bb2), over the main code paths.
MAIN_PLANS = ["paper_task-1", "paper_task-3", "narrow_passage-0"]


@pytest.mark.record
@pytest.mark.parametrize("case", MAIN_PLANS)
def test_two_joint_plans_are_those_of_main(case):
    """Exact: controls hash (torques to 1e-12 N m), nodes, iterations, expansions, trees;
    the same on any x86-64 CPU with FMA and AVX2 (docs/determinism.md)."""
    status, got = plan_record(case)
    assert status == RECORDS[case][4] and got == RECORDS[case][5]


def test_eq3_index_space_is_a_python_int():
    assert PlannerOptions().k ** 6 == 15625
    combos = np.array(list(itertools.product(range(5), repeat=6)))
    idx = input_indices(combos, 5)
    assert idx.dtype == np.int64 and np.array_equal(idx, np.arange(5**6))


#: The other code paths (fly-through, one tree, state sampling, the paper's algorithm with
#: Euler, a base attitude goal), whose counts were recorded on main at c535f5c, before the
#: planner was assembled from injected parts (planners/parts.py), the registry, the
#: kinematics core and the option groups.
BEFORE_PARTS = [c for c in RECORDS if c not in MAIN_PLANS]


@pytest.mark.record
@pytest.mark.parametrize("case", BEFORE_PARTS)
def test_plans_are_those_before_the_parts(case):
    """Exact, as :func:`test_two_joint_plans_are_those_of_main`."""
    status, got = plan_record(case)
    assert status == RECORDS[case][4] and got == RECORDS[case][5]
