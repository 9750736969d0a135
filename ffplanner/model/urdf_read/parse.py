"""Parsing a URDF file into its links and joints (no interpretation: see the package).

Numbers are checked (finite, the right count); errors are one-line
:class:`~ffplanner.errors.InputError` naming the file and the link or joint.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.urdf_read.mesh import mesh_vertices

__all__ = ["Link", "Joint", "MOVING", "read_urdf"]

#: the joint types of a planar revolute chain
MOVING = {"revolute", "continuous"}
_KNOWN = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"}


@dataclass
class Link:
    """A URDF link: inertial parameters and primitive geometries (link frame, metres)."""

    name: str
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))  # link frame
    com_rot: np.ndarray = field(default_factory=lambda: np.eye(3))  # inertial frame
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # inertial frame
    collision: list = field(default_factory=list)  # (kind, T (4x4), dims) in the link frame
    visual: list = field(default_factory=list)


@dataclass
class Joint:
    """A URDF joint: its type, the links it connects, origin, axis and limits."""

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
    """Reads ``<link>`` and ``<joint>`` elements; errors name the file and the element."""

    def __init__(self, source: str, folder: Path | None = None):
        self.source = source
        self.folder = Path(source).parent if folder is None else folder  # meshes' base

    def err(self, message: str, where: str | None = None) -> InputError:
        return InputError(message, source=self.source, field=where)

    def named(self, el: ET.Element, kind: str) -> tuple[str, str]:
        """The element's name and how errors name it (``link 'x'``)."""
        name = el.get("name")
        if not name:
            raise self.err(f"a <{kind}> has no name")
        return name, f"{kind} '{name}'"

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
            elif shape.tag == "mesh" and shape.get("filename"):  # STL: its vertices
                scale = self.floats(shape, "scale", 3, where, [1.0, 1.0, 1.0])
                dims = mesh_vertices(shape.get("filename"), scale, self.folder, self.source,
                                     where)
                dims = [] if dims is None else dims
            else:  # capsule, a mesh that is not STL, ...: extent unknown
                dims = []
            out.append((shape.tag, T, dims))
        return out

    def link(self, el: ET.Element) -> Link:
        name, where = self.named(el, "link")
        link = Link(name=name)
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

    def joint(self, el: ET.Element) -> Joint:
        name, where = self.named(el, "joint")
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
        if jtype in MOVING and norm == 0:
            raise self.err("axis is zero", where)
        j = Joint(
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


def _unique(p: _Parser, kind: str, items: Iterable) -> dict:
    """The items by name (parsed one by one); a name defined twice is refused."""
    out: dict = {}
    for it in items:
        if it.name in out:
            raise p.err("defined twice", f"{kind} '{it.name}'")
        out[it.name] = it
    return out


def read_urdf(path: Path, source: str) -> tuple[str, dict[str, Link], dict[str, Joint]]:
    """The robot name, links and joints of the URDF file ``path`` (``source`` names it in
    errors)."""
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
    p = _Parser(source, path.parent)
    links: dict[str, Link] = _unique(p, "link", (p.link(el) for el in root.findall("link")))
    joints: dict[str, Joint] = _unique(p, "joint",
                                       (p.joint(el) for el in root.findall("joint")))
    if not links:
        raise InputError("the URDF has no <link>", source=source)
    return root.get("name") or path.stem, links, joints
