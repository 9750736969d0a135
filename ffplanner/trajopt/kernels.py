"""Compiled kernels of the refinement's action models: one optimiser step and its cost.

One optimiser step of length ``h`` holds the actuated torques ``u`` [N m]; the state is
integrated over it by ``substeps`` steps of RK4 or Euler (the compiled ``_propagate`` of
:class:`ffplanner.core.integrators.BatchPropagator`; with the plan's integrator and dt it *is*
the re-simulation the certificate checks, bit for bit).  Derivatives (``Fx``, ``Fu``) are
forward differences: the nominal and the ``nx + nu`` perturbed starts are integrated in one
batched call.

The running cost of a step, integrated over its ``h`` seconds (Gauss-Newton Hessians):

* effort ``w_u sum_j (u_j / lim_j)^2``;
* state bounds ``w_b |x - clip(x, lo, hi)|^2`` at the step's start (joint limits, rate bound);
* clearance ``w_c r(margin_p - d_p)^2`` for every pair p at ``samples`` instants of the
  step (each weighted ``h / samples``): the configurations there are the cubic Hermite
  interpolation of the step's two end states ``(q, dq)`` -- within ``h^4 max|q''''| / 384``
  of the integrated motion -- and their sensitivities follow from ``Fx``, ``Fu``.  A step
  whose pairs are all farther than ``margin_p + band`` at both its ends costs nothing (and
  is not sampled: within one step a body moves much less than the band).  ``r(z)`` is
  ``max(0, z)`` or, with ``soft > 0`` [m], the smooth ``soft log(1 + exp(z / soft))``
  (no kink at the margin for the Gauss-Newton model to trip on).
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core.integrators import _propagate
from ffplanner.trajopt.clearance import _clearance_kernel

__all__ = ["step_calc", "step_calc_diff", "running_value", "hermite", "FD_EPS"]

#: forward-difference step, relative to each variable's scale (1 for states, the torque
#: limit for torques); central differences were tried: twice the cost, the same iterations
FD_EPS = 1e-7


@numba.njit(cache=True, nogil=True, inline="always")
def hermite(t):  # pragma: no cover - compiled
    """Cubic Hermite basis at t in [0, 1]: weights of q0, h dq0, q1, h dq1."""
    t2 = t * t
    t3 = t2 * t
    return 2 * t3 - 3 * t2 + 1.0, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2


@numba.njit(cache=True, nogil=True, inline="always")
def _barrier(z, soft):  # pragma: no cover - compiled
    """The clearance residual r(z) of the violation z = margin - d [m] and dr/dz: max(0, z)
    (soft = 0) or its smooth version soft * log(1 + exp(z / soft))."""
    if soft <= 0.0:
        return (z, 1.0) if z > 0.0 else (0.0, 0.0)
    y = z / soft
    if y > 30.0:
        return z, 1.0
    e = np.exp(y)
    return soft * np.log1p(e), e / (1.0 + e)


@numba.njit(cache=True, nogil=True)
def _distances(q, ct, grad, d, J):  # pragma: no cover - compiled
    W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs = ct
    _clearance_kernel(q, W, lengths, shapes, shape_n, obst, obst_n, pairs, self_pairs,
                      grad, d, J)


@numba.njit(cache=True, nogil=True)
def _far(x0, x1, ct, lb, band, d, J):  # pragma: no cover - compiled
    """True when every pair is beyond its margin + band at both ends of the step."""
    n1 = J.shape[1]
    for end in range(2):
        q = (x0 if end == 0 else x1)[:n1].copy()
        _distances(q, ct, False, d, J)
        for p in range(d.shape[0]):
            if d[p] < lb[p] + band:
                return False
    return True


@numba.njit(cache=True, nogil=True)
def _sample(x0, x1, h, t, q):  # pragma: no cover - compiled
    """The Hermite-interpolated configuration at t in [0, 1] of the step into q."""
    n1 = q.shape[0]
    a, b, c, e = hermite(t)
    for i in range(n1):
        q[i] = a * x0[i] + b * h * x0[n1 + i] + c * x1[i] + e * h * x1[n1 + i]


@numba.njit(cache=True, nogil=True)
def _integrate(X0, TAU, dyn):  # pragma: no cover - compiled
    W, lc, m, I, dt, steps, method = dyn
    out = np.empty((X0.shape[0], steps, X0.shape[1]))
    _propagate(X0, TAU, W, lc, m, I, dt, steps, method, out)
    return out


@numba.njit(cache=True, nogil=True)
def running_value(x, u, cost):  # pragma: no cover - compiled
    """The step's effort and state-bound cost (see the module), integrated over h."""
    lim, w_u, h, lo, hi, w_b = cost[0], cost[1], cost[2], cost[3], cost[4], cost[5]
    c = 0.0
    for j in range(u.shape[0]):
        c += 0.5 * w_u * (u[j] / lim[j]) ** 2
    for i in range(x.shape[0]):
        e = x[i] - min(max(x[i], lo[i]), hi[i])
        c += 0.5 * w_b * e * e
    return h * c


@numba.njit(cache=True, nogil=True)
def step_calc(x, u, dyn, cost, ct, xnext):  # pragma: no cover - compiled
    """Next state into ``xnext`` and the step's running cost (see the module)."""
    lim, w_u, h, lo, hi, w_b, lb, w_c, band, samples, soft = cost
    n1 = dyn[0].shape[0]
    nx = 2 * n1
    X0 = np.empty((1, nx))
    X0[0] = x
    TAU = np.zeros((1, n1))
    TAU[0, 1:] = u
    out = _integrate(X0, TAU, dyn)
    xnext[:] = out[0, out.shape[1] - 1]
    total = running_value(x, u, cost)
    P = lb.shape[0]
    if P == 0:
        return total
    d = np.empty(P)
    J = np.empty((P, n1))
    if _far(x, xnext, ct, lb, band, d, J):
        return total
    wk = w_c * h / samples
    q = np.empty(n1)
    for s in range(samples):
        _sample(x, xnext, h, s / samples, q)
        _distances(q, ct, False, d, J)
        for p in range(P):
            z = lb[p] - d[p]
            if z > -band:
                r, _ = _barrier(z, soft)
                total += 0.5 * wk * r * r
    return total


@numba.njit(cache=True, nogil=True)
def _effort_and_bounds(x, u, cost, Lx, Lu, Lxx, Luu, Lxu):  # pragma: no cover - compiled
    lim, w_u, h, lo, hi, w_b = cost[0], cost[1], cost[2], cost[3], cost[4], cost[5]
    nx = x.shape[0]
    nu = u.shape[0]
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


@numba.njit(cache=True, nogil=True)
def step_calc_diff(x, u, dyn, cost, ct, Fx, Fu, Lx, Lu, Lxx, Luu, Lxu):  # pragma: no cover
    """Derivatives of the step and of its running cost (Gauss-Newton), into the arrays."""
    lim, w_u, h, lo, hi, w_b, lb, w_c, band, samples, soft = cost
    n1 = dyn[0].shape[0]
    nx = 2 * n1
    nu = u.shape[0]
    nz = nx + nu
    B = 1 + nz  # nominal, then one perturbed start per variable (forward differences)
    X0 = np.empty((B, nx))
    TAU = np.zeros((B, n1))
    eps = np.empty(nz)
    for b in range(B):
        X0[b] = x
        TAU[b, 1:] = u
    for i in range(nz):
        eps[i] = FD_EPS if i < nx else FD_EPS * lim[i - nx]
        if i < nx:
            X0[1 + i, i] += eps[i]
        else:
            TAU[1 + i, 1 + i - nx] += eps[i]
    out = _integrate(X0, TAU, dyn)
    last = out.shape[1] - 1
    for r in range(nx):
        for i in range(nz):
            g = (out[1 + i, last, r] - out[0, last, r]) / eps[i]
            if i < nx:
                Fx[r, i] = g
            else:
                Fu[r, i - nx] = g
    _effort_and_bounds(x, u, cost, Lx, Lu, Lxx, Luu, Lxu)
    P = lb.shape[0]
    if P == 0:
        return
    x1 = out[0, last]
    d = np.empty(P)
    J = np.empty((P, n1))
    if _far(x, x1, ct, lb, band, d, J):
        return
    wk = w_c * h / samples
    q = np.empty(n1)
    S = np.empty((n1, nz))  # d q_sample / d z, z = (x, u)
    g = np.empty(nz)
    for s in range(samples):
        t = s / samples
        a, b, c, e = hermite(t)
        _sample(x, x1, h, t, q)
        _distances(q, ct, True, d, J)
        for i in range(n1):  # through the end state: c dq1/dz + e h ddq1/dz
            for j in range(nz):
                F = Fx if j < nx else Fu
                jj = j if j < nx else j - nx
                S[i, j] = c * F[i, jj] + e * h * F[n1 + i, jj]
            S[i, i] += a
            S[i, n1 + i] += b * h
        for p in range(P):
            z = lb[p] - d[p]
            r, dr = _barrier(z, soft) if z > -band else (0.0, 0.0)
            if dr == 0.0:
                continue
            for j in range(nz):
                acc = 0.0
                for i in range(n1):
                    acc += J[p, i] * S[i, j]
                g[j] = acc
            # cost 0.5 wk r(lb - d)^2: gradient -wk r r' g, GN Hessian wk r'^2 g g^T
            for i in range(nz):
                gi = -wk * r * dr * g[i]
                if i < nx:
                    Lx[i] += gi
                else:
                    Lu[i - nx] += gi
                for j in range(nz):
                    hij = wk * dr * dr * g[i] * g[j]
                    if i < nx and j < nx:
                        Lxx[i, j] += hij
                    elif i < nx:
                        Lxu[i, j - nx] += hij
                    elif j >= nx:
                        Luu[i - nx, j - nx] += hij
