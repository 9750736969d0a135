"""DOP853 re-simulation of piecewise-constant torques through the DEM, compiled.

The verification's independent re-simulation (:func:`ffplanner.plans.checks.continuous_check`)
integrates a plan's controls with the adaptive 8th-order Dormand-Prince method.  Through
``scipy.integrate.solve_ivp`` that costs one Python call per right-hand side (about 30 per
millisecond of motion) and was more than half of a plan's CPU (issue 22).  This module runs
the same algorithm in one numba call per plan: scipy's DOP853 as written in
``scipy/integrate/_ivp/rk.py`` (its Butcher tableau, imported from scipy; the same initial
step selection, error norm, step-size factors, the dense output evaluated at the same
sample times, each control a fresh solve from the last sample, as ``continuous_check``
called ``solve_ivp``) with the DEM's compiled forward dynamics
(:func:`ffplanner.core.dynamics.fd_kernel`) as the right-hand side.  The sums are written
out in index order, so results agree with scipy's to rounding (scipy's ``np.dot`` may sum in
another order), and they are the same on every CPU.

States are ``[q, dq]`` (relative angles [rad], rates [rad/s]); torques [N m] of the
actuated joints; times [s].
"""

from __future__ import annotations

import math

import numba
import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _c

from ffplanner.core.dynamics import fd_kernel
from ffplanner.model.dem import DEMParameters

__all__ = ["dop853_controls"]

_NS = _c.N_STAGES  # 12
_A = np.ascontiguousarray(_c.A, dtype=np.float64)  # (16, 16): the stages and the extra ones
_B = np.ascontiguousarray(_c.B, dtype=np.float64)
_E3 = np.ascontiguousarray(_c.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_c.E5, dtype=np.float64)
_D = np.ascontiguousarray(_c.D, dtype=np.float64)  # (4, 16)
_NX = _c.N_STAGES_EXTENDED  # 16
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
_EXPONENT = -1.0 / 8.0  # -1 / (error estimator order 7 + 1)


@numba.njit(cache=True, nogil=True)
def _rhs(y, tau, n1, W, lc, m, I, out, work):  # pragma: no cover - compiled
    """dy/dt = [dq, ddq(q, dq, tau)] into ``out``."""
    for i in range(n1):
        out[i] = y[n1 + i]
    fd_kernel(y[:n1], y[n1:], tau, W, lc, m, I, out[n1:], work)


@numba.njit(cache=True, nogil=True)
def _rms(v, scale):  # pragma: no cover - compiled
    s = 0.0
    for i in range(v.shape[0]):
        r = v[i] / scale[i]
        s += r * r
    return math.sqrt(s) / math.sqrt(v.shape[0])


@numba.njit(cache=True, nogil=True)
def _stage(K, s, y, h, A, ytmp):  # pragma: no cover - compiled
    """ytmp = y + h * sum_{j<s} A[s, j] K[j] (scipy: ``y + np.dot(K[:s].T, a[:s]) * h``)."""
    for i in range(y.shape[0]):
        d = 0.0
        for j in range(s):
            d += K[j, i] * A[s, j]
        ytmp[i] = y[i] + d * h


@numba.njit(cache=True, nogil=True)
def _initial_step(y0, f0, T, rtol, atol, tau, n1, W, lc, m, I, work, ytmp, f1, scale
                  ):  # pragma: no cover - compiled
    """scipy's ``select_initial_step`` (order 7, no step bound)."""
    N = y0.shape[0]
    for i in range(N):
        scale[i] = atol + abs(y0[i]) * rtol
    d0 = _rms(y0, scale)
    d1 = _rms(f0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, T)
    for i in range(N):
        ytmp[i] = y0[i] + h0 * f0[i]
    _rhs(ytmp, tau, n1, W, lc, m, I, f1, work)
    for i in range(N):
        ytmp[i] = f1[i] - f0[i]
    d2 = _rms(ytmp, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, T)


@numba.njit(cache=True, nogil=True)
def _segment(y, tau, T, t_eval, rtol, atol, n1, W, lc, m, I, out, row,
             A, B, E3, E5, D):  # pragma: no cover - compiled
    """One control: integrate from ``y`` over [0, T], writing the dense output at
    ``t_eval`` into ``out[row:]``; the next free row, or -1 (step too small)."""
    N = y.shape[0]
    work = np.empty((n1 + 6, n1))  # fd_work's layout
    K = np.empty((16, N))
    f = np.empty(N)
    ytmp = np.empty(N)
    ynew = np.empty(N)
    scale = np.empty(N)
    e5 = np.empty(N)
    F = np.empty((7, N))
    _rhs(y, tau, n1, W, lc, m, I, f, work)
    h_abs = _initial_step(y, f, T, rtol, atol, tau, n1, W, lc, m, I, work, ytmp, e5, scale)
    t = 0.0
    ie = 0
    ne = t_eval.shape[0]
    while True:
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                return -1
            t_new = t + h_abs
            if t_new - T > 0:
                t_new = T
            h = t_new - t
            h_abs = abs(h)
            for i in range(N):
                K[0, i] = f[i]
            for s in range(1, 12):
                _stage(K, s, y, h, A, ytmp)
                _rhs(ytmp, tau, n1, W, lc, m, I, K[s], work)
            for i in range(N):
                d = 0.0
                for j in range(12):
                    d += K[j, i] * B[j]
                ynew[i] = y[i] + h * d
            _rhs(ynew, tau, n1, W, lc, m, I, K[12], work)
            n5 = 0.0
            n3 = 0.0
            for i in range(N):
                scale[i] = atol + max(abs(y[i]), abs(ynew[i])) * rtol
                a5 = 0.0
                a3 = 0.0
                for j in range(13):
                    a5 += K[j, i] * E5[j]
                    a3 += K[j, i] * E3[j]
                a5 /= scale[i]
                a3 /= scale[i]
                n5 += a5 * a5
                n3 += a3 * a3
            if n5 == 0.0 and n3 == 0.0:
                err = 0.0
            else:
                err = abs(h) * n5 / math.sqrt((n5 + 0.01 * n3) * N)
            if err < 1.0:
                factor = _MAX_FACTOR if err == 0.0 else min(_MAX_FACTOR,
                                                             _SAFETY * err ** _EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(_MIN_FACTOR, _SAFETY * err ** _EXPONENT)
            rejected = True
        t_old = t
        t = t_new
        # the samples in (t_old, t] (scipy: searchsorted side="right")
        je = ie
        while je < ne and t_eval[je] <= t:
            je += 1
        if je > ie:
            for s in range(13, 16):
                _stage(K, s, y, h, A, ytmp)
                _rhs(ytmp, tau, n1, W, lc, m, I, K[s], work)
            fnew = K[12]
            for i in range(N):
                dy = ynew[i] - y[i]
                F[0, i] = dy
                F[1, i] = h * K[0, i] - dy
                F[2, i] = 2.0 * dy - h * (fnew[i] + K[0, i])
                for r in range(4):
                    d = 0.0
                    for j in range(16):
                        d += D[r, j] * K[j, i]
                    F[3 + r, i] = h * d
            for k in range(ie, je):
                x = (t_eval[k] - t_old) / h
                for i in range(N):
                    v = 0.0
                    for r in range(7):
                        v += F[6 - r, i]
                        v *= x if r % 2 == 0 else 1.0 - x
                    out[row, i] = v + y[i]
                row += 1
            ie = je
        for i in range(N):
            f[i] = K[12, i]
            y[i] = ynew[i]
        if t - T >= 0:
            return row


@numba.njit(cache=True, nogil=True)
def _controls(x0, taus, steps, T, t_eval, rtol, atol, W, lc, m, I, out,
              A, B, E3, E5, D):  # pragma: no cover - compiled
    n1 = W.shape[0]
    y = x0.copy()
    tau = np.zeros(n1)
    for i in range(y.shape[0]):
        out[0, i] = y[i]
    row = 1
    off = 0
    for c in range(taus.shape[0]):
        for j in range(n1 - 1):
            tau[j + 1] = taus[c, j]
        start = row
        row = _segment(y, tau, T[c], t_eval[off:off + steps[c]], rtol, atol, n1, W, lc, m,
                       I, out, row, A, B, E3, E5, D)
        if row < 0 or row != start + steps[c]:
            return False
        off += steps[c]
        for i in range(y.shape[0]):  # the next control starts from the last sample
            y[i] = out[row - 1, i]
    return True


def dop853_controls(dem: DEMParameters, x0: np.ndarray, taus: np.ndarray, steps: np.ndarray,
                    dt: float, rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray | None:
    """The motion from state ``x0`` under controls ``taus`` (C, n) [N m] held for ``steps``
    (C,) steps of ``dt`` [s] each, sampled every ``dt``: (1 + sum(steps), 2 (n + 1)), ``x0``
    first; None if a step size underflows (scipy's "step size too small")."""
    steps = np.asarray(steps, dtype=np.int64)
    T = steps * float(dt)
    # the sample times of each control as continuous_check asked solve_ivp for them
    t_eval = (np.concatenate([np.linspace(dt, Tc, int(k)) for Tc, k in zip(T, steps)])
              if len(steps) else np.empty(0))
    out = np.empty((1 + int(steps.sum()), len(x0)))
    ok = _controls(np.ascontiguousarray(x0, dtype=np.float64),
                   np.ascontiguousarray(taus, dtype=np.float64).reshape(len(steps), -1),
                   steps, T, t_eval, float(rtol), float(atol),
                   *(np.ascontiguousarray(a, dtype=np.float64)
                     for a in (dem.W, dem.lc, dem.mass, dem.inertia)),
                   out, _A, _B, _E3, _E5, _D)
    return out if ok else None

