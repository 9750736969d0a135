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

import numba
import numpy as np

from .dem import DEMParameters
from .dynamics import mass_matrix

__all__ = ["attitude_along", "attitude_gradient", "base_rate"]


@numba.njit(cache=True)
def _gradient_kernel(Qa, W, lc, m, I, out):  # pragma: no cover - compiled
    """-M_1a / M_11 per row of Qa (K, n): the first row of the DEM mass matrix from the
    CoM Jacobians, dc_i/dq_j = sum_{k=j}^{i-1} W_k e_k^perp + lc_i e_i^perp (j <= i)."""
    K, n = Qa.shape
    n1 = n + 1
    ex = np.empty(n1)
    ey = np.empty(n1)
    px = np.empty(n1 + 1)
    py = np.empty(n1 + 1)
    row = np.empty(n1)
    for r in range(K):
        phi = 0.0  # theta_1 = 0: M does not depend on the base attitude
        px[0] = 0.0
        py[0] = 0.0
        for k in range(n1):
            if k > 0:
                phi += Qa[r, k - 1]
            ex[k] = -np.sin(phi)
            ey[k] = np.cos(phi)
            px[k + 1] = px[k] + W[k] * ex[k]  # sum_{k' <= k} W e^perp
            py[k + 1] = py[k] + W[k] * ey[k]
        for j in range(n1):
            row[j] = 0.0
        for i in range(n1):
            jx = px[i] + lc[i] * ex[i]  # dc_i / dq_0
            jy = py[i] + lc[i] * ey[i]
            for j in range(i + 1):
                row[j] += m[i] * (jx * (jx - px[j]) + jy * (jy - py[j])) + I[i]
        for j in range(n):
            out[r, j] = -row[j + 1] / row[0]


def attitude_gradient(dem: DEMParameters, Qa: np.ndarray) -> np.ndarray:
    """d theta_1 / d q_a = -M_1a / M_11 at joint angles ``Qa`` (..., n) -> (..., n)
    (compiled; equal to the first row of :func:`ffplanner.dynamics.mass_matrix`)."""
    Qa = np.asarray(Qa, dtype=float)
    flat = np.ascontiguousarray(Qa.reshape(-1, Qa.shape[-1]))
    out = np.empty_like(flat)
    _gradient_kernel(flat, np.asarray(dem.W, float), np.asarray(dem.lc, float),
                     np.asarray(dem.mass, float), np.asarray(dem.inertia, float), out)
    return out.reshape(Qa.shape)


def attitude_along(dem: DEMParameters, theta1_0: float | np.ndarray, Qa: np.ndarray
                   ) -> np.ndarray:
    """Base attitude [rad] along joint paths ``Qa`` (..., N, n) under zero momentum.

    Trapezoidal quadrature of ``-(M_1a / M_11) . dq_a`` between the N samples (sample
    finely: the error is second order in the spacing); returns (..., N) attitudes
    starting at ``theta1_0``.
    """
    Qa = np.asarray(Qa, dtype=float)
    g = attitude_gradient(dem, Qa)  # (..., N, n)
    dQ = np.diff(Qa, axis=-2)
    inc = 0.5 * np.einsum("...j,...j->...", g[..., 1:, :] + g[..., :-1, :], dQ)
    th = np.concatenate([np.zeros(inc.shape[:-1] + (1,)), np.cumsum(inc, axis=-1)], axis=-1)
    return np.asarray(theta1_0, dtype=float)[..., None] + th


def base_rate(dem: DEMParameters, q: np.ndarray, dqa: np.ndarray) -> np.ndarray:
    """Base angular rate [rad/s] that keeps the momentum zero for joint rates ``dqa``."""
    M = mass_matrix(dem, q)
    return -np.einsum("...j,...j->...", M[..., 0, 1:], np.asarray(dqa, dtype=float)) / M[..., 0, 0]
