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
        from ffplanner.collision.tree_world import make_sat_world

        return make_sat_world(scenario.model, scenario.dem, obstacles)
    if name == "coal":
        from ffplanner.collision.coal_world import CoalWorld

        return CoalWorld(scenario.model, scenario.dem, obstacles)
    if name == "pinocchio":
        from ffplanner.collision.coal_world import PinocchioCollisionWorld

        return PinocchioCollisionWorld(scenario.model, scenario.dem, obstacles)
    from ffplanner.problem.options import VALIDITY_CHECKERS

    raise ValueError(f"unknown validity checker {name!r} (known: {VALIDITY_CHECKERS})")


def default_parts(scenario: Scenario, options: PlannerOptions) -> PlannerParts:
    """The default parts of ``scenario`` under ``options``: the DEM integrator of
    ``options.integrator`` at ``options.dt``, the ``options.validity`` checker with the obstacles
    grown by ``options.clearance`` (and one for the true obstacles), the metric of
    ``options.metric``, the sampler of ``options.sampling`` and the scenario's goal."""
    from ffplanner.collision.world import inflate_polygon
    from ffplanner.core.integrators import BatchPropagator
    from ffplanner.planners.rrt.metric import make_metric
    from ffplanner.planners.rrt.samplers import make_sampler
    from ffplanner.problem.goal import ScenarioGoal

    grown = [inflate_polygon(o, options.clearance) for o in scenario.obstacle_polygons]
    world = make_validity(options.validity, scenario, grown)
    true_world = (world if options.clearance == 0 else
                  make_validity(options.validity, scenario, list(scenario.obstacle_polygons)))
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
