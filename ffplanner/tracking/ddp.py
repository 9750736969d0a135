"""The ``ddp`` controller: Crocoddyl's time-varying DDP feedback gains around the plan.

The optimal-control problem lives on the controller's tick grid (one node per tick, RK4
over the tick) on the NOMINAL DEM as a Pinocchio model, its first joint passive
(``ActuationModelFloatingBase`` with the DEM's first revolute joint named ``root_joint``:
``tau = [0, u]``).  Its costs are quadratic around the reference (``x_r``, ``u_r``):

* running, per second: deviations of the joint angles and rates, of the base attitude and
  rate, of the torques and of the end-effector position;
* terminal: the end-effector's deviation from where the reference ends, every DEM rate
  (arrive at rest), and the base attitude if the goal asks for one.

One backward pass of :class:`crocoddyl.SolverDDP` at the reference (``setCandidate`` then
``computeDirection``) gives the gains ``K_k`` (``solver.K``); the controller applies
``u = u_r(t) - K_k (x - x_r[k])`` (Crocoddyl's sign).  The reference is not re-optimised:
on the nominal robot the plan runs unchanged.  The gains use the full state, the base
attitude included: through the dynamic coupling (angular momentum) along the motion and
the terminal end-effector cost they move the joints so as to put the end-effector, not
the joints, where the plan ends — which joint-space PD cannot.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import crocoddyl
import numpy as np

from ffplanner.core.kinematics import end_effector
from ffplanner.core.momentum import attitude_gradient
from ffplanner.model.dem import DEMParameters
from ffplanner.tracking.controllers import Controller
from ffplanner.tracking.jacobians import end_effector_jacobian
from ffplanner.tracking.reference import Reference
from ffplanner.tracking.riccati import riccati_gains
from ffplanner.tracking.schedule import path_weights
from ffplanner.tracking.tree_ddp import tree_ddp_gains

__all__ = ["DDPWeights", "DDPController", "ddp_gains", "EndEffectorResidual"]


@dataclass(frozen=True)
class DDPWeights:
    """Cost scales (the cost of a deviation of one scale is 1): angles [rad], rates [rad/s],
    torques [N m], end-effector [m]; running terms per second of motion."""

    base: float = 0.02  # running: base attitude
    joint: float = 0.05  # running: actuated joint angles
    joint_rate: float = 0.2  # running: actuated joint rates
    base_rate: float = 0.5  # running: base attitude rate
    torque: float = 0.01  # running: torque deviation
    end_effector_path: float = 0.002  # running: end-effector position (inf: none)
    end_effector: float = 0.001  # terminal: end-effector position
    rate: float = 0.002  # terminal: every DEM rate
    attitude: float = 0.01  # terminal: base attitude (only if the goal asks for one)
    # the schedule (:mod:`.schedule`): the end-effector path scale is end_effector_path
    # where the plan passes within path_near [m] of an obstacle, path_far_scale [m] (inf:
    # none) beyond path_far [m]; inf path_far: no schedule (end_effector_path along the
    # whole plan, the controller before issue 23's third round)
    path_near: float = 0.03
    path_far: float = 0.06
    path_far_scale: float = 0.01


class EndEffectorResidual(crocoddyl.ResidualModelAbstract):
    """``r = p_ee(q) - p_ref`` (2,) [m] from the DEM's closed form.

    Crocoddyl's own frame residuals crash with the Pinocchio 4.1 Python models here (a
    binary mismatch of the wheels: ``ResidualModelFrameTranslation`` segfaults in ``calc``),
    so the end-effector terms are this Python residual.
    """

    def __init__(self, state: crocoddyl.StateMultibody, dem: DEMParameters, ref: np.ndarray,
                 nu: int):
        crocoddyl.ResidualModelAbstract.__init__(self, state, 2, nu, True, False, False)
        self.dem = dem
        self.ref = np.asarray(ref, dtype=float).copy()
        self.n1 = len(dem.W)

    def calc(self, data, x, u=None) -> None:  # noqa: D102 - crocoddyl API
        data.r[:] = end_effector(self.dem, np.asarray(x)[: self.n1]) - self.ref

    def calcDiff(self, data, x, u=None) -> None:  # noqa: D102,N802 - crocoddyl API
        Rx = np.zeros((2, 2 * self.n1))
        Rx[:, : self.n1] = end_effector_jacobian(self.dem, np.asarray(x)[: self.n1])
        data.Rx[:, :] = Rx


def _state_weights(n1: int, angle: tuple[float, float], rate: tuple[float, float]
                   ) -> np.ndarray:
    """Quadratic weights 1/scale^2 of [theta_1, joints, dtheta_1, joint rates] (0: free)."""
    scales = [angle[0]] + [angle[1]] * (n1 - 1) + [rate[0]] + [rate[1]] * (n1 - 1)
    return np.array([0.0 if not np.isfinite(s) else 1.0 / s**2 for s in scales])


def ddp_gains(reference: Reference, weights: DDPWeights = DDPWeights()) -> np.ndarray:
    """Feedback gains (ticks, n, 2(n+1)) around ``reference`` [N m per rad, per rad/s]."""
    from ffplanner.core.pinocchio_models import dem_pin_model

    sc = reference.scenario
    n1 = sc.model.n_bodies
    w = weights
    run_w = _state_weights(n1, (w.base, w.joint), (w.base_rate, w.joint_rate))
    end_w = _state_weights(n1, (w.attitude if sc.goal.base_attitude is not None else np.inf,
                                np.inf), (w.rate, w.rate))
    ee_w = _path_weights(reference, reference.x[reference.tick_starts, :n1], w)
    if sc.model.is_tree:  # two arms: the same costs on the tree's own dynamics
        return tree_ddp_gains(reference, run_w, end_w, ee_w, weights)
    pm = dem_pin_model(sc.model, sc.dem)
    pm.names[1] = "root_joint"  # ActuationModelFloatingBase: this joint is passive
    state = crocoddyl.StateMultibody(pm)
    actuation = crocoddyl.ActuationModelFloatingBase(state)
    nu = actuation.nu
    xr = reference.x[reference.tick_starts]
    ur = reference.u[reference.tick_starts]
    bounds = list(reference.tick_starts[1:]) + [reference.steps]
    models = []
    for k, (x, u) in enumerate(zip(xr, ur)):
        costs = crocoddyl.CostModelSum(state, nu)
        costs.addCost("x", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(run_w),
            crocoddyl.ResidualModelState(state, x, nu)), 1.0)
        costs.addCost("u", crocoddyl.CostModelResidual(
            state, crocoddyl.ResidualModelControl(state, u)), 1.0 / w.torque**2)
        if ee_w[k] > 0:
            costs.addCost("ee", crocoddyl.CostModelResidual(
                state, EndEffectorResidual(state, sc.dem, end_effector(sc.dem, x[:n1]), nu)),
                float(ee_w[k]))
        dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs)
        dt = (bounds[k] - reference.tick_starts[k]) * reference.dt
        models.append(crocoddyl.IntegratedActionModelRK(dam, crocoddyl.RKType.four, dt))
    x_end = reference.x[-1]
    costs = crocoddyl.CostModelSum(state, nu)
    costs.addCost("x", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuad(end_w),
        crocoddyl.ResidualModelState(state, x_end, nu)), 1.0)
    costs.addCost("ee", crocoddyl.CostModelResidual(
        state, EndEffectorResidual(state, sc.dem, end_effector(sc.dem, x_end[:n1]), nu)),
        1.0 / w.end_effector**2)
    terminal = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs), 0.0)
    problem = crocoddyl.ShootingProblem(xr[0].copy(), models, terminal)
    return riccati_gains(problem, [*xr, x_end], list(ur))


def _path_weights(reference: Reference, Q: np.ndarray, w: DDPWeights) -> np.ndarray:
    """The running end-effector path weight at each tick [1/m^2 per second]."""
    if not np.isfinite(w.path_far):  # no schedule: the same cost everywhere
        ee = 0.0 if not np.isfinite(w.end_effector_path) else 1.0 / w.end_effector_path**2
        return np.full(len(Q), ee)
    return path_weights(reference.scenario, Q, w.end_effector_path, w.path_far_scale,
                        w.path_near, w.path_far)


class DDPController(Controller):
    """``u = u_r + delta``, ``delta = -K_k (x - x_r[k])`` with the DDP gains of the plan.

    The base rate is not fed back as measured.  The angular momentum about the CoM is
    conserved, zero from rest, so the dynamics cannot change it: the gains along it are
    meaningless.  On a robot whose inertias differ from the model the measured rates
    do carry momentum by the NOMINAL inertia (the true momentum is zero), and feeding that
    back drove the torques into saturation and the arm unstable.  The controller uses instead
    the base rate of zero nominal momentum at the measured joint angles and rates.
    """

    name = "ddp"

    def __init__(self, reference: Reference, weights: DDPWeights | None = None,
                 **scales: float):
        super().__init__(reference)
        self.weights = DDPWeights(**scales) if weights is None else weights
        self.K = ddp_gains(reference, self.weights)
        self._xr = reference.x[reference.tick_starts]
        self._dem = reference.scenario.dem
        self._n1 = reference.scenario.model.n_bodies

    def correction(self, k: int, x: np.ndarray) -> np.ndarray:
        n1 = self._n1
        x = np.array(x, dtype=float)
        # the base rate the nominal model allows (zero angular momentum) instead of the
        # measured one: see the class doc
        x[n1] = attitude_gradient(self._dem, x[1:n1]) @ x[n1 + 1:]
        return -(self.K[k] @ (x - self._xr[k]))

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "weights": asdict(self.weights)}
