"""The tracking funnel: how far a closed-loop execution strays from the nominal plan.

A trial (:class:`~.simulate.Trial`) flies the plan on a perturbed robot; its bodies are
placed by the perturbed model in the real robot's frame (origin at its true CoM), the
plan's by the nominal model in the world frame.  Both are known on the same simulation
grid (the trial's state ``j`` and the reference's ``ref.x[j]``), so the *body deviation*
at step ``j`` is the largest distance [m] between a body vertex of the trial (brought
back to the world frame: minus the trial's world offset) and the same vertex of the plan.

For a rigid body the displacement ``|R p + t - p|`` of a point ``p`` is convex in ``p``,
so its largest value over a convex polygon is at a vertex: the body deviation bounds the
displacement of every point of every body.  The distance of a body to a fixed obstacle
is 1-Lipschitz in the body's displacement (Hausdorff), so a trial's clearance to the
obstacles is at least the plan's minus its body deviation; a self pair's (two moving
bodies) at least the plan's minus twice it.  That is what the planner's default
``clearance`` margin is sized by (docs/options.md).
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.core.kinematics import sm_body_polygons
from ffplanner.tracking.reference import Reference
from ffplanner.tracking.schedule import pair_table
from ffplanner.tracking.simulate import Trial

__all__ = ["body_deviation", "max_body_deviation", "clearance_loss", "NEAR"]

#: pairs closer than this in the plan [m] are where a clearance loss is measured
NEAR = 0.05


def body_deviation(reference: Reference, trial: Trial) -> np.ndarray:
    """Per simulation step up to the trial's judgement, the largest vertex distance [m]
    between the trial's bodies (world frame) and the plan's: shape (judged_step + 1,)."""
    n1 = reference.scenario.model.n_bodies
    J = trial.judged_step + 1
    nominal = sm_body_polygons(reference.scenario.model, reference.scenario.dem,
                               reference.x[:J, :n1])
    real = sm_body_polygons(trial.scenario.model, trial.scenario.dem,
                            trial.trajectory[:J, :n1])
    out = np.zeros(J)
    for a, b in zip(nominal, real):  # (J, V, 2) per body
        d = np.hypot(*(b - trial.offset - a).transpose(2, 0, 1)).max(axis=1)
        out = np.maximum(out, d)
    return out


def max_body_deviation(reference: Reference, trial: Trial) -> float:
    """The trial's largest body deviation [m] over the whole execution (settle included)."""
    return float(body_deviation(reference, trial).max())


def clearance_loss(reference: Reference, trial: Trial, near: float = NEAR
                   ) -> dict[str, float]:
    """The largest loss of distance [m] of a checked pair between the plan and the trial,
    over the simulation steps up to the judgement where the plan's pair is closer than
    ``near`` [m]: ``max (d_plan - d_trial)``, for the body-obstacle pairs (``"obstacles"``)
    and the non-adjacent body pairs (``"self"``); -inf where no pair comes that close.  A
    margin larger than this keeps the trial clear wherever the plan came near
    (the SAT world's geometry, signed distances)."""
    n1 = reference.scenario.model.n_bodies
    J = trial.judged_step + 1
    cutoff = 2.0 * near
    d_plan = pair_table(reference.scenario, reference.x[:J, :n1], cutoff)
    d_real = pair_table(trial.scenario, trial.trajectory[:J, :n1], cutoff)
    n_obs = n1 * len(reference.scenario.obstacle_polygons)
    out = {}
    for name, cols in (("obstacles", slice(0, n_obs)), ("self", slice(n_obs, None))):
        dp, dr = d_plan[:, cols], d_real[:, cols]
        close = dp < near
        out[name] = float((dp - dr)[close].max()) if close.any() else -math.inf
    return out
