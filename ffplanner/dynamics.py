"""DEM forward dynamics: a compiled closed-form kernel and the Pinocchio ABA reference.

Both solve ``M(q) ddq + h(q, dq) = tau`` for the DEM, a fixed-base planar chain in zero
gravity whose first joint is passive (``tau_1 = 0``).  ``q`` are relative angles [rad],
``dq`` their rates [rad/s], torques in N m; ``tau`` arguments hold the *actuated* joints
only (length n), the passive joint's zero is added here.

* :class:`PinocchioDEM` calls ``pin.aba`` on the DEM URDF model (one state per call);
* :class:`DEMDynamics` evaluates the same equations in a numba kernel (mass matrix from
  the CoM Jacobians, bias from the centripetal accelerations, Cholesky solve), used by
  the batched propagator in :mod:`ffplanner.integrators`.  Tests prove the two agree.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .dem import DEMParameters
from .model import ArmModel

__all__ = ["DEMDynamics", "PinocchioDEM", "fd_kernel"]


@numba.njit(cache=True, nogil=True)
def fd_kernel(q, dq, tau, W, lc, m, I, out, work):  # pragma: no cover - compiled
    """ddq of the DEM into ``out``; ``tau`` has all n+1 joints; ``work`` (n+1, n+6) scratch."""
    n = q.shape[0]
    M = work[:, :n]
    c = work[:, n]
    s = work[:, n + 1]
    wa = work[:, n + 2]
    jx = work[:, n + 3]
    jy = work[:, n + 4]
    h = work[:, n + 5]
    phi = 0.0
    w = 0.0
    for i in range(n):
        phi += q[i]
        w += dq[i]
        c[i] = math.cos(phi)
        s[i] = math.sin(phi)
        wa[i] = w
        h[i] = 0.0
        for j in range(n):
            M[i, j] = 0.0
    ax_prev = 0.0  # centripetal acceleration of joint i (sum over k < i)
    ay_prev = 0.0
    for i in range(n):
        w2 = wa[i] * wa[i]
        ax = ax_prev - lc[i] * w2 * c[i]
        ay = ay_prev - lc[i] * w2 * s[i]
        ax_prev -= W[i] * w2 * c[i]
        ay_prev -= W[i] * w2 * s[i]
        # d c_i / d q_j = sum_{k=j}^{i-1} W_k e_perp(phi_k) + lc_i e_perp(phi_i),  j <= i
        px = -lc[i] * s[i]
        py = lc[i] * c[i]
        for j in range(i, -1, -1):
            if j < i:
                px -= W[j] * s[j]
                py += W[j] * c[j]
            jx[j] = px
            jy[j] = py
        mi = m[i]
        Ii = I[i]
        for j in range(i + 1):
            h[j] += mi * (jx[j] * ax + jy[j] * ay)
            for k in range(j + 1):
                M[j, k] += mi * (jx[j] * jx[k] + jy[j] * jy[k]) + Ii
    # Cholesky M = L L^T in the lower triangle of M, then solve
    for j in range(n):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k]
        d = math.sqrt(d)
        M[j, j] = d
        for i in range(j + 1, n):
            v = M[i, j]
            for k in range(j):
                v -= M[i, k] * M[j, k]
            M[i, j] = v / d
    for i in range(n):
        v = tau[i] - h[i]
        for k in range(i):
            v -= M[i, k] * out[k]
        out[i] = v / M[i, i]
    for i in range(n - 1, -1, -1):
        v = out[i]
        for k in range(i + 1, n):
            v -= M[k, i] * out[k]
        out[i] = v / M[i, i]


class DEMDynamics:
    """Closed-form DEM forward dynamics (compiled), for one state or a batch."""

    def __init__(self, dem: DEMParameters):
        self.dem = dem
        self.W = np.ascontiguousarray(dem.W, dtype=np.float64)
        self.lc = np.ascontiguousarray(dem.lc, dtype=np.float64)
        self.m = np.ascontiguousarray(dem.mass, dtype=np.float64)
        self.I = np.ascontiguousarray(dem.inertia, dtype=np.float64)
        self.n_joints = len(self.W)
        self._work = np.empty((self.n_joints, self.n_joints + 6))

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

        from .pinocchio_models import dem_pin_model

        self.pin_model = dem_pin_model(model, dem)
        self.pin_data = self.pin_model.createData()
        self.n_joints = self.pin_model.nv
        self._aba = pin.aba
        self._tau = np.zeros(self.n_joints)

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations [rad/s^2] for actuated torques ``tau`` (length n) [N m]."""
        self._tau[1:] = tau
        return self._aba(self.pin_model, self.pin_data, q, dq, self._tau).copy()
