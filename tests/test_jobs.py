"""``plan(jobs=N)`` (planners/rrt/parallel.py): N searches from one seed stream in
processes, the lowest-index solver's plan, the same plan for the same seed and N."""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.errors import InputError
from ffplanner.planners.registry import Budget, solve
from ffplanner.planners.rrt import PlannerOptions, plan
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
from ffplanner.planners.rrt.parallel import search_generators
from ffplanner.problem.scenario import fly_through, load_scenario

OPTS = {"max_nodes": 1500}


@pytest.fixture(scope="module")
def fly():
    return fly_through(load_scenario("paper_task"))


def _serial(scenario, seed, jobs):
    """The searches one after the other, in this process: the reference."""
    opts = PlannerOptions.from_dict({**scenario.planner, **OPTS})
    return [KinodynamicRRT(scenario, opts, rng).solve() for rng in search_generators(seed, jobs)]


def _taus(r):
    return np.array([u.tau for u in r.controls])


def test_jobs_return_the_lowest_index_solver_and_repeat(fly):
    serial = _serial(fly, 5, 2)
    solved = [j for j, r in enumerate(serial) if r.solved]
    assert solved, "neither search solved: pick another seed"
    a = plan(fly, seed=5, options=OPTS, jobs=2)
    b = solve(fly, planner="birrt", seed=5, budget=Budget(max_nodes=OPTS["max_nodes"]), jobs=2)
    assert a.solved and a.stats["search"] == solved[0] and a.stats["jobs"] == 2
    np.testing.assert_array_equal(_taus(a), _taus(serial[solved[0]]))
    np.testing.assert_array_equal(_taus(b), _taus(a))  # the registry's solve: the same
    assert a.checks["continuous"]["ok"] and a.checks["certified_clearance_m"] > 0


def test_jobs_one_is_the_plain_search_and_bad_jobs_are_refused(fly):
    a, b = plan(fly, seed=3, options=OPTS), plan(fly, seed=3, options=OPTS, jobs=1)
    np.testing.assert_array_equal(_taus(a), _taus(b))
    for bad in (0, -2, 1.5):
        with pytest.raises(InputError, match="jobs"):
            plan(fly, seed=3, options=OPTS, jobs=bad)
