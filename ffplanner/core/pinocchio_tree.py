"""Pinocchio's SM of a tree model: the tree URDF under a planar floating root.

Pinocchio numbers the joints depth first, which for a tree need not be the model's file
order (a sibling listed before a grandchild): :class:`TreeSM` keeps the map.  States are
converted as :func:`ffplanner.core.pinocchio_models.sm_state_from_dem` does for chains:
``q_pin = [x, y, cos theta_1, sin theta_1, joints...]`` (x, y the base CoM, inertial frame
at the system CoM), ``v_pin = [vx, vy (base frame), dtheta_1, joint rates...]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ffplanner.core.pinocchio_models import sm_pin_model
from ffplanner.core.treekin import tree_base_velocity, tree_body_frames
from ffplanner.model.arm import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = ["TreeSM", "tree_sm"]


@dataclass
class TreeSM:
    """A tree's Pinocchio SM and the index maps between it and the model's joints."""

    model: ArmModel
    dem: TreeDEM
    pin_model: pin.Model
    #: pin_v[k] = Pinocchio's velocity index of model joint k (k >= 1); pin_v[0] = 2 (yaw)
    pin_v: np.ndarray

    def state(self, q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio's (q_pin, v_pin) for a model state (q, dq) (CoM at the origin)."""
        q = np.asarray(q, dtype=float)
        dq = np.asarray(dq, dtype=float)
        org, _ = tree_body_frames(self.dem, q)
        c, s = np.cos(q[0]), np.sin(q[0])
        v_in = tree_base_velocity(self.dem, q, dq)
        qp = np.zeros(self.pin_model.nq)
        vp = np.zeros(self.pin_model.nv)
        qp[:4] = [org[0, 0], org[0, 1], c, s]
        vp[:2] = [c * v_in[0] + s * v_in[1], -s * v_in[0] + c * v_in[1]]
        vp[2] = dq[0]
        qp[self.pin_v[1:] + 1] = q[1:]  # revolute joints: nq index = nv index + 1
        vp[self.pin_v[1:]] = dq[1:]
        return qp, vp

    def aba(self, q_pin: np.ndarray, v_pin: np.ndarray, tau: np.ndarray,
            data: pin.Data | None = None) -> np.ndarray:
        """ddq in the model's order [rad/s^2] (base yaw first) for actuated torques ``tau``
        (model order, N m), zero root force."""
        data = self.pin_model.createData() if data is None else data
        t = np.zeros(self.pin_model.nv)
        t[self.pin_v[1:]] = tau
        a = pin.aba(self.pin_model, data, np.asarray(q_pin, float), np.asarray(v_pin, float), t)
        return np.asarray(a)[self.pin_v].copy()


def tree_sm(model: ArmModel, dem: TreeDEM) -> TreeSM:
    """The Pinocchio SM of a tree model (:func:`ffplanner.core.pinocchio_models.sm_pin_model`)."""
    pm = sm_pin_model(model)
    pin_v = np.empty(model.n_bodies, dtype=np.int64)
    pin_v[0] = 2
    for k in range(1, model.n_bodies):
        jid = pm.getJointId(f"joint{k + 1}")
        pin_v[k] = pm.joints[jid].idx_v
    return TreeSM(model=model, dem=dem, pin_model=pm, pin_v=pin_v)
