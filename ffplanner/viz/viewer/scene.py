"""The meshcat scene of a plan and its animation.

What the scene shows (all under the meshcat path ``/meshcat/ffplanner``):

* ``sm/<body>``: the space manipulator's bodies as prisms extruded from their collision
  polygons (base orange, links blue); the base moves and rotates as the arm swings;
* ``dem/link<i>``: the Dynamically Equivalent Manipulator as a translucent purple chain of
  thin boxes of lengths W_1 .. W_{n+1} from the system CoM (the inertial origin) through
  the DEM joints to the end-effector;
* ``obstacles/obstacle_<i>``: the obstacles as grey prisms;
* ``goal``: the goal region as a translucent green disc;
* ``trees/<name>``: the search trees' end-effector points (``forward`` blue, ``backward``
  vermillion: Okabe-Ito colours, told apart with any colour vision);
* ``path``: the end-effector trace of the whole motion (a line), ``ee``: the moving
  end-effector (a yellow sphere), ``com``: a small triad at the system CoM.

Frames: the scene's x/y are the inertial frame of the plan (origin = system CoM, metres);
z is up (out of the plane of motion), used only to give the prisms some thickness.  The
``/meshcat/ffplanner`` root is shifted so the scene's centre sits at meshcat's origin,
where the orbit camera looks; the camera looks straight down (the motion is planar), with
x to the right and y up on the screen.

The animation samples the re-simulated motion at ``fps`` frames per second of motion time
and then holds the final pose for :data:`HOLD_S` seconds (the arm at rest on the goal).
"""

from __future__ import annotations

import logging
import math
import warnings
from typing import Any

import numpy as np

from ffplanner.core.kinematics import (
    dem_joint_positions,
    end_effector,
    sm_body_frames,
    sm_body_polygons,
)
from ffplanner.errors import InputError
from ffplanner.plans.plan import PlanLike, Rollout, as_rollout
from ffplanner.viz.figures import OKABE_ITO, goal_region
from ffplanner.viz.tree_drawing import goal_discs, is_tree_scenario, leaf_traces

with warnings.catch_warnings():  # meshcat imports its server, which imports a deprecated zmq API
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat.geometry as g
    from meshcat.animation import Animation, AnimationClip, AnimationTrack

log = logging.getLogger(__name__)

__all__ = ["COLORS", "ROOT", "HOLD_S", "build_scene", "plan_animation", "legend_entries",
           "plan_title", "goal_summary", "final_summary", "sample_times", "scene_bounds",
           "body_poses"]


def _hex(name: str) -> int:
    return int(OKABE_ITO[name].lstrip("#"), 16)


#: Colours (0xRRGGBB) of the scene's objects; distinctive on purpose (tests look for them).
COLORS: dict[str, int] = {
    "base": 0xFF8000,  # orange
    "link": 0x1E64FF,  # blue
    "dem": _hex("reddish purple"),  # translucent
    "obstacle": 0x707070,  # grey
    "goal": _hex("bluish green"),  # translucent
    "forward": _hex("blue"),  # start tree
    "backward": _hex("vermillion"),  # goal tree
    "tree_other": _hex("sky blue"),
    "path": 0x202020,  # end-effector trace
    "ee": _hex("yellow"),  # moving end-effector
    "background": 0xF2F2F2,
}

#: The meshcat path of the scene root (below the visualizer's own ``/meshcat``).
ROOT = "ffplanner"

#: Seconds the final pose is held at the end of the animation.
HOLD_S = 1.0

# heights [m] of the prisms (z is out of the plane of motion)
_Z_BASE = (0.0, 0.06)
_Z_LINK = (0.01, 0.05)
_Z_OBSTACLE = (0.0, 0.08)
_Z_DEM = (0.085, 0.095)
_Z_GOAL = (0.0, 0.02)
_Z_EE = 0.055  # the moving end-effector sphere's centre
_Z_PATH = 0.065  # the end-effector trace: above the base and links, below the DEM
_DEM_WIDTH = 0.012  # m, width of the DEM ghost boxes
_TREE_POINT_SIZE = (0.004, 0.012)  # m: smallest (big trees) and largest (small trees)
_EE_RADIUS = 0.012  # m
_CAMERA_FOV_DEG = 40.0  # vertical field of view (meshcat's default, 75, distorts a lot)
#: from straight down, towards -y: a hair off vertical so the orbit camera's "up" (+y on
#: the screen) is defined; the view is top-down
_CAMERA_TILT_DEG = 0.05
_MAX_TRACE_POINTS = 4000


# ----------------------------------------------------------------------------- text


def plan_title(view: Rollout) -> str:
    """``<scenario> · seed <seed> · <status>``: what every view of a plan is titled."""
    seed = "?" if view.seed is None else str(view.seed)
    return f"{view.scenario.name} · seed {seed} · {view.label}"


def goal_summary(view: Rollout) -> str:
    """The goal conditions in words, with units (one line)."""
    goal = view.scenario.goal
    if goal.points is not None:  # a tree: every named leaf
        parts = [f"end-effectors within {1000 * goal.tolerance:g} mm of " + ", ".join(
            f"{k} ({p[0]:.3f}, {p[1]:.3f})" for k, p in zip(goal.leaves, goal.points)) + " m"]
    elif goal.end_effector is not None:
        x, y = goal.end_effector
        parts = [f"end-effector within {1000 * goal.tolerance:g} mm of ({x:.3f}, {y:.3f}) m"]
    else:
        parts = [f"joint angles within {goal.q_tolerance:g} rad"]
    if goal.max_rate is not None:
        parts.append(f"at rest (rates ≤ {goal.max_rate:g} rad/s)")
    if goal.base_attitude is not None:
        parts.append(f"base attitude {goal.base_attitude:g} ± {goal.attitude_tolerance:g} rad")
    band = view.scenario.path_attitude
    if band is not None:
        parts.append(f"base attitude in [{band[0]:g}, {band[1]:g}] rad throughout")
    return "goal: " + ", ".join(parts)


def final_summary(view: Rollout) -> str:
    """Every goal condition at the re-simulated final state: met (✓) or missed (✗), with
    the value and its unit (one line)."""
    from ffplanner.plans.checks import goal_report

    r = goal_report(view.scenario, view.states[-1])

    def mark(ok: bool) -> str:
        return "✓" if ok else "✗"

    if r.position_unit == "m":
        parts = [f"goal error {1000 * r.goal_error:.1f} mm {mark(r.position_ok)}"]
    else:
        parts = [f"goal error {r.goal_error:.3g} rad {mark(r.position_ok)}"]
    if r.max_rate is not None:
        parts.append(f"max rate {r.final_max_rate:.2g} rad/s {mark(r.rate_ok)}")
    if r.attitude_error is not None:
        parts.append(f"base attitude error {r.attitude_error:.3g} rad {mark(r.attitude_ok)}")
    return "at the end: " + ", ".join(parts)


def legend_entries(view: Rollout) -> list[tuple[str, str, tuple[int, ...]]]:
    """(key, label, colours) of what the scene draws, in legend order."""
    out: list[tuple[str, str, tuple[int, ...]]] = [
        ("sm", "space manipulator (base, links)", (COLORS["base"], COLORS["link"])),
        ("dem", "its DEM (dynamically equivalent manipulator)", (COLORS["dem"],)),
    ]
    if is_tree_scenario(view.scenario):  # a tree's DEM couples its arms: no chain to draw
        out = out[:1]
    for name, pts in view.trees.items():
        if len(pts):
            out.append((f"tree-{name}", f"{name} tree ({len(pts)} nodes)",
                        (COLORS.get(name, COLORS["tree_other"]),)))
    out += [("trace", "end-effector trace", (COLORS["path"],)),
            ("ee", "end-effector", (COLORS["ee"],)),
            ("goal", "goal region", (COLORS["goal"],))]
    if view.scenario.obstacles:
        out.append(("obstacle", "obstacles", (COLORS["obstacle"],)))
    return out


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


def body_poses(view: Rollout, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SM body frames and DEM joints for configurations ``Q`` (K, n+1) [rad].

    Returns ``origins`` (K, n+1, 2) [m] and ``phi`` (K, n+1) [rad] of the SM bodies (base CoM,
    then joint i of link i), and the DEM joint positions (K, n+2, 2) [m] (the CoM first, the
    end-effector last), all in the inertial frame.
    """
    origins, phi = sm_body_frames(view.model, view.dem, Q)
    joints = dem_joint_positions(view.dem, Q)
    return origins, phi, joints


def sample_times(view: Rollout, fps: float, max_frames: int
                 ) -> tuple[np.ndarray, np.ndarray, float]:
    """Step indices and frame numbers (time * fps) of the frames of the motion, and the fps.

    One frame per 1/``fps`` s of motion time from 0, plus the final state when the motion's
    length is not a whole number of frames; ``fps`` is lowered (and returned) so that at
    most ``max_frames`` frames are used.
    """
    if not (math.isfinite(fps) and fps > 0):
        raise InputError(f"must be > 0 (got {fps})", field="fps")
    if max_frames < 2:
        raise InputError(f"must be >= 2 (got {max_frames})", field="max_frames")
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


def scene_bounds(view: Rollout) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper x/y corners [m, inertial frame] of everything the scene draws."""
    n1 = view.model.n_bodies
    step = max(1, len(view.times) // 200)
    Q = np.vstack([view.states[::step, :n1], view.states[-1:, :n1]])
    pts = [np.zeros((1, 2))]  # the bodies placed as the SAT world places them
    pts += [p.reshape(-1, 2) for p in sm_body_polygons(view.model, view.dem, Q)]
    pts += [np.asarray(o.polygon, dtype=float) for o in view.scenario.obstacles]
    centre, radius = goal_region(view.scenario)
    pts.append(np.array([centre - radius, centre + radius]))
    pts += [np.array([c - r, c + r]) for _, c, r in goal_discs(view.scenario)]
    pts += [t for t in view.trees.values() if len(t)]
    allp = np.vstack(pts)
    return allp.min(axis=0), allp.max(axis=0)


def _quat_xyzw(yaw: np.ndarray) -> np.ndarray:
    """Quaternions [x, y, z, w] (three.js order) of rotations ``yaw`` [rad] about z."""
    h = 0.5 * np.asarray(yaw, dtype=float)
    z = np.zeros_like(h)
    return np.stack([z, z, np.sin(h), np.cos(h)], axis=-1)


# ----------------------------------------------------------------------------- scene


def _path_name(name: str, fallback: str) -> str:
    """``name`` made safe as one meshcat path element (no '/', no spaces)."""
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name) or fallback


def _body_names(view: Rollout) -> list[str]:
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
    view = as_rollout(plan)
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

    lo, hi = scene_bounds(view)
    centre = 0.5 * (lo + hi)
    root.set_transform(_pose(-centre[0], -centre[1], 0.0))
    _set_camera(vis, hi - lo)

    names = _body_names(view)
    origins, phi, joints = body_poses(view, view.states[:1, :n1])
    for i, body in enumerate(model.bodies):
        z = _Z_BASE if i == 0 else (_Z_LINK[0], _Z_LINK[1] + 0.002 * i)
        color = COLORS["base"] if i == 0 else COLORS["link"]
        put(f"sm/{names[i]}", _extruded(body.shape, *z), _material(color),
            _pose(origins[0, i, 0], origins[0, i, 1], phi[0, i]))
    tree = is_tree_scenario(view.scenario)
    for i in range(0 if tree else n1):  # (a tree: no DEM chain, its arms are coupled)
        w = float(view.dem.W[i])
        rect = np.array([[0, -_DEM_WIDTH / 2], [w, -_DEM_WIDTH / 2], [w, _DEM_WIDTH / 2],
                         [0, _DEM_WIDTH / 2]])
        put(f"dem/link{i + 1}", _extruded(rect, *_Z_DEM), _material(COLORS["dem"], 0.55),
            _pose(joints[0, i, 0], joints[0, i, 1], phi[0, i]))
    for i, o in enumerate(view.scenario.obstacles):
        put(f"obstacles/obstacle_{i}", _extruded(o.polygon, *_Z_OBSTACLE),
            _material(COLORS["obstacle"]))
    gc, gr = goal_region(view.scenario)
    rot = np.eye(4)
    rot[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # meshcat cylinders run along y: to z
    Tg = _pose(gc[0], gc[1], 0.0, 0.5 * sum(_Z_GOAL)) @ rot
    put("goal", g.Cylinder(_Z_GOAL[1] - _Z_GOAL[0], gr), _material(COLORS["goal"], 0.5), Tg)
    for leaf, c, r in goal_discs(view.scenario)[1:]:  # a tree: the other named leaves
        Tl = _pose(c[0], c[1], 0.0, 0.5 * sum(_Z_GOAL)) @ rot
        put(f"goal_{leaf}", g.Cylinder(_Z_GOAL[1] - _Z_GOAL[0], r),
            _material(COLORS["goal"], 0.5), Tl)
    for name, pts in view.trees.items():
        if not len(pts):
            continue
        color = COLORS.get(name, COLORS["tree_other"])
        rgb = np.array(_rgb(color), dtype=np.float32)
        xyz = np.column_stack([pts, np.full(len(pts), 0.001)]).T.astype(np.float32)
        col = np.repeat(rgb[:, None], len(pts), axis=1)
        size = float(np.clip(0.4 / math.sqrt(len(pts)), *_TREE_POINT_SIZE))
        put(f"trees/{_path_name(name, 'tree')}", g.PointCloud(xyz, col, size=size))
    ee = joints[:, -1]
    step = max(1, len(view.times) // _MAX_TRACE_POINTS)
    Qt = np.vstack([view.states[::step, :n1], view.states[-1:, :n1]])
    trace = end_effector(view.dem, Qt)
    xyz = np.column_stack([trace, np.full(len(trace), _Z_PATH)]).T.astype(np.float32)
    put("path", g.Line(g.PointsGeometry(xyz), g.LineBasicMaterial(color=COLORS["path"])))
    put("ee", g.Sphere(_EE_RADIUS), _material(COLORS["ee"]), _pose(ee[0, 0], ee[0, 1], 0.0,
                                                                    _Z_EE))
    for leaf, pts in (_other_leaves(view, Qt) if tree else []):  # a tree's other leaves
        xyz = np.column_stack([pts, np.full(len(pts), _Z_PATH)]).T.astype(np.float32)
        put(f"path_{leaf}", g.Line(g.PointsGeometry(xyz),
                                   g.LineBasicMaterial(color=COLORS["path"])))
        put(f"ee_{leaf}", g.Sphere(_EE_RADIUS), _material(COLORS["ee"]),
            _pose(pts[0, 0], pts[0, 1], 0.0, _Z_EE))
    put("com", g.triad(0.08))
    log.debug("scene of %s: %d objects", view.source, len(added))
    return added


def _other_leaves(view: Rollout, Q: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """(leaf, end-effector points (K, 2)) of a tree's leaves but the lead one."""
    lead = view.dem.names[view.dem.leaves[view.dem.lead]]
    return [(_path_name(k, "leaf"), p) for k, p in leaf_traces(view.scenario, Q) if k != lead]


def _set_camera(vis, extent: np.ndarray, aspect: float = 4 / 3) -> None:
    """Aim meshcat's camera straight down at the origin so an ``extent`` [m] (w, h) scene
    fits (with room for the title above and the legend below)."""
    half = math.radians(_CAMERA_FOV_DEG) / 2
    need = max(float(extent[1]), float(extent[0]) / aspect, 0.2)
    d = 1.3 * 0.5 * need / math.tan(half) + 0.1
    tilt = math.radians(_CAMERA_TILT_DEG)
    # the camera lives in meshcat's y-up "rotated" frame: world (x, y, z) = (x, -z_r, y_r)
    world = np.array([0.0, -math.sin(tilt) * d, math.cos(tilt) * d])
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", _CAMERA_FOV_DEG)
    camera.set_property("position", [float(world[0]), float(world[2]), float(-world[1])])


def plan_animation(vis, plan: PlanLike, fps: float = 30.0, max_frames: int = 3000,
                   hold: float = HOLD_S):
    """The plan's motion as a :class:`meshcat.animation.Animation` for ``vis``'s scene.

    One frame per 1/``fps`` s of motion time (fewer if that would exceed ``max_frames``),
    plus the final state, then the final pose held for ``hold`` seconds; the clip's time is
    the motion time, so it plays in real time.  The scene must have been built with
    :func:`build_scene` (same ``vis`` path).
    """
    if not (math.isfinite(hold) and hold >= 0):
        raise InputError(f"must be >= 0 (got {hold})", field="hold")
    view = as_rollout(plan)
    n1 = view.model.n_bodies
    idx, frames, fps = sample_times(view, float(fps), int(max_frames))
    if hold > 0 and view.duration > 0:  # one more key, the final pose again
        idx = np.append(idx, idx[-1])
        frames = np.append(frames, frames[-1] + hold * fps)
    anim = Animation(default_framerate=fps)
    origins, phi, joints = body_poses(view, view.states[idx, :n1])
    names = _body_names(view)
    root = vis[ROOT]
    zeros = np.zeros(len(idx))
    tracks: list[tuple[Any, np.ndarray, np.ndarray]] = []
    tree = is_tree_scenario(view.scenario)
    for i in range(n1):
        tracks.append((root[f"sm/{names[i]}"],
                       np.column_stack([origins[:, i], zeros]), _quat_xyzw(phi[:, i])))
        if not tree:
            tracks.append((root[f"dem/link{i + 1}"],
                           np.column_stack([joints[:, i], zeros]), _quat_xyzw(phi[:, i])))
    for leaf, pts in (_other_leaves(view, view.states[idx, :n1]) if tree else []):
        tracks.append((root[f"ee_{leaf}"], np.column_stack([pts, np.full(len(idx), _Z_EE)]),
                       _quat_xyzw(zeros)))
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
    log.debug("animation of %s: %d frames at %.3g fps, %.2f s + %.2f s held", view.source,
              len(idx), fps, view.duration, hold)
    return anim
