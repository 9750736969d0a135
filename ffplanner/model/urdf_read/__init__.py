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

The steps: :mod:`.parse` reads the XML, :mod:`.chain` the tree, the serial chain and its
common axis, :mod:`.bodies` each body's parameters; :func:`import_urdf` mounts them on the
base and validates the model as a model file's (:func:`ffplanner.model.arm.model_from_dict`).
:func:`load_model` loads any model file (YAML or URDF) or built-in name.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.arm import ArmModel, Body, load_yaml_model, model_from_dict, resolve_model_path
from ffplanner.model.urdf_read.bodies import chain_bodies
from ffplanner.model.urdf_read.chain import build_tree, common_axis, serial_chain
from ffplanner.model.urdf_read.parse import read_urdf
from ffplanner.model.urdf_read.sidecar import sidecar_options
from ffplanner.model.urdf_read.tree import is_tree_urdf, tree_model_from_urdf

__all__ = ["UrdfArm", "URDF_TOL", "import_urdf", "model_from_urdf", "load_model"]

#: Relative tolerance of the planarity checks (axes parallel, CoM on the joint line,
#: between the joints).  URDF numbers are written rounded: CAD exports and xacro files
#: give CoMs and angles to 4-6 significant digits (``rpy="1.5708 0 0"`` is pi/2 within
#: 3.7e-6 rad; example-robot-data's double_pendulum.urdf puts link1's CoM 2.2e-6 m off
#: its 0.1 m joint line, 2.2e-5 of its length).  1e-4 accepts rounding at the 4th digit.
#: What it costs: the CoM projected onto the line moves by at most 1e-4 of the link
#: length, which changes the arm's inertia terms by ~1e-4 (and the link's own inertia by
#: m (1e-4 l)^2) -- far below the 1-10 % model errors `ffplanner track` is tested with.
URDF_TOL = 1e-4

log = logging.getLogger(__name__)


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


def load_model(path_or_name: str | Path = "uarm-e",
               urdf_options: dict[str, Any] | None = None) -> ArmModel:
    """Load a model file (``models/*.yaml``, or a planar arm's ``.urdf`` on the UARM-E
    base) or a built-in model name (``uarm-e``).

    A URDF is imported with the options of the YAML file beside it (``ARM.urdf.yaml``,
    :func:`~ffplanner.model.urdf_read.sidecar.sidecar_options`), then ``urdf_options``
    (e.g. the command line's ``--default-torque-limit``) over them."""
    path = resolve_model_path(path_or_name)
    if path.suffix.lower() == ".urdf":
        if is_tree_urdf(path):  # a tree's SM, as ffplanner urdf writes it
            return tree_model_from_urdf(path)
        return model_from_urdf(path, **{**sidecar_options(path), **(urdf_options or {})})
    return load_yaml_model(path)


def _base_body(base: str | Path | ArmModel | Body) -> Body:
    if isinstance(base, Body):
        return base
    if isinstance(base, ArmModel):
        return base.bodies[0]
    if isinstance(base, (str, Path)):
        return load_model(base).bodies[0]
    raise TypeError(f"base must be a model name/path, an ArmModel or a Body (got {base!r})")


def _check_axial(source: str, bodies: list[dict[str, Any]], axial: list[float], tol: float,
                 allow: bool) -> None:
    """Offsets along the joint axis: ignored (logged) or, with ``allow`` False, refused."""
    scale = max(b["L"] + b["R"] for b in bodies)
    if not axial or max(axial) <= tol * scale:
        return
    if not allow:
        raise InputError(
            f"the chain has offsets along the joint axis (up to {max(axial):.6g} m): "
            f"its bodies move in parallel planes (allow_axial_offsets=False)", source=source
        )
    log.info("%s: offsets along the joint axis (up to %.6g m) ignored: the bodies move in "
             "parallel planes", source, max(axial))


def _base_spec(source: str, base: str | Path | ArmModel | Body, bodies: list[dict[str, Any]],
               dropped: tuple[str, ...]) -> dict[str, Any]:
    """The base body's model-file spec (its name must not clash with a link's)."""
    b0 = _base_body(base)
    if any(b["name"] == b0.name for b in bodies):
        raise InputError(f"link name clashes with the base body's name '{b0.name}'",
                         source=source, field=f"link '{b0.name}'")
    if dropped:
        log.info("%s: URDF root links %s replaced by the base body '%s'", source,
                 list(dropped), b0.name)
    return {"name": b0.name, "mass": b0.mass, "inertia": b0.inertia, "L": b0.L, "R": b0.R,
            "shape": {"polygon": [[float(x), float(y)] for x, y in b0.shape]}}


def import_urdf(
    path: str | Path,
    base: str | Path | ArmModel | Body = "uarm-e",
    name: str | None = None,
    link_width: float = 0.04,
    default_torque_limit: float | None = None,
    default_joint_limits: tuple[float, float] | None = None,
    tip: str | None = None,
    tol: float = URDF_TOL,
    allow_axial_offsets: bool = True,
) -> UrdfArm:
    """Import the planar serial arm of the URDF ``path`` mounted on ``base``.

    ``base``: a model name or path (its body 0 is used), an :class:`ArmModel` (body 0) or a
    :class:`Body` (with ``L = 0``).  ``name``: the model name (default: the URDF robot name).
    ``link_width``: the links' rectangle width [m].  ``default_torque_limit`` [N m]: for
    joints with ``effort <= 0`` or none.  ``default_joint_limits`` [rad, model angles]: for
    revolute joints with no usable ``<limit lower upper>``.  ``tip``: the link whose origin is
    the end-effector.  ``tol``: relative tolerance of the parallel-axis and on-the-line
    checks (:data:`URDF_TOL` by default; a CoM off the line within it is projected onto
    the line, logged).
    ``allow_axial_offsets=False`` refuses joint-to-joint offsets along the axis.  Raises
    :class:`InputError` (one line: file, joint/link, reason).
    """
    path = Path(path)
    source = str(path)
    robot_name, links, joints = read_urdf(path, source)
    tree = build_tree(source, links, joints)
    dropped, chain = serial_chain(tree)
    a, signs = common_axis(tree, chain, tol)
    options = {"link_width": link_width, "default_torque_limit": default_torque_limit,
               "default_joint_limits": default_joint_limits, "tip": tip, "tol": tol}
    bodies, directions, tip_used, axial = chain_bodies(tree, chain, a, signs, options)
    _check_axial(source, bodies, axial, tol, allow_axial_offsets)
    base_spec = _base_spec(source, base, bodies, dropped)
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
