"""The one compiled kinematics core of the planar chain (any number of bodies).

Every formula of the chain's forward kinematics and of its Jacobians is written here once,
as small numba functions (``inline="always"``: they cost nothing inside the kernels that
call them), and wrapped below for batches of configurations:

* absolute link angles ``phi_i = q_1 + ... + q_i`` as their cosines and sines;
* the **DEM** (fixed-base chain, joint 1 at the system CoM): joint positions, CoM
  positions ``c_i = sum_{k<i} W_k e(phi_k) + lc_i e(phi_i)`` and the CoM Jacobians
  ``d c_i / d q_j = sum_{k=j}^{i-1} W_k e_perp(phi_k) + lc_i e_perp(phi_i)`` (j <= i);
* the **SM** through Build SM (from the end-effector, common to SM and DEM, back along the
  chain): body-frame origins, body-fixed points in the inertial frame and the Jacobian of
  a point fixed in a body (every joint moves it, the base attitude included).

The DEM joints and the end-effector Jacobian are the CoM formulas at ``lc = W`` (joint
i+1 is the point ``W_i`` along link i).

Users: :mod:`ffplanner.core.dynamics` (the fd kernel: mass matrix and bias from the CoM
Jacobians), :mod:`ffplanner.core.kinematics` (the batched Python API: DEM joints, end-effector
and its Jacobian), :mod:`ffplanner.core.momentum` (the zero-momentum attitude gradient),
:mod:`ffplanner.collision.world` and :mod:`ffplanner.collision.distance` (SAT and signed
distances of the placed bodies), :mod:`ffplanner.trajopt.clearance` (distance gradients).

Conventions: ``q`` relative angles [rad] (base attitude first), lengths [m], inertial
frame with its origin at the system CoM, ``e(phi) = (cos, sin)``, ``e_perp = (-sin, cos)``.
The arithmetic of each function (and its order) is fixed: the propagation that the
planner's plans depend on is bitwise reproducible through it.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ffplanner.model.loading import ArmModel

__all__ = ["sm_lengths", "cos_sin_relative", "cos_sin_absolute", "dem_com_positions",
           "dem_com_jacobian", "sm_origins", "sm_frames", "placement_scratch", "place_bodies",
           "sm_point_jacobian", "sm_frames_batch", "dem_com_positions_batch",
           "dem_com_jacobians_batch", "dem_joints", "dem_end_effector_jacobian",
           "dem_end_effector_jacobians_batch"]

_jit = numba.njit(cache=True, nogil=True, inline="always")


def sm_lengths(model: ArmModel) -> np.ndarray:
    """Joint-to-joint lengths along the SM [m], (n+1,) float64: the base's CoM -> joint 2
    (``R_1``), then each link's joint i -> joint i+1 (``L_i + R_i``)."""
    return np.concatenate(([model.R[0]], (model.L + model.R)[1:])).astype(np.float64)


# ----------------------------------------------------------------------------- angles


@_jit
def cos_sin_relative(q, qo, c, s):  # pragma: no cover - compiled
    """``c[i], s[i]`` = cos, sin of the absolute angle ``q[qo] + ... + q[qo + i]`` for the
    ``len(c)`` bodies (``qo``: offset of the first angle in ``q``, no view made)."""
    phi = 0.0
    for i in range(c.shape[0]):
        phi += q[qo + i]
        c[i] = math.cos(phi)
        s[i] = math.sin(phi)


@_jit
def cos_sin_absolute(phi, c, s):  # pragma: no cover - compiled
    """``c[i], s[i]`` = cos, sin of the absolute angles ``phi`` [rad]."""
    for i in range(c.shape[0]):
        c[i] = math.cos(phi[i])
        s[i] = math.sin(phi[i])


# ----------------------------------------------------------------------------- DEM


@_jit
def dem_com_positions(W, lc, c, s, cx, cy):  # pragma: no cover - compiled
    """DEM CoM positions [m] ``(cx[i], cy[i])`` from the cos / sin of the absolute angles."""
    px = 0.0
    py = 0.0
    for i in range(W.shape[0]):
        cx[i] = px + lc[i] * c[i]
        cy[i] = py + lc[i] * s[i]
        px += W[i] * c[i]
        py += W[i] * s[i]


@_jit
def dem_com_jacobian(i, W, lc, c, s, jx, jy):  # pragma: no cover - compiled
    """Column j <= i of the Jacobian of DEM CoM i [m/rad] into ``(jx[j], jy[j])``, built
    from j = i back to 0; entries j > i (zero) are not written."""
    px = -lc[i] * s[i]
    py = lc[i] * c[i]
    for j in range(i, -1, -1):
        if j < i:
            px -= W[j] * s[j]
            py += W[j] * c[j]
        jx[j] = px
        jy[j] = py


@_jit
def dem_joints(W, c, s, px, py):  # pragma: no cover - compiled
    """DEM joints 2 .. n+1 and the end-effector [m] into ``(px[i], py[i])`` (joint 1 is the
    origin): joint i+1 is the point ``W_i`` along link i, i.e. :func:`dem_com_positions`
    with ``lc = W`` (``px[n-1], py[n-1]`` is the end-effector ``sum_i W_i e(phi_i)``)."""
    dem_com_positions(W, W, c, s, px, py)


@_jit
def dem_end_effector_jacobian(W, c, s, jx, jy):  # pragma: no cover - compiled
    """Jacobian of the DEM end-effector [m/rad] into ``(jx[j], jy[j])`` (every column):
    :func:`dem_com_jacobian` of the point ``W_i`` along the last link i,
    ``d p_ee / d q_j = sum_{k >= j} W_k e_perp(phi_k)``."""
    n = W.shape[0]
    dem_com_jacobian(n - 1, W, W, c, s, jx, jy)


# ----------------------------------------------------------------------------- SM


@_jit
def sm_origins(W, lengths, c, s, ox, oy):  # pragma: no cover - compiled
    """Build SM: body-frame origins ``(ox[i], oy[i])`` [m] from the cos / sin of the
    absolute angles: the end-effector ``sum_i W_i e_i``, then back joint by joint."""
    n = W.shape[0]
    ex = 0.0
    ey = 0.0
    for i in range(n):
        ex += W[i] * c[i]
        ey += W[i] * s[i]
    px = ex
    py = ey
    for i in range(n - 1, -1, -1):
        px -= lengths[i] * c[i]
        py -= lengths[i] * s[i]
        ox[i] = px
        oy[i] = py


@_jit
def sm_frames(q, W, lengths, ox, oy, c, s):  # pragma: no cover - compiled
    """Build SM from relative angles ``q`` (n+1,): origins into ``(ox, oy)`` [m] and the
    cos / sin of the absolute angles into ``(c, s)``."""
    cos_sin_relative(q, 0, c, s)
    sm_origins(W, lengths, c, s, ox, oy)


@_jit
def placement_scratch(n, V):  # pragma: no cover - compiled
    """Scratch of :func:`sm_frames` and :func:`place_bodies` for n bodies of up to V
    vertices: ``world`` (n, V, 2), ``bmin``, ``bmax`` (n, 2), ``ox``, ``oy``, ``c``, ``s``
    (n,)."""
    return (np.empty((n, V, 2)), np.empty((n, 2)), np.empty((n, 2)), np.empty(n),
            np.empty(n), np.empty(n), np.empty(n))


@_jit
def place_bodies(shapes, shape_n, ox, oy, c, s, world, bmin, bmax):  # pragma: no cover
    """Body-fixed points to the inertial frame: vertex v of body i (``shapes[i, v]``, body
    frame [m]) into ``world[i, v]``; each body's bounding box into ``bmin[i], bmax[i]``."""
    for i in range(ox.shape[0]):
        bmin[i, 0] = math.inf
        bmin[i, 1] = math.inf
        bmax[i, 0] = -math.inf
        bmax[i, 1] = -math.inf
        for v in range(shape_n[i]):
            x = shapes[i, v, 0]
            y = shapes[i, v, 1]
            wx = ox[i] + c[i] * x - s[i] * y
            wy = oy[i] + s[i] * x + c[i] * y
            world[i, v, 0] = wx
            world[i, v, 1] = wy
            bmin[i, 0] = min(bmin[i, 0], wx)
            bmin[i, 1] = min(bmin[i, 1], wy)
            bmax[i, 0] = max(bmax[i, 0], wx)
            bmax[i, 1] = max(bmax[i, 1], wy)


@_jit
def sm_point_jacobian(i, px, py, sign, nx, ny, W, lengths, ox, oy, c, s,
                      row):  # pragma: no cover - compiled
    """``row[j] += sign * n . d p / d q_j`` [m/rad] for the point ``p = (px, py)`` fixed in
    SM body i (origins and cos / sin from :func:`sm_frames`).

    Body i's origin is ``o_i = sum_k a_ik e(phi_k)``, ``a_ik = W_k - [k >= i] len_k``, so
    ``d p / d q_j = sum_{k >= j} a_ik e_perp(phi_k) + [j <= i] perp(p - o_i)``.
    """
    acc_x = 0.0  # sum_{k >= j} a_ik e_perp(phi_k), built from the last joint back
    acc_y = 0.0
    for j in range(W.shape[0] - 1, -1, -1):
        a = W[j] - (lengths[j] if j >= i else 0.0)
        acc_x -= a * s[j]
        acc_y += a * c[j]
        gx = acc_x
        gy = acc_y
        if j <= i:  # the body turns with joint j: perp(p - o_i)
            gx -= py - oy[i]
            gy += px - ox[i]
        row[j] += sign * (nx * gx + ny * gy)


# ----------------------------------------------------------------------------- batches


@numba.njit(cache=True, nogil=True)
def sm_frames_batch(Q, W, lengths, O, C, S):  # pragma: no cover - compiled
    """Build SM for each row of ``Q`` (K, n+1): origins into ``O`` (K, n+1, 2) [m], cos /
    sin of the absolute angles into ``C``, ``S`` (K, n+1)."""
    n = W.shape[0]
    ox = np.empty(n)
    oy = np.empty(n)
    for r in range(Q.shape[0]):
        sm_frames(Q[r], W, lengths, ox, oy, C[r], S[r])
        for i in range(n):
            O[r, i, 0] = ox[i]
            O[r, i, 1] = oy[i]


@numba.njit(cache=True, nogil=True)
def dem_com_positions_batch(Q, W, lc, P):  # pragma: no cover - compiled
    """DEM CoM positions for each row of ``Q`` (K, n+1) into ``P`` (K, n+1, 2) [m]; with
    ``lc = W`` the DEM joints 2 .. n+1 and the end-effector (:func:`dem_joints`)."""
    n = W.shape[0]
    c = np.empty(n)
    s = np.empty(n)
    cx = np.empty(n)
    cy = np.empty(n)
    for r in range(Q.shape[0]):
        cos_sin_relative(Q[r], 0, c, s)
        dem_com_positions(W, lc, c, s, cx, cy)
        for i in range(n):
            P[r, i, 0] = cx[i]
            P[r, i, 1] = cy[i]


@numba.njit(cache=True, nogil=True)
def dem_com_jacobians_batch(Q, W, lc, J, C, S):  # pragma: no cover - compiled
    """DEM CoM Jacobians for each row of ``Q`` (K, n+1) into ``J`` (K, n+1 links, 2,
    n+1 joints) [m/rad] (zero where j > i), cos / sin of the absolute angles into C, S."""
    n = W.shape[0]
    jx = np.empty(n)
    jy = np.empty(n)
    for r in range(Q.shape[0]):
        cos_sin_relative(Q[r], 0, C[r], S[r])
        for i in range(n):
            dem_com_jacobian(i, W, lc, C[r], S[r], jx, jy)
            for j in range(n):
                J[r, i, 0, j] = jx[j] if j <= i else 0.0
                J[r, i, 1, j] = jy[j] if j <= i else 0.0


@numba.njit(cache=True, nogil=True)
def dem_end_effector_jacobians_batch(Q, W, J):  # pragma: no cover - compiled
    """DEM end-effector Jacobians (:func:`dem_end_effector_jacobian`) for each row of ``Q``
    (K, n+1) into ``J`` (K, 2, n+1) [m/rad]."""
    n = W.shape[0]
    c = np.empty(n)
    s = np.empty(n)
    for r in range(Q.shape[0]):
        cos_sin_relative(Q[r], 0, c, s)
        dem_end_effector_jacobian(W, c, s, J[r, 0], J[r, 1])
