"""Turning stations: joint configurations where the base can be turned clear of the
obstacles by small loops (issue 20).

Among boxes near the centre of mass, the wide fast loops of :mod:`.reorient` sweep the
arm (and the base, whose corners move round the CoM as it turns) through the obstacles:
within one turn the base attitude swings far beyond the net turn, and the joints go far
from where the motion is known to be clear.  A small loop stays near its entry joints and
its attitude swings little, so it turns the base about where a pure turn of the base
would: a **station** ``a_m`` [rad] is a joint configuration such that

1. the straight joint line from the stop point ``a_s`` to ``a_m`` is valid (the base
   turning along it by the connection's path integral),
2. the base turned at ``a_m`` from where that line leaves it by the angle still needed
   (short way or long way round, widened by ``_PAD`` at both ends) is valid at every
   attitude of the turn, the joints held at ``a_m`` and at ``_REACH`` from it along
   each joint axis (:func:`.loop_roots.sweep_clear`), and
3. the straight line from ``a_m`` on to the goal joints, ending at the goal attitude, is
   valid.

:func:`turning_stations` returns the stations of a grid over the joint box (random
points of a fixed stream for more than three joints), best first by the turn needed over
the curvature there (about the number of turns of a loop of a given size).  The
reorientation then sizes small loops round them (:func:`station_loops`);
its own check of every pose decides.
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.core.angles import wrap_angle
from ffplanner.core.curvature import curvature
from ffplanner.core.momentum import attitude_along
from ffplanner.planners.rrt.loop_roots import sweep_clear

__all__ = ["turning_stations", "station_grid", "station_loops"]

_LINE = np.linspace(0.0, 1.0, 33)[:, None, None]
_KEEP = 6  # stations kept per goal configuration
_GRID = 9  # grid points per joint (two or three joints)
_PAD = 0.3  # rad: attitude swing allowed for within a loop's turn
_REACH = 0.4  # rad: joint offsets of a station's loops checked in its sweep


def station_grid(lo: np.ndarray, hi: np.ndarray, margin: float = 0.4) -> np.ndarray:
    """Candidate stations [rad] (M, n): a grid of ``_GRID`` points per joint inside the
    joint limits less ``margin`` (up to three joints), else 200 points of a fixed
    stream (seed 0)."""
    lo, hi = lo + margin, hi - margin
    n = len(lo)
    if n <= 3:
        axes = [np.linspace(lo[k], hi[k], _GRID) for k in range(n)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, n)
    return np.random.default_rng(0).uniform(lo, hi, (200, n))


def turning_stations(reo, theta_s: float, a_s: np.ndarray, root: np.ndarray,
                     keep: int = _KEEP) -> list[tuple[np.ndarray, float]]:
    """The best ``keep`` stations (see the module docstring) for turning the base from
    rest at ``(theta_s, a_s)`` [rad] to the goal configuration ``root`` (theta*, a*):
    (joints a_m [rad], turn needed there [rad, signed]), best first.  ``reo`` is the
    :class:`~.reorient.ReorientSteer` (its model, limits and planner's world)."""
    dem, world, n = reo.dem, reo.world, reo.n
    th_goal, a_goal = float(root[0]), np.asarray(root[1:n + 1], dtype=float)
    M = station_grid(reo.lo, reo.hi)
    P1 = a_s[None, None, :] + _LINE * (M - a_s)[None, :, :]          # (33, M, n)
    P2 = M[None, :, :] + _LINE * (a_goal - M)[None, :, :]
    P1, P2 = np.swapaxes(P1, 0, 1), np.swapaxes(P2, 0, 1)             # (M, 33, n)
    th1 = attitude_along(dem, theta_s, P1)                             # (M, 33)
    rel2 = attitude_along(dem, 0.0, P2)
    th2 = th_goal - rel2[:, -1:] + rel2                                # ends at th_goal
    ok = world.valid(np.concatenate([th1[..., None], P1], -1)).all(-1)
    ok &= world.valid(np.concatenate([th2[..., None], P2], -1)).all(-1)
    need = wrap_angle(th2[:, 0] - th1[:, -1])
    F = np.abs(curvature(dem, M)).reshape(len(M), -1).max(-1)
    scored = []
    for i in np.flatnonzero(ok):
        for turn in (float(need[i]),
                     float(need[i]) - 2.0 * math.pi * math.copysign(1.0, float(need[i]))):
            if _sweep_clear_round(reo, float(th1[i, -1]), M[i], turn):
                scored.append((abs(turn) / max(float(F[i]), 0.05), int(i), turn))
                break
    scored.sort()
    return [(M[i], turn) for _, i, turn in scored[:keep]]


def _sweep_clear_round(reo, theta: float, a_m: np.ndarray, turn: float) -> bool:
    """:func:`.loop_roots.sweep_clear` of the turn ``turn`` [rad] from ``theta``, widened by
    ``_PAD`` rad at both ends (a loop's attitude swings within each turn), with the joints
    at ``a_m`` and at the ``_REACH`` rad offsets along each joint axis (where a loop round
    ``a_m`` takes them), clipped to the limits."""
    pad = math.copysign(_PAD, turn)
    offsets = np.vstack([np.zeros(reo.n), _REACH * np.eye(reo.n), -_REACH * np.eye(reo.n)])
    return all(sweep_clear(reo.world, theta - pad, np.clip(a_m + d, reo.lo, reo.hi),
                           turn + 2.0 * pad) for d in offsets)


def station_loops(reo, theta_s: float, a_s: np.ndarray, roots: np.ndarray, accept) -> list:
    """Small loops at turning stations for each goal configuration (rows of ``roots``),
    sized and accepted (``accept(spec, a_goal)``) by ``reo.choose_loop``, whose
    candidates are then the small circles round the stations only
    (``reo._stations``, read by its ``_candidates``); LoopSpecs, best first per root."""
    out: list = []
    for root in roots:
        found = turning_stations(reo, theta_s, a_s, root[:reo.n1])
        if not found:
            continue
        reo._stations = [a_m for a_m, _ in found]
        try:
            out += reo.choose_loop(theta_s, a_s, root[:reo.n1], accept)
        finally:
            reo._stations = None
    return out
