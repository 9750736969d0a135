"""Measures of a torque sequence, before and after a refinement (``stats.refine``).

Controls are piecewise-constant actuated torques ``tau`` [N m] held ``steps`` steps of
``dt`` [s]:

* effort ``sum_c |tau_c|^2 steps_c dt`` [N^2 m^2 s] (the integral of the squared torques);
* duration ``sum_c steps_c dt`` [s];
* largest torque jump ``max_c max_j |tau_{c+1, j} - tau_{c, j}|`` [N m] between consecutive
  controls (0 for fewer than two controls).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ffplanner.plans.plan import Control

__all__ = ["effort", "duration", "max_torque_jump", "torque_profile", "comparison"]


def _arrays(controls: Sequence[Control]) -> tuple[np.ndarray, np.ndarray]:
    taus = np.array([np.asarray(c.tau, dtype=float) for c in controls]).reshape(len(controls),
                                                                                  -1)
    steps = np.array([int(c.steps) for c in controls], dtype=float)
    return taus, steps


def effort(controls: Sequence[Control], dt: float) -> float:
    """Integral of |tau|^2 over the motion [N^2 m^2 s]."""
    if not controls:
        return 0.0
    taus, steps = _arrays(controls)
    return float(((taus**2).sum(axis=1) * steps).sum() * dt)


def duration(controls: Sequence[Control], dt: float) -> float:
    """Seconds of motion."""
    return float(sum(int(c.steps) for c in controls) * dt)


def max_torque_jump(controls: Sequence[Control]) -> float:
    """Largest change of any joint torque between consecutive controls [N m]."""
    taus = [np.asarray(c.tau, dtype=float) for c in controls if int(c.steps) > 0]
    if len(taus) < 2:
        return 0.0
    return float(np.abs(np.diff(np.array(taus), axis=0)).max())


def torque_profile(controls: Sequence[Control]) -> np.ndarray:
    """The torque of every integration step, shape (total steps, n) [N m]."""
    if not controls:
        return np.zeros((0, 0))
    taus, steps = _arrays(controls)
    return np.repeat(taus, steps.astype(int), axis=0)


def comparison(before: Sequence[Control], dt_before: float, after: Sequence[Control],
               dt_after: float) -> dict[str, Any]:
    """The before / after fields of ``stats.refine``."""
    return {
        "effort_before": effort(before, dt_before),
        "effort_after": effort(after, dt_after),
        "duration_before": duration(before, dt_before),
        "duration_after": duration(after, dt_after),
        "max_torque_jump_before": max_torque_jump(before),
        "max_torque_jump_after": max_torque_jump(after),
    }
