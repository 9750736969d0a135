"""Whether a direct swing from a rest state meets the goal (the reorientation's trigger,
:mod:`.reorienting`, and the goal test of its tree, :mod:`.loop_tree`)."""

from __future__ import annotations

import numpy as np

from ffplanner.planners.rrt.arrive import ArrivalSteer

__all__ = ["direct_swing"]


def direct_swing(arrival: ArrivalSteer, x0: np.ndarray) -> str:
    """Whether a direct (bent) swing from rest state ``x0`` meets the goal's position and
    attitude conditions within the joint limits: the arrival's shape solve
    (:meth:`~.arrive.ArrivalSteer.shape`, smallest bend, shortest time) from each of its
    initial final angles.  ``"valid"`` when one such path's poses are valid in the
    planner's world, ``"collides"`` when all collide, ``"no shape"`` when none meets the
    goal.  Reads nothing random and changes no counter."""
    w0 = np.zeros(arrival.n)
    T = arrival.opts.arrive_min_time
    shaped = [z for z in (arrival.shape(x0, T, w0, guess) for guess in
                          arrival._initial_ends(x0)) if z is not None]
    if not shaped:
        return "no shape"
    if any(arrival._poses_valid(x0, T, a1, w) for a1, w in shaped):
        return "valid"
    return "collides"
