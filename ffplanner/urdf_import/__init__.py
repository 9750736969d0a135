"""Import a planar serial arm from a URDF and mount it on a base body of another model.

The URDF describes a fixed-base serial chain of revolute joints that all turn about one
common axis (a planar arm, such as example-robot-data's double pendulum).  The URDF's root
link (and whatever is rigidly fixed to it) is replaced by a base body taken from a model
(default: the UARM-E base, ``load_model("uarm-e").bodies[0]``); the URDF's first joint
becomes the SM's joint 2, at the base's ``R`` on the base x axis.

What is read, per moving body (a link after a revolute joint, together with every link
fixed to it by ``fixed`` joints, whose masses and inertias are lumped into it):

* ``L`` = joint i -> CoM i and ``R`` = CoM i -> joint i+1, measured in the **motion plane**
  (the plane perpendicular to the common axis ``a``).  Joint, CoM and next joint must lie on
  one line in that plane (within ``tol`` relative to the link length), the CoM between the
  joints.  Offsets *along* the axis are allowed and ignored (the bodies then move in parallel
  planes, which does not change planar dynamics); ``allow_axial_offsets=False`` refuses them.
* For the last body, the "next joint" is the end-effector: the origin of a link fixed to it
  (``tip=`` names it; found automatically when the fixed links after the last joint form a
  single path), otherwise the farthest extent of its box/cylinder/sphere collision geometry
  (visual geometry if it has no collision primitive) along the joint -> CoM line.
* ``mass``; ``inertia`` = ``a^T I a`` about the lumped CoM, where ``I`` is each link's
  ``<inertia>`` in its ``<inertial>`` frame and ``a`` the axis in that frame (parallel-axis
  terms use the in-plane distances only);
* ``joint_limits`` from ``<limit lower upper>``: a ``continuous`` joint gets ``[-pi, pi]``
  (with a logged warning); a revolute joint whose limits are missing or empty
  (``lower >= upper``, as the double pendulum's ``lower="0" upper="0"``) gets
  ``default_joint_limits`` (model angles) or is refused;
* ``torque_limit`` from ``effort``; ``effort <= 0`` or missing: ``default_torque_limit`` or
  refused.

Angle convention.  The model is planar with its +z along the common axis ``a``, oriented to
point along the URDF root frame's +z (if ``a`` is perpendicular to root z: along +x, then +y).
A joint whose URDF axis is ``-a`` has its angle negated (limits negated and swapped), so an
arm turning about root -z is imported in the +z convention.  The model's relative angles are
``theta = sign * q_urdf + offset``: ``offset`` is the bend of the chain at the URDF's zero
configuration (the in-plane angle from the previous body's joint line to this one's); the
first joint has offset 0: at ``q_urdf = 0`` the first link points straight out of the base
along the base x axis.  :class:`UrdfArm` holds the signs, offsets and the plane frame
(``plane_x`` = first link's direction at zero, ``plane_y = a x plane_x``, in the URDF root
frame) so that URDF configurations can be mapped to model angles.

Errors are one-line :class:`~ffplanner.errors.InputError` naming the file and the joint or
link: a prismatic/planar/floating joint, a mimic joint, non-parallel axes, a CoM off the
joint line, a branching chain (two moving joints hanging off one rigid body), a missing file,
malformed XML, a bad number.
"""

from __future__ import annotations

import logging
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError
from .model import ArmModel, Body, load_model, model_from_dict

__all__ = ["UrdfArm", "import_urdf", "model_from_urdf"]

log = logging.getLogger(__name__)

_MOVING = {"revolute", "continuous"}
_KNOWN = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"}


# ----------------------------------------------------------------------------- parsing


@dataclass
class _Link:
    name: str
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))  # link frame
    com_rot: np.ndarray = field(default_factory=lambda: np.eye(3))  # inertial frame
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # inertial frame
    collision: list = field(default_factory=list)  # (kind, T (4x4), dims) in the link frame
    visual: list = field(default_factory=list)


@dataclass
class _Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray  # 4x4, parent link frame -> joint (= child link) frame
    axis: np.ndarray  # unit, joint frame
    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    mimic: str | None = None


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF fixed-axis roll-pitch-yaw: Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


class _Parser:
    def __init__(self, source: str):
        self.source = source

    def err(self, message: str, where: str | None = None) -> InputError:
        return InputError(message, source=self.source, field=where)

    def floats(
        self,
        el: ET.Element | None,
        attr: str,
        n: int,
        where: str,
        default: list[float] | None = None,
    ) -> list[float]:
        text = None if el is None else el.get(attr)
        if text is None:
            if default is None:
                tag = el.tag if el is not None else "element"
                raise self.err(f"<{tag}> needs a '{attr}' attribute", where)
            return list(default)
        parts = text.split()
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            raise self.err(f"{el.tag} {attr}: not a number ({text!r})", where) from None
        if len(vals) != n or not all(math.isfinite(v) for v in vals):
            raise self.err(f"{el.tag} {attr}: needs {n} finite number(s) (got {text!r})", where)
        return vals

    def origin(self, parent: ET.Element, where: str) -> np.ndarray:
        el = parent.find("origin")
        T = np.eye(4)
        if el is not None:
            T[:3, 3] = self.floats(el, "xyz", 3, where, [0.0, 0.0, 0.0])
            T[:3, :3] = _rpy(*self.floats(el, "rpy", 3, where, [0.0, 0.0, 0.0]))
        return T

    def geometries(self, link_el: ET.Element, tag: str, where: str) -> list:
        out = []
        for g in link_el.findall(tag):
            T = self.origin(g, where)
            geo = g.find("geometry")
            if geo is None or len(geo) == 0:
                raise self.err(f"<{tag}> has no <geometry>", where)
            shape = geo[0]
            if shape.tag == "box":
                dims = self.floats(shape, "size", 3, where)
            elif shape.tag == "cylinder":
                dims = self.floats(shape, "radius", 1, where) + self.floats(
                    shape, "length", 1, where
                )
            elif shape.tag == "sphere":
                dims = self.floats(shape, "radius", 1, where)
            else:  # mesh, capsule, ...: extent unknown without loading it
                dims = []
            out.append((shape.tag, T, dims))
        return out

    def link(self, el: ET.Element) -> _Link:
        name = el.get("name")
        if not name:
            raise self.err("a <link> has no name")
        where = f"link '{name}'"
        link = _Link(name=name)
        inertial = el.find("inertial")
        if inertial is not None:
            mass_el = inertial.find("mass")
            if mass_el is None:
                raise self.err("<inertial> has no <mass value=...>", where)
            (link.mass,) = self.floats(mass_el, "value", 1, where)
            if link.mass < 0:
                raise self.err(f"mass must be >= 0 (got {link.mass})", where)
            T = self.origin(inertial, where)
            link.com, link.com_rot = T[:3, 3].copy(), T[:3, :3].copy()
            I_el = inertial.find("inertia")
            if I_el is not None:
                keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
                v = {k: self.floats(I_el, k, 1, where, [0.0])[0] for k in keys}
                link.inertia = np.array(
                    [
                        [v["ixx"], v["ixy"], v["ixz"]],
                        [v["ixy"], v["iyy"], v["iyz"]],
                        [v["ixz"], v["iyz"], v["izz"]],
                    ]
                )
        link.collision = self.geometries(el, "collision", where)
        link.visual = self.geometries(el, "visual", where)
        return link

    def joint(self, el: ET.Element) -> _Joint:
        name = el.get("name")
        if not name:
            raise self.err("a <joint> has no name")
        where = f"joint '{name}'"
        jtype = el.get("type")
        if jtype not in _KNOWN:
            raise self.err(f"unknown joint type {jtype!r}", where)
        ends = []
        for tag in ("parent", "child"):
            e = el.find(tag)
            if e is None or not e.get("link"):
                raise self.err(f"needs <{tag} link=...>", where)
            ends.append(e.get("link"))
        axis = np.array(self.floats(el.find("axis"), "xyz", 3, where, [1.0, 0.0, 0.0]))
        norm = float(np.linalg.norm(axis))
        if jtype in _MOVING and norm == 0:
            raise self.err("axis is zero", where)
        j = _Joint(
            name=name,
            type=jtype,
            parent=ends[0],
            child=ends[1],
            origin=self.origin(el, where),
            axis=axis / norm if norm else axis,
        )
        lim = el.find("limit")
        if lim is not None:
            if lim.get("lower") is not None:
                (j.lower,) = self.floats(lim, "lower", 1, where)
            if lim.get("upper") is not None:
                (j.upper,) = self.floats(lim, "upper", 1, where)
            if lim.get("effort") is not None:
                (j.effort,) = self.floats(lim, "effort", 1, where)
        mimic = el.find("mimic")
        if mimic is not None:
            j.mimic = mimic.get("joint", "?")
        return j


def _read(path: Path, source: str) -> tuple[str, dict[str, _Link], dict[str, _Joint]]:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read file ({exc.strerror})", source=source) from None
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise InputError(f"malformed XML ({exc})", source=source) from None
    if root.tag != "robot":
        raise InputError(
            f"not a URDF: the root element is <{root.tag}>, not <robot>", source=source
        )
    p = _Parser(source)
    links: dict[str, _Link] = {}
    for el in root.findall("link"):
        link = p.link(el)
        if link.name in links:
            raise p.err("defined twice", f"link '{link.name}'")
        links[link.name] = link
    joints: dict[str, _Joint] = {}
    for el in root.findall("joint"):
        j = p.joint(el)
        if j.name in joints:
            raise p.err("defined twice", f"joint '{j.name}'")
        joints[j.name] = j
    if not links:
        raise InputError("the URDF has no <link>", source=source)
    return root.get("name") or path.stem, links, joints


# ----------------------------------------------------------------------------- result


@dataclass(frozen=True)
class UrdfArm:
    """An imported URDF chain: the model and the map from URDF angles to model angles.

    ``theta = signs * q_urdf + offsets`` gives the model's relative joint angles
    ``theta_2 .. theta_{n+1}`` for the URDF joints ``joint_names`` (chain order).
    Vectors are in the URDF root frame at the zero configuration.
    """

    model: ArmModel
    joint_names: tuple[str, ...]
    signs: np.ndarray  # (n,) +1 or -1
    offsets: np.ndarray  # (n,) rad
    axis: np.ndarray  # (3,) the common axis a = the model's +z
    plane_x: np.ndarray  # (3,) first link's direction at q = 0 (the base x axis)
    plane_y: np.ndarray  # (3,) a x plane_x
    tip: str | None  # link whose origin is the end-effector; None: from the geometry
    dropped_links: tuple[str, ...]  # the URDF root and the links fixed to it (replaced)

    def to_model_angles(self, q_urdf: Any) -> np.ndarray:
        """URDF joint positions (..., n) -> the model's relative angles theta_2.. (..., n)."""
        return self.signs * np.asarray(q_urdf, dtype=float) + self.offsets

    def from_model_angles(self, theta: Any) -> np.ndarray:
        """The model's relative angles theta_2.. (..., n) -> URDF joint positions (..., n)."""
        return self.signs * (np.asarray(theta, dtype=float) - self.offsets)


# ----------------------------------------------------------------------------- import


def _base_body(base: str | Path | ArmModel | Body) -> Body:
    if isinstance(base, Body):
        return base
    if isinstance(base, ArmModel):
        return base.bodies[0]
    if isinstance(base, (str, Path)):
        return load_model(base).bodies[0]
    raise TypeError(f"base must be a model name/path, an ArmModel or a Body (got {base!r})")


def _canonical_axis(a: np.ndarray, tol: float) -> np.ndarray:
    for k in (2, 0, 1):  # root z first, then x, then y
        if abs(a[k]) > tol:
            return a if a[k] > 0 else -a
    return a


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
        else:
            continue
        best = ext if best is None else max(best, ext)
    return best


def import_urdf(
    path: str | Path,
    base: str | Path | ArmModel | Body = "uarm-e",
    name: str | None = None,
    link_width: float = 0.04,
    default_torque_limit: float | None = None,
    default_joint_limits: tuple[float, float] | None = None,
    tip: str | None = None,
    tol: float = 1e-9,
    allow_axial_offsets: bool = True,
) -> UrdfArm:
    """Import the planar serial arm of the URDF ``path`` mounted on ``base``.

    ``base``: a model name or path (its body 0 is used), an :class:`ArmModel` (body 0) or a
    :class:`Body` (with ``L = 0``).  ``name``: the model name (default: the URDF robot name).
    ``link_width``: the links' rectangle width [m].  ``default_torque_limit`` [N m]: for
    joints with ``effort <= 0`` or none.  ``default_joint_limits`` [rad, model angles]: for
    revolute joints with no usable ``<limit lower upper>``.  ``tip``: the link whose origin is
    the end-effector.  ``tol``: relative tolerance of the parallel-axis and on-the-line
    checks (a looser ``tol`` projects a slightly-off CoM onto the joint line).
    ``allow_axial_offsets=False`` refuses joint-to-joint offsets along the axis.  Raises
    :class:`InputError` (one line: file, joint/link, reason).
    """
    path = Path(path)
    source = str(path)
    robot_name, links, joints = _read(path, source)

    def err(message: str, where: str | None = None) -> InputError:
        return InputError(message, source=source, field=where)

    # --- tree structure
    parent_joint: dict[str, _Joint] = {}
    children: dict[str, list[_Joint]] = {n: [] for n in links}
    for j in joints.values():
        for end in (j.parent, j.child):
            if end not in links:
                raise err(f"link '{end}' is not defined", f"joint '{j.name}'")
        if j.child in parent_joint:
            raise err(
                f"link '{j.child}' is the child of two joints "
                f"('{parent_joint[j.child].name}' and '{j.name}')",
                f"joint '{j.name}'",
            )
        parent_joint[j.child] = j
        children[j.parent].append(j)
    roots = [n for n in links if n not in parent_joint]
    if len(roots) != 1:
        what = (
            "no root link (the joints form a loop)"
            if not roots
            else ("several root links (" + ", ".join(f"'{r}'" for r in roots) + ")")
        )
        raise err(f"not a tree: {what}")
    root = roots[0]

    # --- zero-configuration poses (URDF root frame)
    pose: dict[str, np.ndarray] = {root: np.eye(4)}
    stack = [root]
    while stack:
        ln = stack.pop()
        for j in children[ln]:
            pose[j.child] = pose[ln] @ j.origin
            stack.append(j.child)
    if len(pose) != len(links):
        raise err("not a tree: the joints form a loop")

    # --- rigid groups and the single chain of moving joints
    def rigid_group(head: str) -> tuple[list[str], list[_Joint]]:
        group, moving, todo = [], [], [head]
        while todo:
            ln = todo.pop()
            group.append(ln)
            for j in children[ln]:
                if j.type == "fixed":
                    todo.append(j.child)
                else:
                    moving.append(j)
        return group, moving

    groups: list[tuple[_Joint | None, list[str]]] = []
    head, head_joint = root, None
    while True:
        group, moving = rigid_group(head)
        groups.append((head_joint, group))
        for j in moving:
            where = f"joint '{j.name}'"
            if j.type == "prismatic":
                raise err(
                    "prismatic joints are not supported (a planar revolute chain only)", where
                )
            if j.type not in _MOVING:
                raise err(
                    f"{j.type} joints are not supported (a planar revolute chain only)", where
                )
            if j.mimic is not None:
                raise err(f"mimic joints are not supported (mimics '{j.mimic}')", where)
        if len(moving) > 1:
            names = ", ".join(f"'{j.name}'" for j in moving)
            parents = {j.parent for j in moving}
            at = moving[0].parent if len(parents) == 1 else head
            raise err(
                f"branching chain: several moving joints ({names}) hang off the rigid "
                f"body of link '{head}'; only a serial chain can be imported",
                f"link '{at}'",
            )
        if not moving:
            break
        head_joint, head = moving[0], moving[0].child
    dropped = tuple(groups[0][1])
    chain = groups[1:]
    if not chain:
        raise err("no revolute or continuous joint: nothing to import")

    # --- common axis
    first = chain[0][0]
    a0 = pose[first.child][:3, :3] @ first.axis
    a = _canonical_axis(a0, tol)
    signs = []
    for j, _ in chain:
        aj = pose[j.child][:3, :3] @ j.axis
        if np.linalg.norm(np.cross(aj, a)) > tol:
            raise err(
                f"axis {np.round(aj, 6).tolist()} (root frame, zero configuration) is "
                f"not parallel to the common axis {np.round(a, 6).tolist()} of joint "
                f"'{first.name}': not a planar chain",
                f"joint '{j.name}'",
            )
        signs.append(1.0 if aj @ a > 0 else -1.0)

    def perp(v: np.ndarray) -> np.ndarray:
        return v - (v @ a) * a

    # --- bodies
    bodies: list[dict[str, Any]] = []
    directions: list[np.ndarray] = []
    tip_used: str | None = None
    axial = []
    for k, (j, group) in enumerate(chain):
        head = j.child
        where = f"link '{head}'"
        P = pose[head][:3, 3]
        # lumped mass, CoM and axial inertia of the rigid group
        parts = []
        for ln in group:
            lk = links[ln]
            if lk.mass > 0:
                Rw = pose[ln][:3, :3] @ lk.com_rot
                al = Rw.T @ a
                parts.append(
                    (
                        lk.mass,
                        pose[ln][:3, :3] @ lk.com + pose[ln][:3, 3],
                        float(al @ lk.inertia @ al),
                    )
                )
        mass = sum(m for m, _, _ in parts)
        if mass <= 0:
            raise err("has no mass (a moving link needs an <inertial> with mass > 0)", where)
        com = sum(m * c for m, c, _ in parts) / mass
        inertia = sum(i + m * float(perp(c - com) @ perp(c - com)) for m, c, i in parts)
        c_rel = perp(com - P)
        last = k == len(chain) - 1
        if not last:
            nxt = chain[k + 1][0]
            N = pose[nxt.child][:3, 3]
            next_what = f"joint '{nxt.name}'"
        else:
            N = None
            tips = [ln for ln in group if ln != head]
            if tip is not None:
                if tip not in group or tip == head:
                    raise err(
                        f"tip link '{tip}' is not fixed to the last link '{head}'", f"link '{tip}'"
                    )
                tip_used = tip
            elif tips:
                leaves = [ln for ln in tips if not any(c.type == "fixed" for c in children[ln])]
                if len(leaves) > 1:
                    names = ", ".join(f"'{x}'" for x in leaves)
                    raise err(
                        f"ambiguous end-effector: several links are fixed to it "
                        f"({names}); pass tip=",
                        where,
                    )
                tip_used = leaves[0]
            if tip_used is not None:
                N = pose[tip_used][:3, 3]
                next_what = f"tip link '{tip_used}'"
        if N is not None:
            d = perp(N - P)
            length = float(np.linalg.norm(d))
            axial.append(abs(float((N - P) @ a)))
            if length == 0 or length <= tol * float(np.linalg.norm(N - P)):
                raise err(
                    f"zero length in the motion plane: joint '{j.name}' and {next_what} "
                    f"project to the same point",
                    where,
                )
            u = d / length
            L = float(c_rel @ u)
            off = float(np.linalg.norm(c_rel - L * u))
            if off > tol * length:
                raise err(
                    f"CoM is off the line from joint '{j.name}' to {next_what} by "
                    f"{off:.6g} m (in the motion plane; link length {length:.6g} m)",
                    where,
                )
            if L < -tol * length or L > length * (1 + tol):
                raise err(
                    f"CoM is on the line from joint '{j.name}' to {next_what} but not "
                    f"between them (L = {L:.6g} m, length {length:.6g} m)",
                    where,
                )
            L = min(max(L, 0.0), length)
            R = length - L
        else:
            L = float(np.linalg.norm(c_rel))
            if L == 0 or L <= tol * float(np.linalg.norm(com - P)):
                raise err(
                    f"cannot place the end-effector: no link is fixed to the last link "
                    f"and its CoM is on joint '{j.name}'; add a tip link or pass tip=",
                    where,
                )
            u = c_rel / L
            ext = None
            for kind in ("collision", "visual"):
                exts = [
                    e
                    for ln in group
                    if (e := _extent(getattr(links[ln], kind), pose[ln], P, u)) is not None
                ]
                if exts:
                    ext = max(exts)
                    break
            if ext is None:
                raise err(
                    "cannot place the end-effector: no link is fixed to the last link "
                    "and it has no box/cylinder/sphere geometry; add a tip link or "
                    "pass tip=",
                    where,
                )
            if ext <= L * (1 + tol):
                raise err(
                    f"cannot place the end-effector: the geometry does not reach beyond "
                    f"the CoM along the joint -> CoM line (extent {ext:.6g} m, "
                    f"L {L:.6g} m)",
                    where,
                )
            R = ext - L
            log.info(
                "%s: %s: end-effector at the geometry's extent, %.6g m from the CoM",
                source,
                where,
                R,
            )
        directions.append(u)

        # joint limits and torque limit, in model angles
        jwhere = f"joint '{j.name}'"
        s = signs[k]
        phi = 0.0 if k == 0 else _signed_angle(directions[k - 1], u, a)
        if j.type == "continuous":
            limits = [-math.pi, math.pi]
            log.warning(
                "%s: %s: continuous joint, limited to [-pi, pi] in the model", source, jwhere
            )
        elif j.lower is None or j.upper is None or not j.lower < j.upper:
            if default_joint_limits is None:
                raise err(
                    f"no joint range (limit lower={j.lower} upper={j.upper}); pass "
                    f"default_joint_limits=(lower, upper)",
                    jwhere,
                )
            limits = [float(default_joint_limits[0]), float(default_joint_limits[1])]
            log.warning(
                "%s: %s: no joint range in the URDF (lower=%s upper=%s): using "
                "default_joint_limits %s",
                source,
                jwhere,
                j.lower,
                j.upper,
                limits,
            )
        else:
            lo, hi = (j.lower, j.upper) if s > 0 else (-j.upper, -j.lower)
            limits = [lo + phi, hi + phi]
        if j.effort is None or j.effort <= 0:
            if default_torque_limit is None:
                raise err(
                    f"no torque limit (limit effort={j.effort}); pass default_torque_limit=", jwhere
                )
            tmax = float(default_torque_limit)
            log.warning(
                "%s: %s: no effort limit in the URDF (effort=%s): using default_torque_limit %s",
                source,
                jwhere,
                j.effort,
                tmax,
            )
        else:
            tmax = float(j.effort)
        bodies.append(
            {
                "name": head,
                "mass": float(mass),
                "inertia": float(inertia),
                "L": L,
                "R": R,
                "shape": {"width": link_width},
                "joint_limits": limits,
                "torque_limit": tmax,
                "_phi": phi,
            }
        )

    scale = max(b["L"] + b["R"] for b in bodies)
    if axial and max(axial) > tol * scale:
        if not allow_axial_offsets:
            raise err(
                f"the chain has offsets along the joint axis (up to {max(axial):.6g} m): "
                f"its bodies move in parallel planes (allow_axial_offsets=False)"
            )
        log.info(
            "%s: offsets along the joint axis (up to %.6g m) ignored: the bodies move in "
            "parallel planes",
            source,
            max(axial),
        )

    # --- the base, then the model through the shared validation
    b0 = _base_body(base)
    if any(b["name"] == b0.name for b in bodies):
        raise err(f"link name clashes with the base body's name '{b0.name}'", f"link '{b0.name}'")
    if dropped:
        log.info(
            "%s: URDF root links %s replaced by the base body '%s'", source, list(dropped), b0.name
        )
    base_spec = {
        "name": b0.name,
        "mass": b0.mass,
        "inertia": b0.inertia,
        "L": b0.L,
        "R": b0.R,
        "shape": {"polygon": [[float(x), float(y)] for x, y in b0.shape]},
    }
    offsets = np.array([b.pop("_phi") for b in bodies])
    data = {"name": name or robot_name, "bodies": [base_spec, *bodies]}
    model = model_from_dict(data, source=source)
    plane_x = directions[0]
    return UrdfArm(
        model=model,
        joint_names=tuple(j.name for j, _ in chain),
        signs=np.array(signs),
        offsets=offsets,
        axis=a,
        plane_x=plane_x,
        plane_y=np.cross(a, plane_x),
        tip=tip_used,
        dropped_links=dropped,
    )


def model_from_urdf(
    path: str | Path,
    base: str | Path | ArmModel | Body = "uarm-e",
    name: str | None = None,
    link_width: float = 0.04,
    default_torque_limit: float | None = None,
    **options: Any,
) -> ArmModel:
    """The :class:`ArmModel` of the URDF's planar arm on ``base``; see :func:`import_urdf`.

    ``options``: ``default_joint_limits``, ``tip``, ``tol``, ``allow_axial_offsets``.
    """
    return import_urdf(
        path,
        base=base,
        name=name,
        link_width=link_width,
        default_torque_limit=default_torque_limit,
        **options,
    ).model
