"""The URDF's structure: a tree of links, its zero-configuration poses, the single serial
chain of moving joints (each with the rigid group of links fixed to its child) and the
common joint axis of a planar chain.  Vectors are in the URDF root frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.urdf_read.parse import MOVING, Joint, Link

__all__ = ["Tree", "build_tree", "serial_chain", "common_axis", "canonical_axis"]


@dataclass
class Tree:
    """The links, the joints under each link, the root and the zero-configuration pose
    (4x4, URDF root frame) of every link."""

    source: str
    links: dict[str, Link]
    children: dict[str, list[Joint]]
    root: str
    pose: dict[str, np.ndarray]

    def err(self, message: str, where: str | None = None) -> InputError:
        return InputError(message, source=self.source, field=where)


def build_tree(source: str, links: dict[str, Link], joints: dict[str, Joint]) -> Tree:
    """Check that the joints make a tree of the links; the tree with its poses at q = 0."""

    def err(message: str, where: str | None = None) -> InputError:
        return InputError(message, source=source, field=where)

    parent_joint: dict[str, Joint] = {}
    children: dict[str, list[Joint]] = {n: [] for n in links}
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
    pose: dict[str, np.ndarray] = {root: np.eye(4)}
    stack = [root]
    while stack:
        ln = stack.pop()
        for j in children[ln]:
            pose[j.child] = pose[ln] @ j.origin
            stack.append(j.child)
    if len(pose) != len(links):
        raise err("not a tree: the joints form a loop")
    return Tree(source=source, links=links, children=children, root=root, pose=pose)


def _rigid_group(tree: Tree, head: str) -> tuple[list[str], list[Joint]]:
    """The links fixed to ``head`` (itself first) and the non-fixed joints hanging off them."""
    group, moving, todo = [], [], [head]
    while todo:
        ln = todo.pop()
        group.append(ln)
        for j in tree.children[ln]:
            if j.type == "fixed":
                todo.append(j.child)
            else:
                moving.append(j)
    return group, moving


def _check_moving(tree: Tree, head: str, moving: list[Joint]) -> None:
    """Only revolute / continuous, non-mimic joints, at most one per rigid body."""
    for j in moving:
        where = f"joint '{j.name}'"
        if j.type == "prismatic":
            raise tree.err(
                "prismatic joints are not supported (a planar revolute chain only)", where
            )
        if j.type not in MOVING:
            raise tree.err(
                f"{j.type} joints are not supported (a planar revolute chain only)", where
            )
        if j.mimic is not None:
            raise tree.err(f"mimic joints are not supported (mimics '{j.mimic}')", where)
    if len(moving) > 1:
        names = ", ".join(f"'{j.name}'" for j in moving)
        parents = {j.parent for j in moving}
        at = moving[0].parent if len(parents) == 1 else head
        raise tree.err(
            f"branching chain: several moving joints ({names}) hang off the rigid "
            f"body of link '{head}'; only a serial chain can be imported",
            f"link '{at}'",
        )


def serial_chain(tree: Tree) -> tuple[tuple[str, ...], list[tuple[Joint, list[str]]]]:
    """The links rigidly fixed to the root (to be replaced by the base), and the chain:
    each moving joint with the rigid group of its child link, from the root out."""
    groups: list[tuple[Joint | None, list[str]]] = []
    head, head_joint = tree.root, None
    while True:
        group, moving = _rigid_group(tree, head)
        groups.append((head_joint, group))
        _check_moving(tree, head, moving)
        if not moving:
            break
        head_joint, head = moving[0], moving[0].child
    chain = groups[1:]
    if not chain:
        raise tree.err("no revolute or continuous joint: nothing to import")
    return tuple(groups[0][1]), chain  # type: ignore[return-value]


def canonical_axis(a: np.ndarray, tol: float) -> np.ndarray:
    """``a`` or ``-a``: the one along the root frame's +z (if perpendicular: +x, then +y)."""
    for k in (2, 0, 1):  # root z first, then x, then y
        if abs(a[k]) > tol:
            return a if a[k] > 0 else -a
    return a


def common_axis(tree: Tree, chain: list[tuple[Joint, list[str]]], tol: float
                ) -> tuple[np.ndarray, list[float]]:
    """The chain's common axis ``a`` (unit, root frame) and each joint's sign (+1 if its
    axis is ``a``, -1 if ``-a``); a joint whose axis is not parallel is refused."""
    first = chain[0][0]
    a = canonical_axis(tree.pose[first.child][:3, :3] @ first.axis, tol)
    signs = []
    for j, _ in chain:
        aj = tree.pose[j.child][:3, :3] @ j.axis
        if np.linalg.norm(np.cross(aj, a)) > tol:
            raise tree.err(
                f"axis {np.round(aj, 6).tolist()} (root frame, zero configuration) is "
                f"not parallel to the common axis {np.round(a, 6).tolist()} of joint "
                f"'{first.name}': not a planar chain",
                f"joint '{j.name}'",
            )
        signs.append(1.0 if aj @ a > 0 else -1.0)
    return a, signs
