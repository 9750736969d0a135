"""Plan.verify caches its verdict by plan content: a plan file read again (the viewer, the
figures) is not re-verified, and a plan that differs in anything is."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ffplanner.plans import plan as plan_mod
from ffplanner.plans.controls import Control
from ffplanner.plans.plan import Plan, as_rollout


@pytest.fixture
def counted(monkeypatch):
    """Counts the calls of the uncached verification (and empties the cache first)."""
    monkeypatch.setattr(plan_mod, "_VERDICTS", {})
    calls = []
    real = plan_mod.verify_plan

    def counting(*a, **kw):
        calls.append(1)
        return real(*a, **kw)

    monkeypatch.setattr(plan_mod, "verify_plan", counting)
    return calls


def test_reading_a_plan_file_again_reuses_its_verdict(plan_file, counted):
    first = Plan.load(plan_file).verify(continuous=False)
    second = Plan.load(plan_file).verify(continuous=False)
    assert len(counted) == 1
    assert second.ok == first.ok and second.checks == first.checks
    assert second.failed == first.failed
    second.fail("goal", "goal", ["mutated by the caller"])  # a copy: the cache is unchanged
    third = as_rollout(plan_file).plan.verify(continuous=False)
    assert third.failed == first.failed and len(counted) == 1


def test_a_changed_plan_or_mode_is_verified_again(plan_file, counted):
    plan = Plan.load(plan_file)
    plan.verify(continuous=False)
    c0 = plan.controls[0]
    changed = dataclasses.replace(plan, controls=[Control(np.asarray(c0.tau) * 0.5, c0.steps),
                                                  *plan.controls[1:]])
    changed._scenario_doc = plan._scenario_doc
    changed.verify(continuous=False)
    assert len(counted) == 2
    failed = dataclasses.replace(plan, status="failed")
    failed._scenario_doc = plan._scenario_doc
    assert failed.verify(continuous=False).checks["status"] is False
    assert len(counted) == 3
    plan.verify(continuous=False)
    assert len(counted) == 3  # the first one is still cached


def test_another_scenario_is_never_served_from_the_cache(plan_file, counted):
    plan = Plan.load(plan_file)
    plan.verify(continuous=False)
    plan.verify("paper_task", continuous=False)
    assert len(counted) == 2
