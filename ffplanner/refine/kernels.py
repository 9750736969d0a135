"""Compiled kernels of the refinement's action models: one optimiser step and its cost.

One optimiser step of length ``h = k dt`` holds the actuated torques ``u`` [N m] for ``k``
integration steps of the plan's integrator at the plan's ``dt`` -- the very arithmetic of
:class:`ffplanner.integrators.BatchPropagator` (its compiled ``_propagate`` is called), so
the optimiser's motion *is* the re-simulation the certificate checks, bit for bit.

Derivatives of the step (``Fx``, ``Fu``) are central differences: the nominal and the
``2 (nx + nu)`` perturbed starts are integrated in one batched call, which also gives the
sensitivity of every intermediate state, used for the clearance at the sub-steps.

The running cost of a step, integrated over its ``h`` seconds (Gauss-Newton Hessians):

* effort ``w_u sum_j (u_j / lim_j)^2``;
* state bounds ``w_b |x - clip(x, lo, hi)|^2`` at the step's start (joint limits, rate bound);
* clearance ``w_c max(0, margin_p - d_p)^2`` for every pair p at the step's start and its
  ``k - 1`` intermediate states (each weighted ``h / k``); a step whose pairs are all
  farther than ``margin_p + band`` at both its ends costs nothing (and is not sampled).
"""

from __future__ import annotations

import numba
import numpy as np

from ..integrators import _propagate
from .clearance import _clearance_kernel

__all__ = ["step_calc", "step_calc_diff", "FD_EPS"]

#: central-difference step, relative to each variable's scale (1 for states, the torque
#: limit for torques)
FD_EPS = 1e-5


@numba.njit(cache=True, nogil=True)
def _clearance_cost(q, ct, lb, w, band, d, J):  # pragma: no cover - compiled
    """0.5 w sum max(0, lb - d)^2 at configuration q; fills d (and J when near)."""
    W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs = ct
    _clearance_kernel(q, W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs,
                      False, d, J)
    c = 0.0
    near = False
    for p in range(d.shape[0]):
        if d[p] < lb[p] + band:
            near = True
        if d[p] < lb[p]:
            c += 0.5 * w * (lb[p] - d[p]) ** 2
    return c, near


@numba.njit(cache=True, nogil=True)
def _far(x0, x1, ct, lb, band, d, J):  # pragma: no cover - compiled
    """True when every pair is beyond its margin + band at both ends of the step (then
    the step is skipped: within one step a body moves much less than the band)."""
    n1 = J.shape[1]
    for end in range(2):
        q = (x0 if end == 0 else x1)[:n1].copy()
        _clearance_cost(q, ct, lb, 0.0, band, d, J)
        for p in range(d.shape[0]):
            if d[p] < lb[p] + band:
                return False
    return True


@numba.njit(cache=True, nogil=True)
def step_calc(x, u, dyn, cost, ct, xnext):  # pragma: no cover - compiled
    """Next state into ``xnext`` and the step's running cost (see the module)."""
    W, lc, m, I, dt, steps, method = dyn
    lim, w_u, h, lo, hi, w_b, lb, w_c, band = cost
    n1 = W.shape[0]
    nx = 2 * n1
    X0 = np.empty((1, nx))
    X0[0] = x
    TAU = np.zeros((1, n1))
    TAU[0, 1:] = u
    out = np.empty((1, steps, nx))
    _propagate(X0, TAU, W, lc, m, I, dt, steps, method, out)
    xnext[:] = out[0, steps - 1]
    c = 0.0
    for j in range(u.shape[0]):
        c += 0.5 * w_u * (u[j] / lim[j]) ** 2
    for i in range(nx):
        e = x[i] - min(max(x[i], lo[i]), hi[i])
        c += 0.5 * w_b * e * e
    cost_total = h * c
    P = lb.shape[0]
    if P:
        d = np.empty(P)
        J = np.empty((P, n1))
        wk = w_c * h / steps
        if _far(x, out[0, steps - 1], ct, lb, band, d, J):
            return cost_total
        for s in range(steps):
            q = x[:n1] if s == 0 else out[0, s - 1, :n1]
            cs, _ = _clearance_cost(q.copy(), ct, lb, wk, band, d, J)
            cost_total += cs
    return cost_total


@numba.njit(cache=True, nogil=True)
def step_calc_diff(x, u, dyn, cost, ct, Fx, Fu, Lx, Lu, Lxx, Luu, Lxu):  # pragma: no cover
    """Derivatives of the step and of its running cost (Gauss-Newton), into the arrays."""
    W, lc, m, I, dt, steps, method = dyn
    lim, w_u, h, lo, hi, w_b, lb, w_c, band = cost
    n1 = W.shape[0]
    nx = 2 * n1
    nu = u.shape[0]
    nz = nx + nu
    B = 1 + 2 * nz  # nominal, then +eps and -eps along each variable (central differences)
    X0 = np.empty((B, nx))
    TAU = np.zeros((B, n1))
    eps = np.empty(nz)
    for b in range(B):
        X0[b] = x
        TAU[b, 1:] = u
    for i in range(nz):
        eps[i] = FD_EPS if i < nx else FD_EPS * lim[i - nx]
        for sign in range(2):
            b = 1 + i + sign * nz
            e = eps[i] if sign == 0 else -eps[i]
            if i < nx:
                X0[b, i] += e
            else:
                TAU[b, 1 + i - nx] += e
    out = np.empty((B, steps, nx))
    _propagate(X0, TAU, W, lc, m, I, dt, steps, method, out)
    for r in range(nx):
        for i in range(nz):
            g = (out[1 + i, steps - 1, r] - out[1 + nz + i, steps - 1, r]) / (2.0 * eps[i])
            if i < nx:
                Fx[r, i] = g
            else:
                Fu[r, i - nx] = g
    # effort and state bounds (at the step's start)
    for i in range(nx):
        Lx[i] = 0.0
        for j in range(nx):
            Lxx[i, j] = 0.0
        for j in range(nu):
            Lxu[i, j] = 0.0
    for j in range(nu):
        Lu[j] = h * w_u * u[j] / lim[j] ** 2
        for k in range(nu):
            Luu[j, k] = 0.0
        Luu[j, j] = h * w_u / lim[j] ** 2
    for i in range(nx):
        e = x[i] - min(max(x[i], lo[i]), hi[i])
        if e != 0.0:
            Lx[i] += h * w_b * e
            Lxx[i, i] += h * w_b
    P = lb.shape[0]
    if P == 0:
        return
    d = np.empty(P)
    J = np.empty((P, n1))
    if _far(x, out[0, steps - 1], ct, lb, band, d, J):
        return
    wk = w_c * h / steps
    g = np.empty(nz)
    for s in range(steps):
        q = (x[:n1] if s == 0 else out[0, s - 1, :n1]).copy()
        _, near = _clearance_cost(q, ct, lb, wk, band, d, J)
        if not near:
            continue
        W_, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs = ct
        _clearance_kernel(q, W_, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs,
                          True, d, J)
        for p in range(P):
            viol = lb[p] - d[p]
            if viol <= 0.0:
                continue
            # g = d d_p / d z through the sensitivity of the sub-step state
            for i in range(nz):
                acc = 0.0
                for a in range(n1):
                    if s == 0:
                        dqa = 1.0 if i == a else 0.0
                    else:
                        dqa = (out[1 + i, s - 1, a] - out[1 + nz + i, s - 1, a]) / (2 * eps[i])
                    acc += J[p, a] * dqa
                g[i] = acc
            # cost 0.5 wk viol^2, viol = lb - d: gradient -wk viol g, GN Hessian wk g g^T
            for i in range(nz):
                gi = -wk * viol * g[i]
                if i < nx:
                    Lx[i] += gi
                else:
                    Lu[i - nx] += gi
                for j in range(nz):
                    hij = wk * g[i] * g[j]
                    if i < nx and j < nx:
                        Lxx[i, j] += hij
                    elif i < nx:
                        Lxu[i, j - nx] += hij
                    elif j >= nx:
                        Luu[i - nx, j - nx] += hij
