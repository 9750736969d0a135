"""Scenario files (``models/scenarios/*.yaml``): arm, start, goal, obstacles, planner options.

Coordinates are in the inertial frame (origin = system CoM) in metres; start and goal
angles are relative joint angles [rad] with the base attitude first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError, unknown_key
from ffplanner.model.dem import DEMParameters, compute_dem
from ffplanner.model.loading import (
    MODEL_NAMES,
    ArmModel,
    builtin_model_path,
    check_convex_ccw,
    finite_number,
    load_model,
    model_from_dict,
    models_dir,
    not_found_error,
    read_yaml,
)

__all__ = ["Goal", "Obstacle", "Scenario", "load_scenario", "scenario_from_dict",
           "builtin_scenario_path", "box_polygon", "BUILTIN_SCENARIOS"]

BUILTIN_SCENARIOS = ("paper_task", "paper_task_attitude", "two_obstacles", "narrow_passage",
                     "uarm_e_3dof_task", "uarm_e_4dof_task", "two_arm_task", "two_arm_hold_base")


def builtin_scenario_path(name: str = "paper_task") -> Path:
    """Path of a built-in scenario (``paper_task``, ``two_obstacles``, ``narrow_passage``)."""
    return models_dir() / "scenarios" / f"{name}.yaml"


@dataclass(frozen=True)
class Goal:
    """The goal region: a disc around an end-effector point, or a box around joint angles."""

    end_effector: np.ndarray | None = None  # (2,) m, inertial frame
    tolerance: float = 0.01  # m, radius around end_effector
    q: np.ndarray | None = None  # (n+1,) rad, relative angles
    q_tolerance: float = 0.05  # rad, per joint (max norm)
    #: rad/s: at the final state every DEM rate (base attitude rate included) is at most
    #: this (arrive at rest); None: any speed (the end-effector may fly through the goal)
    max_rate: float | None = None
    #: rad: the final base attitude theta_1 (compared wrapped to +-pi), or None
    base_attitude: float | None = None
    attitude_tolerance: float | None = None  # rad, required with base_attitude
    #: a tree's end-effector goal: the named leaves (body names) and their points (k, 2)
    #: [m]; ``end_effector`` is then the first one's point (the lead end-effector's)
    leaves: tuple[str, ...] = ()
    points: np.ndarray | None = None

    @property
    def at_rest(self) -> bool:
        """True when the goal asks to arrive at rest (``max_rate`` set)."""
        return self.max_rate is not None

    @property
    def position_tolerance(self) -> float:
        """The tolerance of the position part: m (end-effector goals) or rad (q goals)."""
        return self.tolerance if self.end_effector is not None else self.q_tolerance

    def to_dict(self) -> dict[str, Any]:
        if self.points is not None:
            d: dict[str, Any] = {"end_effector": {k: [float(v) for v in p] for k, p in
                                                  zip(self.leaves, self.points)},
                                 "tolerance": self.tolerance}
        elif self.end_effector is not None:
            d = {"end_effector": [float(v) for v in self.end_effector],
                 "tolerance": self.tolerance}
        else:
            d = {"q": [float(v) for v in self.q], "q_tolerance": self.q_tolerance}
        if self.max_rate is not None:
            d["max_rate"] = self.max_rate
        if self.base_attitude is not None:
            d["base_attitude"] = self.base_attitude
            d["attitude_tolerance"] = self.attitude_tolerance
        return d


@dataclass(frozen=True)
class Obstacle:
    """A fixed convex obstacle: a counter-clockwise polygon in the inertial frame [m]."""

    polygon: np.ndarray = field(repr=False)
    label: str = "obstacle"
    spec: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)


@dataclass(frozen=True)
class Scenario:
    """A planning problem.  ``start_q``/``start_dq`` define the start state (rest by default)."""

    name: str
    model: ArmModel
    dem: DEMParameters
    start_q: np.ndarray
    goal: Goal
    obstacles: tuple[Obstacle, ...]
    planner: dict[str, Any]
    source: str = "<memory>"
    model_ref: str = ""
    start_dq: np.ndarray | None = None
    #: the file's ``task:`` block: metadata of a generated task (``ffplanner tasks``: seed,
    #: witness file, whether the straight joint-space path is blocked ...); not used in planning
    task: dict[str, Any] = field(default_factory=dict)
    #: ``path: {base_attitude: [lo, hi]}``: theta_1 [rad] stays in this band over the whole
    #: motion (None: no path constraint)
    path_attitude: tuple[float, float] | None = None

    @property
    def start_state(self) -> np.ndarray:
        dq = np.zeros_like(self.start_q) if self.start_dq is None else self.start_dq
        return np.concatenate([self.start_q, dq])

    @property
    def obstacle_polygons(self) -> list[np.ndarray]:
        return [o.polygon for o in self.obstacles]

    def to_dict(self) -> dict[str, Any]:
        """The resolved scenario, model parameters included (for plan files)."""
        start: dict[str, Any] = {"q": [float(v) for v in self.start_q]}
        if self.start_dq is not None:
            start["dq"] = [float(v) for v in self.start_dq]
        out = {
            "name": self.name,
            "source": self.source,
            "model": self.model.to_dict(),
            "start": start,
            "goal": self.goal.to_dict(),
            "obstacles": [{"polygon": [[float(x), float(y)] for x, y in o.polygon],
                           "label": o.label} for o in self.obstacles],
            "planner": dict(self.planner),
        }
        if self.task:
            out["task"] = dict(self.task)
        if self.path_attitude is not None:
            out["path"] = {"base_attitude": [float(v) for v in self.path_attitude]}
        return out


_num = finite_number


def _vec(value: Any, n: int | None, src: str, fld: str) -> np.ndarray:
    if not isinstance(value, list) or (n is not None and len(value) != n):
        want = f"{n} numbers" if n is not None else "a list of numbers"
        raise InputError(f"must be {want} (got {value!r})", source=src, field=fld)
    return np.array([_num(v, src, fld) for v in value], dtype=float)


def box_polygon(center: np.ndarray, size: np.ndarray, angle: float = 0.0) -> np.ndarray:
    """The counter-clockwise corners (4, 2) [m] of a box obstacle: ``center`` [m, inertial
    frame], side lengths ``size`` [m] along its own axes, turned by ``angle`` [rad]."""
    hx, hy = np.asarray(size, dtype=float) / 2
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    c, s = math.cos(angle), math.sin(angle)
    cx, cy = np.asarray(center, dtype=float)
    # the rotation written out (a BLAS product's last bits depend on the CPU)
    return np.column_stack([cx + (local[:, 0] * c - local[:, 1] * s),
                            cy + (local[:, 0] * s + local[:, 1] * c)])


def _obstacle(spec: Any, i: int, src: str) -> Obstacle:
    where = f"obstacles[{i}]"
    label = None
    if isinstance(spec, dict) and "label" in spec:
        spec = dict(spec)
        label = spec.pop("label")
        if not isinstance(label, str):
            raise InputError("label must be a string", source=src, field=where)
    if not isinstance(spec, dict) or len(spec) != 1:
        raise InputError("must be {box: {...}} or {polygon: [[x, y], ...]}", source=src,
                         field=where)
    (kind, value), = spec.items()
    if kind == "box":
        fld = f"{where} (box)"
        if not isinstance(value, dict):
            raise InputError("must be {center: [x, y], size: [sx, sy], angle: rad}",
                             source=src, field=fld)
        extra = sorted(set(value) - {"center", "size", "angle"})
        if extra:
            raise unknown_key(extra[0], ("center", "size", "angle"), source=src,
                              field=f"{fld}: {extra[0]}")
        for key in ("center", "size"):
            if key not in value:
                raise InputError("missing", source=src, field=f"{fld}: {key}")
        c = _vec(value["center"], 2, src, f"{fld}: center")
        s = _vec(value["size"], 2, src, f"{fld}: size")
        a = _num(value.get("angle", 0.0), src, f"{fld}: angle")
        if np.any(s <= 0):
            raise InputError(f"sizes must be > 0 (got {s.tolist()}): a box needs an area",
                             source=src, field=f"{fld}: size")
        poly = box_polygon(c, s, a)
        return Obstacle(polygon=poly, label=label or f"obstacle {i} (box)", spec=dict(spec))
    if kind == "polygon":
        fld = f"{where} (polygon)"
        if not isinstance(value, list) or not all(isinstance(p, list) and len(p) == 2
                                                  for p in value):
            raise InputError("must be a list of [x, y] points", source=src, field=fld)
        pts = np.array([[_num(v, src, fld) for v in p] for p in value], dtype=float)
        poly = check_convex_ccw(pts, src, fld)
        return Obstacle(polygon=poly, label=label or f"obstacle {i} (polygon)", spec=dict(spec))
    raise unknown_key(kind, ("box", "polygon"), source=src, field=where,
                      what=f"obstacle kind {kind!r}")


_GOAL_EXTRAS = ("max_rate", "base_attitude", "attitude_tolerance")


def _positive(value: Any, src: str, fld: str) -> float:
    """A finite number > 0 (NaN, inf, zero and negatives are errors naming ``fld``)."""
    v = _num(value, src, fld)
    if v <= 0:
        raise InputError(f"must be > 0 (got {v})", source=src, field=fld)
    return v


def _leaf_points(value: Any, model: ArmModel, src: str) -> tuple[tuple[str, ...], np.ndarray]:
    """``end_effector`` of a goal as (leaf names, points (k, 2)): a mapping
    ``{leaf: [x, y], ...}``, or ``[x, y]`` for a model with one leaf."""
    leaves = model.leaf_names
    fld = "goal.end_effector"
    if isinstance(value, dict):
        if not value:
            raise InputError(f"names no end-effector (leaves: {', '.join(leaves)})",
                             source=src, field=fld)
        for name in value:
            if name not in leaves:
                raise InputError(f"{name!r} is not an end-effector (the leaf links: "
                                 f"{', '.join(leaves)})", source=src, field=fld)
        names = tuple(value)
        pts = np.array([_vec(value[k], 2, src, f"{fld}.{k}") for k in names])
        return names, pts
    if len(leaves) > 1:
        raise InputError(f"the model has {len(leaves)} end-effectors ({', '.join(leaves)}): "
                         f"give {{leaf: [x, y], ...}}", source=src, field=fld)
    return leaves, _vec(value, 2, src, fld)[None]


def _goal(g: Any, n1: int, src: str, model: ArmModel | None = None) -> Goal:
    """The ``goal:`` block: an end-effector disc or a joint box, plus the rest and base
    attitude conditions (``max_rate``, ``base_attitude`` with ``attitude_tolerance``)."""
    if not isinstance(g, dict):
        raise InputError("must be a mapping", source=src, field="goal")
    if "end_effector" in g:
        kind = ("end_effector", "tolerance")
    elif "q" in g:
        kind = ("q", "q_tolerance")
    else:
        extra = sorted(set(g) - {"end_effector", "tolerance", "q", "q_tolerance",
                                 *_GOAL_EXTRAS})
        if extra:  # a misspelt end_effector, say
            raise unknown_key(extra[0], ("end_effector", "tolerance", "q", "q_tolerance",
                                         *_GOAL_EXTRAS), source=src, field=f"goal.{extra[0]}")
        raise InputError("needs end_effector (with tolerance) or q (with q_tolerance)",
                         source=src, field="goal")
    extra = sorted(set(g) - {*kind, *_GOAL_EXTRAS})
    if extra:
        raise unknown_key(extra[0], (*kind, *_GOAL_EXTRAS), source=src,
                          field=f"goal.{extra[0]}")
    extras: dict[str, float | None] = {}
    for key in _GOAL_EXTRAS:
        value = g.get(key)
        # an attitude is any finite angle; a rate bound or a tolerance must be > 0
        check = _num if key == "base_attitude" else _positive
        extras[key] = None if value is None else check(value, src, f"goal.{key}")
    if (extras["base_attitude"] is None) != (extras["attitude_tolerance"] is None):
        missing = "attitude_tolerance" if extras["attitude_tolerance"] is None else "base_attitude"
        raise InputError("missing: base_attitude and attitude_tolerance go together",
                         source=src, field=f"goal.{missing}")
    if kind[0] == "end_effector":
        tol = _positive(g.get("tolerance", 0.01), src, "goal.tolerance")
        if model is not None and (model.is_tree or isinstance(g["end_effector"], dict)):
            names, pts = _leaf_points(g["end_effector"], model, src)
            if not model.is_tree:  # a chain's one leaf named: the chain's goal
                return Goal(end_effector=pts[0], tolerance=tol, **extras)
            return Goal(end_effector=pts[0], tolerance=tol, leaves=names, points=pts,
                        **extras)
        ee = _vec(g["end_effector"], 2, src, "goal.end_effector")
        return Goal(end_effector=ee, tolerance=tol, **extras)
    qg = _vec(g["q"], n1, src, "goal.q")
    qtol = _positive(g.get("q_tolerance", 0.05), src, "goal.q_tolerance")
    return Goal(q=qg, q_tolerance=qtol, **extras)


_KEYS = {"name", "description", "model", "start", "goal", "obstacles", "planner", "source",
         "task", "path"}


def _path(spec: Any, q0: np.ndarray, src: str) -> tuple[float, float] | None:
    """The ``path:`` block: ``{base_attitude: [lo, hi]}`` [rad], the start inside it."""
    if spec is None:
        return None
    if not isinstance(spec, dict) or set(spec) - {"base_attitude"}:
        bad = sorted(set(spec) - {"base_attitude"}) if isinstance(spec, dict) else []
        raise InputError("must be {base_attitude: [lo, hi]}", source=src,
                         field=f"path.{bad[0]}" if bad else "path")
    if spec.get("base_attitude") is None:
        return None
    lo, hi = _vec(spec["base_attitude"], 2, src, "path.base_attitude")
    if not lo < hi:
        raise InputError(f"lower must be < upper (got [{lo:g}, {hi:g}])", source=src,
                         field="path.base_attitude")
    if not lo <= q0[0] <= hi:
        raise InputError(f"the start's base attitude {q0[0]:g} rad is outside the band "
                         f"[{lo:g}, {hi:g}]", source=src, field="path.base_attitude")
    return float(lo), float(hi)


def scenario_from_dict(data: Any, source: str = "<memory>", base_dir: Path | None = None,
                       urdf_options: dict[str, Any] | None = None) -> Scenario:
    """Validate a parsed scenario and resolve its model; errors name ``source`` and field.

    ``urdf_options``: import options of a URDF model (the command line's
    ``--default-torque-limit`` ...), over those of its ``ARM.urdf.yaml`` and of a
    ``model: {urdf: ARM.urdf, ...}`` mapping."""
    src = source
    if not isinstance(data, dict):
        raise InputError("scenario must be a mapping", source=src)
    extra = sorted(set(data) - _KEYS, key=str)
    if extra:
        raise unknown_key(extra[0], _KEYS, source=src)
    for key in ("model", "start", "goal"):
        if key not in data:
            raise InputError("missing", source=src, field=key)
    mref = data["model"]
    if isinstance(mref, dict) and "urdf" in mref:  # model: {urdf: arm.urdf, <options>}
        model = _urdf_model(mref, src, base_dir or Path("."), urdf_options)
        model_ref = str(mref["urdf"])
    elif isinstance(mref, dict):
        model = model_from_dict(mref, source=f"{src}: model")
        model_ref = model.name
    elif isinstance(mref, str):
        model_ref = mref
        builtin = builtin_model_path(mref)
        path = builtin if builtin is not None else (base_dir or Path(".")) / mref
        if builtin is None and not path.exists():
            raise InputError(f"model file {str(path)!r} not found (built-in models: "
                             f"{', '.join(MODEL_NAMES)})", source=src, field="model")
        model = load_model(path, urdf_options=urdf_options)
    else:
        raise InputError("must be a model file path, a built-in name or a mapping",
                         source=src, field="model")
    dem = compute_dem(model)
    n1 = model.n_bodies

    start = data["start"]
    if isinstance(start, dict) and set(start) - {"q", "dq"}:
        key = sorted(set(start) - {"q", "dq"}, key=str)[0]
        raise unknown_key(key, ("q", "dq"), source=src, field=f"start.{key}")
    if not isinstance(start, dict) or "q" not in start:
        raise InputError("must be {q: [...]} (optionally dq)", source=src, field="start")
    q0 = _vec(start["q"], n1, src, "start.q")
    dq0 = _vec(start["dq"], n1, src, "start.dq") if "dq" in start else None
    lo, hi = model.joint_lower, model.joint_upper
    bad = np.flatnonzero((q0[1:] < lo) | (q0[1:] > hi))
    if bad.size:
        j = int(bad[0])
        raise InputError(f"joint {j + 2} angle {q0[j + 1]} is outside its limits "
                         f"[{lo[j]}, {hi[j]}]", source=src, field="start.q")

    goal = _goal(data["goal"], n1, src, model)
    path_attitude = _path(data.get("path"), q0, src)
    if goal.leaves:  # a tree: the first named leaf is the lead end-effector
        dem = dem.with_lead(model.leaf_names.index(goal.leaves[0]))

    obs_spec = data.get("obstacles", []) or []
    if not isinstance(obs_spec, list):
        raise InputError("must be a list", source=src, field="obstacles")
    obstacles = tuple(_obstacle(o, i, src) for i, o in enumerate(obs_spec))
    planner = data.get("planner", {}) or {}
    if not isinstance(planner, dict):
        raise InputError("must be a mapping of planner options", source=src, field="planner")
    from ffplanner.problem.options import flatten_groups  # the planner package imports this module

    planner = flatten_groups(planner, f"{src}: planner")
    name = data.get("name", Path(src).stem)
    if not isinstance(name, str):
        raise InputError("must be a string", source=src, field="name")
    task = data.get("task", {}) or {}
    if not isinstance(task, dict) or not all(isinstance(k, str) for k in task):
        raise InputError("must be a mapping (metadata of a generated task)", source=src,
                         field="task")
    return Scenario(name=name, model=model, dem=dem, start_q=q0, start_dq=dq0, goal=goal,
                    obstacles=obstacles, planner=dict(planner), source=src,
                    model_ref=model_ref, task=dict(task), path_attitude=path_attitude)


def fly_through(scenario: Scenario) -> Scenario:
    """The same task with the goal's ``max_rate`` dropped (any speed inside the goal
    region), named ``<name>-fly``; the base attitude condition, if any, is kept."""
    import dataclasses

    return dataclasses.replace(scenario, name=f"{scenario.name}-fly",
                               goal=dataclasses.replace(scenario.goal, max_rate=None))


def _urdf_model(mref: dict, src: str, base_dir: Path, urdf_options: dict[str, Any] | None):
    """The model of ``model: {urdf: ARM.urdf, <import options>}``."""
    from ffplanner.model.urdf_read.sidecar import check_urdf_options

    path = mref["urdf"]
    if not isinstance(path, str) or not path.lower().endswith(".urdf"):
        raise InputError("must be the path of a .urdf file", source=src, field="model.urdf")
    full = base_dir / path
    if not full.is_file():
        raise InputError(f"URDF file {str(full)!r} not found", source=src, field="model.urdf")
    options = check_urdf_options({k: v for k, v in mref.items() if k != "urdf"},
                                 f"{src}: model", base_dir)
    return load_model(full, urdf_options={**options, **(urdf_options or {})})


def load_scenario(path: str | Path | None = None,
                  urdf_options: dict[str, Any] | None = None) -> Scenario:
    """Load a scenario file, or a built-in scenario by name; ``None`` = the paper task.
    ``urdf_options``: see :func:`scenario_from_dict`."""
    if path is None:
        path = builtin_scenario_path("paper_task")
    elif isinstance(path, str) and path in BUILTIN_SCENARIOS:
        path = builtin_scenario_path(path)
    elif not Path(path).exists():
        raise not_found_error(str(path), BUILTIN_SCENARIOS, "scenario")
    path = Path(path)
    return scenario_from_dict(read_yaml(path), source=str(path), base_dir=path.parent,
                              urdf_options=urdf_options)
