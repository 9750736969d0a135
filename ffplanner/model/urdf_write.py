"""URDF generation for the space manipulator (SM) and its DEM, from the model object only.

Two robots are written for one :class:`~ffplanner.model.loading.ArmModel`:

* :func:`sm_urdf` -- the free-floating space manipulator.  The root link is the base (its
  frame at the base CoM); load it with a planar floating root, e.g.
  ``pin.buildModelFromXML(xml, pin.JointModelPlanar())``.  One revolute joint (axis z) per
  link, at the previous body's next-joint point (base: ``R_1`` on x; link: ``L + R``),
  then a fixed frame ``end_effector`` at ``L + R`` of the last link.
* :func:`dem_urdf` -- the Dynamically Equivalent Manipulator: a fixed-base chain rooted at
  the system CoM (``dem_root``) whose first joint ``dem_joint1`` is passive (``effort="0"``).

Inertials: mass, CoM origin and ``izz`` = the body's inertia; ``ixx = iyy = izz`` (only
``izz`` matters in the plane; equal diagonal terms satisfy the triangle inequality that
URDF/Pinocchio inertias must obey).

Geometry: each body is a planar prism of thickness :data:`THICKNESS` in z.  A body whose
``shape`` polygon is an axis-aligned rectangle is written exactly as a ``<box>``; any other
convex polygon is written as its minimal axis-aligned bounding box (a comment in the file
says so).  The exact polygon lives in the model file: the collision code uses the polygon
directly, the URDF geometry is for viewers and rough checks.

The text is deterministic: floats are written as Python's shortest round-trip ``repr``
(so Pinocchio reads back exactly the model's numbers), no time stamps, no absolute paths.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from ffplanner.model.dem import DEMParameters, compute_dem
from ffplanner.model.loading import ArmModel
from ffplanner.output import write_text

__all__ = [
    "THICKNESS",
    "DEM_JOINT1_LIMIT",
    "VELOCITY_LIMIT",
    "sm_urdf",
    "dem_urdf",
    "write_urdfs",
    "urdf_stem",
    "shape_box",
]

#: Thickness [m] (z extent) of the prisms used as visual/collision geometry.
THICKNESS = 0.05
#: Limits [rad] of the DEM's passive first joint (the base attitude is unbounded; a
#: ``continuous`` joint would make Pinocchio use nq = 2 (cos, sin), so a revolute joint with
#: wide limits is used instead).
DEM_JOINT1_LIMIT = 1.0e4
#: Placeholder joint velocity limit [rad/s]: the model file has none, URDF requires one.
VELOCITY_LIMIT = 1.0e3
#: Cross-section [m] of the thin boxes drawn along the DEM links.
DEM_BAR = 0.01

# RGBA colours: the base, then the links cycle through the palette.
_BASE_RGBA = (0.55, 0.6, 0.7, 1.0)
_LINK_RGBA = (
    (0.9, 0.5, 0.1, 1.0),
    (0.2, 0.6, 0.3, 1.0),
    (0.2, 0.4, 0.85, 1.0),
    (0.8, 0.2, 0.3, 1.0),
    (0.6, 0.3, 0.75, 1.0),
)
_EE_RGBA = (0.9, 0.1, 0.1, 1.0)


def _f(x: float) -> str:
    """Deterministic float text: shortest round-trip repr, no '-0'."""
    x = float(x)
    if x == 0.0:
        x = 0.0
    if not np.isfinite(x):
        raise ValueError(f"cannot write non-finite number {x!r} to a URDF")
    return repr(x)


def _v(*xs: float) -> str:
    return " ".join(_f(x) for x in xs)


def _rgba(i: int) -> tuple[float, ...]:
    return _BASE_RGBA if i == 0 else _LINK_RGBA[(i - 1) % len(_LINK_RGBA)]


def shape_box(shape: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    """Axis-aligned bounding box of a body-frame polygon.

    Returns ``(center (2,), size (2,), exact)`` where ``exact`` is True when the polygon
    is itself that rectangle (its area equals the box's, to rounding).
    """
    poly = np.asarray(shape, dtype=float)
    lo = poly.min(axis=0)
    hi = poly.max(axis=0)
    size = hi - lo
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * abs(float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))
    box_area = float(size[0] * size[1])
    exact = abs(area - box_area) <= 1e-9 * max(box_area, 1e-300)
    return 0.5 * (lo + hi), size, exact


def _inertial(mass: float, com_x: float, izz: float, ind: str) -> list[str]:
    return [
        f"{ind}<inertial>",
        f'{ind}  <origin xyz="{_v(com_x, 0, 0)}" rpy="0 0 0"/>',
        f'{ind}  <mass value="{_f(mass)}"/>',
        f'{ind}  <inertia ixx="{_f(izz)}" ixy="0" ixz="0" iyy="{_f(izz)}" iyz="0" '
        f'izz="{_f(izz)}"/>',
        f"{ind}</inertial>",
    ]


def _box_geometry(
    center: np.ndarray,
    size: tuple[float, float, float],
    material: str | None,
    rgba: tuple[float, ...] | None,
    ind: str,
) -> list[str]:
    """A <visual> (if material given) or <collision> element holding one box."""
    tag = "visual" if material is not None else "collision"
    out = [
        f"{ind}<{tag}>",
        f'{ind}  <origin xyz="{_v(center[0], center[1], 0)}" rpy="0 0 0"/>',
        f"{ind}  <geometry>",
        f'{ind}    <box size="{_v(*size)}"/>',
        f"{ind}  </geometry>",
    ]
    if material is not None:
        out += [
            f"{ind}  <material name={quoteattr(material)}>",
            f'{ind}    <color rgba="{_v(*rgba)}"/>',
            f"{ind}  </material>",
        ]
    out.append(f"{ind}</{tag}>")
    return out


def _revolute(
    name: str,
    parent: str,
    child: str,
    x: float,
    lower: float,
    upper: float,
    effort: float,
    ind: str,
) -> list[str]:
    return [
        f'{ind}<joint name={quoteattr(name)} type="revolute">',
        f"{ind}  <parent link={quoteattr(parent)}/>",
        f"{ind}  <child link={quoteattr(child)}/>",
        f'{ind}  <origin xyz="{_v(x, 0, 0)}" rpy="0 0 0"/>',
        f'{ind}  <axis xyz="0 0 1"/>',
        f'{ind}  <limit lower="{_f(lower)}" upper="{_f(upper)}" effort="{_f(effort)}" '
        f'velocity="{_f(VELOCITY_LIMIT)}"/>',
        f"{ind}</joint>",
    ]


def _end_effector(parent: str, x: float, ind: str, name: str = "end_effector") -> list[str]:
    r = 0.01
    return [
        f'{ind}<link name={quoteattr(name)}>',
        f"{ind}  <visual>",
        f'{ind}    <origin xyz="0 0 0" rpy="0 0 0"/>',
        f"{ind}    <geometry>",
        f'{ind}      <sphere radius="{_f(r)}"/>',
        f"{ind}    </geometry>",
        f'{ind}    <material name="end_effector_color">',
        f'{ind}      <color rgba="{_v(*_EE_RGBA)}"/>',
        f"{ind}    </material>",
        f"{ind}  </visual>",
        f"{ind}</link>",
        f'{ind}<joint name={quoteattr(name + "_joint")} type="fixed">',
        f"{ind}  <parent link={quoteattr(parent)}/>",
        f'{ind}  <child link={quoteattr(name)}/>',
        f'{ind}  <origin xyz="{_v(x, 0, 0)}" rpy="0 0 0"/>',
        f"{ind}</joint>",
    ]


def _source_name(model: ArmModel) -> str:
    src = Path(model.source)
    if model.source and not model.source.startswith("<") and src.is_file():
        return src.name
    return f"model '{model.name}' (in memory)"


def _header(model: ArmModel, what: str) -> list[str]:
    # "--" is not allowed inside an XML comment: keep names out of trouble.
    src = _source_name(model).replace("--", "- -")
    name = model.name.replace("--", "- -")
    return [
        '<?xml version="1.0" encoding="utf-8"?>',
        f"<!-- generated by ffplanner from {escape(src)} \u2014 do not edit -->",
        f"<!-- {what} of '{escape(name)}'; regenerate with `ffplanner urdf`. -->",
    ]


def _check_names(names: list[str], reserved: set[str]) -> None:
    seen: set[str] = set()
    for nm in names:
        if nm in reserved or nm in seen:
            raise ValueError(f"body name {nm!r} clashes with a generated URDF name")
        seen.add(nm)


def sm_urdf(model: ArmModel) -> str:
    """URDF text of the free-floating space manipulator (root link = the base at its CoM).

    Links carry the model's body names; joint ``joint<i>`` (paper numbering, i = 2..n+1)
    moves body i.  Load with a planar root joint to get the free-floating system.
    """
    if model.is_tree:
        return _sm_tree_urdf(model)
    bodies = model.bodies
    names = [b.name for b in bodies]
    joint_names = [f"joint{i + 1}" for i in range(1, len(bodies))]
    _check_names(
        names, {"end_effector", "end_effector_joint", "root_joint", "universe", *joint_names}
    )
    ind = "  "
    out = _header(model, "Free-floating space manipulator (root: the base, at its CoM)")
    out += [
        "<!-- Geometry: planar prisms of thickness "
        f"{_f(THICKNESS)} m; non-rectangular shape polygons are written as their",
        "     axis-aligned bounding box, the exact polygon is in the model file. -->",
        f"<robot name={quoteattr(model.name.replace('-', '_') + '_sm')}>",
    ]
    for i, b in enumerate(bodies):
        center, size, exact = shape_box(b.shape)
        box = (float(size[0]), float(size[1]), THICKNESS)
        out.append(f"{ind}<link name={quoteattr(b.name)}>")
        out += _inertial(b.mass, 0.0 if i == 0 else b.L, b.inertia, ind * 2)
        if not exact:
            out.append(f"{ind * 2}<!-- polygon shape: bounding box below -->")
        out += _box_geometry(center, box, f"{b.name}_color", _rgba(i), ind * 2)
        out += _box_geometry(center, box, None, None, ind * 2)
        out.append(f"{ind}</link>")
        if i + 1 < len(bodies):
            nxt = bodies[i + 1]
            x = b.R if i == 0 else b.L + b.R
            lo, hi = nxt.joint_limits
            out += _revolute(joint_names[i], b.name, nxt.name, x, lo, hi, nxt.torque_limit, ind)
    last = bodies[-1]
    out += _end_effector(last.name, last.L + last.R, ind)
    out.append("</robot>")
    return "\n".join(out) + "\n"


def _sm_tree_urdf(model: ArmModel) -> str:
    """:func:`sm_urdf` of a tree: joint ``joint<i>`` of body i sits on its parent at the
    mount (``xyz`` = mount.at, ``rpy`` = (0, 0, mount.angle)); one fixed frame
    ``end_effector_<leaf>`` at the tip (L + R) of every leaf link."""
    bodies = model.bodies
    names = [b.name for b in bodies]
    joint_names = [f"joint{i + 1}" for i in range(1, len(bodies))]
    ee = [f"end_effector_{bodies[k].name}" for k in model.leaves]
    _check_names(names, {"root_joint", "universe", *joint_names, *ee,
                         *(e + "_joint" for e in ee)})
    ind = "  "
    out = _header(model, "Free-floating space manipulator, a tree (root: the base, at its CoM)")
    out += [
        "<!-- Geometry: planar prisms of thickness "
        f"{_f(THICKNESS)} m; non-rectangular shape polygons are written as their",
        "     axis-aligned bounding box, the exact polygon is in the model file. -->",
        f"<robot name={quoteattr(model.name.replace('-', '_') + '_sm')}>",
    ]
    mounts, parents = model.mounts, model.parents
    for i, b in enumerate(bodies):
        center, size, exact = shape_box(b.shape)
        box = (float(size[0]), float(size[1]), THICKNESS)
        out.append(f"{ind}<link name={quoteattr(b.name)}>")
        out += _inertial(b.mass, 0.0 if i == 0 else b.L, b.inertia, ind * 2)
        if not exact:
            out.append(f"{ind * 2}<!-- polygon shape: bounding box below -->")
        out += _box_geometry(center, box, f"{b.name}_color", _rgba(i), ind * 2)
        out += _box_geometry(center, box, None, None, ind * 2)
        out.append(f"{ind}</link>")
        if i > 0:
            lo, hi = b.joint_limits
            out += [
                f'{ind}<joint name={quoteattr(joint_names[i - 1])} type="revolute">',
                f"{ind}  <parent link={quoteattr(bodies[parents[i]].name)}/>",
                f"{ind}  <child link={quoteattr(b.name)}/>",
                f'{ind}  <origin xyz="{_v(mounts[i, 0], mounts[i, 1], 0)}" '
                f'rpy="{_v(0, 0, b.mount_angle)}"/>',
                f'{ind}  <axis xyz="0 0 1"/>',
                f'{ind}  <limit lower="{_f(lo)}" upper="{_f(hi)}" '
                f'effort="{_f(b.torque_limit)}" velocity="{_f(VELOCITY_LIMIT)}"/>',
                f"{ind}</joint>",
            ]
    for name, k in zip(ee, model.leaves):
        out += _end_effector(bodies[k].name, bodies[k].L + bodies[k].R, ind, name)
    out.append("</robot>")
    return "\n".join(out) + "\n"


def dem_urdf(model: ArmModel, dem: DEMParameters | None = None) -> str:
    """URDF text of the fixed-base DEM, rooted at the system CoM (``dem_root``).

    ``dem_joint1`` (passive, ``effort="0"``, limits +-:data:`DEM_JOINT1_LIMIT` rad) turns
    ``dem_link1`` (length W_1, CoM at lc_1 = 0, mass m'_1, izz I_1); ``dem_joint<i>`` at
    W_{i-1} on the previous link turns ``dem_link<i>`` with the model's limits and torque
    limit; ``end_effector`` is fixed at W_{n+1} on the last link.
    """
    if model.is_tree:
        raise ValueError("a tree's DEM is no fixed-base mechanism (its arms are coupled): "
                         "no DEM URDF; see ffplanner.model.treedem")
    if dem is None:
        dem = compute_dem(model)
    n1 = model.n_bodies
    if len(dem.W) != n1:
        raise ValueError(f"DEM has {len(dem.W)} links, model has {n1} bodies")
    ind = "  "
    out = _header(model, "Dynamically Equivalent Manipulator (fixed base at the system CoM)")
    out += [
        f"<!-- dem_joint1 is passive (effort 0): its angle is the SM base attitude; its limits "
        f"+-{_f(DEM_JOINT1_LIMIT)} rad",
        "     only stand for 'unbounded' (a continuous joint would give nq = 2). -->",
        f"<robot name={quoteattr(model.name.replace('-', '_') + '_dem')}>",
        f'{ind}<link name="dem_root"/>',
    ]
    parent = "dem_root"
    x = 0.0
    for i in range(n1):
        link = f"dem_link{i + 1}"
        b = model.bodies[i]
        if i == 0:
            lo, hi, effort = -DEM_JOINT1_LIMIT, DEM_JOINT1_LIMIT, 0.0
        else:
            (lo, hi), effort = b.joint_limits, b.torque_limit
        out += _revolute(f"dem_joint{i + 1}", parent, link, x, lo, hi, effort, ind)
        W = float(dem.W[i])
        length = max(W, DEM_BAR)
        center = np.array([0.5 * W, 0.0])
        box = (length, DEM_BAR, DEM_BAR)
        out.append(f"{ind}<link name={quoteattr(link)}>")
        out.append(f"{ind * 2}<!-- DEM of body {escape(b.name.replace('--', '- -'))} -->")
        out += _inertial(dem.mass[i], dem.lc[i], dem.inertia[i], ind * 2)
        out += _box_geometry(center, box, f"dem_link{i + 1}_color", _rgba(i), ind * 2)
        out += _box_geometry(center, box, None, None, ind * 2)
        out.append(f"{ind}</link>")
        parent = link
        x = W
    out += _end_effector(parent, x, ind)
    out.append("</robot>")
    return "\n".join(out) + "\n"


def urdf_stem(model: ArmModel) -> str:
    """File stem for a model's URDFs: the model file's stem, else the name with '_'."""
    src = Path(model.source)
    if model.source and not model.source.startswith("<") and src.is_file():
        return src.stem
    return model.name.replace("-", "_")


def write_urdfs(model: ArmModel, out_dir: str | Path) -> tuple[Path, ...]:
    """Write ``<stem>_sm.urdf`` and ``<stem>_dem.urdf`` into ``out_dir``; return the paths.

    A tree writes its SM only: its DEM couples the arms (moving one shifts the base and so
    the other), which no fixed-base URDF mechanism has (``ffplanner dem`` prints it)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = urdf_stem(model)
    sm_path = out / f"{stem}_sm.urdf"
    dem_path = out / f"{stem}_dem.urdf"
    write_text(sm_path, sm_urdf(model))  # each whole or not at all
    if model.is_tree:
        return (sm_path,)
    write_text(dem_path, dem_urdf(model))
    return sm_path, dem_path
