"""Bounded least squares with a batched forward-difference Jacobian (the shooting solves of
the bridge, the goal steering and the arrival's path shape)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["least_squares_batched"]


def least_squares_batched(residual: Callable[[np.ndarray], np.ndarray], u0: np.ndarray,
                          lim: np.ndarray, max_jac: int, h: float = 1e-7,
                          lower: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bounded least squares, ``lower <= u <= lim`` (``lower`` defaults to ``-lim``), with
    scipy's trust-region reflective method.

    ``residual`` maps rows of U (B, P) to rows of r (B, M); the forward-difference
    Jacobian is one batched call with the rows u + h e_i.
    """
    from scipy.optimize import least_squares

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
    sol = least_squares(fun, u0, jac=jac, bounds=(lo, lim), method="trf", x_scale="jac",
                        xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=max_jac * 2)
    return sol.x, sol.fun
