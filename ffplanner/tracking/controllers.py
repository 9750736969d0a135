"""Controllers that follow a :class:`~ffplanner.tracking.reference.Reference`.

A controller sees, at each tick ``k`` (every ``period`` seconds), the measured DEM state
``x`` and the nominal reference only — never the perturbed model.  It returns a
*correction* ``delta_k`` [N m] added to the plan's feed-forward torque over the tick:
the command is ``u_ff(t) + delta_k`` (``delta_k`` held for the tick, zero-order hold),
saturated at the torque limits by the simulation.

* :class:`OpenLoop` (``open-loop``): ``delta = 0``, the plan's torques;
* :class:`ComputedTorquePD` (``pd``): computed torque on the actuated joints through the
  NOMINAL DEM with the base free (collocated partial feedback linearisation);
* :class:`~ffplanner.tracking.ddp.DDPController` (``ddp``): the time-varying feedback gains
  of Crocoddyl's DDP around the plan (imported lazily: it loads Crocoddyl).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplanner.core.dynamics import DEMDynamics, fd_kernel, fd_work
from ffplanner.core.treekin import TreeDynamics
from ffplanner.tracking.reference import Reference

__all__ = ["Controller", "OpenLoop", "ComputedTorquePD", "CONTROLLERS",
           "inverse_inertia", "passive_torques"]

CONTROLLERS = ("open-loop", "pd", "ddp")


def inverse_inertia(dyn: DEMDynamics, q: np.ndarray) -> np.ndarray:
    """``M(q)^-1`` (n+1, n+1) of the DEM, column j the acceleration of a unit torque on joint
    j at rest (the compiled forward dynamics; ``M`` does not depend on the rates)."""
    n1 = dyn.n_joints
    out = np.empty((n1, n1))
    tau = np.zeros(n1)
    zero = np.zeros(n1)
    for j in range(n1):
        tau[:] = 0.0
        tau[j] = 1.0
        out[:, j] = _fd(dyn, q, zero, tau)
    return out


def _fd(dyn: DEMDynamics, q: np.ndarray, dq: np.ndarray, tau_full: np.ndarray) -> np.ndarray:
    if isinstance(dyn, TreeDynamics):  # a tree (two arms): the tree's compiled kernel
        return dyn.accelerations(q, dq, tau_full)
    out = np.empty(dyn.n_joints)
    fd_kernel(q, dq, tau_full, dyn.W, dyn.lc, dyn.m, dyn.I, out, fd_work(dyn.n_joints))
    return out


def passive_torques(dyn: DEMDynamics, q: np.ndarray, dq: np.ndarray, a: np.ndarray
                    ) -> np.ndarray:
    """Actuated torques [N m] giving the actuated joints the accelerations ``a`` [rad/s^2]
    with the first joint passive: :func:`ffplanner.core.dynamics.passive_inverse_dynamics`, from
    n + 2 calls of the compiled forward dynamics (``ddq = ddq_0 + M^-1[:, 1:] u``)."""
    q = np.ascontiguousarray(q, dtype=float)
    dq = np.ascontiguousarray(dq, dtype=float)
    free = _fd(dyn, q, dq, np.zeros(dyn.n_joints))
    Minv = inverse_inertia(dyn, q)
    return np.linalg.solve(Minv[1:, 1:], np.asarray(a, dtype=float) - free[1:])


class Controller:
    """Base class: the reference, and a zero correction (the open loop)."""

    name = "open-loop"

    def __init__(self, reference: Reference):
        self.reference = reference
        n = reference.scenario.model.n_actuated
        self._zero = np.zeros(n)

    def correction(self, k: int, x: np.ndarray) -> np.ndarray:
        """Torque correction [N m] for tick ``k`` at the measured state ``x`` = [q, dq]."""
        return self._zero

    def describe(self) -> dict[str, Any]:
        """The controller's name and options (written into trial files)."""
        return {"name": self.name}


class OpenLoop(Controller):
    """The plan's torques, whatever the state."""


class ComputedTorquePD(Controller):
    """Feed-forward from the plan plus joint-space PD through the nominal DEM.

    At tick ``k`` with reference ``x_r``, the actuated joints are asked the acceleration
    ``a = a_r + Kp (q_r - q) + Kd (dq_r - dq)`` (``Kp = omega^2``, ``Kd = 2 zeta omega``,
    per actuated joint), where ``a_r`` is what the plan's torque gives the nominal DEM at
    ``x_r``; the command is the nominal DEM's inverse dynamics with the base free at the
    MEASURED state, ``tau = H(q) a + h_a(q, dq)`` (the passive first row eliminated), so on
    the nominal robot on the reference it is the plan's torque exactly.

    What it does about the base: nothing directly.  The base is unactuated and the total
    angular momentum is conserved (zero from rest), so the base attitude follows from the
    joint path through the TRUE inertias; tracking the joints exactly on a robot whose
    inertias differ turns the base by a different angle, and an initial attitude error
    stays as it is.  Joint-space feedback thus brings the joints (and, the momentum being
    zero, the base rate) to rest at the planned angles, but the end-effector ends off by
    about the base attitude error times its distance from the CoM.
    """

    name = "pd"

    def __init__(self, reference: Reference, omega: float = 5.0, zeta: float = 1.0):
        super().__init__(reference)
        if not (omega > 0 and zeta > 0):
            raise ValueError("omega and zeta must be > 0")
        self.omega = float(omega)
        self.zeta = float(zeta)
        self.kp = self.omega**2
        self.kd = 2.0 * self.zeta * self.omega
        ref = reference
        n1 = ref.scenario.model.n_bodies
        self._n1 = n1
        self._xr = ref.x[ref.tick_starts]
        self._ur = ref.u[ref.tick_starts]
        self._dyn = dyn = DEMDynamics(ref.scenario.dem)
        self._ar = np.array([dyn.forward_dynamics(x[:n1], x[n1:], u)[1:]
                             for x, u in zip(self._xr, self._ur)])

    def correction(self, k: int, x: np.ndarray) -> np.ndarray:
        n1 = self._n1
        e = self._xr[k] - x
        a = self._ar[k] + self.kp * e[1:n1] + self.kd * e[n1 + 1:]
        return passive_torques(self._dyn, x[:n1], x[n1:], a) - self._ur[k]

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "omega": self.omega, "zeta": self.zeta}
