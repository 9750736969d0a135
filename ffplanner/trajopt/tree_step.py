"""The refinement's optimiser step on a tree (two arms on one base).

The tree counterpart of :class:`ffplanner.trajopt.problem.StepModel`, with the same costs
(:mod:`ffplanner.trajopt.kernels`: effort, state bounds, clearance at Hermite-interpolated
samples of every step) on the tree's own kernels, so no formula is written twice:

* the step integrates with :class:`ffplanner.core.integrators.BatchPropagator` on the
  tree's DEM (the compiled :func:`ffplanner.core.treecore.tree_propagate`, the plan's
  re-simulation when the integrator and dt are the plan's); ``Fx``, ``Fu`` are forward
  differences of the nominal and the ``nx + nu`` perturbed starts, integrated in one
  batched call (:data:`~ffplanner.trajopt.kernels.FD_EPS`, as for chains);
* the effort and state-bound terms are the chain's compiled ones
  (:func:`~ffplanner.trajopt.kernels.running_value`, ``_effort_and_bounds``); the path
  band ``path: {base_attitude: [lo, hi]}`` is a state bound on theta_1;
* the clearance of every checked pair (each body against each obstacle, then every pair
  not joined by a joint, inter-arm pairs included) is the tree world's signed distance
  (:func:`ffplanner.collision.tree_certificate.tree_pair_distances`), its gradient in q a
  forward difference of the same function (``1 + (n+1)`` configurations per sample, one
  batched call).

States ``x = [q, dq]`` (base attitude first, one relative angle per link in file order)
[rad, rad/s]; controls the n actuated torques [N m]; positions in the inertial frame at the
system CoM [m].
"""

from __future__ import annotations

import crocoddyl
import numba
import numpy as np

from ffplanner.collision.tree_certificate import tree_pair_distances
from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.treekin import tree_absolute_angles
from ffplanner.trajopt.kernels import FD_EPS, _barrier, _effort_and_bounds, hermite, running_value

__all__ = ["TreeStepModel", "Q_EPS"]

#: forward-difference step of the distance gradients [rad]
Q_EPS = 1e-7


@numba.njit(cache=True, nogil=True)
def _barrier_rows(D, lb, band, soft, r, dr):  # pragma: no cover - compiled
    """r(lb - d) and its derivative for every sample and pair of D (S, P); 0 beyond band."""
    for s in range(D.shape[0]):
        for p in range(D.shape[1]):
            z = lb[p] - D[s, p]
            if z > -band:
                r[s, p], dr[s, p] = _barrier(z, soft)
            else:
                r[s, p] = 0.0
                dr[s, p] = 0.0


class _TreeStepData(crocoddyl.ActionDataAbstract):
    def __init__(self, model: crocoddyl.ActionModelAbstract):
        crocoddyl.ActionDataAbstract.__init__(self, model)


class TreeStepModel(crocoddyl.ActionModelAbstract):
    """One optimiser step of a tree: ``substeps`` integration steps, torques held.

    ``cost`` is :class:`~ffplanner.trajopt.problem.StepModel`'s tuple (limits, weights,
    bounds, pair margins ``lb`` (obstacle pairs body-major, then the self pairs), band,
    samples, softness); ``world`` the tree world of the true obstacles.
    """

    def __init__(self, spec, world: TreeSATWorld, cost: tuple):
        sc = spec.scenario
        n1 = sc.model.n_bodies
        crocoddyl.ActionModelAbstract.__init__(self, crocoddyl.StateVector(2 * n1),
                                               sc.model.n_actuated, 0)
        self.n1 = n1
        self.world = world
        self.dem = sc.dem
        self.prop = BatchPropagator(sc.dem, dt=spec.dt, method=spec.integrator)
        self.substeps = int(spec.substeps)
        self.cost = cost
        lim = cost[0]
        self.u_lb = -lim
        self.u_ub = lim
        self._t = [hermite(s / int(cost[9])) for s in range(int(cost[9]))]

    # ------------------------------------------------------------------ dynamics
    def _ends(self, X0: np.ndarray, U: np.ndarray) -> np.ndarray:
        return self.prop.propagate(X0, U, self.substeps)[:, -1]

    # ------------------------------------------------------------------ clearance
    def _samples(self, x: np.ndarray, x1: np.ndarray) -> np.ndarray:
        """The Hermite-interpolated configurations (S, n+1) of the step."""
        n1, h = self.n1, self.cost[2]
        return np.array([a * x[:n1] + b * h * x[n1:] + c * x1[:n1] + e * h * x1[n1:]
                         for a, b, c, e in self._t])

    def _distances(self, Q: np.ndarray) -> np.ndarray:
        return tree_pair_distances(self.world, tree_absolute_angles(self.dem, Q))

    def _far(self, x: np.ndarray, x1: np.ndarray) -> bool:
        lb, band = self.cost[6], self.cost[8]
        if lb.shape[0] == 0:
            return True
        D = self._distances(np.stack([x[: self.n1], x1[: self.n1]]))
        return bool(np.all(D >= lb + band))

    def _barrier(self, D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r = np.empty_like(D)
        dr = np.empty_like(D)
        _barrier_rows(D, self.cost[6], float(self.cost[8]), float(self.cost[10]), r, dr)
        return r, dr

    def _clearance_cost(self, x: np.ndarray, x1: np.ndarray) -> float:
        if self._far(x, x1):
            return 0.0
        r, _ = self._barrier(self._distances(self._samples(x, x1)))
        wk = self.cost[7] * self.cost[2] / len(self._t)
        return float(0.5 * wk * np.sum(r * r))

    # ------------------------------------------------------------------ crocoddyl API
    def calc(self, data, x, u=None):
        if u is None:  # pragma: no cover - running models always get a control
            raise ValueError("a step model needs a control")
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        x1 = self._ends(x[None], u[None])[0]
        data.xnext[:] = x1
        data.cost = running_value(x, u, self.cost) + self._clearance_cost(x, x1)

    def calcDiff(self, data, x, u=None):
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        nx, nu = 2 * self.n1, u.shape[0]
        nz = nx + nu
        lim = self.cost[0]
        eps = np.concatenate([np.full(nx, FD_EPS), FD_EPS * lim])
        X0 = np.repeat(x[None], 1 + nz, axis=0)
        U = np.repeat(u[None], 1 + nz, axis=0)
        X0[1 + np.arange(nx), np.arange(nx)] += eps[:nx]
        U[1 + nx + np.arange(nu), np.arange(nu)] += eps[nx:]
        ends = self._ends(X0, U)
        F = ((ends[1:] - ends[0]) / eps[:, None]).T  # (nx, nz)
        data.Fx[:, :] = F[:, :nx]
        data.Fu[:, :] = F[:, nx:]
        Lx, Lu = np.zeros(nx), np.zeros(nu)
        Lxx, Luu, Lxu = np.zeros((nx, nx)), np.zeros((nu, nu)), np.zeros((nx, nu))
        _effort_and_bounds(x, u, self.cost, Lx, Lu, Lxx, Luu, Lxu)
        x1 = ends[0]
        if not self._far(x, x1):
            gz, Hz = self._clearance_derivatives(x, x1, F)
            Lx += gz[:nx]
            Lu += gz[nx:]
            Lxx += Hz[:nx, :nx]
            Lxu += Hz[:nx, nx:]
            Luu += Hz[nx:, nx:]
        data.Lx[:] = Lx
        data.Lu[:] = Lu
        data.Lxx[:, :] = Lxx
        data.Luu[:, :] = Luu
        data.Lxu[:, :] = Lxu

    def _clearance_derivatives(self, x: np.ndarray, x1: np.ndarray, F: np.ndarray
                               ) -> tuple[np.ndarray, np.ndarray]:
        """Gradient (nz,) and Gauss-Newton Hessian (nz, nz) of the clearance cost in
        z = (x, u); ``F`` = d x1 / d z (nx, nz)."""
        n1, h = self.n1, self.cost[2]
        Qs = self._samples(x, x1)  # (S, n1)
        S = Qs.shape[0]
        pert = np.repeat(Qs[:, None], 1 + n1, axis=1)  # (S, 1 + n1, n1)
        pert[:, 1 + np.arange(n1), np.arange(n1)] += Q_EPS
        D = self._distances(pert.reshape(-1, n1)).reshape(S, 1 + n1, -1)
        J = np.transpose((D[:, 1:] - D[:, :1]) / Q_EPS, (0, 2, 1))  # (S, P, n1)
        r, dr = self._barrier(D[:, 0])
        wk = self.cost[7] * h / S
        nz = F.shape[1]
        gz = np.zeros(nz)
        Hz = np.zeros((nz, nz))
        for s, (a, b, c, e) in enumerate(self._t):
            live = dr[s] != 0.0
            if not live.any():
                continue
            dq = c * F[:n1] + e * h * F[n1:]  # d q_s / d z through the end state
            dq[:, :n1] += a * np.eye(n1)
            dq[:, n1:2 * n1] += b * h * np.eye(n1)
            g = J[s, live] @ dq  # (P_live, nz): d d / d z
            gz -= wk * (r[s, live] * dr[s, live]) @ g
            Hz += wk * (g.T * dr[s, live] ** 2) @ g
        return gz, Hz

    def createData(self):
        return _TreeStepData(self)
