"""The planner's parts (planner/parts.py) are injected, not monkeypatched: a user's
propagator, validity checker, sampler, metric or goal replaces the default and is the one
the search and the re-simulation of every candidate plan use."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ffplanner.core.integrators import BatchPropagator
from ffplanner.planners.parts import (
    DistanceMetric,
    GoalRegion,
    PointTarget,
    StatePropagator,
    TargetSampler,
    ValidityChecker,
    make_validity,
)
from ffplanner.planners.rrt import PlannerOptions, default_parts, plan
from ffplanner.planners.rrt.samplers import StateSampler, WorkspaceSampler, make_sampler
from ffplanner.problem.goal import ScenarioGoal
from ffplanner.problem.scenario import fly_through, load_scenario


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


@pytest.fixture(scope="module")
def fly(paper):
    return fly_through(paper)


class CountingPropagator:
    """A propagator of the user's: the DEM's, counting its own calls and steps."""

    def __init__(self, dem, dt, method):
        self.inner = BatchPropagator(dem, dt=dt, method=method)
        self.calls = 0
        self.steps_propagated = 0

    def propagate(self, x0, taus, steps, dt=None):
        self.calls += 1
        self.steps_propagated += np.atleast_2d(taus).shape[0] * int(steps)
        return self.inner.propagate(x0, taus, steps, dt)


class KeepOut:
    """A validity checker of the user's: the SAT world, and joint 2 kept above ``bound``."""

    def __init__(self, world, bound):
        self.world, self.bound = world, bound
        self.model, self.dem = world.model, world.dem
        self.obstacles, self.self_pairs = world.obstacles, world.self_pairs
        self.calls = 0

    def valid(self, Q):
        self.calls += 1
        return self.world.valid(Q) & (np.asarray(Q)[..., 1] >= self.bound)

    def valid_paths(self, Q):
        self.calls += 1
        return self.world.valid_paths(Q) & np.all(np.asarray(Q)[..., 1] >= self.bound, axis=1)

    def is_valid(self, q):
        return bool(self.valid(np.asarray(q)[None])[0])

    def body_polygons(self, q):
        return self.world.body_polygons(q)


class NoEdgeValid:
    """A validity checker of the user's: configurations as ``world`` says, but every edge
    (a batch of whole paths) fails."""

    def __init__(self, world):
        self.world = world
        self.model, self.dem = world.model, world.dem
        self.obstacles, self.self_pairs = world.obstacles, world.self_pairs

    def valid(self, Q):
        return self.world.valid(Q)

    def valid_paths(self, Q):
        return np.zeros(np.asarray(Q).shape[0], dtype=bool)

    def is_valid(self, q):
        return self.world.is_valid(q)

    def body_polygons(self, q):
        return self.world.body_polygons(q)


def with_parts(scenario, options, **parts):
    """The default parts of ``scenario`` under ``options`` with ``parts`` replaced; a
    validity checker given as a class wraps the default one."""
    base = default_parts(scenario, options)
    for key, value in parts.items():
        if isinstance(value, type):
            parts[key] = value(getattr(base, key))
    return dataclasses.replace(base, **parts)


def test_defaults_satisfy_the_protocols(paper):
    """The defaults have the protocols' members and behave as the protocols say."""
    parts = default_parts(paper, PlannerOptions())
    assert isinstance(parts.propagator, StatePropagator)
    assert isinstance(parts.validity, ValidityChecker)
    assert isinstance(parts.metric, DistanceMetric)
    assert isinstance(parts.sampler, TargetSampler)
    assert isinstance(parts.goal, GoalRegion)
    x0, n1 = paper.start_state, paper.model.n_bodies
    traj = parts.propagator.propagate(x0, np.zeros((3, 2)), 5)
    assert traj.shape == (3, 5, 2 * n1) and parts.propagator.steps_propagated == 15
    np.testing.assert_allclose(traj[:, -1], x0[None].repeat(3, 0), atol=1e-12)  # at rest
    assert parts.validity.is_valid(paper.start_q)
    assert not parts.validity.valid(np.array([[0.0, 9.0, 0.0]]))[0]  # beyond a joint limit
    f = parts.metric.features(x0, np.zeros(2))
    assert parts.metric.distance(f[None], f)[0] == 0.0
    target = parts.sampler.sample(np.random.default_rng(0))
    assert isinstance(target, PointTarget) and np.hypot(*target.point) <= paper.dem.reach
    root = parts.goal.roots(np.random.default_rng(0), 2, parts.validity)
    assert all(parts.goal.report(r).met for r in root)
    assert not parts.goal.report(x0).met
    assert parts.goal.configuration_residual(root[:, :n1]).shape == (2, 2)
    assert parts.true_validity is not parts.validity  # the default margin: two worlds
    bare = default_parts(paper, PlannerOptions(clearance=0.0, limit_margin=0.0))
    assert bare.true_validity is bare.validity  # clearance 0: one world


def test_default_parts_are_the_plan_of_no_parts(fly):
    """Injecting the defaults explicitly gives the very plan of plan() without parts."""
    opts = PlannerOptions.from_dict(fly.planner)
    a = plan(fly, seed=2)
    b = plan(fly, seed=2, parts=default_parts(fly, opts))
    c = plan(fly, seed=2, parts=default_parts)  # a factory (scenario, options) -> parts
    assert a.solved
    for r in (b, c):
        np.testing.assert_array_equal([u.tau for u in a.controls], [u.tau for u in r.controls])


def test_an_injected_propagator_does_all_the_search_work(fly):
    opts = PlannerOptions.from_dict(fly.planner)
    prop = CountingPropagator(fly.dem, opts.dt, opts.integrator)
    parts = dataclasses.replace(default_parts(fly, opts), propagator=prop)
    r = plan(fly, seed=2, parts=parts)
    assert r.solved
    assert prop.calls >= r.stats["expansions"] > 0
    # the search's steps are those of the injected propagator (+ the arrival's copy: none
    # for a fly-through goal); the verification integrates with its own copy
    assert r.stats["steps_propagated"] == prop.steps_propagated


def test_an_injected_validity_checker_shapes_the_plan_and_its_checks(fly):
    """A user's constraint (joint 2 >= bound) holds at every re-simulated step of the
    plan, although the default plan of the same seed breaks it."""
    opts = PlannerOptions.from_dict(fly.planner)
    default = plan(fly, seed=2)
    q2 = default.states[:, 1]
    bound = float(np.quantile(q2, 0.3))  # the default plan goes below this
    assert q2.min() < bound
    base = default_parts(fly, opts)
    keep = KeepOut(base.validity, bound)
    r = plan(fly, seed=2, parts=dataclasses.replace(base, validity=keep, true_validity=keep),
             options=opts.replace(max_nodes=6000))
    assert keep.calls > 0 and r.solved
    from ffplanner.plans.checks import resimulate

    sim = resimulate(fly, keep, r.controls, opts.dt, opts.integrator, opts.max_speed)
    assert sim.valid and sim.trajectory[:, 1].min() >= bound
    assert r.checks["continuous"]["ok"]  # DOP853 + certificate in the user's world too


def test_an_injected_sampler_is_the_one_drawn_from(fly):
    opts = PlannerOptions.from_dict(fly.planner)

    class GoalPoint:
        calls = 0

        def sample(self, rng):
            GoalPoint.calls += 1
            return PointTarget(fly.goal.end_effector + rng.normal(0, 0.01, 2))

    parts = dataclasses.replace(default_parts(fly, opts), sampler=GoalPoint())
    r = plan(fly, seed=2, parts=parts)
    assert GoalPoint.calls > 0
    assert r.stats["iterations"] >= GoalPoint.calls  # one draw per unbiased iteration


def test_an_injected_goal_is_the_one_judged(fly):
    """A goal of the user's with a tighter tolerance: the plan meets it (re-simulated)."""

    class Tight(ScenarioGoal):
        def __init__(self, sc):
            super().__init__(dataclasses.replace(sc, goal=dataclasses.replace(
                sc.goal, tolerance=sc.goal.tolerance / 4)))

    opts = PlannerOptions.from_dict(fly.planner)
    tight = Tight(fly)
    r = plan(fly, seed=2, parts=dataclasses.replace(default_parts(fly, opts), goal=tight))
    assert r.solved
    assert tight.report(r.states[-1]).goal_error <= fly.goal.tolerance / 4


def test_samplers_draw_what_they_say(paper, rng):
    ws = make_sampler("workspace", paper, None, 0.4)
    assert isinstance(ws, WorkspaceSampler)
    pts = np.array([ws.sample(rng).point for _ in range(300)])
    assert np.hypot(*pts.T).max() <= paper.dem.reach
    world = make_validity("sat", paper, list(paper.obstacle_polygons))
    ss = make_sampler("state", paper, world, 0.4)
    assert isinstance(ss, StateSampler)
    xs = np.array([ss.sample(rng) for _ in range(50)])
    assert np.abs(xs[:, paper.model.n_bodies:]).max() <= 0.4
    assert np.mean([world.is_valid(x[:paper.model.n_bodies]) for x in xs]) == 1.0
    with pytest.raises(ValueError, match="unknown sampler"):
        make_sampler("grid", paper, world, 0.4)


def test_coal_validity_agrees_with_sat_on_the_planned_motion(paper):
    """The Coal checker fits the protocol: it accepts the SAT-planned motion's states."""
    r = plan(paper, seed=1)
    coal = make_validity("coal", paper, list(paper.obstacle_polygons))
    assert isinstance(coal, ValidityChecker)
    n1 = paper.model.n_bodies
    assert coal.valid(r.states[:, :n1]).all()
    with pytest.raises(ValueError, match="unknown validity"):
        make_validity("fcl", paper, [])


def test_the_validity_option_picks_the_checker_and_pinocchio_plans_as_sat(fly):
    """validity: pinocchio (Coal through Pinocchio's geometry of the URDF) answers every
    query of the search as the SAT does: the very same plan, node for node.  Without the
    margins: Pinocchio's checker tests touching and the limits only (the SAT world also
    keeps the self and joint-limit margins while planning; the certificate holds both to
    the clearance margin)."""
    opts = PlannerOptions.from_dict({**fly.planner, "validity": "pinocchio"})
    from ffplanner.collision.coal_world import PinocchioCollisionWorld

    assert isinstance(default_parts(fly, opts).validity, PinocchioCollisionWorld)
    bare = {"clearance": 0.0, "limit_margin": 0.0}
    sat = plan(fly, seed=2, options=bare)
    pin = plan(fly, seed=2, options={**bare, "validity": "pinocchio"})
    assert pin.solved and pin.stats["nodes"] == sat.stats["nodes"]
    np.testing.assert_array_equal([u.tau for u in pin.controls], [u.tau for u in sat.controls])
    with pytest.raises(Exception, match="validity"):
        PlannerOptions.from_dict({"validity": "fcl"})
