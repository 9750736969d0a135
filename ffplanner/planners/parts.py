"""The planner's parts, with names (as OMPL's): small protocols and their defaults.

A :class:`~ffplanner.planners.rrt.kinodynamic.KinodynamicRRT` is assembled from

* a **state propagator** (:class:`StatePropagator`: states under constant torques; the
  default is the compiled DEM integrator :class:`~ffplanner.core.integrators.BatchPropagator`),
* a **validity checker** for planning and one for the reported checks
  (:class:`ValidityChecker`: the SAT world :class:`~ffplanner.collision.world.SATWorld`
  by default; :class:`~ffplanner.collision.coal_world.CoalWorld` and
  :class:`~ffplanner.collision.coal_world.PinocchioCollisionWorld` fit the same protocol),
* a **metric** (:class:`DistanceMetric`: :class:`~ffplanner.planners.rrt.metric.Metric`),
* a **sampler** (:class:`TargetSampler`: :mod:`ffplanner.planners.rrt.samplers`),
* a **goal** (:class:`GoalRegion`: :class:`~ffplanner.problem.goal.ScenarioGoal`, built
  from the scenario's end-effector or configuration, rest and attitude conditions).

:func:`default_parts` builds the defaults from a scenario and the options; pass a
:class:`PlannerParts` with any part replaced (``dataclasses.replace``) to
:func:`ffplanner.planners.rrt.plan` or the planner to swap one without monkeypatching.  The
re-simulation of candidate plans (:func:`ffplanner.plans.checks.resimulate`) uses the
same propagator's integrator settings and the same validity checker and goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ffplanner.planners.protocols import (
    DistanceMetric,
    GoalRegion,
    PointTarget,
    StatePropagator,
    TargetSampler,
    ValidityChecker,
)

if TYPE_CHECKING:  # pragma: no cover - types only
    from ffplanner.problem.options import PlannerOptions
    from ffplanner.problem.scenario import Scenario

__all__ = ["StatePropagator", "ValidityChecker", "DistanceMetric", "TargetSampler",
           "GoalRegion", "PointTarget", "PlannerParts", "default_parts", "make_validity"]




@dataclass(frozen=True)
class PlannerParts:
    """The parts one planning problem is assembled from (see the module docstring).

    ``validity`` checks plans (obstacles grown by the ``clearance`` option, and
    non-adjacent bodies kept that far apart),
    ``true_validity`` the reported checks and the DOP853 verification (the true
    obstacles; the same object when ``clearance`` is 0).
    """

    propagator: StatePropagator
    validity: ValidityChecker
    true_validity: ValidityChecker
    metric: DistanceMetric
    sampler: TargetSampler
    goal: GoalRegion


def make_validity(name: str, scenario: Scenario, obstacles: list[np.ndarray],
                  self_margin: float = 0.0, limit_margin: float = 0.0) -> ValidityChecker:
    """A validity checker by name: ``"sat"`` (the paper's SAT, compiled), ``"coal"``
    (Coal's GJK on the same prisms) or ``"pinocchio"`` (Coal through Pinocchio's
    geometry model of the URDF).  ``self_margin`` [m]: non-adjacent bodies must stay this
    far apart, ``limit_margin`` [rad]: the joints this far inside their limits (``"sat"``
    only; the other two check touching and the limits, and the verification's clearance
    certificate still holds every plan to the clearance margin)."""
    if name == "sat":
        from ffplanner.collision.tree_world import make_sat_world

        return make_sat_world(scenario.model, scenario.dem, obstacles, self_margin=self_margin,
                              limit_margin=limit_margin)
    if name == "coal":
        from ffplanner.collision.coal_world import CoalWorld

        return CoalWorld(scenario.model, scenario.dem, obstacles)
    if name == "pinocchio":
        from ffplanner.collision.coal_world import PinocchioCollisionWorld

        return PinocchioCollisionWorld(scenario.model, scenario.dem, obstacles)
    from ffplanner.problem.options import VALIDITY_CHECKERS

    raise ValueError(f"unknown validity checker {name!r} (known: {VALIDITY_CHECKERS})")


def planning_worlds(scenario: Scenario, clearance: float, validity: str = "sat",
                    limit_margin: float = 0.0) -> tuple[ValidityChecker, ValidityChecker]:
    """The two validity checkers of a margin ``clearance`` [m]: the one plans are checked
    in (the obstacles grown by it, :func:`~ffplanner.collision.world.inflate_polygon`, and
    the arm's non-adjacent bodies kept that far apart; the joints ``limit_margin`` [rad]
    inside their limits) and the true one (the scenario's obstacles, touching the only
    collision; the same object when both margins are 0)."""
    from ffplanner.collision.world import inflate_polygon

    grown = [inflate_polygon(o, clearance) for o in scenario.obstacle_polygons]
    world = make_validity(validity, scenario, grown, self_margin=clearance,
                          limit_margin=limit_margin)
    true_world = (world if clearance == 0 and limit_margin == 0 else
                  make_validity(validity, scenario, list(scenario.obstacle_polygons)))
    return world, true_world


def default_parts(scenario: Scenario, options: PlannerOptions) -> PlannerParts:
    """The default parts of ``scenario`` under ``options``: the DEM integrator of
    ``options.integrator`` at ``options.dt``, the ``options.validity`` checker with the obstacles
    grown by ``options.clearance`` and the arm's non-adjacent bodies kept that far apart
    (and one for the true obstacles), the metric of
    ``options.metric``, the sampler of ``options.sampling`` and the scenario's goal."""
    from ffplanner.core.integrators import BatchPropagator
    from ffplanner.planners.rrt.metric import make_metric
    from ffplanner.planners.rrt.samplers import make_sampler
    from ffplanner.problem.goal import ScenarioGoal

    world, true_world = planning_worlds(scenario, options.clearance, options.validity,
                                        options.limit_margin)
    if scenario.path_attitude is not None:  # path: {base_attitude: [lo, hi]}
        from ffplanner.plans.band import BandWorld

        world = BandWorld(world, scenario.path_attitude)
        true_world = BandWorld(true_world, scenario.path_attitude, margin=0.0)
    return PlannerParts(
        propagator=BatchPropagator(scenario.dem, dt=options.dt, method=options.integrator),
        validity=world, true_validity=true_world,
        metric=make_metric(options.metric, scenario.dem, options.velocity_weight,
                           options.attitude_weight),
        sampler=make_sampler(options.sampling, scenario, world, options.sample_speed),
        goal=ScenarioGoal(scenario))
