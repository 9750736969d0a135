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

from ffplanner.core.kincore import cos_sin_relative, dem_com_positions, dem_joints
from ffplanner.core.tree_momentum import running_trapezoid
from ffplanner.core.treekin import tree_attitude_along, tree_attitude_gradient
from ffplanner.model.dem import DEMParameters
from ffplanner.model.treedem import TreeDEM

__all__ = ["attitude_along", "attitude_gradient", "base_rate"]


@numba.njit(cache=True)
def _gradient_kernel(Qa, W, lc, m, I, out):  # pragma: no cover - compiled
    """-M_1a / M_11 per row of Qa (K, n).  The first row of the DEM mass matrix is the
    angular momentum about the CoM per unit joint rate: CoM i moves with joint j by
    ``d c_i / d q_j = perp(c_i - p_j)`` (j <= i; joint 1 at the origin turns the whole
    chain, ``perp(c_i)``), so ``M_1j = sum_{i >= j} m_i c_i . (c_i - p_j) + I_i``, with the
    CoMs ``c_i`` and joints ``p_j`` of :mod:`ffplanner.core.kincore`."""
    K, n = Qa.shape
    n1 = n + 1
    q = np.zeros(n1)  # theta_1 = 0: M does not depend on the base attitude
    c = np.empty(n1)
    s = np.empty(n1)
    cx = np.empty(n1)
    cy = np.empty(n1)
    px = np.zeros(n1 + 1)  # joint 1 (the origin) .. the end-effector
    py = np.zeros(n1 + 1)
    row = np.empty(n1)
    for r in range(K):
        q[1:] = Qa[r]
        cos_sin_relative(q, 0, c, s)
        dem_com_positions(W, lc, c, s, cx, cy)
        dem_joints(W, c, s, px[1:], py[1:])
        for j in range(n1):
            row[j] = 0.0
        for i in range(n1):
            for j in range(i + 1):
                row[j] += m[i] * (cx[i] * (cx[i] - px[j]) + cy[i] * (cy[i] - py[j])) + I[i]
        for j in range(n):
            out[r, j] = -row[j + 1] / row[0]


def attitude_gradient(dem: DEMParameters, Qa: np.ndarray) -> np.ndarray:
    """d theta_1 / d q_a = -M_1a / M_11 at joint angles ``Qa`` (..., n) -> (..., n)
    (compiled; equal to the first row of :func:`ffplanner.core.dynamics.mass_matrix`)."""
    if isinstance(dem, TreeDEM):
        return tree_attitude_gradient(dem, Qa)
    Qa = np.asarray(Qa, dtype=float)
    flat = np.ascontiguousarray(Qa.reshape(-1, Qa.shape[-1]))
    out = np.empty_like(flat)
    _gradient_kernel(flat, np.asarray(dem.W, float), np.asarray(dem.lc, float),
                     np.asarray(dem.mass, float), np.asarray(dem.inertia, float), out)
    return out.reshape(Qa.shape)


@numba.njit(cache=True)
def _along_kernel(Qa, W, lc, m, I, th0, out):  # pragma: no cover - compiled
    """:func:`attitude_along` for paths Qa (B, N, n) from attitudes th0 (B,) into out
    (B, N): the gradient of :func:`_gradient_kernel`, the trapezoid and the running sum in
    numpy's order (``0.5 * sum_j (g_k+1 + g_k)_j dQ_kj``, then the cumulative sum)."""
    B, N, n = Qa.shape
    g = np.empty((N, n))
    for b in range(B):
        _gradient_kernel(Qa[b], W, lc, m, I, g)
        running_trapezoid(g, Qa[b], th0[b], out[b])


def attitude_along(dem: DEMParameters, theta1_0: float | np.ndarray, Qa: np.ndarray
                   ) -> np.ndarray:
    """Base attitude [rad] along joint paths ``Qa`` (..., N, n) under zero momentum.

    Trapezoidal quadrature of ``-(M_1a / M_11) . dq_a`` between the N samples (sample
    finely: the error is second order in the spacing); returns (..., N) attitudes
    starting at ``theta1_0`` (one compiled call, for a chain or a tree).
    """
    Qa = np.asarray(Qa, dtype=float)
    if Qa.ndim >= 2 and Qa.shape[-2] > 0:
        lead, (N, n) = Qa.shape[:-2], Qa.shape[-2:]
        flat = np.ascontiguousarray(Qa.reshape((-1, N, n)))
        th0 = np.ascontiguousarray(np.broadcast_to(np.asarray(theta1_0, dtype=float),
                                                   lead).reshape(-1))
        if isinstance(dem, TreeDEM):
            return tree_attitude_along(dem, th0, flat).reshape(lead + (N,))
        out = np.empty(flat.shape[:2])
        _along_kernel(flat, np.asarray(dem.W, float), np.asarray(dem.lc, float),
                      np.asarray(dem.mass, float), np.asarray(dem.inertia, float), th0, out)
        return out.reshape(lead + (N,))
    g = attitude_gradient(dem, Qa)  # (..., N, n)
    dQ = np.diff(Qa, axis=-2)
    inc = 0.5 * np.einsum("...j,...j->...", g[..., 1:, :] + g[..., :-1, :], dQ)
    th = np.concatenate([np.zeros(inc.shape[:-1] + (1,)), np.cumsum(inc, axis=-1)], axis=-1)
    return np.asarray(theta1_0, dtype=float)[..., None] + th


def base_rate(dem: DEMParameters, q: np.ndarray, dqa: np.ndarray) -> np.ndarray:
    """Base angular rate [rad/s] that keeps the momentum zero for joint rates ``dqa``:
    the connection (:func:`attitude_gradient`, the mass matrix's first row) times ``dqa``."""
    g = attitude_gradient(dem, np.asarray(q, dtype=float)[..., 1:])
    return np.einsum("...j,...j->...", g, np.asarray(dqa, dtype=float))
