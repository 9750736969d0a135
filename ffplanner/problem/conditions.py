"""The goal conditions of a scenario evaluated on states: position error, rest, attitude.

A state is ``[q, dq]`` (relative angles [rad], rates [rad/s]); a pose is ``q`` alone (then
at rest).  These functions are the one definition of "in the goal" for the planner, the
verification and every reader of plan files.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.core.angles import wrap_angle
from ffplanner.core.kinematics import end_effector
from ffplanner.problem.scenario import Goal, Scenario
from ffplanner.problem.tree_goal import leaf_distance

__all__ = ["GoalReport", "goal_report", "goal_error", "position_error", "in_goal",
           "goal_met_steps"]


def position_error(scenario: Scenario, states: np.ndarray) -> np.ndarray:
    """The goal's position error of states (..., 2(n+1)) or poses (..., n+1): distance to
    the goal point [m] (end-effector goals) or the largest joint error [rad, base attitude
    wrapped] (q goals); shape (...)."""
    g: Goal = scenario.goal
    n1 = scenario.model.n_bodies
    states = np.asarray(states, dtype=float)
    if g.points is not None:  # a tree: the farthest named leaf
        return leaf_distance(scenario, states[..., :n1])
    if g.end_effector is not None:
        ee = end_effector(scenario.dem, states[..., :n1])
        return np.hypot(*np.moveaxis(ee - g.end_effector, -1, 0))
    d = states[..., :n1] - g.q
    d[..., 0] = wrap_angle(d[..., 0])
    return np.abs(d).max(axis=-1)


def goal_error(scenario: Scenario, state: np.ndarray) -> float:
    """Distance to the goal point [m] (end-effector goals) or max joint error [rad]."""
    return float(position_error(scenario, state))


@dataclass(frozen=True)
class GoalReport:
    """Every goal condition at one state, and by how much each is met or missed."""

    goal_error: float  # m (end-effector goals) or rad (q goals): the position part
    position_tolerance: float
    final_max_rate: float  # rad/s: the largest DEM rate, base attitude rate included
    max_rate: float | None  # rad/s: the bound, None for fly-through goals
    attitude_error: float | None  # rad, wrapped; None when no base attitude is asked
    attitude_tolerance: float | None
    position_unit: str = "m"  # "m" (end-effector goals) or "rad" (q goals)

    @property
    def position_ok(self) -> bool:
        return self.goal_error <= self.position_tolerance

    @property
    def rate_ok(self) -> bool:
        return self.max_rate is None or self.final_max_rate <= self.max_rate

    @property
    def attitude_ok(self) -> bool:
        return self.attitude_error is None or self.attitude_error <= self.attitude_tolerance

    @property
    def met(self) -> bool:
        return self.position_ok and self.rate_ok and self.attitude_ok

    def missed(self) -> list[str]:
        """The conditions that fail, each with its value and bound (empty when met)."""
        out = []
        if not self.position_ok:
            out.append(f"goal error {self.goal_error:.4g} {self.position_unit} > tolerance "
                       f"{self.position_tolerance:g}")
        if not self.rate_ok:
            out.append(f"final rate {self.final_max_rate:.4g} rad/s > max_rate "
                       f"{self.max_rate:g}")
        if not self.attitude_ok:
            out.append(f"base attitude error {self.attitude_error:.4g} rad > "
                       f"attitude_tolerance {self.attitude_tolerance:g}")
        return out

    def checks(self) -> dict:
        """The plan-file ``checks`` fields of the final state."""
        d = {"goal_error_m": self.goal_error, "final_max_rate": self.final_max_rate}
        if self.attitude_error is not None:
            d["base_attitude_error_rad"] = self.attitude_error
        return d


def goal_report(scenario: Scenario, state: np.ndarray) -> GoalReport:
    """Evaluate every goal condition of ``scenario`` at ``state`` = [q, dq]."""
    g = scenario.goal
    n1 = scenario.model.n_bodies
    state = np.asarray(state, dtype=float)
    rates = state[n1:2 * n1] if len(state) >= 2 * n1 else np.zeros(1)  # a pose: at rest
    att = (None if g.base_attitude is None
           else float(abs(wrap_angle(state[0] - g.base_attitude))))
    return GoalReport(goal_error=goal_error(scenario, state),
                      position_tolerance=g.position_tolerance,
                      final_max_rate=float(np.abs(rates).max()),
                      max_rate=g.max_rate, attitude_error=att,
                      attitude_tolerance=g.attitude_tolerance,
                      position_unit="m" if g.end_effector is not None else "rad")


def in_goal(scenario: Scenario, state: np.ndarray) -> bool:
    """Every goal condition holds at ``state`` (position, and rest / attitude if asked)."""
    return goal_report(scenario, state).met


def goal_met_steps(scenario: Scenario, traj: np.ndarray, margin: float = 1.0) -> np.ndarray:
    """Which states of ``traj`` (S, 2(n+1)) meet every goal condition with each tolerance
    scaled by ``margin`` (<= 1 asks for room to spare): (S,) booleans.  With ``margin``
    1 it is :func:`in_goal` of each row, in one vectorized pass."""
    g = scenario.goal
    n1 = scenario.model.n_bodies
    traj = np.asarray(traj, dtype=float)
    ok = position_error(scenario, traj) <= margin * g.position_tolerance
    if g.max_rate is not None:
        ok &= np.abs(traj[:, n1:2 * n1]).max(axis=1) <= margin * g.max_rate
    if g.base_attitude is not None:
        ok &= np.abs(wrap_angle(traj[:, 0] - g.base_attitude)) <= margin * g.attitude_tolerance
    return ok
