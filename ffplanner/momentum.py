"""Zero angular momentum: the base attitude as a function of the joint path.

The first row of the DEM's ``M(q) dq`` is the system's angular momentum about its CoM
(joint 1 turns the whole chain about the fixed CoM).  Starting at rest with no external
torque it stays zero, so

    d theta_1 = -(M_1a(q_a) / M_11(q_a)) . d q_a

and the attitude reached depends on the *shape* of the joint path only, not on its timing
(``M`` does not depend on ``theta_1``).  This is what a fixed-base plan ignores: the same
joint path executed on the free-floating arm turns the base by this integral.
Angles: ``theta_1`` absolute (the base attitude), ``q_a`` relative joint angles [rad].
"""

from __future__ import annotations

import numpy as np

from .dem import DEMParameters
from .dynamics import mass_matrix

__all__ = ["attitude_along", "base_rate"]


def attitude_along(dem: DEMParameters, theta1_0: float | np.ndarray, Qa: np.ndarray
                   ) -> np.ndarray:
    """Base attitude [rad] along joint paths ``Qa`` (..., N, n) under zero momentum.

    Trapezoidal quadrature of ``-(M_1a / M_11) . dq_a`` between the N samples (sample
    finely: the error is second order in the spacing); returns (..., N) attitudes
    starting at ``theta1_0``.
    """
    Qa = np.asarray(Qa, dtype=float)
    q = np.concatenate([np.zeros(Qa.shape[:-1] + (1,)), Qa], axis=-1)
    M = mass_matrix(dem, q)
    g = -M[..., 0, 1:] / M[..., 0, :1]  # (..., N, n): d theta_1 / d q_a
    dQ = np.diff(Qa, axis=-2)
    inc = 0.5 * np.einsum("...j,...j->...", g[..., 1:, :] + g[..., :-1, :], dQ)
    th = np.concatenate([np.zeros(inc.shape[:-1] + (1,)), np.cumsum(inc, axis=-1)], axis=-1)
    return np.asarray(theta1_0, dtype=float)[..., None] + th


def base_rate(dem: DEMParameters, q: np.ndarray, dqa: np.ndarray) -> np.ndarray:
    """Base angular rate [rad/s] that keeps the momentum zero for joint rates ``dqa``."""
    M = mass_matrix(dem, q)
    return -np.einsum("...j,...j->...", M[..., 0, 1:], np.asarray(dqa, dtype=float)) / M[..., 0, 0]
