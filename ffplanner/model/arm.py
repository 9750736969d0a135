"""The free-floating planar arm: bodies, parameters, model files (YAML).

Body 1 is the base, bodies 2..n+1 the links of one serial arm (the paper's numbering;
in code the index is 0-based, so ``model.bodies[0]`` is the base).  For body i:

* ``mass`` m_i [kg], ``inertia`` I_i [kg m^2] about its CoM, z axis;
* ``L`` [m]: joint i -> CoM i, ``R`` [m]: CoM i -> joint i+1, all on the body x axis
  (``L = 0`` for the base, whose frame is at its CoM);
* ``shape``: a convex polygon in the body frame (origin: joint i for a link, the CoM for
  the base), counter-clockwise, metres;
* links only: ``joint_limits`` [rad, relative angle] and ``torque_limit`` [N m].

The end-effector is the point R_{n+1} beyond the last link's CoM.

This module is the bottom of the model layers: :mod:`ffplanner.model.urdf_read` builds an
:class:`ArmModel` from a URDF on top of it, and :mod:`ffplanner.model.loading` (``load_model``:
any model file, YAML or URDF) on top of both.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ffplanner.errors import InputError, unknown_key

__all__ = [
    "Body",
    "ArmModel",
    "model_from_dict",
    "resolve_model_path",
    "load_yaml_model",
    "builtin_model_path",
    "models_dir",
    "BUILTIN_MODELS",
    "MODEL_NAMES",
    "read_text",
    "read_yaml",
    "not_found_error",
    "check_convex_ccw",
    "finite_number",
]

#: Built-in model names and their files in ``models/``.
BUILTIN_MODELS = {"uarm-e": "uarm_e.yaml", "uarm_e": "uarm_e.yaml",
                  "uarm-e-3dof": "uarm_e_3dof.yaml", "uarm_e_3dof": "uarm_e_3dof.yaml",
                  "uarm-e-4dof": "uarm_e_4dof.yaml", "uarm_e_4dof": "uarm_e_4dof.yaml",
                  "uarm-e-2arm": "uarm_e_2arm.yaml", "uarm_e_2arm": "uarm_e_2arm.yaml"}
#: One name per built-in model (the aliases left out), for messages and help.
MODEL_NAMES = ("uarm-e", "uarm-e-3dof", "uarm-e-4dof", "uarm-e-2arm")


def models_dir() -> Path:
    """The folder that holds the built-in model files, URDFs and scenarios."""
    here = Path(__file__).resolve().parents[1]  # the ffplanner package
    repo = here.parent / "models"
    if (repo / "uarm_e.yaml").is_file():
        return repo
    packaged = here / "_data"
    if (packaged / "uarm_e.yaml").is_file():
        return packaged
    raise FileNotFoundError("ffplanner: built-in models folder not found")


def builtin_model_path(name: str) -> Path | None:
    """The file of a built-in model name such as ``uarm-e`` (two joints), ``uarm-e-3dof``
    or ``uarm-e-4dof``, or None."""
    fname = BUILTIN_MODELS.get(name.lower())
    return models_dir() / fname if fname else None


@dataclass(frozen=True)
class Body:
    """One rigid body of the space manipulator (SI units, body frame)."""

    name: str
    mass: float
    inertia: float
    L: float
    R: float
    #: (N, 2) convex CCW polygon, body frame [m]
    shape: np.ndarray = field(repr=False, compare=False)
    joint_limits: tuple[float, float] | None = None  # rad, relative angle; None = free
    torque_limit: float | None = None  # N m; None for the (unactuated) base
    #: index of the parent body (trees); None: the body listed just before (a chain)
    parent: int | None = None
    #: the joint's place on the parent, ``(x, y)`` [m] in the parent's body frame; None:
    #: the parent's far joint ``(L_p + R_p, 0)`` (the base: ``(R_1, 0)``)
    mount_at: tuple[float, float] | None = None
    #: direction of the link's zero angle relative to the parent's x axis [rad]
    mount_angle: float = 0.0

    @property
    def length(self) -> float:
        """Joint i to joint i+1 distance L + R [m]."""
        return self.L + self.R


@dataclass(frozen=True)
class ArmModel:
    """A free-floating planar serial arm: the base then the links in chain order."""

    name: str
    bodies: tuple[Body, ...]
    source: str = "<memory>"

    @property
    def n_bodies(self) -> int:
        """Number of bodies, base included (n + 1)."""
        return len(self.bodies)

    @property
    def n_actuated(self) -> int:
        """Number of actuated joints n (= links)."""
        return len(self.bodies) - 1

    @property
    def parents(self) -> np.ndarray:
        """Parent index of every body, (n+1,) int (-1 for the base); file order is
        parents first."""
        return np.array([-1] + [i - 1 if b.parent is None else b.parent
                                for i, b in enumerate(self.bodies) if i > 0], dtype=np.int64)

    @property
    def mounts(self) -> np.ndarray:
        """Joint positions on the parents, (n+1, 2) [m, parent body frame]; row 0 zeros."""
        out = np.zeros((self.n_bodies, 2))
        for i, b in enumerate(self.bodies[1:], start=1):
            if b.mount_at is not None:
                out[i] = b.mount_at
            else:
                p = self.bodies[i - 1 if b.parent is None else b.parent]
                out[i, 0] = p.R if p is self.bodies[0] else p.L + p.R
        return out

    @property
    def mount_angles(self) -> np.ndarray:
        """Mount angle of every body [rad], (n+1,) (0 for the base)."""
        return np.array([0.0] + [b.mount_angle for b in self.bodies[1:]])

    @property
    def is_tree(self) -> bool:
        """True when the bodies are not the default chain: a parent other than the body
        before, or a mount other than the parent's far joint at angle 0.  Chains (every
        file without ``parent`` / ``mount``) take the chain code paths, bit for bit."""
        if all(b.parent is None and b.mount_at is None and b.mount_angle == 0.0
               for b in self.bodies):
            return False
        far = np.zeros((self.n_bodies, 2))
        far[1, 0] = self.bodies[0].R
        far[2:, 0] = [b.L + b.R for b in self.bodies[1:-1]]
        return bool(np.any(self.parents != np.arange(-1, self.n_bodies - 1))
                    or np.any(self.mount_angles != 0.0)
                    or not np.array_equal(self.mounts, far))

    @property
    def leaves(self) -> tuple[int, ...]:
        """Indices of the leaf links (no child): the end-effectors, in file order."""
        par = set(self.parents.tolist())
        return tuple(i for i in range(1, self.n_bodies) if i not in par)

    @property
    def leaf_names(self) -> tuple[str, ...]:
        """Body names of the leaf links (the end-effectors' names)."""
        return tuple(self.bodies[i].name for i in self.leaves)

    @property
    def masses(self) -> np.ndarray:
        return np.array([b.mass for b in self.bodies])

    @property
    def inertias(self) -> np.ndarray:
        return np.array([b.inertia for b in self.bodies])

    @property
    def L(self) -> np.ndarray:
        return np.array([b.L for b in self.bodies])

    @property
    def R(self) -> np.ndarray:
        return np.array([b.R for b in self.bodies])

    @property
    def total_mass(self) -> float:
        return float(self.masses.sum())

    @property
    def joint_lower(self) -> np.ndarray:
        """Lower limits of the actuated joints' relative angles [rad], shape (n,)."""
        return np.array([b.joint_limits[0] for b in self.bodies[1:]])

    @property
    def joint_upper(self) -> np.ndarray:
        """Upper limits of the actuated joints' relative angles [rad], shape (n,)."""
        return np.array([b.joint_limits[1] for b in self.bodies[1:]])

    @property
    def torque_limits(self) -> np.ndarray:
        """Torque limits of the actuated joints [N m], shape (n,)."""
        return np.array([b.torque_limit for b in self.bodies[1:]])

    def to_dict(self) -> dict[str, Any]:
        """The model as a plain dict in the model-file format (shapes as polygons)."""
        out: dict[str, Any] = {"name": self.name, "bodies": []}
        for b in self.bodies:
            d: dict[str, Any] = {
                "name": b.name,
                "mass": b.mass,
                "inertia": b.inertia,
                "L": b.L,
                "R": b.R,
                "shape": {"polygon": [[float(x), float(y)] for x, y in b.shape]},
            }
            if b.joint_limits is not None:
                d["joint_limits"] = [float(b.joint_limits[0]), float(b.joint_limits[1])]
            if b.torque_limit is not None:
                d["torque_limit"] = float(b.torque_limit)
            if b.parent is not None:
                d["parent"] = self.bodies[b.parent].name
            if b.mount_at is not None or b.mount_angle != 0.0:
                d["mount"] = {"at": [float(v) for v in self.mounts[len(out["bodies"])]],
                              "angle": float(b.mount_angle)}
            out["bodies"].append(d)
        return out


# ----------------------------------------------------------------------------- loading

_BODY_KEYS_BASE = {"name", "mass", "inertia", "L", "R", "shape"}
_BODY_KEYS_LINK = _BODY_KEYS_BASE | {"joint_limits", "torque_limit"}
_TREE_KEYS = {"parent", "mount"}
_MODEL_KEYS = {"name", "bodies", "description"}


def finite_number(value: Any, where: str, fname: str) -> float:
    """``value`` as a finite float, else an :class:`InputError` naming ``where`` and ``fname``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"must be a number (got {value!r})", source=where, field=fname)
    x = float(value)
    if not math.isfinite(x):
        raise InputError(f"must be finite (got {value!r})", source=where, field=fname)
    return x


def _point_list(value: Any, where: str, fname: str) -> np.ndarray:
    if not isinstance(value, list) or not all(
        isinstance(p, list) and len(p) == 2 for p in value
    ):
        raise InputError("must be a list of [x, y] points", source=where, field=fname)
    pts = np.array([[finite_number(c, where, fname) for c in p] for p in value], dtype=float)
    return pts


def check_convex_ccw(poly: np.ndarray, where: str, fname: str) -> np.ndarray:
    """Check that ``poly`` (N, 2) is a convex counter-clockwise polygon of positive area.

    Raises InputError naming ``where`` and ``fname``; returns the polygon as float64.
    """
    poly = np.asarray(poly, dtype=float)
    if poly.ndim != 2 or poly.shape[1] != 2 or poly.shape[0] < 3:
        raise InputError("polygon needs at least 3 [x, y] vertices", source=where, field=fname)
    if not np.all(np.isfinite(poly)):
        raise InputError("polygon has a NaN or infinite coordinate", source=where, field=fname)
    d1 = np.roll(poly, -1, axis=0) - poly
    d2 = np.roll(d1, -1, axis=0)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    x, y = poly[:, 0], poly[:, 1]
    area2 = float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    scale = max(float(np.ptp(poly, axis=0).max()), 1e-300)
    if abs(area2) <= 1e-12 * scale * scale:
        raise InputError("polygon has zero area", source=where, field=fname)
    if area2 < 0:
        raise InputError("polygon is clockwise; give vertices counter-clockwise",
                         source=where, field=fname)
    if np.any(cross < -1e-12 * scale * scale):
        raise InputError("polygon is not convex", source=where, field=fname)
    # winding number 1: a star-shaped self-intersection has total turning > 2 pi
    turn = np.arctan2(cross, np.einsum("ij,ij->i", d1, d2)).sum()
    if abs(turn - 2 * math.pi) > 1e-6:
        raise InputError("polygon is not simple and convex", source=where, field=fname)
    return poly


def _rect(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def _shape(spec: Any, where: str, body_length: float, is_base: bool) -> np.ndarray:
    if not isinstance(spec, dict) or len(spec) != 1:
        raise InputError(
            "must be one of {box: [sx, sy]}, {width: w}, {polygon: [[x, y], ...]}",
            source=where, field="shape",
        )
    (kind, value), = spec.items()
    if kind == "box":
        center = [0.0, 0.0]
        if isinstance(value, dict):
            extra = set(value) - {"size", "center"}
            if extra or "size" not in value:
                raise InputError("box takes {size: [sx, sy], center: [x, y]}",
                                 source=where, field="shape.box")
            center = value.get("center", center)
            value = value["size"]
        if not isinstance(value, list) or len(value) != 2:
            raise InputError("must be [sx, sy]", source=where, field="shape.box")
        sx, sy = (finite_number(v, where, "shape.box") for v in value)
        if not isinstance(center, list) or len(center) != 2:
            raise InputError("center must be [x, y]", source=where, field="shape.box.center")
        cx, cy = (finite_number(v, where, "shape.box.center") for v in center)
        if sx <= 0 or sy <= 0:
            raise InputError(f"sizes must be > 0 (got [{sx}, {sy}])", source=where,
                             field="shape.box")
        return _rect(cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2)
    if kind == "width":
        w = finite_number(value, where, "shape.width")
        if w <= 0:
            raise InputError(f"must be > 0 (got {w})", source=where, field="shape.width")
        if is_base:
            raise InputError("the base needs a box or polygon shape", source=where,
                             field="shape.width")
        return _rect(0.0, body_length, -w / 2, w / 2)
    if kind == "polygon":
        pts = _point_list(value, where, "shape.polygon")
        return check_convex_ccw(pts, where, "shape.polygon")
    raise unknown_key(kind, ("box", "width", "polygon"), source=where, field="shape",
                      what=f"shape kind {kind!r}")


def _body(spec: Any, index: int, source: str) -> Body:
    is_base = index == 0
    if not isinstance(spec, dict):
        raise InputError("each body must be a mapping", source=source, field=f"bodies[{index}]")
    name = spec.get("name", f"body{index + 1}")
    if not isinstance(name, str) or not name:
        raise InputError("must be a non-empty string", source=source,
                         field=f"bodies[{index}].name")
    where = f"{source}: body '{name}'"
    allowed = _BODY_KEYS_BASE if is_base else _BODY_KEYS_LINK
    unknown = sorted(set(spec) - allowed - (set() if is_base else _TREE_KEYS), key=str)
    if is_base and set(spec) & _TREE_KEYS:
        key = sorted(set(spec) & _TREE_KEYS)[0]
        raise InputError("the base is the root of the tree: it has no parent and no mount",
                         source=where, field=key)
    if unknown:
        meant = difflib.get_close_matches(str(unknown[0]), sorted(_BODY_KEYS_LINK), n=1)
        jointed = set(unknown) & _BODY_KEYS_LINK or set(meant) - _BODY_KEYS_BASE
        if is_base and jointed:  # a link's key (or nearly) on the base
            raise InputError("not a key of the base: the base has no joint", source=where,
                             field=unknown[0])
        raise unknown_key(unknown[0], allowed if is_base else allowed | _TREE_KEYS, source=where)
    required = allowed if not is_base else _BODY_KEYS_BASE
    missing = sorted(required - set(spec) - {"name"})
    if missing:
        raise InputError("missing", source=where, field=missing[0])
    mass = finite_number(spec["mass"], where, "mass")
    inertia = finite_number(spec["inertia"], where, "inertia")
    L = finite_number(spec["L"], where, "L")
    R = finite_number(spec["R"], where, "R")
    if mass <= 0:
        raise InputError(f"must be > 0 (got {mass})", source=where, field="mass")
    if inertia <= 0:
        raise InputError(f"must be > 0 (got {inertia})", source=where, field="inertia")
    if L < 0:
        raise InputError(f"must be >= 0 (got {L})", source=where, field="L")
    if R < 0:
        raise InputError(f"must be >= 0 (got {R})", source=where, field="R")
    if is_base and L != 0:
        raise InputError(f"must be 0 for the base, whose frame is its CoM (got {L})",
                         source=where, field="L")
    if not is_base and L + R <= 0:
        raise InputError("L + R must be > 0 for a link", source=where, field="R")
    shape = _shape(spec["shape"], where, L + R, is_base)
    limits = None
    tmax = None
    if not is_base:
        jl = spec["joint_limits"]
        if not isinstance(jl, list) or len(jl) != 2:
            raise InputError("must be [lower, upper] in rad", source=where, field="joint_limits")
        lo, hi = (finite_number(v, where, "joint_limits") for v in jl)
        if not lo < hi:
            raise InputError(f"lower must be < upper (got [{lo}, {hi}])", source=where,
                             field="joint_limits")
        limits = (lo, hi)
        tmax = finite_number(spec["torque_limit"], where, "torque_limit")
        if tmax <= 0:
            raise InputError(f"must be > 0 (got {tmax})", source=where, field="torque_limit")
    return Body(name=name, mass=mass, inertia=inertia, L=L, R=R, shape=shape,
                joint_limits=limits, torque_limit=tmax)


def _mount(spec: Any, where: str) -> tuple[tuple[float, float] | None, float]:
    """``mount: {at: [x, y], angle: a}`` (either key optional) -> (at or None, angle)."""
    if not isinstance(spec, dict) or not spec or set(spec) - {"at", "angle"}:
        bad = sorted(set(spec) - {"at", "angle"}) if isinstance(spec, dict) else []
        raise InputError("must be {at: [x, y], angle: rad} (either key may be left out)",
                         source=where, field=f"mount.{bad[0]}" if bad else "mount")
    at = None
    if "at" in spec:
        v = spec["at"]
        if not isinstance(v, list) or len(v) != 2:
            raise InputError("must be [x, y] in m, parent body frame", source=where,
                             field="mount.at")
        at = tuple(finite_number(c, where, "mount.at") for c in v)
    angle = finite_number(spec["angle"], where, "mount.angle") if "angle" in spec else 0.0
    return at, angle


def _tree(bodies_spec: list, bodies: tuple[Body, ...], source: str) -> tuple[Body, ...]:
    """Resolve ``parent`` (a body listed earlier, by name) and ``mount`` of every link."""
    index = {b.name: i for i, b in enumerate(bodies)}
    out = [bodies[0]]
    for i, (spec, body) in enumerate(zip(bodies_spec[1:], bodies[1:]), start=1):
        where = f"{source}: body '{body.name}'"
        parent = None
        if "parent" in spec:
            name = spec["parent"]
            if not isinstance(name, str) or name not in index:
                raise InputError(f"unknown body {name!r} (parents: "
                                 f"{', '.join(b.name for b in bodies[:i])})", source=where,
                                 field="parent")
            p = index[name]
            if p == i:
                raise InputError("a body cannot be its own parent (a cycle)", source=where,
                                 field="parent")
            if p > i:
                raise InputError(f"parent {name!r} is listed later; list every parent "
                                 "before its children (a tree has no cycle)", source=where,
                                 field="parent")
            parent = p
        at, angle = _mount(spec["mount"], where) if "mount" in spec else (None, 0.0)
        out.append(replace(body, parent=parent, mount_at=at, mount_angle=angle))
    return tuple(out)


def model_from_dict(data: Any, source: str = "<memory>") -> ArmModel:
    """Validate a parsed model file and build the :class:`ArmModel`.

    Raises :class:`InputError` naming ``source``, the body and the field.
    """
    if not isinstance(data, dict):
        raise InputError("model file must be a mapping with 'name' and 'bodies'", source=source)
    unknown = sorted(set(data) - _MODEL_KEYS, key=str)
    if unknown:
        raise unknown_key(unknown[0], _MODEL_KEYS, source=source)
    bodies_spec = data.get("bodies")
    if not isinstance(bodies_spec, list) or len(bodies_spec) < 2:
        raise InputError("must list the base and at least one link", source=source,
                         field="bodies")
    bodies = tuple(_body(spec, i, source) for i, spec in enumerate(bodies_spec))
    names = [b.name for b in bodies]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError(f"body name {dup[0]!r} used twice", source=source, field="bodies")
    if any(_TREE_KEYS & set(spec) for spec in bodies_spec[1:]):
        bodies = _tree(bodies_spec, bodies, source)
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not name:
        raise InputError("must be a non-empty string", source=source, field="name")
    return ArmModel(name=name, bodies=bodies, source=source)


def read_text(path: Path) -> str:
    """The text of a UTF-8 file; unreadable, binary and non-UTF-8 files are one-line
    :class:`InputError` naming the file."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read file ({exc.strerror})", source=str(path)) from None
    if b"\0" in data:
        raise InputError(f"a binary file (a NUL byte at offset {data.index(0)}), not a text "
                         "file", source=str(path))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not a UTF-8 text file (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start}); save it as UTF-8", source=str(path)) from None


def read_yaml(path: Path) -> Any:
    """Parse a YAML file; errors become one-line :class:`InputError`."""
    text = read_text(path)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or getattr(exc, "reason", None) or \
            "malformed YAML"
        raise InputError(f"malformed YAML: {problem}", source=str(path), field=where) from None


def not_found_error(name: str, builtins: Iterable[str], kind: str) -> InputError:
    """The error for ``name``, neither an existing file nor a built-in ``kind`` name: it
    lists the built-ins and suggests the closest one."""
    names = list(dict.fromkeys(builtins))
    close = difflib.get_close_matches(str(name), names, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return InputError(f"no such file, and not a built-in {kind} (built-in {kind}s: "
                      f"{', '.join(names)}){hint}", source=str(name))


def resolve_model_path(path_or_name: str | Path = "uarm-e") -> Path:
    """The file of a model given by its path or a built-in name (``uarm-e``); a name that
    is neither raises :class:`InputError` listing the built-ins."""
    if isinstance(path_or_name, str):
        builtin = builtin_model_path(path_or_name)
        if builtin is not None:
            return builtin
        if not Path(path_or_name).exists():
            raise not_found_error(path_or_name, MODEL_NAMES, "model")
    return Path(path_or_name)


def load_yaml_model(path: Path) -> ArmModel:
    """The model of a model file (``models/*.yaml``)."""
    return model_from_dict(read_yaml(path), source=str(path))
