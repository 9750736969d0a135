"""When the search reorients from the start (option ``reorient_start``), and free-space
rest goals from random rest starts planned in a small seeded run."""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.collision import SATWorld
from ffplanner.core.kinematics import end_effector
from ffplanner.errors import InputError
from ffplanner.planners.rrt import PlannerOptions, plan
from ffplanner.problem.scenario import load_scenario, scenario_from_dict


def test_reorient_start_must_be_a_known_rule():
    with pytest.raises(InputError, match="reorient_start"):
        PlannerOptions.from_dict({"reorient_start": "later"})
    with pytest.raises(InputError, match="reorient_after"):
        PlannerOptions.from_dict({"reorient_after": -1})


def _paper(rule: str):
    return plan(load_scenario("paper_task"), seed=0,
                options={"reorient_start": rule, "reorient_after": 40, "max_nodes": 200,
                         "cpu_limit": 60})


def test_defer_and_fallback_wait_for_the_search_then_reorient():
    """The paper task's direct swing from the start collides.  "now" reorients before the
    search (a handful of nodes); "fallback" makes the same loops' plan at once but keeps
    it until the search alone has had its 40 nodes (seed 0 needs more), so it returns the
    same controls after more nodes; "defer" makes its loops only then."""
    now = _paper("now")
    assert now.solved and now.stats["direct_swing"] == "collides"
    assert now.stats["nodes"] < 10 and now.stats["reorient_successes"] == 1
    kept = _paper("fallback")
    assert kept.solved and kept.stats["reorient_successes"] == 1
    assert kept.stats["nodes"] >= 40
    assert kept.stats["reorient_turns"] == now.stats["reorient_turns"] >= 1
    assert len(kept.controls) == len(now.controls)
    assert all(a.steps == b.steps and np.array_equal(a.tau, b.tau)
               for a, b in zip(kept.controls, now.controls))
    late = _paper("defer")
    assert late.stats["reorient_attempts"] >= 1 and late.stats["nodes"] >= 40
    assert late.solved and late.checks["continuous"]["ok"]


def test_defer_leaves_a_small_node_budget_to_the_search_alone():
    """With fewer nodes than reorient_after the search never loops (and fails here)."""
    r = plan("paper_task", seed=0, options={"max_nodes": 30})
    assert r.status == "failed" and r.stats["reorient_attempts"] == 0


def _random_free_task(rng: np.random.Generator) -> dict:
    """A rest start and a rest end-effector goal, both at random collision-free
    configurations of UARM-E in free space."""
    sc = load_scenario("paper_task")
    world = SATWorld(sc.model, sc.dem, [])

    def q():
        while True:
            x = np.concatenate(([rng.uniform(-np.pi, np.pi)],
                                rng.uniform(sc.model.joint_lower, sc.model.joint_upper)))
            if world.is_valid(x):
                return x
    start, goal = q(), q()
    return {"model": "uarm-e", "obstacles": [], "start": {"q": [float(x) for x in start]},
            "goal": {"end_effector": [float(x) for x in end_effector(sc.dem, goal)],
                     "tolerance": 0.01, "max_rate": 0.01}}


@pytest.mark.parametrize("seed", [11, 12])
def test_free_space_goals_from_random_starts_are_planned(seed):
    """Random reachable rest goals from random rest starts (no task picked by hand): each
    solved and verified (goal reached at rest, DOP853, certificate with the margin)."""
    sc = scenario_from_dict(_random_free_task(np.random.default_rng(seed)))
    r = plan(sc, seed=0, options={"cpu_limit": 30})
    assert r.solved, r.message
    assert r.checks["continuous"]["ok"]
    assert r.checks["certified_clearance_m"] >= r.checks["clearance_margin_m"] > 0
