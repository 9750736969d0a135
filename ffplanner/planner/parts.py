"""The planner's parts, with names (as OMPL's): small protocols and their defaults.

A :class:`~ffplanner.planner.rrt.KinodynamicRRT` is assembled from

* a **state propagator** (:class:`StatePropagator`: states under constant torques; the
  default is the compiled DEM integrator :class:`~ffplanner.integrators.BatchPropagator`),
* a **validity checker** for planning and one for the reported checks
  (:class:`ValidityChecker`: the SAT world :class:`~ffplanner.collision.world.SATWorld`
  by default; :class:`~ffplanner.collision.coal_world.CoalWorld` and
  :class:`~ffplanner.collision.coal_world.PinocchioCollisionWorld` fit the same protocol),
* a **metric** (:class:`DistanceMetric`: :class:`~ffplanner.planner.metric.Metric`),
* a **sampler** (:class:`TargetSampler`: :mod:`ffplanner.planner.samplers`),
* a **goal** (:class:`GoalRegion`: :class:`~ffplanner.planner.goal.ScenarioGoal`, built
  from the scenario's end-effector or configuration, rest and attitude conditions).

:func:`default_parts` builds the defaults from a scenario and the options; pass a
:class:`PlannerParts` with any part replaced (``dataclasses.replace``) to
:func:`ffplanner.planner.plan` or the planner to swap one without monkeypatching.  The
re-simulation of candidate plans (:func:`ffplanner.planner.checks.resimulate`) uses the
same propagator's integrator settings and the same validity checker and goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - types only
    from ..scenario import Scenario
    from .checks import GoalReport
    from .options import PlannerOptions

__all__ = ["StatePropagator", "ValidityChecker", "DistanceMetric", "TargetSampler",
           "GoalRegion", "PointTarget", "PlannerParts", "default_parts", "make_validity"]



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
    :class:`~ffplanner.model.ArmModel`), ``dem``, ``obstacles`` (convex polygons [m]) and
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

    def report(self, state: np.ndarray) -> GoalReport:
        """Every goal condition at ``state``, met or missed by how much."""
        ...

    def hits(self, traj: np.ndarray, radius: float) -> tuple[int, int] | None:
        """First (row, step) of trajectories (B, S, 2(n+1)) within ``radius`` of the
        goal position, or None."""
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


@dataclass(frozen=True)
class PlannerParts:
    """The parts one planning problem is assembled from (see the module docstring).

    ``validity`` checks plans (obstacles grown by the ``clearance`` option),
    ``true_validity`` the reported checks and the DOP853 verification (the true
    obstacles; the same object when ``clearance`` is 0).
    """

    propagator: StatePropagator
    validity: ValidityChecker
    true_validity: ValidityChecker
    metric: DistanceMetric
    sampler: TargetSampler
    goal: GoalRegion


def make_validity(name: str, scenario: Scenario, obstacles: list[np.ndarray]
                  ) -> ValidityChecker:
    """A validity checker by name: ``"sat"`` (the paper's SAT, compiled), ``"coal"``
    (Coal's GJK on the same prisms) or ``"pinocchio"`` (Coal through Pinocchio's
    geometry model of the URDF)."""
    if name == "sat":
        from ..collision.tree_world import make_sat_world

        return make_sat_world(scenario.model, scenario.dem, obstacles)
    if name == "coal":
        from ..collision.coal_world import CoalWorld

        return CoalWorld(scenario.model, scenario.dem, obstacles)
    if name == "pinocchio":
        from ..collision.coal_world import PinocchioCollisionWorld

        return PinocchioCollisionWorld(scenario.model, scenario.dem, obstacles)
    from .options import VALIDITY_CHECKERS

    raise ValueError(f"unknown validity checker {name!r} (known: {VALIDITY_CHECKERS})")


def default_parts(scenario: Scenario, options: PlannerOptions) -> PlannerParts:
    """The default parts of ``scenario`` under ``options``: the DEM integrator of
    ``options.integrator`` at ``options.dt``, the ``options.validity`` checker with the obstacles
    grown by ``options.clearance`` (and one for the true obstacles), the metric of
    ``options.metric``, the sampler of ``options.sampling`` and the scenario's goal."""
    from ..collision.world import inflate_polygon
    from ..integrators import BatchPropagator
    from .goal import ScenarioGoal
    from .metric import make_metric
    from .samplers import make_sampler

    grown = [inflate_polygon(o, options.clearance) for o in scenario.obstacle_polygons]
    world = make_validity(options.validity, scenario, grown)
    true_world = (world if options.clearance == 0 else
                  make_validity(options.validity, scenario, list(scenario.obstacle_polygons)))
    if scenario.path_attitude is not None:  # path: {base_attitude: [lo, hi]}
        from .band import BandWorld

        world = BandWorld(world, scenario.path_attitude)
        true_world = BandWorld(true_world, scenario.path_attitude, margin=0.0)
    return PlannerParts(
        propagator=BatchPropagator(scenario.dem, dt=options.dt, method=options.integrator),
        validity=world, true_validity=true_world,
        metric=make_metric(options.metric, scenario.dem, options.velocity_weight,
                           options.attitude_weight),
        sampler=make_sampler(options.sampling, scenario, world, options.sample_speed),
        goal=ScenarioGoal(scenario))
