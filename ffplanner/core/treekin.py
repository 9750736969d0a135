"""Kinematics, dynamics and momentum of a tree model: the Python API over the compiled
:mod:`ffplanner.core.treecore`.  The chains' modules (:mod:`ffplanner.core.kinematics`,
:mod:`ffplanner.core.dynamics`, :mod:`ffplanner.core.momentum`) call these when given a
:class:`~ffplanner.model.treedem.TreeDEM`, and :class:`ffplanner.core.integrators.BatchPropagator`
propagates a tree with :func:`ffplanner.core.treecore.tree_propagate`.

Every function takes a batch: ``q`` of shape (..., n+1) relative angles [rad] (base
attitude first, then one per link in file order); the inertial frame is at the system CoM.
End-effectors are the tips of the leaf links, in file order (``model.leaf_names``).
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.model_tuple import per_object
from ffplanner.core.tree_momentum import tree_along_kernel, tree_gradient_kernel
from ffplanner.core.treecore import (
    TreeArrays,
    tree_fd,
    tree_fd_work,
    tree_frames_batch,
    tree_mass_matrix_kernel,
    tree_point_jacobians_batch,
    tree_points_batch,
)
from ffplanner.model.arm import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = ["tree_absolute_angles", "tree_absolute_rates", "tree_end_effectors",
           "tree_end_effector_jacobians", "tree_body_frames", "tree_body_polygons",
           "tree_coms", "tree_base_velocity", "tree_mass_matrix", "tree_bias_forces",
           "tree_attitude_gradient", "tree_attitude_along", "TreeDynamics"]

_ARRAYS: dict[int, tuple[TreeDEM, TreeArrays]] = {}


def _arrays(dem: TreeDEM) -> TreeArrays:
    return per_object(_ARRAYS, dem, TreeArrays)


def _flat(q: np.ndarray) -> tuple[np.ndarray, tuple[int, ...]]:
    q = np.asarray(q, dtype=np.float64)
    return np.ascontiguousarray(q.reshape(-1, q.shape[-1])), q.shape[:-1]


def tree_absolute_angles(dem: TreeDEM, q: np.ndarray) -> np.ndarray:
    """Absolute body angles [rad] (..., n+1): parent's + mount angle + relative angle."""
    q = np.asarray(q, dtype=float)
    phi = np.empty(q.shape)
    for k, p in enumerate(dem.parent):
        phi[..., k] = q[..., k] if p < 0 else phi[..., p] + dem.mount_angle[k] + q[..., k]
    return phi


def _points(dem: TreeDEM, T: np.ndarray, q: np.ndarray) -> np.ndarray:
    a = _arrays(dem)
    flat, lead = _flat(q)
    out = np.empty((flat.shape[0], T.shape[0], 2))
    tree_points_batch(flat, a.parent, a.moff, np.ascontiguousarray(T), out)
    return out.reshape(lead + (T.shape[0], 2))


def tree_end_effectors(dem: TreeDEM, q: np.ndarray) -> np.ndarray:
    """End-effector positions [m] (..., n_leaves, 2), leaves in file order."""
    return _points(dem, dem.E, q)


def tree_coms(dem: TreeDEM, q: np.ndarray) -> np.ndarray:
    """Body CoMs [m] (..., n+1, 2)."""
    return _points(dem, dem.C, q)


def tree_end_effector_jacobians(dem: TreeDEM, q: np.ndarray) -> np.ndarray:
    """d p_e / d q (..., n_leaves, 2, n+1) [m/rad] of every end-effector."""
    a = _arrays(dem)
    flat, lead = _flat(q)
    E = np.ascontiguousarray(dem.E)
    out = np.empty((flat.shape[0], E.shape[0], 2, a.n))
    tree_point_jacobians_batch(flat, a.parent, a.moff, E, a.anc, out)
    return out.reshape(lead + (E.shape[0], 2, a.n))


def tree_body_frames(dem: TreeDEM, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body origins (..., n+1, 2) [m] (base: its CoM; a link: its joint) and absolute
    angles (..., n+1) [rad]."""
    a = _arrays(dem)
    flat, lead = _flat(q)
    K = flat.shape[0]
    org = np.empty((K, a.n, 2))
    c = np.empty((K, a.n))
    s = np.empty((K, a.n))
    tree_frames_batch(flat, a.parent, a.moff, a.O, org, c, s)
    return org.reshape(lead + (a.n, 2)), tree_absolute_angles(dem, q)


def tree_body_polygons(model: ArmModel, dem: TreeDEM, q: np.ndarray) -> list[np.ndarray]:
    """Every body's polygon (..., V_i, 2) [m, inertial frame] at configurations ``q``."""
    org, phi = tree_body_frames(dem, q)
    c, s = np.cos(phi), np.sin(phi)
    out = []
    for i, body in enumerate(model.bodies):
        x, y = body.shape[:, 0], body.shape[:, 1]
        ci, si = c[..., i, None], s[..., i, None]
        out.append(np.stack([org[..., i, None, 0] + ci * x - si * y,
                             org[..., i, None, 1] + si * x + ci * y], axis=-1))
    return out


def tree_base_velocity(dem: TreeDEM, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Inertial velocity [m/s] of the base CoM that keeps the system CoM fixed:
    ``sum_j w_j perp(Rot(phi_j) O[0, j])``."""
    phi = tree_absolute_angles(dem, q)
    w = tree_absolute_rates(dem, dq)
    c, s = np.cos(phi), np.sin(phi)
    ox, oy = dem.O[0, :, 0], dem.O[0, :, 1]
    px = c * ox - s * oy
    py = s * ox + c * oy
    return np.stack([-(w * py).sum(axis=-1), (w * px).sum(axis=-1)], axis=-1)


def tree_absolute_rates(dem: TreeDEM, dq: np.ndarray) -> np.ndarray:
    """Absolute body rates [rad/s] (..., n+1): the parent's rate + the joint's."""
    dq = np.asarray(dq, dtype=float)
    w = np.empty(dq.shape)
    for k, p in enumerate(dem.parent):
        w[..., k] = dq[..., k] if p < 0 else w[..., p] + dq[..., k]
    return w


def tree_bias_forces(dem: TreeDEM, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Velocity-product terms h(q, dq) [N m] (..., n+1) of ``M ddq + h = tau``:
    ``-M ddq`` at zero torque (the compiled kernel)."""
    a = _arrays(dem)
    fq, lead = _flat(q)
    fd, _ = _flat(np.broadcast_to(dq, np.shape(q)))
    work = tree_fd_work(a.n)
    zero = np.zeros(a.n)
    acc = np.empty(a.n)
    out = np.empty(fq.shape)
    M = tree_mass_matrix(dem, fq)
    for r in range(fq.shape[0]):
        tree_fd(fq[r], fd[r], zero, *a.args(), acc, work)
        out[r] = -M[r] @ acc
    return out.reshape(lead + (a.n,))


def tree_mass_matrix(dem: TreeDEM, q: np.ndarray) -> np.ndarray:
    """Joint-space mass matrix [kg m^2] (..., n+1, n+1) (compiled kernel)."""
    a = _arrays(dem)
    flat, lead = _flat(q)
    out = np.empty((flat.shape[0], a.n, a.n))
    tree_mass_matrix_kernel(flat, *a.args(), out)
    return out.reshape(lead + (a.n, a.n))


def tree_attitude_gradient(dem: TreeDEM, Qa: np.ndarray) -> np.ndarray:
    """d theta_1 / d q_a = -M_1a / M_11 (..., n) under zero angular momentum.
    (Compiled, from the mass matrix's first row only: :mod:`ffplanner.core.tree_momentum`.)"""
    a = _arrays(dem)
    flat, lead = _flat(Qa)
    out = np.empty(flat.shape)
    tree_gradient_kernel(flat, *a.args(), out)
    return out.reshape(lead + (flat.shape[-1],))


def tree_attitude_along(dem: TreeDEM, th0: np.ndarray, Qa: np.ndarray) -> np.ndarray:
    """Base attitude [rad] (B, N) along joint paths ``Qa`` (B, N, n) from attitudes ``th0``
    (B,) under zero momentum (compiled trapezoid of :func:`tree_attitude_gradient`)."""
    a = _arrays(dem)
    Qa = np.ascontiguousarray(Qa, dtype=np.float64)
    out = np.empty(Qa.shape[:2])
    tree_along_kernel(Qa, *a.args(), np.ascontiguousarray(th0, dtype=np.float64), out)
    return out


class TreeDynamics:
    """Forward dynamics of a tree (compiled), the :class:`ffplanner.core.dynamics.DEMDynamics`
    interface: ``forward_dynamics(q, dq, tau)`` with ``tau`` the actuated torques (n,)."""

    def __init__(self, dem: TreeDEM):
        self.dem = dem
        self._a = _arrays(dem)
        self.n_joints = self._a.n
        self._work = tree_fd_work(self.n_joints)

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint accelerations [rad/s^2], base attitude first."""
        full = np.zeros(self.n_joints)
        full[1:] = tau
        return self.accelerations(q, dq, full)

    def accelerations(self, q: np.ndarray, dq: np.ndarray, tau_full: np.ndarray
                      ) -> np.ndarray:
        """Joint accelerations [rad/s^2] under generalized torques ``tau_full`` (n+1,)
        [N m], the base's (passive) first: the compiled kernel."""
        out = np.empty(self.n_joints)
        tree_fd(np.asarray(q, dtype=float), np.asarray(dq, dtype=float),
                np.asarray(tau_full, dtype=float), *self._a.args(), out, self._work)
        return out
