"""The compiled kinematics and dynamics core of a tree of bodies (two arms on one base).

The tree counterpart of :mod:`ffplanner.kincore` (which stays the chains' core, bit for
bit): every formula of a tree's kinematics and dynamics is written here once, on the
barycentric tables of :class:`ffplanner.model.treedem.TreeDEM` (derivation in its docstring):

* absolute angles ``phi_k = phi_p(k) + a_k + q_k`` and absolute rates;
* ``P[k, j] = Rot(phi_j) O[k, j]`` (inertial [m]): body origin k is ``sum_j P[k, j]``;
  a point fixed in body b at ``x`` (body frame) is ``o_b + Rot(phi_b) x``;
* the Jacobian of such a point: ``d p / d q_l = sum_j anc[j, l] perp(Rot(phi_j) X_j)``;
* the joint-space dynamics ``(A^T H A) ddq + A^T h = tau`` (tau_1 = 0) from
  ``H_ij = -M (Rot_i b_ij) . (Rot_j b_ji)``, ``H_ii = K_i``,
  ``h_i = M sum_j (Rot_i b_ij x Rot_j b_ji) w_j^2`` with ``b_ij = O[j, i]``.

Conventions: ``q`` = [theta_1, then one relative angle per link in file order] [rad],
inertial frame at the system CoM, ``e(phi) = (cos, sin)``, ``perp(x, y) = (-y, x)``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ffplanner.core.spd import cholesky_solve
from ffplanner.core.stepcore import euler_update, rk4_update, stage_state, store_stage
from ffplanner.model.treedem import TreeDEM

__all__ = ["TreeArrays", "tree_arrays", "tree_angles", "tree_frames", "tree_origins", "tree_fd",
           "tree_mass_matrix_kernel", "tree_fd_work", "tree_propagate", "tree_frames_batch",
           "tree_points_batch", "tree_point_jacobians_batch"]

_jit = numba.njit(cache=True, nogil=True, inline="always")


class TreeArrays:
    """The contiguous arrays of a :class:`TreeDEM` that the compiled kernels take."""

    def __init__(self, dem: TreeDEM):
        f64 = np.float64
        self.dem = dem
        self.parent = np.ascontiguousarray(dem.parent, dtype=np.int64)
        self.moff = np.ascontiguousarray(dem.mount_angle, dtype=f64)
        self.O = np.ascontiguousarray(dem.O, dtype=f64)
        self.anc = np.ascontiguousarray(dem.anc, dtype=f64)
        self.K = np.ascontiguousarray(dem.K, dtype=f64)
        self.Mt = float(dem.total_mass)
        self.n = len(dem.parent)

    def args(self):
        """(parent, moff, O, anc, K, Mt): the dynamics kernels' model arguments."""
        return self.parent, self.moff, self.O, self.anc, self.K, self.Mt


def tree_arrays(dem: TreeDEM) -> TreeArrays:
    """The kernels' arrays of ``dem``."""
    return TreeArrays(dem)


@_jit
def tree_angles(q, qo, parent, moff, c, s, phi):  # pragma: no cover - compiled
    """Absolute angles ``phi`` and their cos / sin from ``q[qo:qo+n]`` (parents first)."""
    for k in range(parent.shape[0]):
        p = parent[k]
        a = q[qo + k] if p < 0 else phi[p] + moff[k] + q[qo + k]
        phi[k] = a
        c[k] = math.cos(a)
        s[k] = math.sin(a)


@_jit
def tree_frames(q, parent, moff, O, ox, oy, c, s, phi):  # pragma: no cover - compiled
    """Body origins ``(ox[k], oy[k])`` [m] (base: its CoM; a link: its joint) and the cos /
    sin of the absolute angles, from ``q`` (n+1,)."""
    tree_angles(q, 0, parent, moff, c, s, phi)
    tree_origins(O, c, s, ox, oy)


@_jit
def tree_origins(O, c, s, ox, oy):  # pragma: no cover - compiled
    """Body origins ``ox[k] = sum_j Rot(phi_j) O[k, j]`` [m] from the cos / sin ``(c, s)``
    of the absolute angles."""
    n = O.shape[0]
    for k in range(n):
        x = 0.0
        y = 0.0
        for j in range(n):
            x += c[j] * O[k, j, 0] - s[j] * O[k, j, 1]
            y += s[j] * O[k, j, 0] + c[j] * O[k, j, 1]
        ox[k] = x
        oy[k] = y


def tree_fd_work(n: int) -> np.ndarray:
    """Scratch of :func:`tree_fd`: (n + 4 + 4 n, n) C-contiguous."""
    return np.empty((n + 4 + 4 * n, n))


@_jit
def tree_abs_inertia(c, s, O, K, Mt, px, py, hm):  # pragma: no cover - compiled
    """The inertial vectors ``px``, ``py`` (n, n) [m] (``px[k, j]``: x of Rot(phi_j)
    ``O[k, j]``) and the mass matrix ``hm`` (n, n) [kg m^2] in the absolute angles' rates,
    from the bodies' absolute-angle cosines ``c`` and sines ``s`` (n,)."""
    n = c.shape[0]
    for k in range(n):
        for j in range(n):
            px[k, j] = c[j] * O[k, j, 0] - s[j] * O[k, j, 1]
            py[k, j] = s[j] * O[k, j, 0] + c[j] * O[k, j, 1]
    for i in range(n):
        hm[i, i] = K[i]
        for j in range(i):
            v = -Mt * (px[j, i] * px[i, j] + py[j, i] * py[i, j])
            hm[i, j] = v
            hm[j, i] = v


@_jit
def tree_abs_bias(da, do, parent, px, py, Mt, w, hb):  # pragma: no cover - compiled
    """The bias ``hb`` (n,) [N m] in the absolute angles' rates for the relative rates
    ``da[do:do+n]`` [rad/s]: ``w`` (n,) receives the absolute rates."""
    n = parent.shape[0]
    for k in range(n):
        p = parent[k]
        w[k] = da[do + k] if p < 0 else w[p] + da[do + k]
    for i in range(n):
        v = 0.0
        for j in range(n):
            if j != i:
                v += (px[j, i] * py[i, j] - py[j, i] * px[i, j]) * w[j] * w[j]
        hb[i] = Mt * v


@_jit
def _tree_mass(qa, qo, parent, moff, O, anc, K, Mt, work):  # pragma: no cover - compiled
    """Joint-space mass matrix into ``work[0:n]`` (full, symmetric); fills the rows of
    cos, sin, phi and the inertial vectors ``P`` (rows n+4 .., x then y per body)."""
    n = parent.shape[0]
    c = work[n]
    s = work[n + 1]
    phi = work[n + 2]
    tree_angles(qa, qo, parent, moff, c, s, phi)
    px = work[n + 4:n + 4 + n]  # px[k, j] = x of Rot(phi_j) O[k, j]
    py = work[n + 4 + n:n + 4 + 2 * n]
    hm = work[n + 4 + 2 * n:n + 4 + 3 * n]  # H in the absolute rates
    tree_abs_inertia(c, s, O, K, Mt, px, py, hm)
    for a in range(n):
        for b in range(a + 1):
            v = 0.0
            for i in range(n):
                if anc[i, a] == 0.0:
                    continue
                for j in range(n):
                    if anc[j, b] != 0.0:
                        v += hm[i, j]
            work[a, b] = v
            work[b, a] = v


@_jit
def _tree_fd_core(qa, qo, da, do, tau, parent, moff, O, anc, K, Mt, out,
                  work):  # pragma: no cover - compiled
    """ddq into ``out`` for ``q = qa[qo:qo+n]``, ``dq = da[do:do+n]``, joint torques ``tau``
    (n,), tau[0] = 0 for the passive base."""
    n = parent.shape[0]
    _tree_mass(qa, qo, parent, moff, O, anc, K, Mt, work)
    w = work[n + 3]
    px = work[n + 4:n + 4 + n]
    py = work[n + 4 + n:n + 4 + 2 * n]
    hb = work[n + 4 + 3 * n]  # h in the absolute rates (row 0 of the last block)
    tree_abs_bias(da, do, parent, px, py, Mt, w, hb)
    for a in range(n):
        v = tau[a]
        for i in range(n):
            if anc[i, a] != 0.0:
                v -= hb[i]
        out[a] = v
    cholesky_solve(work, out)


@numba.njit(cache=True, nogil=True)
def tree_fd(q, dq, tau, parent, moff, O, anc, K, Mt, out, work):  # pragma: no cover
    """ddq [rad/s^2] of the tree into ``out``; ``tau`` all n+1 joints (tau[0] = 0)."""
    _tree_fd_core(q, 0, dq, 0, tau, parent, moff, O, anc, K, Mt, out, work)


@numba.njit(cache=True, nogil=True)
def tree_mass_matrix_kernel(Q, parent, moff, O, anc, K, Mt, out):  # pragma: no cover
    """Joint-space mass matrices [kg m^2] of each row of ``Q`` (B, n) into ``out`` (B, n, n)."""
    n = parent.shape[0]
    work = np.empty((n + 4 + 4 * n, n))
    for b in range(Q.shape[0]):
        _tree_mass(Q[b], 0, parent, moff, O, anc, K, Mt, work)
        for i in range(n):
            for j in range(n):
                out[b, i, j] = work[i, j]


@numba.njit(cache=True, nogil=True)
def tree_propagate(X0, TAU, parent, moff, O, anc, K, Mt, dt, steps, method,
                   out):  # pragma: no cover - compiled
    """As :func:`ffplanner.core.integrators._propagate` (Euler 0 / RK4 1, the same step
    arithmetic: :mod:`ffplanner.core.stepcore`) with the tree's dynamics: out[b, step]
    for each start X0[b] under TAU[b]."""
    B = X0.shape[0]
    n = parent.shape[0]
    n2 = 2 * n
    work = np.empty((n + 4 + 4 * n, n))
    x = np.empty(n2)
    xt = np.empty(n2)
    k = np.empty((4, n2))
    acc = np.empty(n)
    for b in range(B):
        tau = TAU[b]
        for i in range(n2):
            x[i] = X0[b, i]
        for st in range(steps):
            if method == 0:
                _tree_fd_core(x, 0, x, n, tau, parent, moff, O, anc, K, Mt, acc, work)
                euler_update(x, acc, dt)
            else:
                for stage in range(4):
                    stage_state(x, k, stage, dt, xt)
                    _tree_fd_core(xt, 0, xt, n, tau, parent, moff, O, anc, K, Mt, acc, work)
                    store_stage(xt, acc, stage, k)
                rk4_update(x, k, dt)
            for i in range(n2):
                out[b, st, i] = x[i]


@numba.njit(cache=True, nogil=True)
def tree_frames_batch(Q, parent, moff, O, Org, C, S):  # pragma: no cover - compiled
    """Body origins (K, n, 2) [m] and cos / sin of the absolute angles (K, n) per row."""
    n = parent.shape[0]
    ox = np.empty(n)
    oy = np.empty(n)
    phi = np.empty(n)
    for r in range(Q.shape[0]):
        tree_frames(Q[r], parent, moff, O, ox, oy, C[r], S[r], phi)
        for i in range(n):
            Org[r, i, 0] = ox[i]
            Org[r, i, 1] = oy[i]


@numba.njit(cache=True, nogil=True)
def tree_points_batch(Q, parent, moff, T, out):  # pragma: no cover - compiled
    """Points ``p_e = sum_j Rot(phi_j) T[e, j]`` (T (E, n, 2)) per row of Q into out (K, E, 2)."""
    n = parent.shape[0]
    c = np.empty(n)
    s = np.empty(n)
    phi = np.empty(n)
    for r in range(Q.shape[0]):
        tree_angles(Q[r], 0, parent, moff, c, s, phi)
        for e in range(T.shape[0]):
            x = 0.0
            y = 0.0
            for j in range(n):
                x += c[j] * T[e, j, 0] - s[j] * T[e, j, 1]
                y += s[j] * T[e, j, 0] + c[j] * T[e, j, 1]
            out[r, e, 0] = x
            out[r, e, 1] = y


@numba.njit(cache=True, nogil=True)
def tree_point_jacobians_batch(Q, parent, moff, T, anc, out):  # pragma: no cover - compiled
    """Jacobians d p_e / d q (K, E, 2, n) [m/rad] of the points of :func:`tree_points_batch`:
    ``sum_j anc[j, l] perp(Rot(phi_j) T[e, j])``."""
    n = parent.shape[0]
    c = np.empty(n)
    s = np.empty(n)
    phi = np.empty(n)
    for r in range(Q.shape[0]):
        tree_angles(Q[r], 0, parent, moff, c, s, phi)
        for e in range(T.shape[0]):
            for ll in range(n):
                x = 0.0
                y = 0.0
                for j in range(n):
                    if anc[j, ll] != 0.0:
                        x -= s[j] * T[e, j, 0] + c[j] * T[e, j, 1]
                        y += c[j] * T[e, j, 0] - s[j] * T[e, j, 1]
                out[r, e, 0, ll] = x
                out[r, e, 1, ll] = y
