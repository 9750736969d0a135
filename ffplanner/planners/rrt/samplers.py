"""The sampler part: random targets the trees grow towards (the Random Sampler block).

* :class:`WorkspaceSampler` (``sampling: workspace``, the default): end-effector points
  uniform over the disc of the arm's reach [m, inertial frame];
* :class:`StateSampler` (``sampling: state``, the paper's): a valid random configuration
  within the joint limits (the base attitude on [-pi, pi)) with random rates in
  +-``sample_speed`` [rad/s].
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.planners.protocols import PointTarget, TargetSampler, ValidityChecker
from ffplanner.problem.scenario import Scenario

__all__ = ["WorkspaceSampler", "StateSampler", "make_sampler", "SAMPLERS"]

SAMPLERS = ("workspace", "state")


class WorkspaceSampler:
    """End-effector points, uniform over the disc of radius ``reach`` [m]."""

    def __init__(self, reach: float):
        self.reach = float(reach)

    def sample(self, rng: np.random.Generator) -> PointTarget:
        r = self.reach * math.sqrt(rng.random())
        a = rng.uniform(-math.pi, math.pi)
        return PointTarget(np.array([r * math.cos(a), r * math.sin(a)]))


class StateSampler:
    """Random states [q, dq]: q uniform within ``lo``..``hi`` [rad] until ``validity``
    accepts one (after ``tries`` invalid draws the last is returned: targets need not be
    valid), dq uniform in +-``speed`` [rad/s]."""

    def __init__(self, validity: ValidityChecker, lo: np.ndarray, hi: np.ndarray,
                 speed: float, tries: int = 100):
        self.validity = validity
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        self.speed = float(speed)
        self.tries = int(tries)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        for _ in range(self.tries):
            q = rng.uniform(self.lo, self.hi)
            if self.validity.is_valid(q):
                break
        dq = rng.uniform(-self.speed, self.speed, len(self.lo))
        return np.concatenate([q, dq])


def configuration_bounds(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Sampling bounds of q [rad]: the base attitude on [-pi, pi], the joint limits."""
    m = scenario.model
    return (np.concatenate(([-math.pi], m.joint_lower)),
            np.concatenate(([math.pi], m.joint_upper)))


def make_sampler(name: str, scenario: Scenario, validity: ValidityChecker,
                 speed: float) -> TargetSampler:
    """The sampler ``name`` (:data:`SAMPLERS`) of ``scenario``."""
    if name == "workspace":
        return WorkspaceSampler(scenario.dem.reach)
    if name == "state":
        return StateSampler(validity, *configuration_bounds(scenario), speed)
    raise ValueError(f"unknown sampler {name!r} (known: {SAMPLERS})")
