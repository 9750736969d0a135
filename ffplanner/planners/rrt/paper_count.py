"""The paper's own success criterion, counted beside ours (issue 22, item 8).

The paper (Sec. 5) counts a run as solved when Check Connection finds a pair of nodes of
the two trees with rho < delta: the halves are joined there.  Our planner re-simulates the
joined torques from the start and counts a plan only when that motion meets every goal
condition.  This module records, once per search, the paper's event — the first pair with
rho < delta — and the *state jump at the joint*: the difference between the forward node's
state (where the forward half's motion actually is) and the backward node's (where the
backward half's motion starts).  A real arm cannot jump: the joined plan is executable only
if the jump is zero, and its rate part is the error the re-simulated backward half starts
with (it drifts from the backward tree's motion and misses the goal).

``stats["paper_connection"]`` (in a :class:`~ffplanner.plans.plan.Plan`'s stats) holds:

* ``nodes``, ``iterations``: the search's counts when the pair was found (the paper's
  node count of a solved run);
* ``rho``: the pair's eq. 4-5 (or the planner's) metric distance;
* ``angle_jump_rad``: the largest |difference| of the joint angles, the base attitude
  included (wrapped to [-pi, pi)) [rad];
* ``rate_jump_rad_s``: the largest |difference| of the joint rates, the base's included
  [rad/s];
* ``ee_gap_m``: the end-effectors' distance [m];
* ``impulse_Nms``: the largest |generalised momentum change| ``|M(q) d(dq)|`` over the
  joints [N m s] that the jump in the rates would take at the forward node's pose
  (an impulsive torque; the passive base's row is what no actuator can provide).

With ``connect_ends_search`` the first such pair ends the search as the paper's does (a
plan only if the joined, re-simulated motion also verifies; otherwise the search fails
with the event recorded).
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.angles import wrap_angle
from ffplanner.core.dynamics import mass_matrix
from ffplanner.core.kinematics import end_effector

__all__ = ["SearchEnded", "joint_jump", "note_connection"]


class SearchEnded(Exception):
    """Raised inside a search to end it at the paper's connection (caught by ``solve``)."""


def joint_jump(dem, x_fwd: np.ndarray, x_bwd: np.ndarray) -> dict[str, float]:
    """The state jump from the forward node's state ``x_fwd`` to the backward node's
    ``x_bwd`` (both ``[q, dq]``, relative angles [rad] and rates [rad/s]): see the module
    docstring for the keys."""
    x_fwd, x_bwd = np.asarray(x_fwd, float), np.asarray(x_bwd, float)
    n1 = len(x_fwd) // 2
    dq = wrap_angle(x_bwd[:n1] - x_fwd[:n1])
    ddq = x_bwd[n1:] - x_fwd[n1:]
    M = mass_matrix(dem, x_fwd[:n1])
    impulse = np.array([sum(float(M[i, j]) * float(ddq[j]) for j in range(n1))
                        for i in range(n1)])  # (no numpy @: docs/determinism.md)
    gap = end_effector(dem, x_bwd[:n1]) - end_effector(dem, x_fwd[:n1])
    return {"angle_jump_rad": float(np.abs(dq).max()),
            "rate_jump_rad_s": float(np.abs(ddq).max()),
            "ee_gap_m": float(np.hypot(gap[0], gap[1])),
            "impulse_Nms": float(np.abs(impulse).max()),
            "base_impulse_Nms": float(abs(impulse[0]))}


def note_connection(stats: dict, dem, x_fwd: np.ndarray, x_bwd: np.ndarray,
                    rho: float) -> None:
    """Record the first pair with rho < delta (the paper's solved event) in ``stats``."""
    if "paper_connection" in stats:
        return
    stats["paper_connection"] = {"nodes": int(stats["nodes"]),
                                 "iterations": int(stats["iterations"]), "rho": float(rho),
                                 **joint_jump(dem, x_fwd, x_bwd)}
