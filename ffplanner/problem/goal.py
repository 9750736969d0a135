"""The goal part: a scenario's goal conditions as one :class:`~.parts.GoalRegion`.

A goal is a position condition — the end-effector on a point [m] within ``tolerance``, or
the configuration on ``q`` [rad] within ``q_tolerance`` — and, when the scenario asks,
rest (every DEM rate, the base's included, <= ``max_rate`` [rad/s]) and a base attitude
(wrapped error <= ``attitude_tolerance`` [rad]).  The planner asks the goal for
reports (every condition, met or missed by how much), for the first step of a
trajectory inside the goal's position region, for scaled residuals (local steering), and
for goal states at rest rooting the backward tree (IK through the DEM).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ffplanner.collision.world import collision_report
from ffplanner.core.angles import wrap_angle
from ffplanner.core.kinematics import end_effector, solve_ik
from ffplanner.errors import InputError
from ffplanner.problem.conditions import GoalReport, goal_report, position_error
from ffplanner.problem.scenario import Scenario
from ffplanner.problem.tree_goal import leaf_errors, tree_goal_roots

__all__ = ["ScenarioGoal"]


class ScenarioGoal:
    """The goal of ``scenario`` (see the module docstring)."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.spec = scenario.goal
        self.dem = scenario.dem
        self.n1 = scenario.model.n_bodies
        self.at_rest = self.spec.at_rest
        # several named leaves (a tree): no one point stands for the goal, the trees aim at
        # the goal roots' states instead (every joint, both arms)
        self.point = (None if len(self.spec.leaves) > 1 else self.spec.end_effector)
        self.position_tolerance = self.spec.position_tolerance

    def report(self, state: np.ndarray) -> GoalReport:
        return goal_report(self.scenario, state)

    def hits(self, traj: np.ndarray, radius: float) -> tuple[int, int] | None:
        """First (candidate, step) of forward trajectories (B, S, 2(n+1)) within
        ``radius`` of the goal position (m, or rad for joint goals)."""
        inside = position_error(self.scenario, traj) <= radius
        if not inside.any():
            return None
        first = np.where(inside.any(axis=1), inside.argmax(axis=1), inside.shape[1])
        b = int(np.argmin(first))
        return b, int(first[b])

    def residual(self, X: np.ndarray, rate_weight: float) -> np.ndarray:
        """Goal conditions of states X (B, 2(n+1)) as residuals scaled by their bounds.

        Columns: the position error over its tolerance (end-effector x, y [m / m] or the
        joint errors [rad / rad]); the rates over ``max_rate`` (goals at rest) or, for
        fly-through goals, weighted by ``rate_weight`` [s] over the tolerance (of the
        torques that reach the goal, slower arrivals win); the wrapped base attitude error
        over its tolerance when one is asked.  A condition holds when its part is <= 1."""
        g, n1 = self.spec, self.n1
        parts = self._configuration_parts(X[:, :n1])
        rates = (X[:, n1:] / g.max_rate if g.max_rate is not None
                 else rate_weight * X[:, n1:] / g.position_tolerance)
        return np.hstack([parts[0], rates, *parts[1:]])

    def configuration_residual(self, Q: np.ndarray) -> np.ndarray:
        """The position error of configurations Q (B, n+1) over its tolerance
        (end-effector x, y [m / m] or the joint errors [rad / rad]) and, when one is
        asked, the wrapped base attitude error over its tolerance: (B, M)."""
        return np.hstack(self._configuration_parts(Q))

    def _configuration_parts(self, Q: np.ndarray) -> list[np.ndarray]:
        g = self.spec
        if g.points is not None:  # a tree: every named leaf's (x, y)
            err = leaf_errors(self.scenario, Q).reshape(len(Q), -1) / g.tolerance
        elif g.end_effector is not None:
            err = (end_effector(self.dem, Q) - g.end_effector) / g.tolerance
        else:
            err = Q - g.q
            err[:, 0] = wrap_angle(err[:, 0])
            err = err / g.q_tolerance
        parts = [err]
        if g.base_attitude is not None:
            parts.append(wrap_angle(Q[:, :1] - g.base_attitude) / g.attitude_tolerance)
        return parts

    def residual_ok(self, r: np.ndarray, margin: float = 0.5) -> bool:
        """Every goal condition of a scaled residual row holds within ``margin``."""
        g, n1 = self.spec, self.n1
        m = 2 if g.end_effector is not None else n1
        if g.points is not None:  # a tree: (x, y) per named leaf
            m = 2 * len(g.leaves)
            pos = float(np.hypot(r[0:m:2], r[1:m:2]).max())
        else:
            pos = float(np.hypot(*r[:2])) if m == 2 else float(np.abs(r[:m]).max())
        ok = pos <= margin
        if g.max_rate is not None:
            ok &= float(np.abs(r[m:m + n1]).max()) <= margin
        if g.base_attitude is not None:
            ok &= abs(float(r[-1])) <= margin
        return bool(ok)

    def roots(self, rng: np.random.Generator, count: int, accept,
              why: Callable[[np.ndarray], str] | None = None) -> np.ndarray:
        """Goal states at rest (count, 2(n+1)): IK solutions that ``accept`` (a validity
        checker) finds valid, or the goal configuration.

        With a ``base_attitude`` goal the IK draws the attitude within 0.8 of its
        tolerance (a q goal takes the asked attitude as its theta_1).  Raises
        :class:`InputError` naming the goal's field when there is none (``why`` says
        why a configuration is invalid; default :func:`~.checks.collision_report`)."""
        g, sc = self.spec, self.scenario
        zeros = np.zeros(self.n1)
        if g.q is not None:
            q = g.q.copy()
            if g.base_attitude is not None:
                q[0] = g.base_attitude
            if not accept.is_valid(q):
                why = why or (lambda x: collision_report(accept, x))
                raise InputError(f"goal configuration is invalid: {why(q)}",
                                 source=sc.source, field="goal.q")
            return np.concatenate([q, zeros])[None]
        att = (None if g.base_attitude is None
               else (g.base_attitude, 0.8 * g.attitude_tolerance))
        if att is None and sc.path_attitude is not None:  # the band: roots inside it
            lo, hi = sc.path_attitude
            att = (0.5 * (lo + hi), 0.4 * (hi - lo))
        try:
            if g.points is not None:
                qs = tree_goal_roots(sc, rng, count, accept, att)
            else:
                qs = solve_ik(sc.model, self.dem, g.end_effector, rng, count=count,
                              accept=accept.is_valid, base_attitude=att)
        except InputError as exc:
            fld = ("goal.end_effector" if att is None else "goal.base_attitude"
                   if g.base_attitude is not None else "path.base_attitude")
            raise InputError(str(exc) + ("" if att is None else
                                         f" with the base attitude {att[0]:g} +- "
                                         f"{att[1]:g} rad"),
                             source=sc.source, field=fld) from None
        return np.hstack([qs, np.zeros_like(qs)])
