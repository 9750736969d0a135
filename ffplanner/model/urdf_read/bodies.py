"""The model's parameters of each moving body of the URDF chain: lumped mass, CoM and axial
inertia, ``L`` and ``R`` in the motion plane, joint and torque limits (see the package
documentation for the rules).  Vectors are in the URDF root frame at q = 0, metres.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.model.urdf_read.chain import Tree
from ffplanner.model.urdf_read.parse import Joint

__all__ = ["chain_bodies"]

log = logging.getLogger(__package__)


def _perp(v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``v`` projected on the motion plane (perpendicular to the unit axis ``a``)."""
    return v - (v @ a) * a


def _plane_length(d: np.ndarray, v: np.ndarray, tol: float) -> float:
    """|d| [m] of the in-plane part ``d`` of ``v``, 0 when within ``tol`` of |v| of zero."""
    length = float(np.linalg.norm(d))
    return 0.0 if length <= tol * float(np.linalg.norm(v)) else length


def _signed_angle(u: np.ndarray, v: np.ndarray, a: np.ndarray) -> float:
    return math.atan2(float(a @ np.cross(u, v)), float(u @ v))


def _extent(geoms: list, T_link: np.ndarray, P: np.ndarray, u: np.ndarray) -> float | None:
    """Largest (x - P) . u over the primitive geometries (world frame), None if none."""
    best = None
    for kind, T, dims in geoms:
        Tw = T_link @ T
        c = float((Tw[:3, 3] - P) @ u)
        w = Tw[:3, :3].T @ u  # u in the geometry frame
        if kind == "box":
            ext = c + 0.5 * float(np.abs(w) @ np.abs(dims))
        elif kind == "cylinder":
            r, length = abs(dims[0]), abs(dims[1])
            ext = c + 0.5 * length * abs(w[2]) + r * math.sqrt(max(0.0, 1.0 - w[2] ** 2))
        elif kind == "sphere":
            ext = c + abs(dims[0])
        elif kind == "mesh" and len(dims):  # its vertices, in the geometry frame
            ext = float(((np.asarray(dims) @ Tw[:3, :3].T + Tw[:3, 3] - P) @ u).max())
        else:
            continue
        best = ext if best is None else max(best, ext)
    return best


def _lumped_inertial(tree: Tree, group: list[str], a: np.ndarray, where: str
                     ) -> tuple[float, np.ndarray, float]:
    """Mass [kg], CoM and inertia about the CoM and the axis [kg m^2] of a rigid group."""
    parts = []
    for ln in group:
        lk = tree.links[ln]
        if lk.mass > 0:
            Rw = tree.pose[ln][:3, :3] @ lk.com_rot
            al = Rw.T @ a
            parts.append((lk.mass, tree.pose[ln][:3, :3] @ lk.com + tree.pose[ln][:3, 3],
                          float(al @ lk.inertia @ al)))
    mass = sum(m for m, _, _ in parts)
    if mass <= 0:
        raise tree.err("has no mass (a moving link needs an <inertial> with mass > 0)", where)
    com = sum(m * c for m, c, _ in parts) / mass
    inertia = sum(i + m * float(_perp(c - com, a) @ _perp(c - com, a)) for m, c, i in parts)
    return mass, com, inertia


def _next_point(tree: Tree, chain: list, k: int, tip: str | None
                ) -> tuple[np.ndarray | None, str, str | None]:
    """The point the body's joint line runs to: the next joint, or for the last body the
    tip link's origin (``None`` when there is none); its description; the tip link used."""
    if k < len(chain) - 1:
        nxt = chain[k + 1][0]
        return tree.pose[nxt.child][:3, 3], f"joint '{nxt.name}'", None
    j, group = chain[k]
    head = j.child
    tips = [ln for ln in group if ln != head]
    tip_used = None
    if tip is not None:
        if tip not in group or tip == head:
            raise tree.err(
                f"tip link '{tip}' is not fixed to the last link '{head}'", f"link '{tip}'"
            )
        tip_used = tip
    elif tips:
        leaves = [ln for ln in tips if not any(c.type == "fixed" for c in tree.children[ln])]
        if len(leaves) > 1:
            names = ", ".join(f"'{x}'" for x in leaves)
            raise tree.err(
                f"ambiguous end-effector: several links are fixed to it ({names}); pass tip=",
                f"link '{head}'",
            )
        tip_used = leaves[0]
    if tip_used is None:
        return None, "", None
    return tree.pose[tip_used][:3, 3], f"tip link '{tip_used}'", tip_used


def _along_line(tree: Tree, j: Joint, P: np.ndarray, N: np.ndarray, c_rel: np.ndarray,
                next_what: str, a: np.ndarray, tol: float, where: str
                ) -> tuple[float, float, np.ndarray]:
    """``L``, ``R`` [m] and the in-plane direction of a body from joint ``P`` to ``N``."""
    d = _perp(N - P, a)
    length = _plane_length(d, N - P, tol)
    if length == 0:
        raise tree.err(
            f"zero length in the motion plane: joint '{j.name}' and {next_what} "
            f"project to the same point",
            where,
        )
    u = d / length
    L = float(c_rel @ u)
    off = float(np.linalg.norm(c_rel - L * u))
    if off > tol * length:
        raise tree.err(
            f"CoM is off the line from joint '{j.name}' to {next_what} by "
            f"{off:.6g} m (in the motion plane; link length {length:.6g} m)",
            where,
        )
    if off > 1e-12 * length:  # accepted within tol: the CoM is projected onto the line
        log.info("%s: %s: CoM %.3g m off the joint line (%.2g of the link length), "
                 "projected onto it", tree.source, where, off, off / length)
    if L < -tol * length or L > length * (1 + tol):
        raise tree.err(
            f"CoM is on the line from joint '{j.name}' to {next_what} but not "
            f"between them (L = {L:.6g} m, length {length:.6g} m)",
            where,
        )
    L = min(max(L, 0.0), length)
    return L, length - L, u


def _to_geometry(tree: Tree, j: Joint, group: list[str], P: np.ndarray, com: np.ndarray,
                 c_rel: np.ndarray, tol: float, where: str) -> tuple[float, float, np.ndarray]:
    """``L``, ``R`` [m] and direction of the last body without a tip link: the end-effector
    is the geometry's farthest extent along the joint -> CoM line."""
    L = _plane_length(c_rel, com - P, tol)
    if L == 0:
        raise tree.err(
            f"cannot place the end-effector: no link is fixed to the last link "
            f"and its CoM is on joint '{j.name}'; add a tip link or pass tip=",
            where,
        )
    u = c_rel / L
    ext = None
    for kind in ("collision", "visual"):
        exts = [e for ln in group
                if (e := _extent(getattr(tree.links[ln], kind), tree.pose[ln], P, u))
                is not None]
        if exts:
            ext = max(exts)
            break
    if ext is None:
        raise tree.err(
            "cannot place the end-effector: no link is fixed to the last link "
            "and it has no box/cylinder/sphere/STL-mesh geometry; add a tip link or pass "
            "tip=",
            where,
        )
    if ext <= L * (1 + tol):
        raise tree.err(
            f"cannot place the end-effector: the geometry does not reach beyond "
            f"the CoM along the joint -> CoM line (extent {ext:.6g} m, L {L:.6g} m)",
            where,
        )
    log.info("%s: %s: end-effector at the geometry's extent, %.6g m from the CoM",
             tree.source, where, ext - L)
    return L, ext - L, u


def _joint_limits(tree: Tree, j: Joint, sign: float, phi: float,
                  default: tuple[float, float] | None) -> list[float]:
    """The joint's range in model angles [rad] (sign, then the zero bend ``phi``)."""
    jwhere = f"joint '{j.name}'"
    if j.type == "continuous":
        log.warning("%s: %s: continuous joint, limited to [-pi, pi] in the model",
                    tree.source, jwhere)
        return [-math.pi, math.pi]
    if j.lower is None or j.upper is None or not j.lower < j.upper:
        if default is None:
            raise tree.err(
                f"no joint range (limit lower={j.lower} upper={j.upper}); give "
                f"default_joint_limits=(lower, upper) (command line: --default-joint-limits "
                f"LO HI, or default_joint_limits in {Path(tree.source).name}.yaml beside it)",
                jwhere,
            )
        limits = [float(default[0]), float(default[1])]
        log.warning("%s: %s: no joint range in the URDF (lower=%s upper=%s): using "
                    "default_joint_limits %s", tree.source, jwhere, j.lower, j.upper, limits)
        return limits
    lo, hi = (j.lower, j.upper) if sign > 0 else (-j.upper, -j.lower)
    return [lo + phi, hi + phi]


def _torque_limit(tree: Tree, j: Joint, default: float | None) -> float:
    """The joint's torque limit [N m]: its effort, else ``default``."""
    if j.effort is not None and j.effort > 0:
        return float(j.effort)
    jwhere = f"joint '{j.name}'"
    if default is None:
        raise tree.err(
            f"no torque limit (limit effort={j.effort}); give default_torque_limit= "
            f"(command line: --default-torque-limit NM, or default_torque_limit in "
            f"{Path(tree.source).name}.yaml beside it)", jwhere
        )
    log.warning("%s: %s: no effort limit in the URDF (effort=%s): using "
                "default_torque_limit %s", tree.source, jwhere, j.effort, float(default))
    return float(default)


def chain_bodies(tree: Tree, chain: list, a: np.ndarray, signs: list[float],
                 options: dict[str, Any]) -> tuple[list[dict[str, Any]], list[np.ndarray],
                                                   str | None, list[float]]:
    """The model-file specs of the chain's bodies (with their zero bend ``_phi``), their
    in-plane directions at q = 0, the tip link used and the axial offsets [m] of the
    joint lines.  ``options``: ``link_width``, ``default_torque_limit``,
    ``default_joint_limits``, ``tip``, ``tol`` (see :func:`~ffplanner.model.urdf_read.import_urdf`).
    """
    tol = options["tol"]
    bodies: list[dict[str, Any]] = []
    directions: list[np.ndarray] = []
    axial: list[float] = []
    tip_used = None
    for k, (j, group) in enumerate(chain):
        head = j.child
        where = f"link '{head}'"
        P = tree.pose[head][:3, 3]
        mass, com, inertia = _lumped_inertial(tree, group, a, where)
        c_rel = _perp(com - P, a)
        N, next_what, tip_k = _next_point(tree, chain, k, options["tip"])
        tip_used = tip_k if k == len(chain) - 1 else tip_used
        if N is not None:
            axial.append(abs(float((N - P) @ a)))
            L, R, u = _along_line(tree, j, P, N, c_rel, next_what, a, tol, where)
        else:
            L, R, u = _to_geometry(tree, j, group, P, com, c_rel, tol, where)
        directions.append(u)
        phi = 0.0 if k == 0 else _signed_angle(directions[k - 1], u, a)
        bodies.append({
            "name": head,
            "mass": float(mass),
            "inertia": float(inertia),
            "L": L,
            "R": R,
            "shape": {"width": options["link_width"]},
            "joint_limits": _joint_limits(tree, j, signs[k], phi,
                                          options["default_joint_limits"]),
            "torque_limit": _torque_limit(tree, j, options["default_torque_limit"]),
            "_phi": phi,
        })
    return bodies, directions, tip_used, axial
