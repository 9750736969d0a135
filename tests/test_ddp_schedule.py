"""The ``ddp`` controller's path-cost schedule (ffplanner.tracking.schedule, issue 23).

The end-effector path cost is full (2 mm) where the nominal plan passes near an obstacle
and weak (10 mm) away from them.  The plan here is test_tracking's short rest-to-rest
motion of the paper task's arm, here one that starts 39 mm from the obstacle and moves 68
mm away from it, so a schedule over 4-6 cm takes both values.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_tracking import plan_trajectory, short_plan

from ffplanner.collision.world import SATWorld
from ffplanner.tracking.ddp import DDPController, DDPWeights, ddp_gains
from ffplanner.tracking.reference import make_reference
from ffplanner.tracking.schedule import path_weights, proximity_share, reference_clearance
from ffplanner.tracking.simulate import simulate_trial


@pytest.fixture(scope="module")
def plan():
    return short_plan(end=(1.5, 0.5))


@pytest.fixture(scope="module")
def reference(plan):
    return make_reference(plan, settle=0.5)


@given(d=st.floats(-0.1, 0.3), e=st.floats(0.0, 0.2), near=st.floats(0.0, 0.1),
       width=st.floats(1e-3, 0.1))
def test_proximity_share_is_a_monotone_ramp(d, e, near, width):
    """1 within ``near``, 0 beyond ``far``, in [0, 1] and non-increasing in between."""
    far = near + width
    s = float(proximity_share(np.array([d]), near, far)[0])
    assert 0.0 <= s <= 1.0
    if d <= near:
        assert s == 1.0
    if d >= far:
        assert s == 0.0
    assert float(proximity_share(np.array([d + e]), near, far)[0]) <= s + 1e-15


def test_proximity_share_needs_near_below_far():
    with pytest.raises(ValueError):
        proximity_share(np.zeros(1), 0.05, 0.05)


def test_reference_clearance_is_the_worlds(reference):
    """The schedule's obstacle distance is the SAT world's clearance of the same pose."""
    sc = reference.scenario
    n1 = sc.model.n_bodies
    world = SATWorld(sc.model, sc.dem, sc.obstacle_polygons)
    Q = reference.x[reference.tick_starts[::20], :n1]
    obstacles, own = reference_clearance(sc, Q, 1.0)
    expect = np.array([world.clearance(q) for q in Q])
    np.testing.assert_allclose(obstacles, expect, atol=1e-9)
    assert np.all(own > 0) and np.all(own <= 1.0)


def test_the_path_weight_follows_the_obstacle_distance(reference):
    """The near weight (1/0.002^2) within ``near`` of the obstacle, the far one (1/0.01^2)
    beyond ``far``, in between in between; this plan has both (near 4 cm, far 6 cm)."""
    sc = reference.scenario
    n1 = sc.model.n_bodies
    Q = reference.x[reference.tick_starts, :n1]
    d, _ = reference_clearance(sc, Q, 1.0)
    w = path_weights(sc, Q, 0.002, 0.01, 0.04, 0.06)
    assert d.min() < 0.04 < 0.06 < d.max()
    np.testing.assert_allclose(w[d <= 0.04], 1 / 0.002**2)
    np.testing.assert_allclose(w[d >= 0.06], 1 / 0.01**2)
    mid = (d > 0.04) & (d < 0.06)
    assert mid.any() and np.all((w[mid] >= 1 / 0.01**2) & (w[mid] <= 1 / 0.002**2))
    none = path_weights(sc, Q, 0.002, np.inf, 0.04, 0.06)
    assert np.all(none[d >= 0.06] == 0.0)


def test_equal_scales_are_the_unscheduled_gains(reference):
    """A schedule whose near and far scales are equal is the constant path cost."""
    flat = ddp_gains(reference, DDPWeights(path_far=np.inf))
    same = ddp_gains(reference, DDPWeights(path_far_scale=DDPWeights().end_effector_path))
    np.testing.assert_allclose(same, flat, rtol=1e-9, atol=1e-9)
    scheduled = ddp_gains(reference, DDPWeights())
    assert np.abs(scheduled - flat).max() > 1e-3  # the schedule changes the gains


def test_the_scheduled_controller_reproduces_the_plan_on_the_nominal_robot(plan, reference):
    """... and records its schedule in the trial file's controller options."""
    _, X = plan_trajectory(plan)
    ctrl = DDPController(reference)
    trial = simulate_trial(ctrl, None)
    assert np.abs(trial.trajectory[reference.plan_steps] - X[-1]).max() <= 1e-9
    assert trial.success
    weights = trial.controller["weights"]
    assert weights == dataclasses.asdict(DDPWeights()) and weights["path_far_scale"] == 0.01
