"""Kinematics through the DEM: forward kinematics, Build SM and inverse kinematics.

Frames: the inertial frame has its origin at the system CoM (fixed, no external force).
Angles ``q`` are **relative** joint angles ``[theta_1, ..., theta_{n+1}]`` [rad], with
``theta_1`` the base attitude; ``absolute_angles`` gives the links' inertial orientations.
Every function accepts a batch: ``q`` of shape (..., n+1).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.core.angles import wrap_angle
from ffplanner.core.kincore import (
    dem_com_positions_batch,
    dem_end_effector_jacobians_batch,
    sm_frames_batch,
    sm_lengths,
)
from ffplanner.core.tree_ik import solve_tree_ik
from ffplanner.core.treekin import (
    tree_base_velocity,
    tree_body_frames,
    tree_body_polygons,
    tree_coms,
    tree_end_effector_jacobians,
    tree_end_effectors,
)
from ffplanner.errors import InputError
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = [
    "absolute_angles",
    "dem_joint_positions",
    "end_effector",
    "end_effector_jacobian",
    "SMPose",
    "build_sm",
    "sm_body_frames",
    "sm_body_polygons",
    "sm_base_velocity",
    "solve_ik",
    "workspace_radii",
]


def absolute_angles(q: np.ndarray) -> np.ndarray:
    """Absolute (inertial) link orientations [rad] from relative joint angles."""
    return np.cumsum(np.asarray(q, dtype=float), axis=-1)


def _dem_joints(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """DEM joints 2 .. n+1 and the end-effector (..., n+1, 2) [m], compiled core.

    A tree (:class:`~ffplanner.model.treedem.TreeDEM`): its SM joints 2 .. n+1 then the
    end-effector of every leaf (..., n + n_leaves, 2), the lead one last."""
    if isinstance(dem, TreeDEM):
        org, _ = tree_body_frames(dem, q)
        ee = tree_end_effectors(dem, q)
        order = [e for e in range(ee.shape[-2]) if e != dem.lead] + [dem.lead]
        return np.concatenate([org[..., 1:, :], ee[..., order, :]], axis=-2)
    q = np.asarray(q, dtype=np.float64)
    flat = np.ascontiguousarray(q.reshape(-1, q.shape[-1]))
    P = np.empty(flat.shape + (2,))
    W = np.asarray(dem.W, dtype=np.float64)
    dem_com_positions_batch(flat, W, W, P)  # joint i+1: the point W_i along link i
    return P.reshape(q.shape + (2,))


def dem_joint_positions(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """DEM joint positions, shape (..., n+2, 2): joint 1 (the CoM, origin) .. end-effector
    (:func:`ffplanner.core.kincore.dem_joints`)."""
    P = _dem_joints(dem, q)
    return np.concatenate([np.zeros(P.shape[:-2] + (1, 2)), P], axis=-2)


def end_effector(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """End-effector position [m], inertial frame, shape (..., 2) (a tree: its lead
    end-effector, ``dem.lead``)."""
    if isinstance(dem, TreeDEM):
        return tree_end_effectors(dem, q)[..., dem.lead, :]
    return _dem_joints(dem, q)[..., -1, :]


def end_effector_jacobian(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """d p_ee / d q (..., 2, n+1) [m/rad] of the DEM end-effector
    (:func:`ffplanner.core.kincore.dem_end_effector_jacobian`; a tree: its lead
    end-effector)."""
    if isinstance(dem, TreeDEM):
        return tree_end_effector_jacobians(dem, q)[..., dem.lead, :, :]
    q = np.asarray(q, dtype=np.float64)
    flat = np.ascontiguousarray(q.reshape(-1, q.shape[-1]))
    J = np.empty((flat.shape[0], 2, flat.shape[1]))
    dem_end_effector_jacobians_batch(flat, np.asarray(dem.W, dtype=np.float64), J)
    return J.reshape(q.shape[:-1] + (2, q.shape[-1]))


@dataclass(frozen=True)
class SMPose:
    """The full SM pose for one DEM configuration (inertial frame, metres, radians)."""

    body_angles: np.ndarray  # (n+1,) absolute orientation of each body
    body_origins: np.ndarray  # (n+1, 2) body-frame origins: base CoM, then joint i of link i
    coms: np.ndarray  # (n+1, 2) body CoMs
    end_effector: np.ndarray  # (2,)

    @property
    def base_position(self) -> np.ndarray:
        return self.body_origins[0]

    @property
    def base_angle(self) -> float:
        return float(self.body_angles[0])

    @property
    def joint_positions(self) -> np.ndarray:
        """SM joints 2..n+1 and the end-effector, shape (n+1, 2)."""
        return np.vstack([self.body_origins[1:], self.end_effector[None]])


def _sm_frames(model: ArmModel, dem: DEMParameters, q: np.ndarray):
    """Origins (..., n+1, 2) and cos, sin of the absolute angles (..., n+1), compiled core."""
    q = np.asarray(q, dtype=np.float64)
    flat = np.ascontiguousarray(q.reshape(-1, q.shape[-1]))
    K, n1 = flat.shape
    origins = np.empty((K, n1, 2))
    c = np.empty((K, n1))
    s = np.empty((K, n1))
    sm_frames_batch(flat, np.asarray(dem.W, dtype=np.float64), sm_lengths(model), origins,
                    c, s)
    lead = q.shape[:-1]
    return origins.reshape(lead + (n1, 2)), c.reshape(lead + (n1,)), s.reshape(lead + (n1,))


def sm_body_frames(model: ArmModel, dem: DEMParameters, q: np.ndarray):
    """Build SM, batched: body-frame origins (..., n+1, 2) and absolute angles (..., n+1).

    As the paper's Build SM block: start at the end-effector (common to SM and DEM) and
    walk back along the chain, joint by joint, to the base CoM (the compiled
    :func:`ffplanner.core.kincore.sm_frames`, bit for bit the SAT world's).  A tree: the
    tree core's frames (:func:`ffplanner.core.treekin.tree_body_frames`).
    """
    if isinstance(dem, TreeDEM):
        return tree_body_frames(dem, q)
    origins, _, _ = _sm_frames(model, dem, q)
    return origins, absolute_angles(q)


def sm_body_polygons(model: ArmModel, dem: DEMParameters, Q: np.ndarray) -> list[np.ndarray]:
    """Every SM body's polygon at every configuration of ``Q`` (..., n+1): one
    (..., V_i, 2) array per body [m, inertial frame] (vertices placed as the SAT world's
    compiled kernel places them, :func:`ffplanner.core.kincore.place_bodies`)."""
    if isinstance(dem, TreeDEM):
        return tree_body_polygons(model, dem, Q)
    origins, c, s = _sm_frames(model, dem, Q)
    out = []
    for i, body in enumerate(model.bodies):
        x, y = body.shape[:, 0], body.shape[:, 1]
        ci, si = c[..., i, None], s[..., i, None]
        wx = origins[..., i, None, 0] + ci * x - si * y
        wy = origins[..., i, None, 1] + si * x + ci * y
        out.append(np.stack([wx, wy], axis=-1))
    return out


def build_sm(model: ArmModel, dem: DEMParameters, q: np.ndarray) -> SMPose:
    """The SM pose (base position and attitude, every link) for one DEM configuration."""
    q = np.asarray(q, dtype=float)
    if q.shape != (model.n_bodies,):
        raise ValueError(f"q must have shape ({model.n_bodies},), got {q.shape}")
    if isinstance(dem, TreeDEM):
        origins, phi = tree_body_frames(dem, q)
        return SMPose(body_angles=phi, body_origins=origins, coms=tree_coms(dem, q),
                      end_effector=end_effector(dem, q))
    origins, c, s = _sm_frames(model, dem, q)
    coms = origins.copy()  # link i: its CoM is L_i along its x axis from joint i
    coms[1:] += model.L[1:, None] * np.stack([c[1:], s[1:]], axis=-1)
    return SMPose(body_angles=absolute_angles(q), body_origins=origins, coms=coms,
                  end_effector=end_effector(dem, q))


def sm_base_velocity(model: ArmModel, dem: DEMParameters, q: np.ndarray,
                     dq: np.ndarray) -> np.ndarray:
    """Inertial velocity of the base CoM [m/s] that keeps the system CoM fixed.

    The base CoM is ``sum_i c_i e(phi_i)`` with ``c_1 = W_1 - R_1`` and
    ``c_i = W_i - (L_i + R_i)``; its velocity is ``sum_i c_i dphi_i e_perp(phi_i)``.
    """
    if isinstance(dem, TreeDEM):
        return tree_base_velocity(dem, q, dq)
    phi = absolute_angles(q)
    w = np.cumsum(np.asarray(dq, dtype=float), axis=-1)
    c = dem.W - sm_lengths(model)
    eperp = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    return np.einsum("i,...i,...ij->...j", c, w, eperp)


# ----------------------------------------------------------------------------- IK


def workspace_radii(dem: DEMParameters) -> tuple[float, float]:
    """Inner and outer radius [m] of the DEM end-effector workspace, ignoring joint limits."""
    W = dem.W
    r_max = float(W.sum())
    r_min = float(max(0.0, 2 * W.max() - W.sum()))
    return r_min, r_max


def ik_last_two(dem: DEMParameters, q_free: np.ndarray, goal: np.ndarray, elbow: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form IK of the last two DEM links: the last two relative angles that put
    the end-effector on ``goal`` [m], the first ``n-1`` angles ``q_free`` (K, n-1) given
    (base attitude first), ``elbow`` (K,) the sign of the last angle.

    Returns ``(q (K, n+1), reachable (K,))``; unreachable rows hold clipped angles.
    An arm of one link (``q_free`` of zero columns) solves its base attitude.
    """
    q_free = np.atleast_2d(np.asarray(q_free, dtype=float))
    k, nf = q_free.shape
    a, b = dem.W[-2], dem.W[-1]
    phi_free = np.cumsum(q_free, axis=1)
    px = (dem.W[:nf] * dm.cos(phi_free)).sum(axis=1)
    py = (dem.W[:nf] * dm.sin(phi_free)).sum(axis=1)
    dx, dy = goal[0] - px, goal[1] - py
    c = (dx * dx + dy * dy - a * a - b * b) / (2 * a * b)
    t_last = np.asarray(elbow, dtype=float) * dm.arccos(np.clip(c, -1.0, 1.0))
    phi_a = dm.arctan2(dy, dx) - dm.arctan2(b * dm.sin(t_last), a + b * dm.cos(t_last))
    prev = phi_free[:, -1] if nf else np.zeros(k)
    return np.column_stack([q_free, wrap_angle(phi_a - prev), t_last]), np.abs(c) <= 1.0


def _reachable_free_angles(dem: DEMParameters, goal: np.ndarray, rng: np.random.Generator,
                           k: int, base: np.ndarray) -> np.ndarray:
    """``k`` draws of the first ``n-1`` relative angles (base attitude ``base`` (k,) given)
    after which the last two links can reach ``goal``: each next link's absolute angle is
    drawn uniformly over the arcs that keep the goal within the annulus the links after it
    can reach (NaN rows where none is left).  Joint limits are not looked at."""
    W = dem.W
    nf = len(W) - 2
    phi = np.empty((k, nf))
    phi[:, 0] = base
    p = np.zeros((k, 2))
    for i in range(nf):
        rest = W[i + 1:]
        r_hi, r_lo = rest.sum(), max(0.0, 2 * rest.max() - rest.sum())
        if i > 0:
            v = goal - p
            D = np.maximum(np.hypot(v[:, 0], v[:, 1]), 1e-300)
            # |goal - p - W_i e(phi)|^2 = D^2 + W_i^2 - 2 W_i D cos(phi - alpha)
            c_min = (D * D + W[i] ** 2 - r_hi**2) / (2 * W[i] * D)
            c_max = (D * D + W[i] ** 2 - r_lo**2) / (2 * W[i] * D)
            empty = ~((c_min <= 1.0) & (c_max >= -1.0))  # (NaN rows stay NaN)
            b_lo = np.where(empty, 0.0, dm.arccos(np.clip(c_max, -1.0, 1.0)))
            b_hi = np.where(empty, 0.0, dm.arccos(np.clip(c_min, -1.0, 1.0)))
            beta = rng.uniform(b_lo, b_hi) * rng.choice([-1.0, 1.0], size=k)
            phi[:, i] = np.where(empty, np.nan, dm.arctan2(v[:, 1], v[:, 0]) + beta)
        p = p + W[i] * np.column_stack([dm.cos(phi[:, i]), dm.sin(phi[:, i])])
    q = np.diff(phi, axis=1, prepend=0.0)
    q[:, 1:] = wrap_angle(q[:, 1:])
    return q


def solve_ik(
    model: ArmModel,
    dem: DEMParameters,
    goal: np.ndarray,
    rng: np.random.Generator,
    count: int = 1,
    max_tries: int = 20000,
    accept: Callable[[np.ndarray], bool] | None = None,
    batch: int = 256,
    base_attitude: tuple[float, float] | None = None,
) -> np.ndarray:
    """Joint solutions for an end-effector goal [m, inertial frame], within joint limits.

    The redundant degrees of freedom (the base attitude and, for arms of more than two
    links, the first relative angles) are sampled at random from ``rng`` (with three links
    or more, each next angle among those that keep the goal within reach of the links
    after it); the last two DEM links are then solved in closed form (both elbow
    branches).  ``accept`` may reject a solution (e.g. one in collision).
    ``base_attitude = (theta, half_width)`` draws the base attitude from
    ``[theta - half_width, theta + half_width]`` instead of the whole circle (a goal that
    asks for a final attitude).  Returns ``(count, n+1)`` relative
    angles [rad].

    Raises :class:`InputError` if the goal is outside the workspace or no solution within
    the limits (and accepted) is found in ``max_tries`` samples.  A tree: the lead
    end-effector on ``goal``, the other leaves free (:func:`ffplanner.core.tree_ik.solve_tree_ik`).
    """
    if isinstance(dem, TreeDEM):
        leaf = model.leaf_names[dem.lead]
        return solve_tree_ik(model, dem, {leaf: np.asarray(goal, dtype=float)}, rng,
                             count=count, accept=accept, base_attitude=base_attitude)
    goal = np.asarray(goal, dtype=float)
    if goal.shape != (2,) or not np.all(np.isfinite(goal)):
        raise InputError(f"end-effector goal must be two finite numbers (got {goal})")
    r_min, r_max = workspace_radii(dem)
    r = float(np.hypot(*goal))
    if r > r_max or r < r_min:
        raise InputError(
            f"goal end-effector [{goal[0]:.4f}, {goal[1]:.4f}] is out of reach: distance "
            f"{r:.4f} m from the CoM, workspace {r_min:.4f}..{r_max:.4f} m"
        )
    n1 = model.n_bodies
    lo = np.concatenate(([-np.pi], model.joint_lower))
    hi = np.concatenate(([np.pi], model.joint_upper))
    found: list[np.ndarray] = []
    tries = 0
    while tries < max_tries and len(found) < count:
        k = min(batch, max_tries - tries)
        tries += k
        if n1 > 3:  # three links or more: the free joints keep the goal reachable
            if base_attitude is None:
                base = rng.uniform(-np.pi, np.pi, size=k)
            else:
                base = base_attitude[0] + rng.uniform(-base_attitude[1], base_attitude[1], k)
            free = _reachable_free_angles(dem, goal, rng, k, base)
        else:  # (two links: the draws of the original sampler, plans unchanged)
            free = rng.uniform(lo[: n1 - 2], hi[: n1 - 2], size=(k, n1 - 2))
            if base_attitude is not None and n1 > 2:
                th, half = base_attitude
                free[:, 0] = th + rng.uniform(-half, half, size=k)
        elbow_sign = rng.choice([-1.0, 1.0], size=k)
        for sign_flip in (1.0, -1.0):
            qs, ok = ik_last_two(dem, free, goal, elbow_sign * sign_flip)
            within = ok & np.all((qs >= lo) & (qs <= hi), axis=1)
            if base_attitude is not None:  # (an arm of one link has no free attitude)
                within &= np.abs(wrap_angle(qs[:, 0] - base_attitude[0])) <= base_attitude[1]
            for qi in qs[within]:
                if accept is None or accept(qi):
                    found.append(qi)
                    if len(found) >= count:
                        break
            if len(found) >= count:
                break
    if len(found) < count:
        raise InputError(
            f"goal end-effector [{goal[0]:.4f}, {goal[1]:.4f}]: no inverse-kinematics "
            f"solution within the joint limits{' and collision-free' if accept else ''} "
            f"after {tries} samples"
        )
    return np.array(found[:count])
