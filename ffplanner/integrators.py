"""Time integration of the DEM: explicit Euler (the paper's) and RK4, forward or backward.

A state is ``x = [q, dq]`` (relative angles [rad], rates [rad/s]), length 2(n+1).
Torques are piecewise constant over a control.  A negative ``dt`` integrates backward in
time (the paper's dt' = -dt for the goal tree).

* :func:`simulate` is the per-call path: any object with ``forward_dynamics(q, dq, tau)``
  (e.g. :class:`ffplanner.dynamics.PinocchioDEM`), one Python call per evaluation;
* :class:`BatchPropagator` integrates many (start state, torque) pairs over many steps in
  one compiled call, the path the planner uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from .dem import DEMParameters
from .dynamics import WORK_EXTRA_ROWS, _fd_core
from .treecore import TreeArrays, tree_propagate
from .treedem import TreeDEM

__all__ = ["METHODS", "simulate", "step", "BatchPropagator"]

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
def _propagate(X0, TAU, W, lc, m, I, dt, steps, method, out):  # pragma: no cover - compiled
    """Integrate each row b of X0 under TAU[b] (all n+1 joints) into out[b, step, :].

    No views or allocations inside the loops; the RK4 stages are the rows of ``k``.
    The arithmetic is that of :func:`step` (same order): results are bitwise deterministic.
    """
    B = X0.shape[0]
    n = W.shape[0]
    n2 = 2 * n
    work = np.empty((n + WORK_EXTRA_ROWS, n))
    x = np.empty(n2)
    xt = np.empty(n2)
    k = np.empty((4, n2))
    acc = np.empty(n)
    half = 0.5 * dt
    sixth = dt / 6.0
    for b in range(B):
        tau = TAU[b]
        for i in range(n2):
            x[i] = X0[b, i]
        for st in range(steps):
            if method == 0:
                _fd_core(x, 0, x, n, tau, W, lc, m, I, acc, work)
                for i in range(n):
                    x[i] += dt * x[n + i]
                    x[n + i] += dt * acc[i]
            else:
                for stage in range(4):
                    if stage == 0:
                        for i in range(n2):
                            xt[i] = x[i]
                    elif stage == 3:
                        for i in range(n2):
                            xt[i] = x[i] + dt * k[2, i]
                    else:
                        for i in range(n2):
                            xt[i] = x[i] + half * k[stage - 1, i]
                    _fd_core(xt, 0, xt, n, tau, W, lc, m, I, acc, work)
                    for i in range(n):
                        k[stage, i] = xt[n + i]
                        k[stage, n + i] = acc[i]
                for i in range(n2):
                    x[i] += sixth * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
            for i in range(n2):
                out[b, st, i] = x[i]


@dataclass
class BatchPropagator:
    """Compiled batched integration of the DEM.

    ``dt`` [s] is the step (negative integrates backward in time), ``method`` "rk4" or
    "euler".  Torques are those of the actuated joints [N m].  ``steps_propagated`` counts
    the integration steps taken so far, one per state and step (a call with B torque rows
    and S steps adds B * S): the unit of work of the planner benchmarks.  A tree's DEM
    (:class:`~ffplanner.treedem.TreeDEM`) is integrated by the tree kernel
    (:func:`ffplanner.treecore.tree_propagate`, the same arithmetic order).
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
        X0 = np.ascontiguousarray(np.broadcast_to(x0, (B, 2 * n1)))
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
