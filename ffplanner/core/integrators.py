"""Time integration of the DEM: explicit Euler (the paper's) and RK4, forward or backward.

A state is ``x = [q, dq]`` (relative angles [rad], rates [rad/s]), length 2(n+1).
Torques are piecewise constant over a control.  A negative ``dt`` integrates backward in
time (the paper's dt' = -dt for the goal tree).

* :func:`simulate` is the per-call path: any object with ``forward_dynamics(q, dq, tau)``
  (e.g. :class:`ffplanner.core.dynamics.PinocchioDEM`), one Python call per evaluation;
* :class:`BatchPropagator` integrates many (start state, torque) pairs over many steps in
  one compiled call, the path the planner uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from ffplanner.core import dem_unrolled as _u
from ffplanner.core.dynamics import WORK_EXTRA_ROWS, _fd_core
from ffplanner.core.stepcore import euler_update, rk4_update, stage_state, store_stage
from ffplanner.core.treecore import TreeArrays, tree_propagate
from ffplanner.model.dem import DEMParameters
from ffplanner.model.treedem import TreeDEM

__all__ = ["METHODS", "simulate", "step", "dem_step", "BatchPropagator"]

METHODS = {"euler": 0, "rk4": 1}


def _check_method(method: str) -> int:
    try:
        return METHODS[method]
    except KeyError:
        raise ValueError(f"unknown integrator {method!r} (one of {sorted(METHODS)})") from None


def step(dynamics, x: np.ndarray, tau: np.ndarray, dt: float, method: str = "rk4") -> np.ndarray:
    """One integration step of length ``dt`` [s] (negative: backward in time)."""
    n = len(x) // 2

    def f(s: np.ndarray) -> np.ndarray:
        return np.concatenate([s[n:], dynamics.forward_dynamics(s[:n], s[n:], tau)])

    if _check_method(method) == 0:
        return x + dt * f(x)
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)


def simulate(dynamics, x0: np.ndarray, tau: np.ndarray, dt: float, steps: int,
             method: str = "rk4") -> np.ndarray:
    """States along ``steps`` steps under constant ``tau``; shape (steps + 1, 2(n+1))."""
    out = np.empty((steps + 1, len(x0)))
    out[0] = x0
    x = np.asarray(x0, dtype=float)
    for i in range(steps):
        x = step(dynamics, x, tau, dt, method)
        out[i + 1] = x
    return out


@numba.njit(cache=True, nogil=True)
def _step_generic(X, TAU, rows, nr, W, lc, m, I, dt, method, K, XT, ACC,
                  work):  # pragma: no cover - compiled
    """:func:`dem_step` with the loop kernel (any number of bodies)."""
    n = W.shape[0]
    if method == 0:
        for r in range(nr):
            b = rows[r]
            _fd_core(X[b], 0, X[b], n, TAU[b], W, lc, m, I, ACC[b], work)
            euler_update(X[b], ACC[b], dt)
        return
    for stage in range(4):
        for r in range(nr):
            b = rows[r]
            stage_state(X[b], K[b], stage, dt, XT[b])
            _fd_core(XT[b], 0, XT[b], n, TAU[b], W, lc, m, I, ACC[b], work)
            store_stage(XT[b], ACC[b], stage, K[b])
    for r in range(nr):
        b = rows[r]
        rk4_update(X[b], K[b], dt)


@numba.njit(cache=True, nogil=True, inline="always")
def dem_step(X, TAU, rows, nr, W, lc, m, I, dt, method, K, XT, ACC,
             work):  # pragma: no cover - compiled
    """One step of ``dt`` [s] (negative: backward), in place, of the DEM states ``X[b]``
    (B, 2N) under the torques ``TAU[b]`` (B, N: all joints) for the ``nr`` rows ``b =
    rows[:nr]``; ``method`` 0 Euler, 1 RK4.  Scratch: ``K`` (B, 4, 2N), ``XT`` (B, 2N),
    ``ACC`` (B, N), ``work`` (N + 6, N).  The rows advance in lockstep (their independent
    evaluations overlap in the CPU); each row's arithmetic is that of :func:`step`.
    Chains of 2 .. 7 bodies take the unrolled kernels of :mod:`ffplanner.core.dem_unrolled`."""
    n = W.shape[0]
    if n == 3:
        _u.step_3(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    elif n == 2:
        _u.step_2(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    elif n == 4:
        _u.step_4(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    elif n == 5:
        _u.step_5(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    elif n == 6:
        _u.step_6(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    elif n == 7:
        _u.step_7(X, TAU, rows, nr, W, lc, m, I, dt, method, K)
    else:
        _step_generic(X, TAU, rows, nr, W, lc, m, I, dt, method, K, XT, ACC, work)


@numba.njit(cache=True, nogil=True, inline="always")
def step_scratch(B, n):  # pragma: no cover - compiled
    """Scratch of :func:`dem_step` for B rows of n bodies: ``K``, ``XT``, ``ACC``, ``work``."""
    return (np.empty((B, 4, 2 * n)), np.empty((B, 2 * n)), np.empty((B, n)),
            np.empty((n + WORK_EXTRA_ROWS, n)))


@numba.njit(cache=True, nogil=True)
def _propagate(X0, TAU, W, lc, m, I, dt, steps, method, out):  # pragma: no cover - compiled
    """Integrate each row b of X0 under TAU[b] (all n+1 joints) into out[b, step, :].

    All rows advance in lockstep (:func:`dem_step`); no allocations inside the loops.  The
    arithmetic is that of :func:`step` with the same kernel: results are bitwise
    deterministic (and independent of the batch).
    """
    B = X0.shape[0]
    n2 = X0.shape[1]
    X = X0.copy()
    K, XT, ACC, work = step_scratch(B, W.shape[0])
    rows = np.arange(B)
    for st in range(steps):
        dem_step(X, TAU, rows, B, W, lc, m, I, dt, method, K, XT, ACC, work)
        for b in range(B):
            for i in range(n2):
                out[b, st, i] = X[b, i]


@dataclass
class BatchPropagator:
    """Compiled batched integration of the DEM.

    ``dt`` [s] is the step (negative integrates backward in time), ``method`` "rk4" or
    "euler".  Torques are those of the actuated joints [N m].  ``steps_propagated`` counts
    the integration steps taken so far, one per state and step (a call with B torque rows
    and S steps adds B * S): the unit of work of the planner benchmarks.  A tree's DEM
    (:class:`~ffplanner.model.treedem.TreeDEM`) is integrated by the tree kernel
    (:func:`ffplanner.core.treecore.tree_propagate`, the same arithmetic order).
    """

    dem: DEMParameters | TreeDEM
    dt: float = 0.001
    method: str = "rk4"
    steps_propagated: int = field(default=0, init=False, compare=False)

    def __post_init__(self) -> None:
        self._code = _check_method(self.method)
        if not np.isfinite(self.dt) or self.dt == 0:
            raise ValueError(f"dt must be finite and non-zero (got {self.dt})")
        self._tree = TreeArrays(self.dem) if isinstance(self.dem, TreeDEM) else None
        if self._tree is not None:
            return
        self._W = np.ascontiguousarray(self.dem.W, dtype=np.float64)
        self._lc = np.ascontiguousarray(self.dem.lc, dtype=np.float64)
        self._m = np.ascontiguousarray(self.dem.mass, dtype=np.float64)
        self._I = np.ascontiguousarray(self.dem.inertia, dtype=np.float64)

    @property
    def n_joints(self) -> int:
        return self._tree.n if self._tree is not None else len(self._W)

    def propagate(self, x0: np.ndarray, taus: np.ndarray, steps: int,
                  dt: float | None = None) -> np.ndarray:
        """Integrate each torque row of ``taus`` (B, n) for ``steps`` steps.

        ``x0`` is one state (2(n+1),) shared by all rows, or one per row (B, 2(n+1)).
        Returns the states after every step, shape (B, steps, 2(n+1)) (the start excluded).
        """
        taus = np.atleast_2d(np.asarray(taus, dtype=np.float64))
        B = taus.shape[0]
        n1 = self.n_joints
        if taus.shape[1] != n1 - 1:
            raise ValueError(f"taus must have {n1 - 1} columns, got {taus.shape[1]}")
        x0 = np.asarray(x0, dtype=np.float64)
        # writable and C-contiguous either way (one compiled signature, not a read-only one
        # for a (B, 2N) x0): np.require copies a broadcast view
        X0 = np.require(np.broadcast_to(x0, (B, 2 * n1)), requirements=("C", "W"))
        full = np.zeros((B, n1))
        full[:, 1:] = taus
        out = np.empty((B, steps, 2 * n1))
        self.steps_propagated += B * int(steps)
        if self._tree is not None:
            tree_propagate(X0, full, *self._tree.args(), float(self.dt if dt is None else dt),
                           int(steps), self._code, out)
            return out
        _propagate(X0, full, self._W, self._lc, self._m, self._I,
                   float(self.dt if dt is None else dt), int(steps), self._code, out)
        return out
