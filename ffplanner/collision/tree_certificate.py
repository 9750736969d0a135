"""The clearance certificate's parts for a tree (two arms on one base).

:func:`ffplanner.collision.certificate.certify_clearance` proves a lower bound on the
clearance between samples from (G) a seminorm per checked pair, (D) an enclosure of the
absolute angular accelerations and (I), (L) interpolation and Lipschitz bounds.  (I) and
(L) do not depend on the arm's topology; (G) and (D) do, and are written here for a tree,
in its absolute angles ``phi_k = phi_p(k) + a_k + q_k`` and rates ``w``
(:mod:`ffplanner.model.treedem`: body k's origin is ``sum_i Rot(phi_i) O[k, i]``).

(G) A point ``s`` of body j is ``sum_i Rot(phi_i) O[j, i] + Rot(phi_j) s``: against an
    obstacle ``N_j(delta) = sum_{i != j} |O[j, i]| |delta_i| + max_s |O[j, j] + s| |delta_j|``.
    For a self pair (a, b), ``p_b - p_a = sum_i Rot(phi_i) (O[b, i] - O[a, i]) + Rot(phi_b)
    s_b - Rot(phi_a) s_a`` gives the coefficients ``|O[b, i] - O[a, i]|`` (zero off the
    path between a and b), ``max |O[b, a] - O[a, a] - s_a|`` and ``max |O[b, b] - O[a, b] +
    s_b|``; the pair's distance is invariant under a common rotation (the same ``psi``
    argument as for chains).
(D) Lagrange's equations in the absolute angles are ``H(phi) dw/dt + h = Q`` with
    ``H_ij = -mu_ij cos(theta_ij)``, ``h_i = -sum_j mu_ij sin(theta_ij) w_j^2``,
    ``mu_ij = M_t |b_ij| |b_ji|`` (``H_ii = K_i``), ``theta_ij = phi_i + ang(b_ij) - phi_j -
    ang(b_ji)`` and ``Q_i = tau_i - sum_{children c of i} tau_c`` (tau_1 = 0).  Within
    ``|phi - phi_k| <= rho``: ``|H_ij(phi) - H_ij(phi_k)| <= mu_ij min(2, rho_i + rho_j)``,
    so ``lambda_min(H) >= lambda_min(H(phi_k)) - ||E||_F`` (Weyl; the interval is unproven
    when this is not positive), ``|h_i| <= sum_j mu_ij min(1, |sin theta_ij(phi_k)| + rho_i +
    rho_j) wbar_j^2``, and ``|dw/dt| <= || |Q| + hbar || / lambda``, then the a-priori
    enclosure lemma of :mod:`ffplanner.collision.enclosure`.
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.collision.distance import pair_distances
from ffplanner.collision.enclosure import FLOAT_SAFETY, _iterate
from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.model.treedem import TreeDEM

__all__ = ["tree_pair_seminorms", "tree_pair_distances", "tree_accel_enclosure",
           "tree_generalized_forces", "tree_mu_theta"]


def tree_pair_seminorms(world: TreeSATWorld, pairs: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(G): coefficients (P, n+1) [m/rad] for the checked ``pairs`` (body, -1 - obstacle)
    or (body, body), and the self-pair mask."""
    O = world.dem.O
    shapes = [np.asarray(b.shape, dtype=float) for b in world.model.bodies]
    n1 = world.model.n_bodies
    rows, selfmask = [], []
    for a, b in pairs:
        if b < 0:
            c = np.hypot(O[a, :, 0], O[a, :, 1])
            c[a] = np.hypot(*(shapes[a] + O[a, a]).T).max()
        else:
            d = O[b] - O[a]
            c = np.hypot(d[:, 0], d[:, 1])
            c[a] = np.hypot(*(d[a] - shapes[a]).T).max()
            c[b] = np.hypot(*(d[b] + shapes[b]).T).max()
        rows.append(c)
        selfmask.append(b >= 0)
    return np.array(rows).reshape(-1, n1), np.array(selfmask, dtype=bool)


def tree_pair_distances(world: TreeSATWorld, phi: np.ndarray,
                        cutoff: float = math.inf) -> np.ndarray:
    """:func:`ffplanner.collision.distance.pair_distances` of a tree's world at its absolute
    angles ``phi`` (K, n+1) (:func:`ffplanner.core.treekin.tree_absolute_angles`): the one
    pair-distance kernel, named for the tree's callers."""
    return pair_distances(world, phi, cutoff)


def tree_mu_theta(dem: TreeDEM) -> tuple[np.ndarray, np.ndarray]:
    """``mu`` (n+1, n+1) [kg m^2] (K on the diagonal) and the angle offsets ``beta`` [rad]
    with ``theta_ij = phi_i - phi_j + beta_ij`` of (D)."""
    O = dem.O
    n1 = len(dem.parent)
    b = np.transpose(O, (1, 0, 2))  # b[i, j] = O[j, i]: body i's vector toward j
    norm = np.hypot(b[..., 0], b[..., 1])
    ang = np.arctan2(b[..., 1], b[..., 0])
    mu = dem.total_mass * norm * norm.T
    beta = ang - ang.T
    mu[np.diag_indices(n1)] = dem.K
    beta[np.diag_indices(n1)] = 0.0
    return mu, beta


def tree_generalized_forces(dem: TreeDEM, taus: np.ndarray) -> np.ndarray:
    """``Q_i = tau_i - sum_{children c} tau_c`` (..., n+1) [N m] from the actuated torques
    (..., n)."""
    taus = np.asarray(taus, dtype=float)
    full = np.concatenate([np.zeros(taus.shape[:-1] + (1,)), taus], axis=-1)
    Q = full.copy()
    for k in range(1, len(dem.parent)):
        Q[..., dem.parent[k]] -= full[..., k]
    return Q


def tree_accel_enclosure(dem: TreeDEM, phi: np.ndarray, w: np.ndarray, Q_abs: np.ndarray,
                         dt: float, eps_phi: float, eps_w: float,
                         iterations: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """(D): a proven bound ``alpha`` [rad/s^2] on ``|d^2 phi_i / dt^2|`` per interval and
    whether it holds (the :func:`ffplanner.collision.enclosure.accel_enclosure` contract)."""
    mu, beta = tree_mu_theta(dem)
    n1 = mu.shape[0]
    off = 1.0 - np.eye(n1)
    amu = np.abs(mu) * off
    tol = FLOAT_SAFETY * np.linalg.norm(mu)
    theta = phi[:, :, None] - phi[:, None, :] + beta[None]
    H = -mu * np.cos(theta)
    H[:, np.arange(n1), np.arange(n1)] = mu[np.arange(n1), np.arange(n1)]
    sin0 = np.abs(np.sin(theta)) * off
    lam_k = np.linalg.eigvalsh(H)[:, 0] - tol
    aw = np.abs(w) + eps_w

    def alpha_of(r: np.ndarray, idx: np.ndarray) -> np.ndarray:
        wbar = aw[idx] + r[:, None]
        rho = eps_phi + wbar * abs(dt)
        rr = rho[:, :, None] + rho[:, None, :]
        hbar = np.einsum("kl,ikl,il->ik", amu, np.minimum(1.0, sin0[idx] + rr), wbar**2)
        lam = lam_k[idx] - np.sqrt(np.einsum("kl,ikl->i", amu**2, np.minimum(2.0, rr) ** 2))
        lam = np.where(lam > 0, lam, np.nan)  # Weyl's bound must stay positive
        return np.linalg.norm(Q_abs[idx] + hbar, axis=1) / lam * (1.0 + FLOAT_SAFETY)

    K = phi.shape[0]
    with np.errstate(over="ignore", invalid="ignore"):
        return _iterate(alpha_of, K, np.arange(K), dt, iterations)
