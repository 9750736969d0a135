"""Pinocchio models of the space manipulator (SM) and of its DEM, built from the URDFs.

Model/data separation as in Pinocchio: the functions here return ``pin.Model`` objects
(and geometry models); callers make their own ``Data`` with ``model.createData()`` and pass
it to the algorithm helpers below.

* SM: the URDF of :func:`ffplanner.model.urdf_write.sm_urdf` under a planar floating root
  (``JointModelPlanar``: nq = 4 ``[x, y, cos(yaw), sin(yaw)]``, nv = 3 ``[vx, vy, omega]``
  with the linear velocity **in the base (body) frame**), then one revolute joint per link.
  So ``nq = 4 + n``, ``nv = 3 + n``.  Gravity is zero; the root's x/y position limits are
  set to +-:data:`PLANAR_XY_LIMIT` (Pinocchio's defaults are +-1.8e308).
* DEM: the URDF of :func:`ffplanner.model.urdf_write.dem_urdf`, fixed base at the system CoM,
  ``nq = nv = n + 1``, first joint passive.  Gravity is zero.

Models are cached per (model object, DEM object) and a fresh copy is returned on each call,
so a caller may change its copy (limits, say) without affecting others.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ffplanner.core.kinematics import build_sm, sm_base_velocity
from ffplanner.model.dem import DEMParameters, compute_dem
from ffplanner.model.loading import ArmModel
from ffplanner.model.urdf_write import dem_urdf, sm_urdf

__all__ = [
    "PLANAR_XY_LIMIT",
    "sm_pin_model",
    "sm_geometry_models",
    "dem_pin_model",
    "sm_state_from_dem",
    "dem_aba",
    "sm_aba",
    "sm_centroidal_angular_momentum",
    "sm_com",
    "dem_angular_momentum",
    "clear_cache",
]

#: Position limits [m] set on the planar root's x and y.
PLANAR_XY_LIMIT = 10.0

# id(model) -> (model, pin.Model); the model reference keeps its id from being reused.
_SM_CACHE: dict[int, tuple[ArmModel, pin.Model]] = {}
# (id(model), id(dem) or None) -> (model, dem, pin.Model)
_DEM_CACHE: dict[tuple[int, int | None], tuple[ArmModel, DEMParameters | None, pin.Model]] = {}
_CACHE_MAX = 32


def clear_cache() -> None:
    """Forget the cached Pinocchio models."""
    _SM_CACHE.clear()
    _DEM_CACHE.clear()


def _zero_gravity(pm: pin.Model) -> pin.Model:
    pm.gravity = pin.Motion.Zero()
    return pm


def _build_sm(model: ArmModel) -> pin.Model:
    pm = pin.buildModelFromXML(sm_urdf(model), pin.JointModelPlanar())
    lo = pm.lowerPositionLimit.copy()
    hi = pm.upperPositionLimit.copy()
    lo[:2] = -PLANAR_XY_LIMIT
    hi[:2] = PLANAR_XY_LIMIT
    lo[2:4] = -1.0  # cos, sin of the yaw
    hi[2:4] = 1.0
    pm.lowerPositionLimit = lo
    pm.upperPositionLimit = hi
    return _zero_gravity(pm)


def sm_pin_model(model: ArmModel) -> pin.Model:
    """The free-floating SM as a Pinocchio model (planar root, zero gravity)."""
    hit = _SM_CACHE.get(id(model))
    if hit is None or hit[0] is not model:
        if len(_SM_CACHE) >= _CACHE_MAX:
            _SM_CACHE.clear()
        hit = (model, _build_sm(model))
        _SM_CACHE[id(model)] = hit
    return hit[1].copy()


def sm_geometry_models(
    model: ArmModel, pin_model: pin.Model | None = None
) -> tuple[pin.GeometryModel, pin.GeometryModel]:
    """(visual, collision) geometry models of the SM URDF for ``pin_model``.

    One collision object per body (named ``<body>_0``); the visual model also has the
    end-effector marker.  Geometry is the URDF's boxes (see :mod:`ffplanner.model.urdf_write`).
    """
    if pin_model is None:
        pin_model = sm_pin_model(model)
    xml = sm_urdf(model)
    visual = pin.buildGeomFromUrdfString(pin_model, xml, pin.GeometryType.VISUAL)
    collision = pin.buildGeomFromUrdfString(pin_model, xml, pin.GeometryType.COLLISION)
    return visual, collision


def dem_pin_model(model: ArmModel, dem: DEMParameters | None = None) -> pin.Model:
    """The fixed-base DEM as a Pinocchio model (zero gravity, first joint passive)."""
    key = (id(model), None if dem is None else id(dem))
    hit = _DEM_CACHE.get(key)
    if hit is None or hit[0] is not model or hit[1] is not dem:
        if len(_DEM_CACHE) >= _CACHE_MAX:
            _DEM_CACHE.clear()
        d = compute_dem(model) if dem is None else dem
        pm = _zero_gravity(pin.buildModelFromXML(dem_urdf(model, d)))
        hit = (model, dem, pm)
        _DEM_CACHE[key] = hit
    return hit[2].copy()


def sm_state_from_dem(
    model: ArmModel, dem: DEMParameters, q: np.ndarray, dq: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The SM Pinocchio state ``(q_pin, v_pin)`` for a DEM state ``(q, dq)``.

    ``q_pin = [x, y, cos(theta_1), sin(theta_1), theta_2, ..]`` with (x, y) the base CoM
    (inertial frame, origin = system CoM); ``v_pin = [vx, vy, dtheta_1, dtheta_2, ..]`` with
    (vx, vy) the base CoM velocity that keeps the system CoM fixed, **in the base frame**.
    """
    q = np.asarray(q, dtype=float)
    dq = np.asarray(dq, dtype=float)
    n1 = model.n_bodies
    if q.shape != (n1,) or dq.shape != (n1,):
        raise ValueError(f"q and dq must have shape ({n1},), got {q.shape} and {dq.shape}")
    pose = build_sm(model, dem, q)
    th = q[0]
    c, s = np.cos(th), np.sin(th)
    v_in = sm_base_velocity(model, dem, q, dq)
    v_body = np.array([c * v_in[0] + s * v_in[1], -s * v_in[0] + c * v_in[1]])
    q_pin = np.concatenate([pose.base_position, [c, s], q[1:]])
    v_pin = np.concatenate([v_body, dq])
    return q_pin, v_pin


def dem_aba(
    pin_model: pin.Model,
    data: pin.Data,
    q: np.ndarray,
    dq: np.ndarray,
    tau_actuated: np.ndarray,
) -> np.ndarray:
    """DEM joint accelerations ``ddq`` (n+1,) [rad/s^2]; ``tau_actuated`` (n,), tau_1 = 0."""
    tau = np.zeros(pin_model.nv)
    tau[1:] = tau_actuated
    return pin.aba(pin_model, data, np.asarray(q, float), np.asarray(dq, float), tau).copy()


def sm_aba(
    pin_model: pin.Model,
    data: pin.Data,
    q_pin: np.ndarray,
    v_pin: np.ndarray,
    tau_actuated: np.ndarray,
    full: bool = False,
):
    """SM forward dynamics with zero root force.

    Returns ``ddq`` (n+1,): the base yaw acceleration then the joint accelerations; with
    ``full=True`` returns ``(ddq, a)`` where ``a`` (3+n,) is Pinocchio's whole acceleration
    (the root's part is the spatial acceleration in the base frame).
    """
    tau = np.zeros(pin_model.nv)
    tau[3:] = tau_actuated
    a = pin.aba(pin_model, data, np.asarray(q_pin, float), np.asarray(v_pin, float), tau)
    a = a.copy()
    ddq = a[2:].copy()
    return (ddq, a) if full else ddq


def sm_centroidal_angular_momentum(
    pin_model: pin.Model, data: pin.Data, q_pin: np.ndarray, v_pin: np.ndarray
) -> float:
    """z angular momentum of the SM about its CoM [kg m^2/s]."""
    h = pin.computeCentroidalMomentum(
        pin_model, data, np.asarray(q_pin, float), np.asarray(v_pin, float)
    )
    return float(h.angular[2])


def sm_com(pin_model: pin.Model, data: pin.Data, q_pin: np.ndarray) -> np.ndarray:
    """System CoM (x, y) of the SM [m], inertial frame."""
    return pin.centerOfMass(pin_model, data, np.asarray(q_pin, float))[:2].copy()


def dem_angular_momentum(
    pin_model: pin.Model, data: pin.Data, q: np.ndarray, dq: np.ndarray
) -> float:
    """z angular momentum of the DEM about its fixed origin (the SM's CoM) [kg m^2/s].

    Sum over the links of their spatial momenta, expressed at the world origin.
    """
    pin.forwardKinematics(pin_model, data, np.asarray(q, float), np.asarray(dq, float))
    total = 0.0
    for j in range(1, pin_model.njoints):
        h_local = pin_model.inertias[j] * data.v[j]
        total += float(data.oMi[j].act(h_local).angular[2])
    return total
