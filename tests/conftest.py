"""Shared fixtures: the UARM-E model and its DEM, loaded once."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import settings

from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model

settings.register_profile("ffplanner", derandomize=True, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ffplanner"))


@pytest.fixture(scope="session")
def uarm():
    return load_model("uarm-e")


@pytest.fixture(scope="session")
def uarm_dem(uarm):
    return compute_dem(uarm)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    """A hand-built plan file of the paper task (test_viewer.hand_plan), one per module."""
    from test_viewer import write_hand_plan

    return write_hand_plan(tmp_path_factory.mktemp("plan") / "plan.json")


@pytest.fixture(scope="module")
def view(plan_file):
    """The viewer's reading of ``plan_file``."""
    from ffplanner.viz import viewer

    return viewer.as_rollout(plan_file)


def benchmark_module(name: str):
    """The script ``benchmarks/<name>.py`` imported as a module (its functions under test)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def random_state(p):
    """A random state target for planner ``p``: the state sampler's draw (q within the
    bounds, valid when one is found, rates within +-sample_speed), from ``p``'s generator."""
    from ffplanner.planners.rrt.samplers import StateSampler

    return StateSampler(p.world, p.lo, p.hi, p.opts.sample_speed).sample(p.rng)
