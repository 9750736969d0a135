"""Warm starts: a motion (torques and states) carried to another duration and grid.

A :class:`Guess` is piecewise-constant torques ``taus`` [N m] held ``step`` seconds each
and the DEM states ``[q, dq]`` at the multiples of ``step``.  :meth:`Guess.scaled` gives
it at another duration ``T`` on ``nodes`` equal steps, by **time scaling**: the same path
traversed ``s = T_src / T`` times faster,

    q_new(t) = q(s t),  dq_new(t) = s dq(s t),  u_new(t) = s^2 tau(s t).

For the DEM in zero gravity (``M(q) ddq + C(q, dq) dq = [0, u]``, C linear in dq) this
is an exact solution of the dynamics, the passive joint included; torques are clipped to
their limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Guess", "resample"]


def resample(profile: np.ndarray, step_src: float, duration: float, nodes: int,
             limits: np.ndarray) -> np.ndarray:
    """Time-scale a piecewise-constant torque profile (rows held ``step_src`` s) to
    ``duration`` and average it over ``nodes`` equal steps; torques scaled by
    ``(T_src / T)^2``, clipped to the limits [N m]."""
    profile = np.asarray(profile, dtype=float)
    T_src = len(profile) * step_src
    s = T_src / duration
    # integral of the source torque at the source times of the new step edges
    edges_src = np.linspace(0.0, T_src, nodes + 1)
    cum = np.vstack([np.zeros(profile.shape[1]), np.cumsum(profile * step_src, axis=0)])
    grid = np.arange(len(profile) + 1) * step_src
    integ = np.stack([np.interp(edges_src, grid, cum[:, j]) for j in range(profile.shape[1])],
                     axis=1)
    mean = np.diff(integ, axis=0) / (T_src / nodes)
    return np.clip(mean * s * s, -limits, limits)


@dataclass(frozen=True)
class Guess:
    """A motion to start from (see the module): ``taus`` (M, n), ``states`` (M + 1, nx)."""

    taus: np.ndarray
    states: np.ndarray
    step: float  # s

    @property
    def duration(self) -> float:
        return len(self.taus) * self.step

    def scaled(self, duration: float, nodes: int, limits: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
        """Controls (nodes, n) and states (nodes + 1, nx) at ``duration`` [s]."""
        us = resample(self.taus, self.step, duration, nodes, limits)
        s = self.duration / duration
        n1 = self.states.shape[1] // 2
        t_src = np.linspace(0.0, self.duration, nodes + 1)
        grid = np.arange(len(self.states)) * self.step
        xs = np.stack([np.interp(t_src, grid, self.states[:, i])
                       for i in range(self.states.shape[1])], axis=1)
        xs[:, n1:] *= s
        return us, xs
