"""Bounded least squares by the Trust Region Reflective method, CPU-independent.

The algorithm is scipy's ``least_squares(method="trf", tr_solver="exact", x_scale="jac",
loss="linear")`` with bounds (Branch, Coleman and Li 1999; scipy/optimize/_lsq/trf.py and
common.py, BSD-3-Clause), step for step, but every inner product, matrix-vector product
and the SVD of the trust-region subproblem go through :mod:`ffplanner.core.detmath` instead of
OpenBLAS/LAPACK, whose kernels (and so the last bits of their results) depend on the CPU.
The planner's steering solves (bridge, goal steering, repair) run through it, so a seed
gives the same plan on any x86-64 CPU (docs/determinism.md).

The problems are tiny (a few to a dozen unknowns and residuals); elementwise numpy
arithmetic is exact IEEE and CPU-independent, so only the reductions are replaced.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ffplanner.core import detmath as dm

__all__ = ["trf_least_squares"]

_EPS = float(np.finfo(float).eps)


def _strictly_feasible(x: np.ndarray, lb: np.ndarray, ub: np.ndarray,
                       rstep: float) -> np.ndarray:
    """scipy's ``make_strictly_feasible``: move points on (or within rstep of) a bound in."""
    x_new = x.copy()
    if rstep == 0:
        lower, upper = x <= lb, x >= ub
    else:
        ld, ud = x - lb, ub - x
        lower = np.isfinite(lb) & (ld <= np.minimum(ud, rstep * np.maximum(1, np.abs(lb))))
        upper = np.isfinite(ub) & (ud <= np.minimum(ld, rstep * np.maximum(1, np.abs(ub))))
    lower &= ~upper  # (scipy's active-constraint rule: the upper bound wins)
    if rstep == 0:
        x_new[lower] = np.nextafter(lb[lower], ub[lower])
        x_new[upper] = np.nextafter(ub[upper], lb[upper])
    else:
        x_new[lower] = lb[lower] + rstep * np.maximum(1, np.abs(lb[lower]))
        x_new[upper] = ub[upper] - rstep * np.maximum(1, np.abs(ub[upper]))
    tight = (x_new < lb) | (x_new > ub)
    x_new[tight] = 0.5 * (lb[tight] + ub[tight])
    return x_new


def _cl_scaling(x, g, lb, ub):
    """Coleman-Li scaling vector v and its derivative dv."""
    v, dv = np.ones_like(x), np.zeros_like(x)
    mask = (g < 0) & np.isfinite(ub)
    v[mask], dv[mask] = ub[mask] - x[mask], -1
    mask = (g > 0) & np.isfinite(lb)
    v[mask], dv[mask] = x[mask] - lb[mask], 1
    return v, dv


def _jac_scale(J: np.ndarray, scale_inv_old: np.ndarray | None = None):
    scale_inv = np.sqrt(np.diag(dm.gram(J)))
    if scale_inv_old is None:
        scale_inv[scale_inv == 0] = 1
    else:
        scale_inv = np.maximum(scale_inv, scale_inv_old)
    return 1 / scale_inv, scale_inv


def _step_to_bound(x, s, lb, ub):
    nz = np.nonzero(s)
    steps = np.full_like(x, np.inf)
    with np.errstate(over="ignore"):
        steps[nz] = np.maximum((lb - x)[nz] / s[nz], (ub - x)[nz] / s[nz])
    m = np.min(steps)
    return m, np.equal(steps, m) * np.sign(s).astype(int)


def _intersect_tr(x, s, Delta):
    a = dm.dot(s, s)
    if a == 0:
        raise ValueError("`s` is zero.")
    b = dm.dot(x, s)
    c = dm.dot(x, x) - Delta * Delta
    if c > 0:
        raise ValueError("`x` is not within the trust region.")
    d = math.sqrt(b * b - a * c)
    q = -(b + math.copysign(d, b))
    t1, t2 = q / a, c / q
    return (t1, t2) if t1 < t2 else (t2, t1)


def _quadratic_1d(J, g, s, diag, s0=None):
    v = dm.matvec(J, s)
    a = 0.5 * (dm.dot(v, v) + dm.dot(s * diag, s))
    b = dm.dot(g, s)
    if s0 is None:
        return a, b
    u = dm.matvec(J, s0)
    b += dm.dot(u, v)
    c = 0.5 * dm.dot(u, u) + dm.dot(g, s0)
    b += dm.dot(s0 * diag, s)
    c += 0.5 * dm.dot(s0 * diag, s0)
    return a, b, c


def _minimize_1d(a, b, lb, ub, c=0.0):
    t = [lb, ub]
    if a != 0:
        extremum = -0.5 * b / a
        if lb < extremum < ub:
            t.append(extremum)
    y = [ti * (a * ti + b) + c for ti in t]
    i = int(np.argmin(y))
    return t[i], y[i]


def _evaluate_quadratic(J, g, s, diag):
    Js = dm.matvec(J, s)
    return 0.5 * (dm.dot(Js, Js) + dm.dot(s * diag, s)) + dm.dot(s, g)


def _solve_tr(n, m, uf, s, V, Delta, alpha0, rtol=0.01, max_iter=10):
    """scipy's ``solve_lsq_trust_region`` (More's method on the SVD)."""
    def phi_and_derivative(alpha):
        denom = s * s + alpha
        p_norm = dm.norm(suf / denom)
        return p_norm - Delta, -float(np.sum(suf * suf / (denom * denom * denom))) / p_norm

    suf = s * uf
    full_rank = m >= n and s[-1] > _EPS * m * s[0]
    if full_rank:
        p = -dm.matvec(V, uf / s)
        if dm.norm(p) <= Delta:
            return p, 0.0
    alpha_upper = dm.norm(suf) / Delta
    if full_rank:
        phi, phi_prime = phi_and_derivative(0.0)
        alpha_lower = -phi / phi_prime
    else:
        alpha_lower = 0.0
    if not full_rank and alpha0 == 0:
        alpha = max(0.001 * alpha_upper, math.sqrt(alpha_lower * alpha_upper))
    else:
        alpha = alpha0
    for _ in range(max_iter):
        if alpha < alpha_lower or alpha > alpha_upper:
            alpha = max(0.001 * alpha_upper, math.sqrt(alpha_lower * alpha_upper))
        phi, phi_prime = phi_and_derivative(alpha)
        if phi < 0:
            alpha_upper = alpha
        ratio = phi / phi_prime
        alpha_lower = max(alpha_lower, alpha - ratio)
        alpha -= (phi + Delta) * ratio / Delta
        if abs(phi) < rtol * Delta:
            break
    p = -dm.matvec(V, suf / (s * s + alpha))
    p *= Delta / dm.norm(p)
    return p, alpha


def _select_step(x, J_h, diag_h, g_h, p, p_h, d, Delta, lb, ub, theta):
    """scipy's ``select_step``: the trust-region step, its reflection or the scaled
    anti-gradient, whichever lowers the quadratic model most."""
    if np.all((x + p >= lb) & (x + p <= ub)):
        return p, p_h, -_evaluate_quadratic(J_h, g_h, p_h, diag_h)
    p_stride, hits = _step_to_bound(x, p, lb, ub)
    r_h = p_h.copy()
    r_h[hits.astype(bool)] *= -1
    r = d * r_h
    p = p * p_stride
    p_h = p_h * p_stride
    x_on_bound = x + p
    _, to_tr = _intersect_tr(p_h, r_h, Delta)
    to_bound, _ = _step_to_bound(x_on_bound, r, lb, ub)
    r_stride = min(to_bound, to_tr)
    if r_stride > 0:
        r_stride_l = (1 - theta) * p_stride / r_stride
        r_stride_u = theta * to_bound if r_stride == to_bound else to_tr
    else:
        r_stride_l, r_stride_u = 0.0, -1.0
    if r_stride_l <= r_stride_u:
        a, b, c = _quadratic_1d(J_h, g_h, r_h, diag_h, s0=p_h)
        r_stride, r_value = _minimize_1d(a, b, r_stride_l, r_stride_u, c=c)
        r_h = r_h * r_stride + p_h
        r = r_h * d
    else:
        r_value = math.inf
    p = p * theta
    p_h = p_h * theta
    p_value = _evaluate_quadratic(J_h, g_h, p_h, diag_h)
    ag_h = -g_h
    ag = d * ag_h
    to_tr = Delta / dm.norm(ag_h)
    to_bound, _ = _step_to_bound(x, ag, lb, ub)
    ag_stride = theta * to_bound if to_bound < to_tr else to_tr
    a, b = _quadratic_1d(J_h, g_h, ag_h, diag_h)
    ag_stride, ag_value = _minimize_1d(a, b, 0.0, ag_stride)
    if p_value < r_value and p_value < ag_value:
        return p, p_h, -p_value
    if r_value < p_value and r_value < ag_value:
        return r, r_h, -r_value
    return ag * ag_stride, ag_h * ag_stride, -ag_value


def _update_radius(Delta, actual, predicted, step_norm, bound_hit):
    if predicted > 0:
        ratio = actual / predicted
    elif predicted == actual == 0:
        ratio = 1.0
    else:
        ratio = 0.0
    if ratio < 0.25:
        Delta = 0.25 * step_norm
    elif ratio > 0.75 and bound_hit:
        Delta *= 2.0
    return Delta, ratio


def _converged(dF, F, dx_norm, x_norm, ratio, ftol, xtol) -> bool:
    return (dF < ftol * F and ratio > 0.25) or dx_norm < xtol * (xtol + x_norm)


def trf_least_squares(fun: Callable[[np.ndarray], np.ndarray],
                      jac: Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                      lb: np.ndarray, ub: np.ndarray, max_nfev: int, ftol: float = 1e-12,
                      xtol: float = 1e-12, gtol: float = 1e-12
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Minimise ``0.5 |fun(x)|^2`` subject to ``lb <= x <= ub`` (finite, lb < ub).

    ``fun`` maps x (n,) to residuals (m,), ``jac`` x to the Jacobian (m, n).  Stops as
    scipy's does (gtol on the scaled gradient, ftol / xtol on a step, ``max_nfev``
    evaluations of ``fun``).  Returns ``(x, fun(x))``.
    """
    lb, ub = np.asarray(lb, dtype=float), np.asarray(ub, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    if np.any(lb >= ub) or not np.all((x0 >= lb) & (x0 <= ub)):
        raise ValueError("trf_least_squares: x0 must lie within lb < ub")
    x = _strictly_feasible(x0, lb, ub, rstep=1e-10)
    f = np.asarray(fun(x), dtype=float)
    J = np.asarray(jac(x), dtype=float)
    nfev = 1
    m, n = J.shape
    cost = 0.5 * dm.dot(f, f)
    g = dm.rmatvec(J, f)
    scale, scale_inv = _jac_scale(J)
    Delta = None
    alpha = 0.0
    while True:
        v, dv = _cl_scaling(x, g, lb, ub)
        if Delta is None:  # the first radius, from the scaled start
            v0 = v.copy()
            v0[dv != 0] *= scale_inv[dv != 0]
            Delta = dm.norm(x * scale_inv / np.sqrt(v0)) or 1.0
        if np.max(np.abs(g * v), initial=0.0) < gtol or nfev == max_nfev:
            break
        g_norm = float(np.max(np.abs(g * v), initial=0.0))
        v[dv != 0] *= scale_inv[dv != 0]
        d = np.sqrt(v) * scale
        diag_h = g * dv * scale
        g_h = d * g
        J_h = J * d
        U, s, V = dm.svd(np.vstack([J_h, np.diag(np.sqrt(diag_h))]))
        uf = dm.rmatvec(U, np.concatenate([f, np.zeros(n)]))
        theta = max(0.995, 1 - g_norm)
        actual = -1.0
        done = False
        while actual <= 0 and nfev < max_nfev:
            p_h, alpha = _solve_tr(n, m, uf, s, V, Delta, alpha)
            p = d * p_h
            step, step_h, predicted = _select_step(x, J_h, diag_h, g_h, p, p_h, d, Delta,
                                                   lb, ub, theta)
            x_new = _strictly_feasible(x + step, lb, ub, rstep=0)
            f_new = np.asarray(fun(x_new), dtype=float)
            nfev += 1
            step_h_norm = dm.norm(step_h)
            if not np.all(np.isfinite(f_new)):
                Delta = 0.25 * step_h_norm
                continue
            cost_new = 0.5 * dm.dot(f_new, f_new)
            actual = cost - cost_new
            Delta_new, ratio = _update_radius(Delta, actual, predicted, step_h_norm,
                                              step_h_norm > 0.95 * Delta)
            if _converged(actual, cost, dm.norm(step), dm.norm(x), ratio, ftol, xtol):
                done = True
                break
            alpha *= Delta / Delta_new
            Delta = Delta_new
        if actual > 0:
            x, f, cost = x_new, f_new, cost_new
            if done:
                break
            J = np.asarray(jac(x), dtype=float)
            g = dm.rmatvec(J, f)
            scale, scale_inv = _jac_scale(J, scale_inv)
        elif done:
            break
    return x, f
