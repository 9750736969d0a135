"""The ``ddp`` controller's gains on a tree (two arms on one base).

The chain's gains (:func:`ffplanner.tracking.ddp.ddp_gains`) come from Crocoddyl's
multibody action models on the DEM's Pinocchio model; a tree's DEM is not a serial
mechanism, so here the problem is written on Crocoddyl's core (``ActionModelAbstract``,
``StateVector``) around the tree's own compiled dynamics, with the same costs and grid:

* one node per controller tick, one RK4 step over the tick
  (:class:`ffplanner.core.integrators.BatchPropagator` on the tree's DEM); ``Fx``, ``Fu``
  forward differences of one batched call;
* running cost per second of the tick, ``0.5 dt (|W_run (x - x_r)|^2 + |u - u_r|^2 /
  torque^2 + sum_leaves |p_e(q) - p_e(q_r)|^2 / end_effector_path^2)``;
* terminal: the weighted state (every rate, the base attitude if the goal asks for one)
  and every end-effector's position where the reference ends.

Gauss-Newton Hessians; one backward pass at the reference gives ``K`` (Crocoddyl's sign:
``u = u_r - K (x - x_r)``).  States ``[q, dq]`` [rad, rad/s], torques [N m], positions [m].
"""

from __future__ import annotations

import crocoddyl
import numpy as np

from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.treekin import tree_end_effector_jacobians, tree_end_effectors
from ffplanner.tracking.reference import Reference
from ffplanner.tracking.riccati import riccati_gains

__all__ = ["tree_ddp_gains", "TreeTrackingModel"]

#: forward-difference step of the dynamics derivatives (states; torques: times the limit)
FD_EPS = 1e-7


class TreeTrackingModel(crocoddyl.ActionModelAbstract):
    """One tick around ``(x_r, u_r)``: the quadratic tracking cost (see the module);
    ``dt`` 0 makes it the terminal node (no dynamics, no torque cost)."""

    def __init__(self, dem, x_r: np.ndarray, u_r: np.ndarray, dt: float, w_state: np.ndarray,
                 w_torque: float, w_ee: float, limits: np.ndarray):
        n1 = len(x_r) // 2
        crocoddyl.ActionModelAbstract.__init__(self, crocoddyl.StateVector(2 * n1), n1 - 1, 0)
        self.dem = dem
        self.n1 = n1
        self.xr = np.asarray(x_r, dtype=float)
        self.ur = np.asarray(u_r, dtype=float)
        self.ee_r = tree_end_effectors(dem, self.xr[:n1])
        self.dt = float(dt)
        self.scale = self.dt if dt > 0 else 1.0  # running costs per second
        self.w_state = np.asarray(w_state, dtype=float)
        self.w_torque = float(w_torque)
        self.w_ee = float(w_ee)
        self.limits = np.asarray(limits, dtype=float)
        self.prop = BatchPropagator(dem, dt=self.dt, method="rk4") if dt > 0 else None

    def _residuals(self, x: np.ndarray, u: np.ndarray):
        """Stacked weighted residuals and their Jacobians in x and u."""
        n1, nx, nu = self.n1, 2 * self.n1, self.n1 - 1
        rs, Jx, Ju = [], [], []
        ws = np.sqrt(self.w_state)
        rs.append(ws * (x - self.xr))
        Jx.append(np.diag(ws))
        Ju.append(np.zeros((nx, nu)))
        if self.prop is not None and self.w_torque > 0:
            rs.append(np.sqrt(self.w_torque) * (u - self.ur))
            Jx.append(np.zeros((nu, nx)))
            Ju.append(np.sqrt(self.w_torque) * np.eye(nu))
        if self.w_ee > 0:
            e = (tree_end_effectors(self.dem, x[:n1]) - self.ee_r).ravel()
            J = np.zeros((e.size, nx))
            J[:, :n1] = tree_end_effector_jacobians(self.dem, x[:n1]).reshape(-1, n1)
            rs.append(np.sqrt(self.w_ee) * e)
            Jx.append(np.sqrt(self.w_ee) * J)
            Ju.append(np.zeros((e.size, nu)))
        return np.concatenate(rs), np.vstack(Jx), np.vstack(Ju)

    def calc(self, data, x, u=None):
        x = np.asarray(x, dtype=float)
        u = self.ur if u is None or self.prop is None else np.asarray(u, dtype=float)
        r, _, _ = self._residuals(x, u)
        data.cost = 0.5 * self.scale * float(r @ r)
        if self.prop is not None:
            data.xnext[:] = self.prop.propagate(x, u[None], 1)[0, -1]
        else:
            data.xnext[:] = x

    def calcDiff(self, data, x, u=None):
        x = np.asarray(x, dtype=float)
        u = self.ur if u is None or self.prop is None else np.asarray(u, dtype=float)
        r, Jx, Ju = self._residuals(x, u)
        s = self.scale
        data.Lx[:] = s * (Jx.T @ r)
        data.Lxx[:, :] = s * (Jx.T @ Jx)
        if self.prop is None:
            return
        data.Lu[:] = s * (Ju.T @ r)
        data.Luu[:, :] = s * (Ju.T @ Ju)
        data.Lxu[:, :] = s * (Jx.T @ Ju)
        nx, nu = 2 * self.n1, self.n1 - 1
        eps = np.concatenate([np.full(nx, FD_EPS), FD_EPS * self.limits])
        X0 = np.repeat(x[None], 1 + nx + nu, axis=0)
        U = np.repeat(u[None], 1 + nx + nu, axis=0)
        X0[1 + np.arange(nx), np.arange(nx)] += eps[:nx]
        U[1 + nx + np.arange(nu), np.arange(nu)] += eps[nx:]
        ends = self.prop.propagate(X0, U, 1)[:, -1]
        F = ((ends[1:] - ends[0]) / eps[:, None]).T
        data.Fx[:, :] = F[:, :nx]
        data.Fu[:, :] = F[:, nx:]


def tree_ddp_gains(reference: Reference, run_w: np.ndarray, end_w: np.ndarray,
                   ee_w: np.ndarray, weights) -> np.ndarray:
    """Feedback gains (ticks, n, 2(n+1)) around ``reference`` on a tree; ``run_w`` and
    ``end_w`` the state weights (1/scale^2), ``ee_w`` the running end-effector path weight
    of each tick [1/m^2 per second], ``weights`` the
    :class:`~ffplanner.tracking.ddp.DDPWeights`."""
    sc = reference.scenario
    lim = sc.model.torque_limits
    xr = reference.x[reference.tick_starts]
    ur = reference.u[reference.tick_starts]
    bounds = list(reference.tick_starts[1:]) + [reference.steps]
    models = [TreeTrackingModel(sc.dem, x, u, (bounds[k] - reference.tick_starts[k])
                                * reference.dt, run_w, 1.0 / weights.torque**2,
                                float(ee_w[k]), lim)
              for k, (x, u) in enumerate(zip(xr, ur))]
    x_end = reference.x[-1]
    terminal = TreeTrackingModel(sc.dem, x_end, np.zeros(len(lim)), 0.0, end_w, 0.0,
                                 1.0 / weights.end_effector**2, lim)
    problem = crocoddyl.ShootingProblem(xr[0].copy(), models, terminal)
    return riccati_gains(problem, [*xr, x_end], list(ur))
