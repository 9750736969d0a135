"""A-priori enclosure of the DEM's motion over one sampling interval (validated-ODE style).

Everything here is in **absolute** coordinates: the body angles ``phi = cumsum(q)`` [rad]
and rates ``w = cumsum(dq)`` [rad/s] (``q`` the DEM's relative angles, ``q_1`` the base
attitude).  In these coordinates the DEM (a planar chain rooted at the system CoM, zero
gravity) has the equations of motion

    D(phi) dw/dt + h(phi, w) = Q,                                                  (E1)
    D_kl = mu_kl cos(phi_k - phi_l),   h_k = sum_l mu_kl sin(phi_k - phi_l) w_l^2,
    mu_kl = sum_{i >= max(k, l)} m'_i b_ik b_il + delta_kl I'_k,
    b_ik = W_k (k < i), lc_i (k = i), 0 (k > i),
    Q_k = tau_k - tau_{k+1}   (tau_1 = 0: the passive joint; tau_{n+2} = 0),

the Lagrange equations of ``T = 1/2 sum_kl mu_kl cos(phi_k - phi_l) w_k w_l``; it is
``M(q) ddq + C = tau`` of :mod:`ffplanner.core.dynamics` with ``phi = T q``, ``D = T^-T M T^-1``,
``h = T^-T C``, ``Q = T^-T tau`` (``T`` the lower-triangular matrix of ones; the tests
check the identity against the compiled dynamics).

Bounds used (``|.|`` componentwise, ``||.||`` Euclidean):

(B1) Schur: ``mu`` is positive definite and ``C(phi) = [cos(phi_k - phi_l)]`` is positive
     semidefinite with unit diagonal, so ``lambda_min(D(phi)) = lambda_min(mu o C) >=
     lambda_min(mu)`` for every ``phi`` (Schur's Hadamard-product inequality).
(B2) Weyl: for ``|phi - phi_k| <= rho``, ``|D_ij(phi) - D_ij(phi_k)| <= |mu_ij|
     min(2, rho_i + rho_j)`` (``i != j``; the diagonal is constant), so ``lambda_min(D(phi))
     >= lambda_min(D(phi_k)) - ||E||_F`` with ``E_ij`` that bound.
(B3) ``|h_i| <= sum_{l != i} |mu_il| min(1, |sin(phi_ki - phi_kl)| + rho_i + rho_l) wbar_l^2``
     for ``|phi - phi_k| <= rho``, ``|w| <= wbar`` (sin is 1-Lipschitz).
(B4) ``|dw/dt|_inf <= ||dw/dt|| <= || |Q| + hbar || / lambda_low`` by (E1).

The enclosure (the a-priori bound lemma of validated ODE solvers): let the true state at
``t_k`` be within ``eps_phi`` [rad] / ``eps_w`` [rad/s] of the sample ``(phi_k, w_k)``
(every component).  Suppose ``|w(t) - w(t_k)| <= r`` on ``[t_k, t_k + dt]``; then
``|w(t)| <= wbar = |w_k| + eps_w + r`` and ``|phi(t) - phi_k| <= rho = eps_phi + wbar dt``,
and (B1)-(B4) give ``|dw/dt| <= alpha(r)``.  If ``alpha(r) dt <= r`` the supposition holds:
let ``T*`` be the largest time up to which it holds; if ``T* < dt``, then
``|w(T*) - w(t_k)| <= alpha T* < alpha dt <= r`` and by continuity it holds beyond ``T*``,
a contradiction.  So ``|d^2 phi / dt^2| = |dw/dt| <= alpha(r)`` on the whole interval.
"""

from __future__ import annotations

import numpy as np

from ffplanner.model.dem import DEMParameters

__all__ = ["absolute_inertia", "absolute_dynamics", "generalized_forces", "accel_enclosure"]

#: relative safety factor on every computed eigenvalue / acceleration bound (floating point)
FLOAT_SAFETY = 1e-9


def absolute_inertia(dem: DEMParameters) -> np.ndarray:
    """The constant matrix ``mu`` (n+1, n+1) [kg m^2] of (E1): ``D(phi) = mu o C(phi)``."""
    W, lc, m = np.asarray(dem.W), np.asarray(dem.lc), np.asarray(dem.mass)
    n1 = len(W)
    b = np.tril(np.broadcast_to(W, (n1, n1)), k=-1) + np.diag(lc)  # b[i, k]
    return np.einsum("i,ik,il->kl", m, b, b) + np.diag(np.asarray(dem.inertia, dtype=float))


def absolute_dynamics(dem: DEMParameters, phi: np.ndarray, w: np.ndarray,
                      Q: np.ndarray) -> np.ndarray:
    """dw/dt [rad/s^2] from (E1) for one state (absolute angles, rates, forces Q [N m])."""
    mu = absolute_inertia(dem)
    d = np.subtract.outer(phi, phi)
    return np.linalg.solve(mu * np.cos(d), Q - (mu * np.sin(d)) @ (np.asarray(w) ** 2))


def generalized_forces(taus: np.ndarray) -> np.ndarray:
    """``Q`` of (E1) from the actuated torques (..., n) [N m]: shape (..., n+1)."""
    taus = np.asarray(taus, dtype=float)
    full = np.concatenate([np.zeros(taus.shape[:-1] + (1,)), taus], axis=-1)
    nxt = np.concatenate([taus, np.zeros(taus.shape[:-1] + (1,))], axis=-1)
    return full - nxt


def accel_enclosure(dem: DEMParameters, phi: np.ndarray, w: np.ndarray, Q_abs: np.ndarray,
                    dt: float, eps_phi: float, eps_w: float,
                    iterations: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Proven bound ``alpha`` [rad/s^2] on ``|d^2 phi_i/dt^2|`` over each interval.

    ``phi``, ``w`` (K, n+1): the samples at the start of each interval; ``Q_abs`` (K, n+1)
    a bound on ``|Q|`` held on it.  Returns ``(alpha, ok)``, shape (K,): where ``ok`` is
    False no radius ``r`` passed the test ``alpha(r) dt <= r`` (``alpha`` is then inf).
    """
    mu = absolute_inertia(dem)
    n1 = mu.shape[0]
    off = 1.0 - np.eye(n1)
    amu = np.abs(mu) * off
    tol = FLOAT_SAFETY * np.linalg.norm(mu)
    lam_global = np.linalg.eigvalsh(mu)[0] - tol  # (B1)
    d = phi[:, :, None] - phi[:, None, :]
    sin0 = np.abs(np.sin(d))
    lam_k = np.linalg.eigvalsh(mu * np.cos(d))[:, 0] - tol
    aw = np.abs(w) + eps_w

    def alpha_of(r: np.ndarray, idx: np.ndarray) -> np.ndarray:
        wbar = aw[idx] + r[:, None]
        rho = eps_phi + wbar * abs(dt)
        rr = rho[:, :, None] + rho[:, None, :]
        hbar = np.einsum("kl,ikl,il->ik", amu, np.minimum(1.0, sin0[idx] + rr), wbar**2)  # B3
        weyl = lam_k[idx] - np.sqrt(np.einsum("kl,ikl->i", amu**2, np.minimum(2.0, rr) ** 2))
        lam = np.maximum(lam_global, weyl)  # (B1), (B2)
        return np.linalg.norm(Q_abs[idx] + hbar, axis=1) / lam * (1.0 + FLOAT_SAFETY)  # (B4)

    K = phi.shape[0]
    todo = np.arange(K)
    with np.errstate(over="ignore", invalid="ignore"):  # violent motions: alpha = inf, not ok
        return _iterate(alpha_of, K, todo, dt, iterations)


def _iterate(alpha_of, K: int, todo: np.ndarray, dt: float,
             iterations: int) -> tuple[np.ndarray, np.ndarray]:
    """Fixed point of the enclosure test ``alpha(r) dt <= r``, from ``r = 1.25 alpha(0) dt``."""
    r = 1.25 * alpha_of(np.zeros(K), todo) * abs(dt)
    alpha = np.full(K, np.inf)
    ok = np.zeros(K, dtype=bool)
    for _ in range(iterations):
        a = alpha_of(r, todo)
        good = np.isfinite(a) & (a * abs(dt) <= r)
        alpha[todo[good]] = a[good]
        ok[todo[good]] = True
        todo, r = todo[~good], 1.5 * a[~good] * abs(dt)
        if todo.size == 0:
            break
    return alpha, ok
