"""DEM forward dynamics: a compiled closed-form kernel and the Pinocchio ABA reference.

Both solve ``M(q) ddq + h(q, dq) = tau`` for the DEM, a fixed-base planar chain in zero
gravity whose first joint is passive (``tau_1 = 0``).  ``q`` are relative angles [rad],
``dq`` their rates [rad/s], torques in N m; ``tau`` arguments hold the *actuated* joints
only (length n), the passive joint's zero is added here.

* :class:`PinocchioDEM` calls ``pin.aba`` on the DEM URDF model (one state per call);
* :class:`DEMDynamics` evaluates the same equations in a numba kernel (mass matrix from
  the CoM Jacobians, bias from the centripetal accelerations, Cholesky solve), used by
  the batched propagator in :mod:`ffplanner.core.integrators`.  Tests prove the two agree.
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core import dem_unrolled as _u
from ffplanner.core.kincore import cos_sin_relative, dem_com_jacobian, dem_com_jacobians_batch
from ffplanner.core.model_tuple import cached_model_tuple
from ffplanner.core.spd import cholesky_solve
from ffplanner.core.treecore import _tree_mass, tree_abs_bias
from ffplanner.core.treekin import TreeDynamics, tree_bias_forces, tree_mass_matrix
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = ["DEMDynamics", "PinocchioDEM", "fd_kernel", "fd_work", "mass_matrix", "bias_forces",
           "passive_inverse_dynamics", "passive_id_kernel"]


#: rows of the ``work`` scratch of :func:`fd_kernel` beyond the n rows of the mass matrix
WORK_EXTRA_ROWS = 6


def fd_work(n_joints: int) -> np.ndarray:
    """Scratch for :func:`fd_kernel`: C-contiguous (n + 6, n) (M, then one row per vector)."""
    return np.empty((n_joints + WORK_EXTRA_ROWS, n_joints))


@numba.njit(cache=True, nogil=True, inline="always")
def mass_bias_core(qa, qo, da, do, W, lc, m, I, work):  # pragma: no cover - compiled
    """The mass matrix (lower triangle, rows 0..n-1 of ``work``) and the bias h (row
    n + 5) at ``q = qa[qo:qo+n]``, ``dq = da[do:do+n]``; ``work`` as :func:`_fd_core`'s."""
    n = W.shape[0]
    c = work[n]
    s = work[n + 1]
    wr = work[n + 2]
    jx = work[n + 3]
    jy = work[n + 4]
    h = work[n + 5]
    cos_sin_relative(qa, qo, c, s)
    w = 0.0
    for i in range(n):
        w += da[do + i]
        wr[i] = w
        h[i] = 0.0
        for j in range(n):
            work[i, j] = 0.0
    ax_prev = 0.0  # centripetal acceleration of joint i (sum over k < i)
    ay_prev = 0.0
    for i in range(n):
        ci = c[i]
        si = s[i]
        w2 = wr[i] * wr[i]
        ax = ax_prev - lc[i] * w2 * ci
        ay = ay_prev - lc[i] * w2 * si
        ax_prev -= W[i] * w2 * ci
        ay_prev -= W[i] * w2 * si
        dem_com_jacobian(i, W, lc, c, s, jx, jy)
        mi = m[i]
        Ii = I[i]
        for j in range(i + 1):
            jxj = jx[j]
            jyj = jy[j]
            h[j] += mi * (jxj * ax + jyj * ay)
            for k in range(j + 1):
                work[j, k] += mi * (jxj * jx[k] + jyj * jy[k]) + Ii


@numba.njit(cache=True, nogil=True, inline="always")
def _fd_core(qa, qo, da, do, tau, W, lc, m, I, out, work):  # pragma: no cover - compiled
    """ddq into ``out`` with ``q = qa[qo:qo+n]``, ``dq = da[do:do+n]``.

    ``work`` is (n + 6, n), C-contiguous: rows 0..n-1 the mass matrix (then its Cholesky
    factor), rows n.. cos, sin, absolute rates, Jacobian x, Jacobian y, bias; every access
    is unit-stride.  The CoM Jacobians are those of :mod:`ffplanner.core.kincore`.  The
    arithmetic (and its order) is fixed: results are bitwise deterministic.
    """
    n = W.shape[0]
    mass_bias_core(qa, qo, da, do, W, lc, m, I, work)
    h = work[n + 5]
    for i in range(n):
        out[i] = tau[i] - h[i]
    cholesky_solve(work, out)  # M = L L^T in the lower triangle of M, then solve


@numba.njit(cache=True, nogil=True)
def fd_kernel(q, dq, tau, W, lc, m, I, out, work):  # pragma: no cover - compiled
    """ddq of the DEM into ``out``; ``tau`` has all n+1 joints; ``work`` from :func:`fd_work`.

    Chains of 2 .. 7 bodies take the unrolled kernels of :mod:`ffplanner.core.dem_unrolled` (the
    same equations in straight-line code, ``work`` unused; the propagator's too), longer
    ones the loops of :func:`_fd_core`."""
    n = W.shape[0]
    if n == 2:
        _u.fd_2(q, 0, dq, 0, tau, W, lc, m, I, out)
    elif n == 3:
        _u.fd_3(q, 0, dq, 0, tau, W, lc, m, I, out)
    elif n == 4:
        _u.fd_4(q, 0, dq, 0, tau, W, lc, m, I, out)
    elif n == 5:
        _u.fd_5(q, 0, dq, 0, tau, W, lc, m, I, out)
    elif n == 6:
        _u.fd_6(q, 0, dq, 0, tau, W, lc, m, I, out)
    elif n == 7:
        _u.fd_7(q, 0, dq, 0, tau, W, lc, m, I, out)
    else:
        _fd_core(q, 0, dq, 0, tau, W, lc, m, I, out, work)


class DEMDynamics:
    """Closed-form DEM forward dynamics (compiled), for one state or a batch."""

    def __new__(cls, dem: DEMParameters | TreeDEM):
        """A tree's DEM gets :class:`ffplanner.core.treekin.TreeDynamics` (same interface)."""
        if isinstance(dem, TreeDEM):
            return TreeDynamics(dem)
        return super().__new__(cls)

    def __init__(self, dem: DEMParameters):
        self.dem = dem
        self.W = np.ascontiguousarray(dem.W, dtype=np.float64)
        self.lc = np.ascontiguousarray(dem.lc, dtype=np.float64)
        self.m = np.ascontiguousarray(dem.mass, dtype=np.float64)
        self.I = np.ascontiguousarray(dem.inertia, dtype=np.float64)
        self.n_joints = len(self.W)
        self._work = fd_work(self.n_joints)

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations [rad/s^2] for actuated torques ``tau`` (length n) [N m]."""
        full = np.zeros(self.n_joints)
        full[1:] = tau
        out = np.empty(self.n_joints)
        fd_kernel(np.asarray(q, dtype=float), np.asarray(dq, dtype=float), full,
                  self.W, self.lc, self.m, self.I, out, self._work)
        return out


class PinocchioDEM:
    """DEM forward dynamics by Pinocchio's ABA on the generated DEM URDF model."""

    def __init__(self, model: ArmModel, dem: DEMParameters | None = None):
        import pinocchio as pin

        from ffplanner.core.pinocchio_models import dem_pin_model

        self.pin_model = dem_pin_model(model, dem)
        self.pin_data = self.pin_model.createData()
        self.n_joints = self.pin_model.nv
        self._aba = pin.aba
        self._tau = np.zeros(self.n_joints)

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations [rad/s^2] for actuated torques ``tau`` (length n) [N m]."""
        self._tau[1:] = tau
        return self._aba(self.pin_model, self.pin_data, q, dq, self._tau).copy()


# ----------------------------------------------------------------------------- batched numpy
def _com_jacobians(dem: DEMParameters, q: np.ndarray):
    """CoM Jacobians of the DEM links, (..., n+1 links, 2, n+1 joints) [m/rad], and cos/sin
    of the absolute angles (..., n+1) (the compiled core, batched)."""
    q = np.asarray(q, dtype=float)
    flat = np.ascontiguousarray(q.reshape(-1, q.shape[-1]))
    K, n = flat.shape
    J = np.empty((K, n, 2, n))
    c = np.empty((K, n))
    s = np.empty((K, n))
    dem_com_jacobians_batch(flat, np.asarray(dem.W, dtype=float),
                            np.asarray(dem.lc, dtype=float), J, c, s)
    lead = q.shape[:-1]
    return J.reshape(lead + (n, 2, n)), c.reshape(lead + (n,)), s.reshape(lead + (n,))


def mass_matrix(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """DEM joint-space inertia M(q) [kg m^2], shape (..., n+1, n+1); q relative angles."""
    if isinstance(dem, TreeDEM):
        return tree_mass_matrix(dem, q)
    J, _, _ = _com_jacobians(dem, q)
    n = J.shape[-1]
    m = np.asarray(dem.mass)
    M = np.einsum("i,...iaj,...iak->...jk", m, J, J)
    # rotational part: link i turns with every joint j <= i
    A = np.tril(np.ones((n, n)))  # A[i, j] = 1 if j <= i
    M = M + np.einsum("i,ij,ik->jk", np.asarray(dem.inertia), A, A)
    return M


def bias_forces(dem: DEMParameters, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Velocity-product terms h(q, dq) [N m] of ``M ddq + h = tau`` (zero gravity)."""
    if isinstance(dem, TreeDEM):
        return tree_bias_forces(dem, q, dq)
    J, c, s = _com_jacobians(dem, q)
    n = J.shape[-1]
    W, lc, m = np.asarray(dem.W), np.asarray(dem.lc), np.asarray(dem.mass)
    w2 = np.cumsum(np.asarray(dq, dtype=float), axis=-1) ** 2
    # centripetal acceleration of CoM i: -sum_{k<i} W_k w_k^2 e_k - lc_i w_i^2 e_i
    acc = np.zeros(J.shape[:-2] + (2,))
    prev = np.zeros(J.shape[:-3] + (2,))
    for i in range(n):
        acc[..., i, 0] = prev[..., 0] - lc[i] * w2[..., i] * c[..., i]
        acc[..., i, 1] = prev[..., 1] - lc[i] * w2[..., i] * s[..., i]
        prev = prev - W[i] * w2[..., i, None] * np.stack([c[..., i], s[..., i]], axis=-1)
    return np.einsum("i,...iaj,...ia->...j", m, J, acc)


@numba.njit(cache=True, nogil=True, inline="always")
def _mass_bias(model, q, dq, work, M, h):  # pragma: no cover - compiled
    """Full mass matrix ``M`` (n, n) and bias ``h`` (n,) at ``q``, ``dq`` (n,)."""
    kind, W, lc, m, I, parent, moff, O, anc, K, Mt = model
    n = M.shape[0]
    if kind == 0:
        mass_bias_core(q, 0, dq, 0, W, lc, m, I, work)
        for i in range(n):
            for j in range(i + 1):
                M[i, j] = work[i, j]
                M[j, i] = work[i, j]
            h[i] = work[n + 5, i]
        return
    _tree_mass(q, 0, parent, moff, O, anc, K, Mt, work)
    for i in range(n):
        for j in range(n):
            M[i, j] = work[i, j]
    w = work[n + 3]
    px = work[n + 4:n + 4 + n]
    py = work[n + 4 + n:n + 4 + 2 * n]
    hb = work[n + 4 + 3 * n]  # the bias in the absolute rates (as _tree_fd_core)
    tree_abs_bias(dq, 0, parent, px, py, Mt, w, hb)
    for a in range(n):
        v = 0.0
        for i in range(n):
            if anc[i, a] != 0.0:
                v += hb[i]
        h[a] = v


@numba.njit(cache=True, nogil=True)
def passive_id_kernel(model, Q, DQ, DDA, tau, dd0):  # pragma: no cover - compiled
    """Passive-base inverse dynamics per row: ``tau`` (K, n-1) [N m] and the base
    acceleration ``dd0`` (K,) [rad/s^2] for ``Q``, ``DQ`` (K, n) and ``DDA`` (K, n-1)."""
    n = Q.shape[1]
    work = np.empty((n + 4 + 4 * n, max(n, 1)))
    M = np.empty((n, n))
    h = np.empty(n)
    for r in range(Q.shape[0]):
        _mass_bias(model, Q[r], DQ[r], work, M, h)
        s = 0.0
        for j in range(n - 1):
            s += M[0, j + 1] * DDA[r, j]
        a0 = -(s + h[0]) / M[0, 0]
        dd0[r] = a0
        for i in range(n - 1):
            s = 0.0
            for j in range(n - 1):
                s += M[i + 1, j + 1] * DDA[r, j]
            tau[r, i] = (M[i + 1, 0] * a0 + s) + h[i + 1]


def passive_inverse_dynamics(dem: DEMParameters, q: np.ndarray, dq: np.ndarray,
                             ddq_actuated: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Torques of the actuated joints [N m] giving the actuated accelerations
    ``ddq_actuated`` [rad/s^2] with the passive first joint free (tau_1 = 0).

    Returns ``(tau, ddq_passive)``: the first row of ``M ddq + h = tau`` fixes the passive
    acceleration, the others give the torques.  Shapes (..., n) and (...).  One compiled
    call for chains and trees (:func:`passive_id_kernel`).
    """
    q = np.asarray(q, dtype=np.float64)
    lead, n1 = q.shape[:-1], q.shape[-1]
    dda = np.asarray(ddq_actuated, dtype=np.float64)
    lead = np.broadcast_shapes(lead, np.shape(dq)[:-1], dda.shape[:-1])
    Q = np.ascontiguousarray(np.broadcast_to(q, lead + (n1,)).reshape(-1, n1))
    DQ = np.ascontiguousarray(np.broadcast_to(np.asarray(dq, dtype=np.float64),
                                              lead + (n1,)).reshape(-1, n1))
    DDA = np.ascontiguousarray(np.broadcast_to(dda, lead + (n1 - 1,)).reshape(-1, n1 - 1))
    tau = np.empty((Q.shape[0], n1 - 1))
    dd0 = np.empty(Q.shape[0])
    passive_id_kernel(cached_model_tuple(dem), Q, DQ, DDA, tau, dd0)
    return tau.reshape(lead + (n1 - 1,)), dd0.reshape(lead)
