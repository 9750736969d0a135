"""The momentum form over joint space and its curvature: how joint loops turn the base.

Under zero angular momentum the base attitude obeys ``d theta_1 = A(q_a) . d q_a`` with
the **connection form** ``A = -M_1a / M_11`` (:func:`ffplanner.core.momentum.attitude_gradient`,
the compiled kernel built on :mod:`ffplanner.core.kincore`; no second mass-matrix formula).
``A`` does not depend on the base attitude, so the form lives on the space of the n
actuated joints.  It is not exact: its **curvature**, the 2-form

    F_ij(q_a) = dA_j / dq_i - dA_i / dq_j            [rad / rad^2]

is not zero, and by Stokes' theorem a closed joint loop ``gamma`` turns the base by

    Delta theta_1 = oint_gamma A . dq = iint_S F        (S any surface with boundary gamma)

with the joints back where they started (the "falling cat").  For two actuated joints
``F`` is one scalar field ``F_12(q_2, q_3)``: a loop traversed counter-clockwise in the
(q_2, q_3) plane turns the base by the integral of ``F_12`` over the area it encloses.

How F is computed: a **central difference of the compiled gradient kernel** (step
``h = 1e-5`` rad; error O(h^2 A''') ~ 1e-10 plus rounding ~ eps |A| / h ~ 1e-11), all
2n perturbed configurations of every point in one batched call of the kernel.
Angles [rad]; ``q_a`` are the relative joint angles of the actuated joints (the DEM
angles without the base attitude).
"""

from __future__ import annotations

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.core.momentum import attitude_along, attitude_gradient
from ffplanner.model.dem import DEMParameters

__all__ = ["connection", "curvature", "curvature_12", "loop_rotation", "area_integral",
           "circle_loop", "CURVATURE_STEP"]

#: the central-difference step of :func:`curvature` [rad]
CURVATURE_STEP = 1e-5


def connection(dem: DEMParameters, Qa: np.ndarray) -> np.ndarray:
    """The connection form ``A(q_a) = -M_1a / M_11`` [rad / rad], (..., n) -> (..., n):
    the base rate per unit joint rate under zero angular momentum."""
    return attitude_gradient(dem, Qa)


def curvature(dem: DEMParameters, Qa: np.ndarray, h: float = CURVATURE_STEP) -> np.ndarray:
    """The curvature 2-form ``F_ij = dA_j/dq_i - dA_i/dq_j`` [rad / rad^2] at joint angles
    ``Qa`` (..., n) -> (..., n, n), antisymmetric (central differences of step ``h``)."""
    Qa = np.asarray(Qa, dtype=float)
    n = Qa.shape[-1]
    E = h * np.eye(n)
    # rows: +h e_i then -h e_i for every i, for every point, in one compiled call
    pts = np.concatenate([Qa[..., None, :] + E, Qa[..., None, :] - E], axis=-2)
    g = attitude_gradient(dem, pts)  # (..., 2n, n)
    D = (g[..., :n, :] - g[..., n:, :]) / (2.0 * h)  # D[..., i, j] = dA_j / dq_i
    return D - np.swapaxes(D, -1, -2)


def curvature_12(dem: DEMParameters, Qa: np.ndarray) -> np.ndarray:
    """``F_12`` of the first two actuated joints [rad / rad^2], (..., n) -> (...): the
    whole curvature for a two-joint arm (positive: a counter-clockwise loop in the
    (q_2, q_3) plane turns the base counter-clockwise)."""
    return curvature(dem, Qa)[..., 0, 1]


def circle_loop(base: np.ndarray, u: np.ndarray, v: np.ndarray, radius: float,
                phi: np.ndarray) -> np.ndarray:
    """Points (len(phi), n) of the joint-space circle through ``base`` [rad]: centre
    ``base - radius u``, in the plane of the orthonormal ``u``, ``v``;
    ``q(phi) = base + radius ((cos phi - 1) u + sin phi v)`` (``phi = 0`` at ``base``;
    increasing ``phi`` runs from ``u`` towards ``v``)."""
    phi = np.asarray(phi, dtype=float)[:, None]
    # (the C library's cos / sin: the reorientation steers with these points, and numpy's
    # loops depend on the CPU, docs/determinism.md)
    return base + radius * ((dm.cos(phi) - 1.0) * u + dm.sin(phi) * v)


def loop_rotation(dem: DEMParameters, loop: np.ndarray) -> float:
    """Net base rotation [rad] of a closed joint path ``loop`` (N, n), first point = last:
    the path integral of the connection (trapezoids: sample finely)."""
    return float(attitude_along(dem, 0.0, loop)[-1])


def area_integral(dem: DEMParameters, base: np.ndarray, u: np.ndarray, v: np.ndarray,
                  radius: float, nodes: int = 24) -> float:
    """The integral of the curvature over the disc of :func:`circle_loop` [rad]:
    ``iint F(u, v) dA`` in polar coordinates about the centre (Gauss-Legendre in the radius,
    the trapezoid rule in the angle), with the orientation of a loop run with increasing
    ``phi``."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    rho = 0.5 * radius * (x + 1.0)
    wr = 0.5 * radius * w
    ang = np.linspace(0.0, 2.0 * np.pi, 2 * nodes, endpoint=False)
    centre = base - radius * u
    P = (centre + rho[:, None, None] * (np.cos(ang)[None, :, None] * u
                                        + np.sin(ang)[None, :, None] * v))
    F = curvature(dem, P)  # (nodes, 2 nodes, n, n)
    Fuv = np.einsum("...ij,i,j->...", F, u, v)
    return float(np.sum(wr[:, None] * rho[:, None] * Fuv) * (2.0 * np.pi / len(ang)))
