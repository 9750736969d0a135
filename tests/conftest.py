"""Shared fixtures: the UARM-E model and its DEM, loaded once."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model

settings.register_profile("ffplanner", derandomize=True, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ffplanner"))

_WARM: dict = {}


def _sentinels() -> dict:
    """Kernels compiled last by each half of tests/warm_kernels.py: cached means warm."""
    from ffplanner.core.integrators import _propagate
    from ffplanner.planners.rrt.arrive_kernels import track_chain
    from ffplanner.planners.rrt.expansion import _integrate_checked
    from ffplanner.trajopt.kernels import step_calc_diff

    return {"propagate": _propagate, "track_chain": track_chain,
            "integrate_checked": _integrate_checked, "step_calc_diff": step_calc_diff}


def pytest_configure(config):
    """In the xdist controller, with a cold numba cache: compile the kernels into the cache
    in two processes (tests/warm_kernels.py) before the workers start, so that they load
    them instead of each compiling every kernel family (``FFPLANNER_NO_WARM=1``: don't)."""
    if hasattr(config, "workerinput") or not config.getoption("numprocesses", None):
        return
    if os.environ.get("FFPLANNER_NO_WARM") or config.getoption("collectonly", False):
        return
    from ffplanner.cli.jit_cache import cold_kernels

    cold = cold_kernels(_sentinels())
    if not cold:
        return
    t = time.perf_counter()
    script = Path(__file__).with_name("warm_kernels.py")
    procs = [subprocess.Popen([sys.executable, str(script), str(part)]) for part in (0, 1)]
    codes = [p.wait() for p in procs]
    _WARM["line"] = (f"numba: {len(cold)} of {len(_sentinels())} sentinel kernels were cold; "
                     f"compiled into the cache by tests/warm_kernels.py in "
                     f"{time.perf_counter() - t:.0f} s (exit codes {codes})")


def pytest_report_header(config):
    return _WARM.get("line")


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
