"""The compiled expansion (planners/rrt/expansion.py) is the generic one, compiled: for the
built-in parts it draws the same input sets, keeps the same valid candidates with the same
trajectories, and the search makes the same plan; a user's Python validity checker takes the
generic path and still plans."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ffplanner.collision.world import SATWorld
from ffplanner.planners.rrt import PlannerOptions, default_parts, plan
from ffplanner.planners.rrt.expansion import Expander
from ffplanner.planners.rrt.samplers import StateSampler, configuration_bounds
from ffplanner.planners.rrt.tree import Tree
from ffplanner.problem.scenario import fly_through, load_scenario


class PythonSAT:
    """A user's validity checker in Python: the SAT world's answers, counted."""

    def __init__(self, world: SATWorld):
        self.world = world
        self.model, self.dem = world.model, world.dem
        self.obstacles, self.self_pairs = world.obstacles, world.self_pairs
        self.calls = 0

    def valid(self, Q):
        self.calls += 1
        return self.world.valid(Q)

    def valid_paths(self, Q):
        self.calls += 1
        return np.array([bool(self.world.valid(row).all()) for row in Q])

    def is_valid(self, q):
        return bool(self.valid(np.asarray(q)[None])[0])

    def body_polygons(self, q):
        return self.world.body_polygons(q)


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


@pytest.mark.parametrize("direction", [+1, -1])
def test_compiled_candidates_are_the_generic_ones(paper, direction):
    """From random valid states (many near obstacles), the compiled path and the generic
    one (the same SAT world behind a Python checker) integrate the same fresh sets, keep
    the same candidates, with bitwise the same trajectories, and leave the generator in the
    same state; a kept candidate is valid at every step, a dropped one has an invalid
    step in the full generic trajectory."""
    opts = PlannerOptions.from_dict(paper.planner).replace(max_speed=0.6)
    parts = default_parts(paper, opts)
    world, prop = parts.validity, parts.propagator
    user = PythonSAT(world)
    n = paper.model.n_actuated
    limits = paper.model.torque_limits
    ex = Expander(opts, n, opts.delta_torque * limits, limits)
    lo, hi = configuration_bounds(paper)
    sampler = StateSampler(world, lo, hi, 0.4)
    rng = np.random.default_rng(4)
    dropped = kept = 0
    for _ in range(40):
        tree = Tree(2 * (n + 1), n, opts.k**n, 4, direction)
        tree.add(sampler.sample(rng), rng.uniform(-limits, limits), -1, np.zeros(4),
                 np.zeros(2), opts.steps)
        for _ in range(3):  # fresh, then with tried sets in the node's log
            seed = int(rng.integers(1 << 30))
            a = ex.candidates(tree, 0, r1 := np.random.default_rng(seed), prop, world)
            b = ex.candidates(tree, 0, r2 := np.random.default_rng(seed), prop, user)
            assert r1.bit_generator.state == r2.bit_generator.state
            np.testing.assert_array_equal(a.idx, b.idx)
            np.testing.assert_array_equal(a.taus, b.taus)
            np.testing.assert_array_equal(a.ok, b.ok)
            np.testing.assert_array_equal(a.traj[a.ok], b.traj[b.ok])
            assert world.valid_paths(a.traj[a.ok][..., : n + 1]).all()
            assert np.abs(a.traj[a.ok][..., n + 1:]).max(initial=0) <= opts.max_speed
            bad = b.traj[~b.ok]
            assert (~world.valid_paths(bad[..., : n + 1])
                    | (np.abs(bad[..., n + 1:]) > opts.max_speed).any(axis=(1, 2))).all()
            dropped += int((~a.ok).sum())
            kept += int(a.ok.sum())
            tree.mark_tried(0, a.idx)
    assert user.calls > 0
    assert dropped > 20 and kept > 20  # both kinds were compared


def test_a_python_validity_checker_plans_the_default_plan():
    """The generic path (a user's checker, Python) and the compiled one (the built-in SAT
    world) make the same plan for the same seed."""
    fly = fly_through(load_scenario("paper_task"))
    opts = PlannerOptions.from_dict(fly.planner)
    base = default_parts(fly, opts)
    user = PythonSAT(base.validity)
    a = plan(fly, seed=2, options={"max_nodes": 3000})
    b = plan(fly, seed=2, options={"max_nodes": 3000},
             parts=dataclasses.replace(base, validity=user, true_validity=user))
    assert a.solved and b.solved and user.calls > 0
    np.testing.assert_array_equal([u.tau for u in a.controls], [u.tau for u in b.controls])
    assert a.stats["nodes"] == b.stats["nodes"]
