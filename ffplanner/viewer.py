"""meshcat playback of a plan file: a live viewer on localhost, or one self-contained HTML file.

What the scene shows (all under the meshcat path ``/meshcat/ffplanner``):

* ``sm/<body>``: the space manipulator's bodies as prisms extruded from their collision
  polygons (base orange, links blue); the base moves and rotates as the arm swings;
* ``dem/link<i>``: the Dynamically Equivalent Manipulator as a translucent magenta chain of
  thin boxes of lengths W_1 .. W_{n+1} from the system CoM (the inertial origin) through
  the DEM joints to the end-effector;
* ``obstacles/obstacle_<i>``: the obstacles as grey prisms;
* ``goal``: the goal region as a translucent green disc (radius = the goal tolerance);
* ``trees/<name>``: the search trees' end-effector points (``forward`` blue, ``backward`` red);
* ``path``: the end-effector trace of the whole motion (a line), ``ee``: the moving
  end-effector (a yellow sphere), ``com``: a small triad at the system CoM.

Frames: the scene's x/y are the inertial frame of the plan (origin = system CoM, metres);
z is up (out of the plane of motion), used only to give the prisms some thickness.  The
``/meshcat/ffplanner`` root is shifted so the scene's centre sits at meshcat's origin,
where the orbit camera looks.

The motion is re-simulated from the plan's ``start_state`` and ``controls`` at the plan's
``dt`` with the plan's ``integrator`` (every step), then sampled at ``fps`` frames per second
of motion time into a :class:`meshcat.animation.Animation` that plays in real time
(meshcat's *Animations* panel has play / pause / reset and a time slider).

Two outputs:

* :func:`write_html`: one HTML file with the viewer's JavaScript, the scene and the
  animation inlined; it opens in any browser without a server.  It is produced in process
  by :class:`OfflineWindow`, which runs meshcat's own server-side scene bookkeeping and
  ``static_html`` code without opening a socket;
* :func:`serve`: starts a meshcat server (ZeroMQ + web) bound to 127.0.0.1, sends the scene
  and animation to it and returns the page's URL.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import io
import logging
import math
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings
import webbrowser
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import numpy as np
import umsgpack
import zmq

from .errors import InputError
from .kinematics import dem_joint_positions, end_effector, sm_body_frames
from .model import finite_number
from .planner.result import PLAN_FORMAT, PlanResult, load_plan_json
from .scenario import Scenario, scenario_from_dict

with warnings.catch_warnings():  # meshcat imports its server, which imports a deprecated zmq API
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    import meshcat.geometry as g
    from meshcat.animation import Animation, AnimationClip, AnimationTrack
    from meshcat.servers.tree import SceneTree
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

log = logging.getLogger(__name__)

__all__ = [
    "COLORS",
    "PlanView",
    "OfflineWindow",
    "ViewerServer",
    "plan_view",
    "offline_visualizer",
    "build_scene",
    "plan_animation",
    "scene_html",
    "write_html",
    "serve",
    "stop_server",
    "cli_view",
    "add_view_command",
]

#: Colours (0xRRGGBB) of the scene's objects; distinctive on purpose (tests look for them).
COLORS: dict[str, int] = {
    "base": 0xFF8000,  # orange
    "link": 0x1E64FF,  # blue
    "dem": 0xD040D0,  # magenta, translucent
    "obstacle": 0x707070,  # grey
    "goal": 0x20C040,  # green, translucent
    "forward": 0x0050FF,  # start tree: blue
    "backward": 0xFF2020,  # goal tree: red
    "tree_other": 0x808000,
    "path": 0x202020,  # end-effector trace
    "ee": 0xFFD700,  # moving end-effector
    "background": 0xF2F2F2,
}

#: The meshcat path of the scene root (below the visualizer's own ``/meshcat``).
ROOT = "ffplanner"

# heights [m] of the prisms (z is out of the plane of motion)
_Z_BASE = (0.0, 0.06)
_Z_LINK = (0.01, 0.05)
_Z_OBSTACLE = (0.0, 0.08)
_Z_DEM = (0.085, 0.095)
_Z_GOAL = (0.0, 0.02)
_Z_EE = 0.055  # the moving end-effector sphere's centre
_Z_PATH = 0.065  # the end-effector trace: above the base and links, below the DEM
_DEM_WIDTH = 0.012  # m, width of the DEM ghost boxes
_TREE_POINT_SIZE = (0.003, 0.010)  # m: smallest (big trees) and largest (small trees)
_EE_RADIUS = 0.012  # m
_CAMERA_FOV_DEG = 40.0  # vertical field of view (meshcat's default, 75, distorts a lot)
_CAMERA_TILT_DEG = 20.0  # from straight down, towards -y
_MAX_TRACE_POINTS = 4000

#: what the functions below accept as a plan: a plan file's path, its parsed JSON, the
#: PlanResult itself, or an already resolved PlanView
PlanLike = Union["PlanView", PlanResult, Mapping[str, Any], str, os.PathLike]


# ----------------------------------------------------------------------------- plan


@dataclass(frozen=True)
class PlanView:
    """A plan file resolved for display.

    ``times`` [s] and ``states`` (DEM states ``[q, dq]``, rad and rad/s) cover every
    integration step of the re-simulated motion, the start included: shapes (N+1,) and
    (N+1, 2(n+1)).  ``trees`` maps a tree name to its end-effector points [m, inertial].
    """

    scenario: Scenario
    dt: float
    integrator: str
    times: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    trees: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    status: str = "solved"
    source: str = "<memory>"
    obstacle_labels: tuple[str, ...] = ()

    @property
    def duration(self) -> float:
        """Seconds of motion."""
        return float(self.times[-1])

    @property
    def model(self):
        return self.scenario.model

    @property
    def dem(self):
        return self.scenario.dem


_num = finite_number


def _vec(value: Any, n: int, src: str, fld: str) -> np.ndarray:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InputError(f"must be {n} numbers (got {value!r})", source=src, field=fld)
    return np.array([_num(v, src, fld) for v in value], dtype=float)


def _scenario_from_plan(scn: Any, src: str):
    """The plan's ``scenario`` (``Scenario.to_dict()``) back as a validated Scenario."""
    if not isinstance(scn, Mapping):
        raise InputError("must be a mapping (the resolved scenario)", source=src,
                         field="scenario")
    data = {k: v for k, v in scn.items() if k != "source"}
    labels: list[str] = []
    obstacles = data.get("obstacles", []) or []
    if isinstance(obstacles, list):
        conv = []
        for i, o in enumerate(obstacles):
            if isinstance(o, Mapping) and "polygon" in o:
                conv.append({"polygon": o["polygon"]})
                label = o.get("label", f"obstacle {i}")
                labels.append(str(label))
            else:
                conv.append(o)  # let the scenario validation name the problem
                labels.append(f"obstacle {i}")
        data["obstacles"] = conv
    try:
        scenario = scenario_from_dict(data, source=f"{src}: scenario")
    except InputError:  # already names the file and the field (and is a ValueError)
        raise
    except (TypeError, KeyError, ValueError, AttributeError) as exc:
        raise InputError(f"malformed ({exc})", source=src, field="scenario") from None
    return scenario, tuple(labels)


def _resimulate(scenario, x0: np.ndarray, controls: Sequence[tuple[np.ndarray, int]],
                dt: float, integrator: str) -> np.ndarray:
    """Every state of the forward motion under ``controls``, start included."""
    from .integrators import BatchPropagator

    prop = BatchPropagator(scenario.dem, dt=dt, method=integrator)
    out = [x0[None]]
    x = x0
    for tau, steps in controls:
        done = 0
        while done < steps:  # chunks keep the temporary arrays small for long controls
            k = min(steps - done, 200_000)
            seg = prop.propagate(x, tau[None], k)[0]
            out.append(seg)
            x = seg[-1]
            done += k
    return np.concatenate(out, axis=0)


def plan_view(plan: PlanLike, source: str | None = None) -> PlanView:
    """Resolve a plan (a path, the parsed plan JSON, a PlanResult or a PlanView).

    Validates what the viewer needs (scenario, integrator, dt, start state, controls,
    trees) and re-simulates the controls; raises :class:`InputError` naming the file and
    the field on anything malformed.
    """
    from .integrators import METHODS

    if isinstance(plan, PlanView):
        return plan
    if isinstance(plan, PlanResult):
        data: Any = plan.to_dict()
        src = source or "<plan>"
    elif isinstance(plan, (str, os.PathLike)):
        data = load_plan_json(plan)
        src = source or str(plan)
    else:
        data = plan
        src = source or "<plan>"
    if not isinstance(data, Mapping):
        raise InputError("a plan must be a mapping", source=src)
    if data.get("format") != PLAN_FORMAT:
        raise InputError(f"not a plan file (format must be {PLAN_FORMAT!r})", source=src,
                         field="format")
    for key in ("scenario", "integrator", "dt", "start_state", "controls"):
        if key not in data:
            raise InputError("missing", source=src, field=key)
    scenario, labels = _scenario_from_plan(data["scenario"], src)
    n1 = scenario.model.n_bodies
    integrator = data["integrator"]
    if integrator not in METHODS:
        raise InputError(f"unknown integrator {integrator!r} (one of {sorted(METHODS)})",
                         source=src, field="integrator")
    dt = _num(data["dt"], src, "dt")
    if dt <= 0:
        raise InputError(f"must be > 0 (got {dt})", source=src, field="dt")
    x0 = _vec(data["start_state"], 2 * n1, src, "start_state")
    raw = data["controls"]
    if not isinstance(raw, list):
        raise InputError("must be a list of {tau: [...], steps: N}", source=src,
                         field="controls")
    controls: list[tuple[np.ndarray, int]] = []
    raw_steps: list[int] = []
    for i, c in enumerate(raw):
        fld = f"controls[{i}]"
        if not isinstance(c, Mapping) or "tau" not in c or "steps" not in c:
            raise InputError("must be {tau: [...], steps: N}", source=src, field=fld)
        tau = _vec(c["tau"], n1 - 1, src, f"{fld}.tau")
        steps = c["steps"]
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
            raise InputError(f"must be a whole number >= 0 (got {steps!r})", source=src,
                             field=f"{fld}.steps")
        raw_steps.append(steps)
        if steps:
            controls.append((tau, steps))
    trees: dict[str, np.ndarray] = {}
    raw_trees = data.get("trees", {}) or {}
    if not isinstance(raw_trees, Mapping):
        raise InputError("must be a mapping of tree name to [[x, y], ...]", source=src,
                         field="trees")
    for name, pts in raw_trees.items():
        fld = f"trees.{name}"
        if not isinstance(pts, list):
            raise InputError("must be a list of [x, y] points", source=src, field=fld)
        arr = np.array([_vec(p, 2, src, fld) for p in pts], dtype=float).reshape(-1, 2)
        trees[str(name)] = arr

    states = _resimulate(scenario, x0, controls, dt, integrator)
    if not np.all(np.isfinite(states)):
        raise InputError("the controls' re-simulation diverges (non-finite states)",
                         source=src, field="controls")
    times = np.arange(states.shape[0]) * dt
    _compare_planner_states(data.get("states"), states, raw_steps, src)
    status = data.get("status", "solved")
    return PlanView(scenario=scenario, dt=dt, integrator=str(integrator), times=times,
                    states=states, trees=trees, status=str(status), source=src,
                    obstacle_labels=labels)


def _compare_planner_states(planned: Any, states: np.ndarray, steps: Sequence[int],
                            src: str) -> None:
    """Log how far the re-simulation is from the planner's own states after each control."""
    if not isinstance(planned, list) or len(planned) != len(steps) or not planned:
        return
    try:
        ref = np.asarray(planned, dtype=float)
    except (TypeError, ValueError):
        return
    ends = np.cumsum(steps)
    if ref.shape != (len(ends), states.shape[1]):
        return
    err = float(np.max(np.abs(states[ends] - ref)))
    (log.warning if err > 1e-6 else log.debug)(
        "%s: re-simulated states differ from the planner's by %.3g at most", src, err)


# ----------------------------------------------------------------------------- geometry


def _extruded(poly: np.ndarray, z0: float, z1: float):
    """A prism: the convex CCW polygon ``poly`` (V, 2) [m] extruded from z0 to z1 [m].

    Faces have their own vertices so the viewer's computed normals shade them flat.
    """
    poly = np.asarray(poly, dtype=float)
    V = len(poly)
    verts: list[list[float]] = []
    faces: list[list[int]] = []
    # bottom (clockwise seen from above) and top caps: fans
    base = len(verts)
    verts += [[x, y, z0] for x, y in poly]
    faces += [[base, base + i + 1, base + i] for i in range(1, V - 1)]
    base = len(verts)
    verts += [[x, y, z1] for x, y in poly]
    faces += [[base, base + i, base + i + 1] for i in range(1, V - 1)]
    for i in range(V):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % V]
        base = len(verts)
        verts += [[ax, ay, z0], [bx, by, z0], [bx, by, z1], [ax, ay, z1]]
        faces += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return g.TriangularMeshGeometry(np.array(verts), np.array(faces))


def _material(color: int, opacity: float = 1.0):
    return g.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1.0,
                                 depthWrite=opacity >= 1.0)


def _rgb(color: int) -> list[float]:
    """0xRRGGBB as [r, g, b] in 0..1."""
    return [((color >> shift) & 0xFF) / 255 for shift in (16, 8, 0)]


def _pose(x: float, y: float, yaw: float, z: float = 0.0) -> np.ndarray:
    """Homogeneous transform: rotation ``yaw`` [rad] about z, then translation [m]."""
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [x, y, z]
    return T


def _body_poses(view: PlanView, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SM body frames and DEM joints for configurations ``Q`` (K, n+1) [rad].

    Returns ``origins`` (K, n+1, 2) [m] and ``phi`` (K, n+1) [rad] of the SM bodies (base CoM,
    then joint i of link i), and the DEM joint positions (K, n+2, 2) [m] (the CoM first, the
    end-effector last), all in the inertial frame.
    """
    origins, phi = sm_body_frames(view.model, view.dem, Q)
    joints = dem_joint_positions(view.dem, Q)
    return origins, phi, joints


def _sample_indices(view: PlanView, fps: float, max_frames: int) -> tuple[np.ndarray,
                                                                           np.ndarray, float]:
    """Step indices and frame numbers (time * fps) of the animation frames, and the fps."""
    T = view.duration
    if T <= 0:
        return np.zeros(1, dtype=int), np.zeros(1), fps
    if T * fps + 1 > max_frames:
        new = (max_frames - 1) / T
        log.info("a %.1f s plan at %g fps needs more than %d frames: using %.3g fps",
                 T, fps, max_frames, new)
        fps = new
    K = int(math.floor(T * fps + 1e-9))
    frames = np.arange(K + 1, dtype=float)
    if T * fps - K > 1e-6:
        frames = np.append(frames, T * fps)
    idx = np.clip(np.rint(frames / fps / view.dt).astype(int), 0, len(view.times) - 1)
    return idx, frames, fps


def _scene_bounds(view: PlanView) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper x/y corners [m, inertial frame] of everything the scene draws."""
    n1 = view.model.n_bodies
    step = max(1, len(view.times) // 200)
    Q = np.vstack([view.states[::step, :n1], view.states[-1:, :n1]])
    origins, phi = sm_body_frames(view.model, view.dem, Q)
    pts = [np.zeros((1, 2))]
    for i, body in enumerate(view.model.bodies):
        c, s = np.cos(phi[:, i, None]), np.sin(phi[:, i, None])
        x, y = body.shape[:, 0], body.shape[:, 1]
        wx = origins[:, i, 0, None] + c * x - s * y
        wy = origins[:, i, 1, None] + s * x + c * y
        pts.append(np.stack([wx, wy], axis=-1).reshape(-1, 2))
    pts += [np.asarray(o.polygon, dtype=float) for o in view.scenario.obstacles]
    centre, radius = _goal_disc(view)
    pts.append(np.array([centre - radius, centre + radius]))
    pts += [t for t in view.trees.values() if len(t)]
    allp = np.vstack(pts)
    return allp.min(axis=0), allp.max(axis=0)


def _goal_disc(view: PlanView) -> tuple[np.ndarray, float]:
    """Centre [m, inertial] and radius [m] of the goal disc."""
    goal = view.scenario.goal
    if goal.end_effector is not None:
        return np.asarray(goal.end_effector, dtype=float), float(goal.tolerance)
    # a joint-space goal: mark the end-effector of the goal configuration
    return end_effector(view.dem, np.asarray(goal.q, dtype=float)), 0.01


def _quat_xyzw(yaw: np.ndarray) -> np.ndarray:
    """Quaternions [x, y, z, w] (three.js order) of rotations ``yaw`` [rad] about z."""
    h = 0.5 * np.asarray(yaw, dtype=float)
    z = np.zeros_like(h)
    return np.stack([z, z, np.sin(h), np.cos(h)], axis=-1)


# ----------------------------------------------------------------------------- scene


def _path_name(name: str, fallback: str) -> str:
    """``name`` made safe as one meshcat path element (no '/', no spaces)."""
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name) or fallback


def _body_names(view: PlanView) -> list[str]:
    """The bodies' meshcat path elements (their model names, made safe and unique)."""
    names: list[str] = []
    for i, b in enumerate(view.model.bodies):
        safe = _path_name(b.name, f"body{i}")
        names.append(safe if safe not in names else f"{safe}_{i}")
    return names


def build_scene(vis, plan: PlanLike) -> list[str]:
    """Add the plan's scene to meshcat visualizer ``vis`` at the start pose.

    Returns the meshcat paths of the objects it set (below ``vis``'s own path), e.g.
    ``/meshcat/ffplanner/sm/base``.  See the module docstring for what each one is.
    """
    view = plan_view(plan)
    model, n1 = view.model, view.model.n_bodies
    root = vis[ROOT]
    added: list[str] = []

    def put(path: str, obj, material=None, T: np.ndarray | None = None) -> None:
        node = root[path]
        node.set_object(obj, material)
        if T is not None:
            node.set_transform(T)
        added.append(node.path.lower())

    # the viewer's look: plain light background, no meshcat axes (we draw the CoM triad)
    vis["/Background"].set_property("top_color", _rgb(COLORS["background"]))
    vis["/Background"].set_property("bottom_color", [0.82, 0.82, 0.82])
    vis["/Axes"].set_property("visible", False)

    lo, hi = _scene_bounds(view)
    centre = 0.5 * (lo + hi)
    root.set_transform(_pose(-centre[0], -centre[1], 0.0))
    _set_camera(vis, hi - lo)

    names = _body_names(view)
    origins, phi, joints = _body_poses(view, view.states[:1, :n1])
    for i, body in enumerate(model.bodies):
        z = _Z_BASE if i == 0 else (_Z_LINK[0], _Z_LINK[1] + 0.002 * i)
        color = COLORS["base"] if i == 0 else COLORS["link"]
        put(f"sm/{names[i]}", _extruded(body.shape, *z), _material(color),
            _pose(origins[0, i, 0], origins[0, i, 1], phi[0, i]))
    for i in range(n1):
        w = float(view.dem.W[i])
        rect = np.array([[0, -_DEM_WIDTH / 2], [w, -_DEM_WIDTH / 2], [w, _DEM_WIDTH / 2],
                         [0, _DEM_WIDTH / 2]])
        put(f"dem/link{i + 1}", _extruded(rect, *_Z_DEM), _material(COLORS["dem"], 0.45),
            _pose(joints[0, i, 0], joints[0, i, 1], phi[0, i]))
    for i, o in enumerate(view.scenario.obstacles):
        put(f"obstacles/obstacle_{i}", _extruded(o.polygon, *_Z_OBSTACLE),
            _material(COLORS["obstacle"]))
    gc, gr = _goal_disc(view)
    rot = np.eye(4)
    rot[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # meshcat cylinders run along y: to z
    Tg = _pose(gc[0], gc[1], 0.0, 0.5 * sum(_Z_GOAL)) @ rot
    put("goal", g.Cylinder(_Z_GOAL[1] - _Z_GOAL[0], gr), _material(COLORS["goal"], 0.45), Tg)
    for name, pts in view.trees.items():
        if not len(pts):
            continue
        color = COLORS.get(name, COLORS["tree_other"])
        rgb = np.array(_rgb(color), dtype=np.float32)
        xyz = np.column_stack([pts, np.full(len(pts), 0.001)]).T.astype(np.float32)
        col = np.repeat(rgb[:, None], len(pts), axis=1)
        size = float(np.clip(0.3 / math.sqrt(len(pts)), *_TREE_POINT_SIZE))
        put(f"trees/{_path_name(name, 'tree')}", g.PointCloud(xyz, col, size=size))
    ee = joints[:, -1]
    step = max(1, len(view.times) // _MAX_TRACE_POINTS)
    Qt = np.vstack([view.states[::step, :n1], view.states[-1:, :n1]])
    trace = end_effector(view.dem, Qt)
    xyz = np.column_stack([trace, np.full(len(trace), _Z_PATH)]).T.astype(np.float32)
    put("path", g.Line(g.PointsGeometry(xyz), g.LineBasicMaterial(color=COLORS["path"])))
    put("ee", g.Sphere(_EE_RADIUS), _material(COLORS["ee"]), _pose(ee[0, 0], ee[0, 1], 0.0,
                                                                    _Z_EE))
    put("com", g.triad(0.08))
    log.debug("scene of %s: %d objects", view.source, len(added))
    return added


def _set_camera(vis, extent: np.ndarray, aspect: float = 4 / 3) -> None:
    """Aim meshcat's default camera at the origin so an ``extent`` [m] (w, h) scene fits."""
    half = math.radians(_CAMERA_FOV_DEG) / 2
    need = max(float(extent[1]), float(extent[0]) / aspect, 0.2)
    d = 1.15 * 0.5 * need / math.tan(half) + 0.1
    tilt = math.radians(_CAMERA_TILT_DEG)
    # the camera lives in meshcat's y-up "rotated" frame: world (x, y, z) = (x, -z_r, y_r)
    world = np.array([0.0, -math.sin(tilt) * d, math.cos(tilt) * d])
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", _CAMERA_FOV_DEG)
    camera.set_property("position", [float(world[0]), float(world[2]), float(-world[1])])


def plan_animation(vis, plan: PlanLike, fps: float = 30.0, max_frames: int = 3000):
    """The plan's motion as a :class:`meshcat.animation.Animation` for ``vis``'s scene.

    One frame per 1/``fps`` s of motion time (fewer if that would exceed ``max_frames``),
    plus the final state; the clip's time is the motion time, so it plays in real time.
    The scene must have been built with :func:`build_scene` (same ``vis`` path).
    """
    if not (math.isfinite(fps) and fps > 0):
        raise InputError(f"must be > 0 (got {fps})", field="fps")
    if max_frames < 2:
        raise InputError(f"must be >= 2 (got {max_frames})", field="max_frames")
    view = plan_view(plan)
    n1 = view.model.n_bodies
    idx, frames, fps = _sample_indices(view, float(fps), int(max_frames))
    anim = Animation(default_framerate=fps)
    origins, phi, joints = _body_poses(view, view.states[idx, :n1])
    names = _body_names(view)
    root = vis[ROOT]
    zeros = np.zeros(len(idx))
    tracks: list[tuple[Any, np.ndarray, np.ndarray]] = []
    for i in range(n1):
        tracks.append((root[f"sm/{names[i]}"],
                       np.column_stack([origins[:, i], zeros]), _quat_xyzw(phi[:, i])))
        tracks.append((root[f"dem/link{i + 1}"],
                       np.column_stack([joints[:, i], zeros]), _quat_xyzw(phi[:, i])))
    tracks.append((root["ee"], np.column_stack([joints[:, -1], np.full(len(idx), _Z_EE)]),
                   _quat_xyzw(zeros)))
    frame_list = [float(x) for x in frames]
    for node, pos, quat in tracks:
        clip = AnimationClip(fps=fps)
        clip.tracks["position"] = AnimationTrack("position", "vector3", list(frame_list),
                                                 pos.tolist())
        clip.tracks["quaternion"] = AnimationTrack("quaternion", "quaternion",
                                                   list(frame_list), quat.tolist())
        anim.clips[node.path] = clip
    log.debug("animation of %s: %d frames at %.3g fps, %.2f s", view.source, len(idx), fps,
              view.duration)
    return anim


# ----------------------------------------------------------------------------- offline


class _ReplySocket:
    """Collects what meshcat's server-side handler would send back over ZeroMQ."""

    def __init__(self) -> None:
        self.reply: bytes = b""

    def send(self, data: bytes) -> None:
        self.reply = bytes(data)


class OfflineWindow:
    """A stand-in for meshcat's ``ViewerWindow`` that needs no server and no socket.

    ``send`` runs meshcat's own server-side command handler
    (``ZMQWebSocketBridge.handle_zmq``) in this process on this object's scene tree, so
    ``get_scene`` (what ``Visualizer.static_html`` calls) returns exactly the HTML the real
    server would.  ``commands`` records (type, path) of every command received.
    """

    web_url = "about:blank"

    def __init__(self) -> None:
        self.tree = SceneTree()
        self.zmq_socket = _ReplySocket()
        self.websocket_pool: set = set()
        self.commands: list[tuple[str, str]] = []

    def forward_to_websockets(self, frames) -> None:  # no browser is attached
        pass

    def _handle(self, frames: list[bytes]) -> bytes:
        ZMQWebSocketBridge.handle_zmq(self, frames)
        return self.zmq_socket.reply

    def send(self, command) -> None:
        data = command.lower()
        reply = self._handle([data["type"].encode("utf-8"), data["path"].encode("utf-8"),
                              umsgpack.packb(data)])
        if reply != b"ok":
            raise RuntimeError(f"meshcat rejected {data['type']} {data['path']}: {reply!r}")
        self.commands.append((data["type"], data["path"]))

    def get_scene(self) -> str:
        return self._handle([b"get_scene"]).decode("utf-8")

    def open(self):
        return self


def offline_visualizer():
    """A ``meshcat.Visualizer`` on an :class:`OfflineWindow` (for static HTML, no server)."""
    return meshcat.Visualizer(window=OfflineWindow())


def scene_html(plan: PlanLike, fps: float = 30.0, title: str | None = None) -> str:
    """The self-contained HTML page (viewer, scene and animation) of a plan."""
    view = plan_view(plan)
    vis = offline_visualizer()
    build_scene(vis, view)
    if view.duration > 0:
        vis.set_animation(plan_animation(vis, view, fps=fps), play=True, repetitions=1)
    html = vis.static_html()
    name = title or f"ffplanner: {view.scenario.name} ({view.status}, {view.duration:.2f} s)"
    esc = name.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return html.replace("<title>MeshCat</title>", f"<title>{esc}</title>", 1)


def write_html(plan: PlanLike, path: str | os.PathLike, fps: float = 30.0) -> Path:
    """Write the plan's playback as ONE self-contained HTML file; returns its path."""
    html = scene_html(plan, fps=fps)
    out = Path(path)
    try:
        out.write_text(html, encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot write file ({exc.strerror})", source=str(out)) from None
    log.info("wrote %s (%.1f MB)", out, len(html.encode("utf-8")) / 1e6)
    return out


# ----------------------------------------------------------------------------- server

# Run in a child Python: meshcat's server bound to 127.0.0.1 (web and ZeroMQ), on the
# requested web port or the first free one from 7000; prints its URLs then goes quiet.
_SERVER_SCRIPT = r"""
import os, sys
from meshcat.servers.zmqserver import ZMQWebSocketBridge

class Bridge(ZMQWebSocketBridge):
    def make_app(self):
        app = super().make_app()
        listen = app.listen
        app.listen = lambda port, **kw: listen(port, address="127.0.0.1", **kw)
        return app

port = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1] else None
try:
    bridge = Bridge(host="127.0.0.1", port=port)
except OSError as exc:
    print("error=" + " ".join(str(exc).split()), flush=True)
    raise SystemExit(3)
print("zmq_url=" + bridge.zmq_url, flush=True)
print("web_url=" + bridge.web_url, flush=True)
null = os.open(os.devnull, os.O_WRONLY)
os.dup2(null, 1)
os.dup2(null, 2)
try:
    bridge.run()
except KeyboardInterrupt:
    pass
"""


@dataclass
class ViewerServer:
    """A meshcat server process started by :func:`serve`, and the visualizer talking to it."""

    process: subprocess.Popen
    url: str
    zmq_url: str
    vis: Any = None

    def stop(self) -> None:
        """End the server process (and close this side's ZeroMQ socket)."""
        if self.vis is not None:
            with contextlib.suppress(Exception):
                self.vis.window.zmq_socket.close(linger=0)
            self.vis = None
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)


_SERVERS: dict[str, ViewerServer] = {}


def _read_line(proc: subprocess.Popen, deadline: float) -> str:
    """One line of the server's stdout (unbuffered, so select sees what is left)."""
    assert proc.stdout is not None
    buf = b""
    while not buf.endswith(b"\n"):
        left = deadline - time.monotonic()
        if left <= 0:
            raise RuntimeError("the meshcat server did not start within the time limit")
        ready, _, _ = select.select([proc.stdout], [], [], left)
        if ready:
            ch = os.read(proc.stdout.fileno(), 1)
            if not ch:
                raise RuntimeError(f"the meshcat server exited (status {proc.wait(5)})")
            buf += ch
    return buf.decode("utf-8").strip()


def _start_server(port: int | None, timeout: float = 30.0) -> tuple[subprocess.Popen, str, str]:
    """Start the meshcat server process; returns it, its ZeroMQ URL and its page's URL."""
    if port is not None and not (0 < int(port) < 65536):
        raise InputError(f"must be a port number 1..65535 (got {port})", field="--port")
    with tempfile.TemporaryFile() as errors:  # what the server says before it goes quiet
        proc = subprocess.Popen(
            [sys.executable, "-u", "-c", _SERVER_SCRIPT, "" if port is None else str(int(port))],
            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=errors,
            start_new_session=True)
        try:
            first = _read_line(proc, time.monotonic() + timeout)
            if first.startswith("error="):
                proc.wait(5)
                raise InputError(f"cannot serve on port {port}: {first[6:]}", field="--port")
            zmq_url = first.split("=", 1)[1]
            web_url = _read_line(proc, time.monotonic() + timeout).split("=", 1)[1]
        except RuntimeError as exc:
            errors.seek(0)
            tail = " ".join(errors.read().decode("utf-8", "replace").split()[-40:])
            _end(proc)
            raise RuntimeError(f"{exc}: {tail}" if tail else str(exc)) from None
        except BaseException:
            _end(proc)
            raise
    proc.stdout.close()  # the server's stdout is /dev/null from here on
    return proc, zmq_url, web_url


def _end(proc: subprocess.Popen) -> None:
    """Kill a server process that failed to start (if it still runs) and reap it."""
    if proc.poll() is None:
        proc.kill()
    proc.wait(5)
    if proc.stdout is not None:
        proc.stdout.close()


def _start_viewer(view: PlanView, port: int | None, fps: float, detach: bool) -> ViewerServer:
    """Start a server, send it the scene and the animation, register it; returns it."""
    proc, zmq_url, url = _start_server(port)
    server = ViewerServer(process=proc, url=url, zmq_url=zmq_url)
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        server.vis = vis
        vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, 60_000)
        vis.window.zmq_socket.setsockopt(zmq.LINGER, 0)
        build_scene(vis, view)
        if view.duration > 0:
            vis.set_animation(plan_animation(vis, view, fps=fps), play=True, repetitions=1)
    except BaseException:
        server.stop()
        raise
    _SERVERS[url] = server
    if not detach:
        atexit.register(server.stop)
    return server


def serve(plan: PlanLike, open_browser: bool = False, block: bool = True,
          port: int | None = None, fps: float = 30.0, detach: bool = False) -> str:
    """Serve the plan's playback with meshcat on 127.0.0.1; returns the page's URL.

    Starts a meshcat server process (web ``port``, or the first free one from 7000),
    sends it the scene and the animation (which plays whenever a browser connects) and,
    with ``block``, serves until Ctrl-C (or SIGTERM / SIGHUP), then stops the server and
    returns.  Without ``block`` it returns at once; the server runs until
    :func:`stop_server` or the end of this Python process (or, with ``detach``, until it is
    killed: its pid is logged).
    """
    view = plan_view(plan)
    if not block:
        server = _start_viewer(view, port, fps, detach)
        log.info("meshcat viewer of %s at %s", view.source, server.url)
        if detach:
            pid = server.process.pid
            log.info("the viewer server keeps running (pid %d): stop it with `kill %d`",
                     pid, pid)
        if open_browser:
            webbrowser.open(server.url, new=2)
        return server.url
    previous = _interrupt_on_termination()
    url = ""
    try:
        server = _start_viewer(view, port, fps, detach=False)
        url = server.url
        log.info("meshcat viewer of %s at %s", view.source, url)
        if open_browser:
            webbrowser.open(url, new=2)
        log.info("press Ctrl-C to stop the viewer")
        while server.process.poll() is None:
            time.sleep(0.5)
        log.warning("the meshcat server exited (status %s)", server.process.returncode)
    except KeyboardInterrupt:
        log.info("viewer stopped")
    finally:
        if url:
            stop_server(url)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return url


def _interrupt_on_termination() -> dict[int, Any]:
    """Make SIGTERM and SIGHUP stop a blocking viewer as Ctrl-C does (main thread only).

    The server runs in its own session (so a terminal's Ctrl-C reaches only this process);
    without this, ``kill`` of the viewer would leave the server behind.  Returns the
    previous handlers.
    """
    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous: dict[int, Any] = {}
    if threading.current_thread() is not threading.main_thread():
        return previous
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None:
            previous[sig] = signal.signal(sig, interrupt)
    return previous


def stop_server(url: str | None = None) -> None:
    """Stop the viewer server at ``url`` (None: every one this process started)."""
    urls = list(_SERVERS) if url is None else [url]
    for u in urls:
        server = _SERVERS.pop(u, None)
        if server is not None:
            server.stop()


# ----------------------------------------------------------------------------- CLI


def cli_view(args: argparse.Namespace) -> int:
    """``ffplanner view PLAN [--html FILE] [--no-block] [--port N]``; returns the exit status.

    With ``--html`` writes the self-contained HTML file and returns without serving;
    otherwise serves on 127.0.0.1 (``--no-block``: leaves the server running in the
    background and returns).  A bad plan file raises :class:`InputError`.
    """
    view = plan_view(args.plan)
    fps = float(getattr(args, "fps", None) or 30.0)
    html = getattr(args, "html", None)
    if html:
        write_html(view, html, fps=fps)
        return 0
    no_block = bool(getattr(args, "no_block", False))
    url = serve(view, open_browser=bool(getattr(args, "open", False)), block=not no_block,
                port=getattr(args, "port", None), fps=fps, detach=no_block)
    log.debug("viewer served at %s", url)
    return 0


def add_view_command(subparsers) -> argparse.ArgumentParser:
    """Add the ``view`` subcommand (calling :func:`cli_view`) to an argparse subparsers."""
    v = subparsers.add_parser("view", help="meshcat playback of a plan file in the browser")
    v.add_argument("plan", help="plan JSON written by `ffplanner plan --out`")
    v.add_argument("--html", metavar="FILE",
                   help="write one self-contained HTML file instead of serving")
    v.add_argument("--port", type=int, default=None,
                   help="web port (default: the first free one from 7000)")
    v.add_argument("--no-block", action="store_true",
                   help="start the server in the background, print its URL and return")
    v.add_argument("--open", action="store_true", help="open the page in the web browser")
    v.add_argument("--fps", type=float, default=30.0, help="animation frames per second")
    v.set_defaults(func=cli_view)
    return v
