"""The OMPL side of our problems: state layouts, the goal regions and KPIECE1's projection.

Two state layouts of x = [theta_1, q_2 .. q_{n+1}, dq_1 .. dq_{n+1}] (relative angles
[rad], rates [rad/s]):

* ``fair`` — a ``CompoundStateSpace`` of ``SO2`` (the base attitude theta_1, wrapped; weight
  ``attitude_weight``), ``RealVector(n)`` (the actuated joints within their limits; weight
  1) and ``RealVector(n+1)`` (every rate within +-max_speed; weight ``velocity_weight``):
  OMPL's distance is then the weighted sum of the three parts, close to our default metric
  (the chord of the attitude, the joint angles, the rates weighted 0.25 s);
* ``basic`` — one ``RealVectorStateSpace(2(n+1))`` with theta_1 on [-4 pi, 4 pi] (not
  wrapped) and the plain Euclidean distance (the first baseline of issue 5).

Goals: a ``GoalSampleableRegion`` (``fair``: OMPL's RRT and EST draw goal states from it
with their goal bias) whose samples are the collision-free IK solutions of our own goal
roots (:meth:`ffplanner.planners.rrt.kinodynamic.KinodynamicRRT.goal_states`: at rest, at the asked
base
attitude), or a plain ``GoalRegion`` (``basic``).  Both measure the distance to the goal so
that ``isSatisfied`` holds exactly when every goal condition of the scenario does (position,
rest, attitude; :func:`scaled_goal_distance`).

Every method OMPL calls back into Python adds its wall time to ``problem.callback_time``.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ffplanner.core.kinematics import end_effector
from ffplanner.plans.checks import goal_report, wrap_angle
from ffplanner.problem.options import DEFAULTS
from ffplanner.problem.scenario import Scenario

__all__ = ["SETUPS", "StateLayout", "scaled_goal_distance", "goal_class", "ee_projection_class"]

#: the OMPL setups: "fair" (issue 13) and "basic" (the first baseline)
SETUPS = ("fair", "basic")


def scaled_goal_distance(scenario: Scenario, x: np.ndarray) -> float:
    """The distance to the goal region in units of the position tolerance [m or rad]:
    ``tol * max(position error / tol, rate / max_rate, attitude error / its tolerance)``,
    so that it is <= tol exactly when every goal condition holds (``in_goal``)."""
    r = goal_report(scenario, x)
    parts = [r.goal_error / r.position_tolerance]
    if r.max_rate is not None:
        parts.append(r.final_max_rate / r.max_rate)
    if r.attitude_error is not None:
        parts.append(r.attitude_error / r.attitude_tolerance)
    return r.position_tolerance * max(parts)


class StateLayout:
    """Reads and writes our state vectors from and to OMPL states of one layout."""

    def __init__(self, ob, setup: str, n1: int, joint_lower: np.ndarray,
                 joint_upper: np.ndarray, max_speed: float,
                 velocity_weight: float = DEFAULTS.velocity_weight,
                 attitude_weight: float = DEFAULTS.attitude_weight):
        self.setup, self.n1, self.n = setup, n1, n1 - 1
        att = math.pi if setup == "fair" else 4 * math.pi
        #: bounds of a valid state (theta_1: SO(2) wraps; the basic layout bounds it)
        self.lo = np.concatenate(([-att], joint_lower, np.full(n1, -max_speed)))
        self.hi = np.concatenate(([att], joint_upper, np.full(n1, max_speed)))
        if setup == "fair":
            self.space = ob.CompoundStateSpace()
            self.space.addSubspace(ob.SO2StateSpace(), float(attitude_weight))
            self.space.addSubspace(self._box(ob, self.lo[1:n1], self.hi[1:n1]), 1.0)
            self.space.addSubspace(self._box(ob, self.lo[n1:], self.hi[n1:]),
                                   float(velocity_weight))
        else:
            self.space = self._box(ob, self.lo, self.hi)

    @staticmethod
    def _box(ob, lo: np.ndarray, hi: np.ndarray):
        space = ob.RealVectorStateSpace(len(lo))
        bounds = ob.RealVectorBounds(len(lo))
        for i, (a, b) in enumerate(zip(lo, hi)):
            bounds.setLow(i, float(a))
            bounds.setHigh(i, float(b))
        space.setBounds(bounds)
        return space

    def read(self, state: Any) -> np.ndarray:
        """Our state vector (2(n+1),) of an OMPL state."""
        if self.setup != "fair":
            return np.array([state[i] for i in range(2 * self.n1)], dtype=float)
        joints, rates = state[1], state[2]
        return np.array([state[0].value, *(joints[i] for i in range(self.n)),
                         *(rates[i] for i in range(self.n1))], dtype=float)

    def write(self, state: Any, x: np.ndarray) -> None:
        """Write our state vector ``x`` into an OMPL state (theta_1 wrapped for SO(2))."""
        if self.setup != "fair":
            for i, v in enumerate(x):
                state[i] = float(v)
            return
        state[0].value = float(wrap_angle(x[0]))
        joints, rates = state[1], state[2]
        for i in range(self.n):
            joints[i] = float(x[1 + i])
        for i in range(self.n1):
            rates[i] = float(x[self.n1 + i])

    def q(self, state: Any) -> np.ndarray:
        """The configuration (n+1,) of an OMPL state."""
        return self.read(state)[: self.n1]


def goal_class(ob, sampleable: bool):
    """The goal class: a ``GoalSampleableRegion`` (``sampleable``) or a ``GoalRegion``."""
    base = ob.GoalSampleableRegion if sampleable else ob.GoalRegion

    class ScenarioGoal(base):
        """The scenario's goal region: ``scaled_goal_distance(state) <= tolerance``; with
        samples, a random one of ``problem.goal_pool`` (our goal roots) per ``sampleGoal``."""

        def __init__(self, si, problem):
            super().__init__(si)
            self.problem = problem
            self.setThreshold(problem.goal_tol)

        def distanceGoal(self, state) -> float:  # noqa: N802 - OMPL's name
            p = self.problem
            t0 = time.perf_counter()
            d = p.goal_distance(p.layout.read(state))
            p.callback_time += time.perf_counter() - t0
            return d

        if sampleable:
            def sampleGoal(self, state) -> None:  # noqa: N802 - OMPL's name
                p = self.problem
                t0 = time.perf_counter()
                pool = p.goal_pool
                p.layout.write(state, pool[int(p.goal_rng.integers(len(pool)))])
                p.goal_samples += 1
                p.callback_time += time.perf_counter() - t0

            def maxSampleCount(self) -> int:  # noqa: N802 - OMPL's name
                return len(self.problem.goal_pool)

    return ScenarioGoal


def ee_projection_class(ob):
    class EEProjection(ob.ProjectionEvaluator):
        """KPIECE1's projection: the end-effector position (2-D, inertial frame).

        Why this one: the goal is a disc in the end-effector plane, so the end effector is
        the low-dimensional summary of progress that matters; KPIECE1 spreads exploration
        over grid cells of the projection, and cells of the end-effector plane make it
        cover the workspace (reaching round the obstacles) instead of the 2(n+1)-D state
        space, whose rates and redundant attitude say little about progress.  It is also
        what our own planner samples (``sampling: workspace``).
        """

        def __init__(self, space, problem):
            super().__init__(space)
            self.problem = problem

        def getDimension(self) -> int:  # noqa: N802 - OMPL's name
            return 2

        def project(self, state, projection) -> None:
            p = self.problem
            t0 = time.perf_counter()
            ee = end_effector(p.scenario.dem, p.layout.q(state))
            projection[0] = float(ee[0])
            projection[1] = float(ee[1])
            p.callback_time += time.perf_counter() - t0

    return EEProjection
