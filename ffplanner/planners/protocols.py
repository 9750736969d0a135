"""The protocols of the planner's parts (as OMPL's): what a state propagator, a validity
checker, a metric, a target sampler and a goal region must offer.

The defaults and the assembly of a planner's parts are :mod:`ffplanner.planners.parts`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - types only
    from ffplanner.problem.conditions import GoalReport

__all__ = ["StatePropagator", "ValidityChecker", "DistanceMetric", "TargetSampler",
           "GoalRegion", "PointTarget"]


class PointTarget:
    """An end-effector point [m, inertial frame] to aim at (end-effector distance)."""

    __slots__ = ("point",)

    def __init__(self, point: np.ndarray):
        self.point = np.asarray(point, dtype=float)


@runtime_checkable
class StatePropagator(Protocol):
    """Model Integration: DEM states [q, dq] under constant actuated torques [N m]."""

    #: integration steps taken so far (rows x steps of every call): the unit of work
    steps_propagated: int

    def propagate(self, x0: np.ndarray, taus: np.ndarray, steps: int,
                  dt: float | None = None) -> np.ndarray:
        """States after every step, (B, steps, 2(n+1)), for torque rows ``taus`` (B, n)
        from ``x0`` (one state or one per row); ``dt`` [s] < 0 integrates backward."""
        ...


@runtime_checkable
class ValidityChecker(Protocol):
    """Build SM + Collision Detection: joint limits, obstacles and self-collision of
    configurations q (relative DEM angles [rad]).

    Besides the methods, the reports and the clearance certificate read ``model`` (the
    :class:`~ffplanner.model.loading.ArmModel`), ``dem``, ``obstacles`` (convex polygons [m]) and
    ``self_pairs`` (the body index pairs checked for self-collision)."""

    def valid(self, Q: np.ndarray) -> np.ndarray:
        """(..., n+1) configurations -> (...) booleans."""
        ...

    def valid_paths(self, Q: np.ndarray) -> np.ndarray:
        """(B, S, n+1) -> (B,): True where every step of row b is valid."""
        ...

    def is_valid(self, q: np.ndarray) -> bool:
        ...

    def body_polygons(self, q: np.ndarray) -> list[np.ndarray]:
        """The SM bodies' polygons [m, inertial frame] at ``q`` (for reports and plots)."""
        ...


@runtime_checkable
class DistanceMetric(Protocol):
    """rho between tree nodes and a target, evaluated on per-node feature rows."""

    def features(self, states: np.ndarray, taus: np.ndarray) -> np.ndarray:
        """(..., F) features of states (..., 2(n+1)) with torques (..., n)."""
        ...

    def distance(self, feats: np.ndarray, target: np.ndarray) -> np.ndarray:
        """rho of every row of ``feats`` (N, F) to ``target`` (F,)."""
        ...


@runtime_checkable
class TargetSampler(Protocol):
    """Random Sampler: a target to grow towards, a :class:`PointTarget` (end-effector
    point) or a state [q, dq] (the planner adds a random torque for its features)."""

    def sample(self, rng: np.random.Generator) -> PointTarget | np.ndarray:
        ...


@runtime_checkable
class GoalRegion(Protocol):
    """The goal: a position condition (end-effector point or configuration) and, when
    asked, rest (every rate below ``max_rate``) and a base attitude."""

    #: the goal asks to arrive at rest
    at_rest: bool
    #: the goal point [m] of end-effector goals, None for configuration goals
    point: np.ndarray | None
    #: the tolerance of the position condition [m, or rad for configuration goals]
    position_tolerance: float
    #: the goal's specification (:class:`~ffplanner.problem.scenario.GoalSpec`): what the
    #: arrival steering seeds its final angles and its rate target from
    spec: Any

    def report(self, state: np.ndarray) -> GoalReport:
        """Every goal condition at ``state``, met or missed by how much."""
        ...

    def hits(self, traj: np.ndarray, radius: float) -> tuple[int, int] | None:
        """First (row, step) of trajectories (B, S, 2(n+1)) within ``radius`` of the
        goal position, or None."""
        ...

    def configuration_residual(self, Q: np.ndarray) -> np.ndarray:
        """The position condition and (when asked) the base attitude of configurations
        (B, n+1) as residuals scaled by their tolerances (B, M)."""
        ...

    def residual(self, X: np.ndarray, rate_weight: float) -> np.ndarray:
        """Goal conditions of states (B, 2(n+1)) as residuals scaled by their bounds
        (a condition holds when its part is <= 1)."""
        ...

    def residual_ok(self, r: np.ndarray, margin: float = 0.5) -> bool:
        """Every condition of one scaled residual row holds within ``margin``."""
        ...

    def roots(self, rng: np.random.Generator, count: int,
              accept: ValidityChecker) -> np.ndarray:
        """Goal states at rest (count, 2(n+1)) that ``accept`` finds valid."""
        ...
