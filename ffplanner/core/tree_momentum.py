"""Zero angular momentum on a tree (two arms on one base), compiled: the base rate per
unit joint rate from the **first row** of the mass matrix only.

Starting at rest, the base attitude obeys ``d theta_1 = -(M_1a / M_11) . d q_a``
(:mod:`ffplanner.core.momentum`).  The joint-space mass matrix of a tree is
``M = A^T H A`` (:mod:`ffplanner.core.treecore`, ``H`` in the absolute rates, ``A`` the
ancestor table); its first row needs every ``H_ij`` but only one row of the congruence:
``M_b1 = sum_{i: anc[i, b]} sum_j H_ij`` (the base moves every body), O(n^3) instead of
the whole O(n^4) matrix and with no numpy glue.  The sums run in the order of
:func:`ffplanner.core.treecore._tree_mass` (``i`` outer, ``j`` inner, its lower triangle),
so the row is the same bits as the first row of
:func:`ffplanner.core.treekin.tree_mass_matrix`.

Angles [rad]: ``q_a`` the relative angles of the links (file order) without the base
attitude; ``M`` in [kg m^2].
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core.treecore import tree_abs_inertia, tree_angles

__all__ = ["tree_first_row", "tree_gradient_kernel", "tree_along_kernel"]


@numba.njit(cache=True, nogil=True, inline="always")
def tree_first_row(q, parent, moff, O, anc, K, Mt, work, row):  # pragma: no cover
    """First row ``M[0, :]`` [kg m^2] of the tree's mass matrix at ``q`` (n,) (base
    attitude first) into ``row`` (n,); ``work`` is (3 + 3 n, n) scratch."""
    n = parent.shape[0]
    c = work[0]
    s = work[1]
    phi = work[2]
    tree_angles(q, 0, parent, moff, c, s, phi)
    px = work[3:3 + n]
    py = work[3 + n:3 + 2 * n]
    hm = work[3 + 2 * n:3 + 3 * n]
    tree_abs_inertia(c, s, O, K, Mt, px, py, hm)
    for b in range(n):  # M[b, 0] as _tree_mass sums it (its lower triangle)
        v = 0.0
        for i in range(n):
            if anc[i, b] == 0.0:
                continue
            for j in range(n):
                if anc[j, 0] != 0.0:
                    v += hm[i, j]
        row[b] = v


@numba.njit(cache=True, nogil=True)
def running_trapezoid(g, Qa, th0, out):  # pragma: no cover - compiled
    """The attitude [rad] along one joint path ``Qa`` (N, m) from ``th0`` into ``out`` (N,):
    the trapezoid of the connection ``g`` (N, m) between samples and the running sum, in
    numpy's order (``0.5 * sum_j (g_k+1 + g_k)_j dQ_kj``, then the cumulative sum); the
    one integral of chains (:mod:`ffplanner.core.momentum`) and trees."""
    N, m = Qa.shape
    acc = 0.0
    out[0] = th0 + 0.0
    for k in range(N - 1):
        s = 0.0
        for j in range(m):
            s += (g[k + 1, j] + g[k, j]) * (Qa[k + 1, j] - Qa[k, j])
        acc += 0.5 * s
        out[k + 1] = th0 + acc


@numba.njit(cache=True, nogil=True)
def tree_gradient_kernel(Qa, parent, moff, O, anc, K, Mt, out):  # pragma: no cover
    """``-M_1a / M_11`` (K, n-1) per row of ``Qa`` (K, n-1) into ``out`` (base attitude 0:
    ``M`` does not depend on it)."""
    n = parent.shape[0]
    q = np.zeros(n)
    work = np.empty((3 + 3 * n, n))
    row = np.empty(n)
    for r in range(Qa.shape[0]):
        for j in range(n - 1):
            q[j + 1] = Qa[r, j]
        tree_first_row(q, parent, moff, O, anc, K, Mt, work, row)
        for j in range(n - 1):
            out[r, j] = -row[j + 1] / row[0]


@numba.njit(cache=True, nogil=True)
def tree_along_kernel(Qa, parent, moff, O, anc, K, Mt, th0, out):  # pragma: no cover
    """Base attitude [rad] along paths ``Qa`` (B, N, n-1) from ``th0`` (B,) into ``out``
    (B, N): the trapezoid of the connection between samples and the running sum (as
    :func:`ffplanner.core.momentum._along_kernel` for chains)."""
    B, N, m = Qa.shape
    g = np.empty((N, m))
    for b in range(B):
        tree_gradient_kernel(Qa[b], parent, moff, O, anc, K, Mt, g)
        running_trapezoid(g, Qa[b], th0[b], out[b])
