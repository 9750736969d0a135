"""Read back the SM URDF of a tree (``ffplanner urdf`` of a two-arm model) as a model.

The URDF that :func:`ffplanner.model.urdf_write.sm_urdf` writes for a tree: the root link
is the base (frame at its CoM), each link hangs from its parent by a revolute joint about z whose
origin is the mount (``xyz`` = mount.at, ``rpy`` = (0, 0, mount.angle)), every leaf has a
fixed frame ``end_effector_<leaf>`` at its tip; inertials at ``(L, 0, 0)`` with ``izz``
the inertia; one box (collision) per link.  Read back per link: ``mass``, ``inertia``
(izz), ``L`` (the inertial origin's x), ``R`` (to the tip frame for a leaf, else to the
child mounted on the link's x axis, else to its farthest child), ``shape`` (the collision
box as a polygon), ``joint_limits``, ``torque_limit``, ``parent`` and ``mount``.  The base's
``R`` is the distance to its first child's joint.  The result is validated as a model file.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.arm import ArmModel, model_from_dict
from ffplanner.model.urdf_read.parse import read_urdf

__all__ = ["tree_model_from_urdf", "is_tree_urdf"]


def _box_polygon(link, source: str) -> list[list[float]]:
    boxes = [(T, dims) for kind, T, dims in link.collision if kind == "box"]
    if not boxes:
        raise InputError("needs one box collision geometry", source=source,
                         field=f"link {link.name!r}")
    T, dims = boxes[0]
    cx, cy = T[0, 3], T[1, 3]
    hx, hy = 0.5 * dims[0], 0.5 * dims[1]
    return [[cx - hx, cy - hy], [cx + hx, cy - hy], [cx + hx, cy + hy], [cx - hx, cy + hy]]


def is_tree_urdf(path: str | Path) -> bool:
    """True when the URDF has a link with two or more revolute children, or the
    ``end_effector_<leaf>`` frames of a tree written by ``ffplanner urdf``."""
    _, _, joints = read_urdf(Path(path), str(path))
    parents = [j.parent for j in joints.values() if j.type == "revolute"]
    return len(parents) != len(set(parents)) or any(
        j.type == "fixed" and j.child.startswith("end_effector_") for j in joints.values())


def tree_model_from_urdf(path: str | Path, name: str | None = None) -> ArmModel:
    """The tree model of an SM URDF written by ``ffplanner urdf`` (module docstring)."""
    path = Path(path)
    source = str(path)
    robot, links, joints = read_urdf(path, source)
    revolute = [j for j in joints.values() if j.type == "revolute"]
    tips = {j.parent: j.origin[:3, 3] for j in joints.values()
            if j.type == "fixed" and j.child.startswith("end_effector")}
    children = {j.child for j in revolute}
    roots = [n for n in links if n not in children and any(j.parent == n for j in revolute)]
    if len(roots) != 1:
        raise InputError("needs one root link with revolute children", source=source)
    order = [roots[0]]
    for j in revolute:  # file order, parents first (as written)
        if j.parent not in order:
            raise InputError(f"joint {j.name!r}: its parent comes after it", source=source)
        order.append(j.child)
    by_child = {j.child: j for j in revolute}
    bodies: list[dict[str, Any]] = []
    for name_ in order:
        link = links[name_]
        kids = [j for j in revolute if j.parent == name_]
        L = 0.0 if name_ == roots[0] else float(link.com[0])
        on_axis = [j.origin[0, 3] for j in kids if abs(j.origin[1, 3]) < 1e-12]
        if name_ in tips:
            reach = float(tips[name_][0])
        elif name_ == roots[0]:
            reach = float(np.hypot(*kids[0].origin[:2, 3]))
        else:
            reach = float(max(on_axis) if on_axis else max(j.origin[0, 3] for j in kids))
        body: dict[str, Any] = {"name": name_, "mass": float(link.mass),
                                "inertia": float(link.inertia[2, 2]), "L": L,
                                "R": max(reach - L, 0.0),
                                "shape": {"polygon": _box_polygon(link, source)}}
        j = by_child.get(name_)
        if j is not None:
            yaw = math.atan2(j.origin[1, 0], j.origin[0, 0])
            body.update(parent=j.parent, joint_limits=[float(j.lower), float(j.upper)],
                        torque_limit=float(j.effort),
                        mount={"at": [float(j.origin[0, 3]), float(j.origin[1, 3])],
                               "angle": yaw})
        bodies.append(body)
    name = name or (robot[:-3] if robot.endswith("_sm") else robot).replace("_", "-")
    return model_from_dict({"name": name, "bodies": bodies}, source=source)
