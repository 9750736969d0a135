"""Bounded least squares with a batched forward-difference Jacobian (the shooting solves of
the bridge, the goal steering and the arrival's path shape).

Both solvers do their linear algebra in :mod:`ffplanner.core.detmath` (fixed order of
operations, no BLAS / LAPACK): the same residuals give the same bits on any x86-64 CPU
(docs/determinism.md)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.planners.rrt.trf import trf_least_squares

__all__ = ["least_squares_batched"]


def least_squares_batched(residual: Callable[[np.ndarray], np.ndarray], u0: np.ndarray,
                          lim: np.ndarray, max_jac: int, h: float = 1e-7,
                          lower: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bounded least squares, ``lower <= u <= lim`` (``lower`` defaults to ``-lim``), with
    the trust-region reflective method (scipy's, step for step: :mod:`.trf`).

    ``residual`` maps rows of U (B, P) to rows of r (B, M); the forward-difference
    Jacobian is one batched call with the rows u + h e_i.
    """
    P = len(u0)
    eye = h * np.eye(P)

    def fun(u: np.ndarray) -> np.ndarray:
        return residual(u[None])[0]

    def jac(u: np.ndarray) -> np.ndarray:
        step = np.where(u + h > lim, -eye, eye)  # stay inside the bounds
        R = residual(np.vstack([u, u + step]))
        return (R[1:] - R[0]).T / np.diag(step)

    lo = -lim if lower is None else lower
    pad = 1e-9 * (lim - lo)
    u0 = np.clip(u0, lo + pad, lim - pad)
    return trf_least_squares(fun, jac, u0, lo, lim, max_nfev=max_jac * 2,
                             xtol=1e-12, ftol=1e-12, gtol=1e-12)


def levenberg_marquardt_batched(residual: Callable[[np.ndarray], np.ndarray], u0: np.ndarray,
                                lower: np.ndarray, upper: np.ndarray, max_iter: int,
                                done: Callable[[np.ndarray], bool] | None = None,
                                h: float = 1e-7) -> tuple[np.ndarray, np.ndarray]:
    """A small projected Levenberg-Marquardt for few unknowns and a cheap batched residual.

    ``residual`` maps rows of U (B, P) to rows of r (B, M).  Each iteration evaluates the
    forward-difference Jacobian in one batched call (P + 1 rows) and takes damped
    Gauss-Newton steps clipped to ``[lower, upper]``, raising the damping until the cost
    falls; it stops after ``max_iter`` Jacobians, when ``done(r)`` holds, or when no step
    lowers the cost.  Returns ``(u, r)``.
    """
    P = len(u0)
    u = np.clip(np.asarray(u0, dtype=float), lower, upper)
    r = residual(u[None])[0]
    cost = dm.dot(r, r)
    lam = 1e-3
    eye = h * np.eye(P)
    for _ in range(max_iter):
        if done is not None and done(r):
            break
        step = np.where(u + h > upper, -eye, eye)
        R = residual(np.vstack([u, u + step]))
        J = (R[1:] - R[0]).T / np.diag(step)  # (M, P)
        H, g = dm.gram(J), dm.rmatvec(J, r)
        scale = np.diag(H) + 1e-12
        while lam < 1e8:
            du = -dm.solve(H + lam * np.diag(scale), g)
            un = np.clip(u + du, lower, upper)
            rn = residual(un[None])[0]
            cn = dm.dot(rn, rn)
            if cn < cost:
                u, r, cost = un, rn, cn
                lam = max(lam / 4.0, 1e-9)
                break
            lam *= 5.0
        else:
            break
    return u, r
