"""Figures of a plan, after the paper's Figs. 6-8, from a plan dict alone.

A *plan dict* is what :func:`ffplanner.planner.result.load_plan_json` returns (or
:meth:`PlanResult.to_dict`): everything here is rebuilt from it — the scenario (model,
start, goal, obstacles) from ``plan["scenario"]``, the motion by re-simulating
``plan["controls"]`` forward from ``plan["start_state"]`` with the plan's integrator and
step.  Coordinates are the inertial frame (origin = system CoM) in metres, angles in
radians, time in seconds.

* :func:`plot_trees` — Fig. 6/7: end-effector points of both trees, obstacles, goal region;
* :func:`plot_path` — Fig. 8: DEM poses along the path, grey to black towards the goal;
* :func:`plot_time_series` — joint angles, base attitude, torques, angular momentum;
* :func:`save_figures`, :func:`plan_figure` — PNG files (``ffplanner plan --plot``).

Figures are plain :class:`matplotlib.figure.Figure` objects drawn with the Agg canvas: no
pyplot state, no display, safe in scripts, tests and notebooks alike.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from .collision.world import body_polygons
from .dem import DEMParameters
from .integrators import BatchPropagator
from .kinematics import dem_joint_positions, end_effector
from .scenario import Scenario, scenario_from_dict

__all__ = [
    "scenario_from_plan",
    "plan_trajectory",
    "dem_angular_momentum",
    "goal_region",
    "plot_trees",
    "plot_path",
    "plot_time_series",
    "save_figures",
    "plan_figure",
]

log = logging.getLogger(__name__)

PlanDict = Mapping[str, Any]

DPI = 120
FORWARD_COLOR = "blue"
BACKWARD_COLOR = "red"
GOAL_COLOR = "green"
OBSTACLE_COLOR = "black"
EE_TRACE_COLOR = "tab:orange"
POSE_GREY_START = 0.78  # grey level of the first DEM pose (1 = white); the last is 0 (black)

#: keys of a plan's "scenario" that :func:`scenario_from_dict` accepts
_SCENARIO_KEYS = ("name", "description", "model", "start", "goal", "obstacles", "planner")


# ----------------------------------------------------------------------------- data


def scenario_from_plan(plan: PlanDict) -> Scenario:
    """The :class:`Scenario` of a plan dict (``plan["scenario"]``, as Scenario.to_dict()).

    Drops what the scenario loader does not take (``source``; obstacles' ``label``) and
    keeps the rest: the model mapping, start, goal, obstacle polygons, planner options.
    """
    sc = plan["scenario"]
    data = {k: sc[k] for k in _SCENARIO_KEYS if k in sc}
    obstacles = []
    for o in sc.get("obstacles", []) or []:
        o = {k: v for k, v in dict(o).items() if k != "label"}
        if "polygon" in o:
            o = {"polygon": [[float(x), float(y)] for x, y in o["polygon"]]}
        obstacles.append(o)
    data["obstacles"] = obstacles
    source = str(sc.get("source") or "<plan>")
    return scenario_from_dict(_plain(data), source=source)


def _plain(value: Any) -> Any:
    """Nested numpy arrays / scalars to lists and floats (the loader wants plain types)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def plan_trajectory(plan: PlanDict, scenario: Scenario | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] (K,) and DEM states (K, 2(n+1)) at every step of the plan, start included.

    Re-simulates ``plan["controls"]`` forward from ``plan["start_state"]`` with
    :class:`BatchPropagator` at ``plan["dt"]`` with ``plan["integrator"]``.
    """
    sc = scenario_from_plan(plan) if scenario is None else scenario
    dt = float(plan["dt"])
    prop = BatchPropagator(sc.dem, dt=dt, method=str(plan.get("integrator", "rk4")))
    x = np.asarray(plan.get("start_state", sc.start_state), dtype=float)
    pieces = [x[None]]
    for c in plan.get("controls", []) or []:
        steps = int(c["steps"])
        if steps <= 0:
            continue
        traj = prop.propagate(x, np.asarray(c["tau"], dtype=float)[None], steps)[0]
        pieces.append(traj)
        x = traj[-1]
    X = np.concatenate(pieces, axis=0)
    return np.arange(len(X)) * dt, X


def dem_angular_momentum(dem: DEMParameters, X: np.ndarray) -> np.ndarray:
    """z angular momentum of the DEM about its fixed origin (the system CoM) [kg m^2/s].

    ``X`` (..., 2(n+1)) DEM states.  Equals the first row of M(q) dq (the passive joint's
    generalized momentum) and the SM's angular momentum about its CoM; conserved.
    """
    X = np.asarray(X, dtype=float)
    n1 = dem.n_joints
    phi = np.cumsum(X[..., :n1], axis=-1)
    w = np.cumsum(X[..., n1:], axis=-1)  # absolute rates
    e = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    ep = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    seg_p = dem.W[:, None] * e
    seg_v = (dem.W * w)[..., None] * ep
    # joint i: sum over k < i (exclusive cumulative sums); CoM i = joint i + lc_i e_i
    p = np.cumsum(seg_p, axis=-2) - seg_p
    v = np.cumsum(seg_v, axis=-2) - seg_v
    c = p + dem.lc[:, None] * e
    cv = v + (dem.lc * w)[..., None] * ep
    cross = c[..., 0] * cv[..., 1] - c[..., 1] * cv[..., 0]
    return np.sum(dem.mass * cross + dem.inertia * w, axis=-1)


def goal_region(sc: Scenario) -> tuple[np.ndarray, float]:
    """Centre [m] and radius [m] of the goal region in the end-effector plane.

    End-effector goals: the goal point and its tolerance.  Joint goals: the goal pose's
    end-effector, and the first-order reach of the per-joint tolerance box
    (``q_tolerance * sum_j |EE - joint_j|``).
    """
    g = sc.goal
    if g.end_effector is not None:
        return np.asarray(g.end_effector, dtype=float), float(g.tolerance)
    joints = dem_joint_positions(sc.dem, g.q)
    ee = joints[-1]
    reach = float(np.hypot(*(ee - joints[:-1]).T).sum())
    return ee, float(g.q_tolerance) * reach


# ----------------------------------------------------------------------------- drawing


def _new_axes(ax: Axes | None, figsize: tuple[float, float] = (6.0, 6.0)) -> Axes:
    if ax is not None:
        return ax
    fig = Figure(figsize=figsize, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig.add_subplot(1, 1, 1)


def _draw_scene(ax: Axes, sc: Scenario) -> None:
    """Obstacles (black filled), the goal region (green circle), the CoM origin."""
    for i, o in enumerate(sc.obstacle_polygons):
        ax.add_patch(Polygon(np.asarray(o), closed=True, facecolor=OBSTACLE_COLOR,
                             edgecolor=OBSTACLE_COLOR, zorder=3,
                             label="obstacle" if i == 0 else None, gid=f"obstacle-{i}"))
    centre, radius = goal_region(sc)
    ax.add_patch(Circle(tuple(centre), radius, facecolor=GOAL_COLOR, alpha=0.25,
                        edgecolor="none", zorder=2, gid="goal-region-fill"))
    ax.add_patch(Circle(tuple(centre), radius, fill=False, edgecolor=GOAL_COLOR, lw=1.2,
                        zorder=4, label="goal region", gid="goal-region"))
    ax.plot([0.0], [0.0], marker="+", color="0.3", ms=8, ls="none", zorder=2,
            label="system CoM (origin)")


def _finish(ax: Axes, title: str) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.autoscale_view()


def _tree_points(plan: PlanDict, key: str) -> np.ndarray:
    pts = (plan.get("trees") or {}).get(key)
    if pts is None or len(pts) == 0:
        return np.zeros((0, 2))
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def plot_trees(plan: PlanDict, ax: Axes | None = None) -> Axes:
    """Fig. 6/7: both trees' end-effector points, obstacles, goal region; metres, equal axes.

    Forward tree (rooted at the start) blue, backward tree (rooted at the goal) red, one
    small dot per node; the start and goal end-effectors marked.
    """
    ax = _new_axes(ax)
    sc = scenario_from_plan(plan)
    fwd, bwd = _tree_points(plan, "forward"), _tree_points(plan, "backward")
    dot = dict(s=2.0, marker=".", linewidths=0, zorder=1, rasterized=True)
    ax.scatter(fwd[:, 0], fwd[:, 1], color=FORWARD_COLOR, label=f"forward tree ({len(fwd)})",
               gid="tree-forward", **dot)
    if len(bwd):
        ax.scatter(bwd[:, 0], bwd[:, 1], color=BACKWARD_COLOR,
                   label=f"backward tree ({len(bwd)})", gid="tree-backward", **dot)
    _draw_scene(ax, sc)
    start_ee = end_effector(sc.dem, np.asarray(plan.get("start_state", sc.start_state),
                                               dtype=float)[: sc.model.n_bodies])
    centre, _ = goal_region(sc)
    ax.plot(*start_ee, marker="o", ms=7, color=FORWARD_COLOR, mec="white", mew=1.2, ls="none",
            zorder=5, label="start end-effector", gid="start-ee")
    ax.plot(*centre, marker="*", ms=8, color=GOAL_COLOR, mec="black", mew=0.6, ls="none",
            zorder=5, label="goal end-effector", gid="goal-ee")
    ax.legend(loc="best", fontsize=7, markerscale=1.0, framealpha=0.85)
    nodes = (plan.get("stats") or {}).get("nodes")
    extra = f", {nodes} nodes grown" if nodes is not None else ""
    _finish(ax, f"Trees ({plan.get('status', '?')}{extra})")
    return ax


def _pose_indices(K: int, n_poses: int) -> np.ndarray:
    return np.unique(np.linspace(0, K - 1, max(1, min(n_poses, K))).round().astype(int))


def pose_grey(k: int, count: int) -> float:
    """Grey level (1 = white, 0 = black) of DEM pose ``k`` of ``count``: darker to the goal."""
    return POSE_GREY_START * (1.0 - k / (count - 1)) if count > 1 else 0.0


def plot_path(plan: PlanDict, ax: Axes | None = None, n_poses: int = 15) -> Axes:
    """Fig. 8: the DEM at ``n_poses`` instants along the path, grey (start) to black (goal).

    The DEM is drawn from the CoM origin through its joints to the end-effector; the SM
    bodies are drawn faintly at the start (blue) and the end (green); the obstacles, the
    goal region and the end-effector trace (orange).  Each pose line has gid
    ``dem-pose-<k>`` (k = 0 at the start).
    """
    ax = _new_axes(ax)
    sc = scenario_from_plan(plan)
    n1 = sc.model.n_bodies
    t, X = plan_trajectory(plan, sc)
    Q = X[:, :n1]
    ends = [(Q[0], "tab:blue", "start")] + ([(Q[-1], "tab:green", "end")] if len(Q) > 1 else [])
    for q, color, name in ends:
        for i, poly in enumerate(body_polygons(sc.model, sc.dem, q)):
            ax.add_patch(Polygon(poly, closed=True, facecolor=color, alpha=0.15,
                                 edgecolor=color, lw=0.6, zorder=1,
                                 label=f"SM at {name}" if i == 0 else None,
                                 gid=f"sm-{name}-{i}"))
    _draw_scene(ax, sc)
    ee = end_effector(sc.dem, Q)
    ax.plot(ee[:, 0], ee[:, 1], color=EE_TRACE_COLOR, lw=1.2, zorder=6,
            label="end-effector trace", gid="ee-trace")
    idx = _pose_indices(len(Q), n_poses)
    joints = dem_joint_positions(sc.dem, Q[idx])
    for k, J in enumerate(joints):
        g = pose_grey(k, len(idx))
        ax.plot(J[:, 0], J[:, 1], color=(g, g, g), lw=1.4, marker="o", ms=2.5,
                zorder=7 + k / len(idx),
                label="DEM (darker towards the goal)" if k == len(idx) - 1 else None,
                gid=f"dem-pose-{k}")
    ax.legend(loc="best", fontsize=7, framealpha=0.85)
    checks = plan.get("checks") or {}
    parts = [f"{t[-1]:.1f} s", f"{len(plan.get('controls') or [])} controls"]
    if "goal_error_m" in checks:
        parts.append(f"goal error {1000 * float(checks['goal_error_m']):.1f} mm")
    if "min_clearance_m" in checks and math.isfinite(float(checks["min_clearance_m"])):
        parts.append(f"clearance {100 * float(checks['min_clearance_m']):.1f} cm")
    _finish(ax, f"Path ({plan.get('status', '?')}): " + ", ".join(parts))
    return ax


def plot_time_series(plan: PlanDict, fig: Figure | None = None) -> Figure:
    """Joint angles, base attitude, torques and angular momentum over time [s].

    Four panels sharing the time axis, from the re-simulated states: (1) the relative
    joint angles, base attitude first [rad]; (2) the base attitude theta_1 [rad];
    (3) the actuated torques, a step plot of the controls [N m], with the limits dotted;
    (4) the DEM angular momentum about the origin [kg m^2/s] (gid ``angular-momentum``),
    which is conserved.
    """
    if fig is None:
        fig = Figure(figsize=(8.0, 9.0), dpi=DPI)
        FigureCanvasAgg(fig)
    sc = scenario_from_plan(plan)
    n1 = sc.model.n_bodies
    t, X = plan_trajectory(plan, sc)
    axes = fig.subplots(4, 1, sharex=True)
    a_q, a_base, a_tau, a_h = axes

    for j in range(n1):
        name = r"$\theta_1$ (base)" if j == 0 else rf"$\theta_{j + 1}$"
        a_q.plot(t, X[:, j], lw=1.2, ls="--" if j == 0 else "-", label=name, gid=f"q-{j}")
    a_q.set_ylabel("joint angle [rad]")
    a_q.legend(loc="best", fontsize=7, ncol=n1)

    dth = X[-1, 0] - X[0, 0]
    a_base.plot(t, X[:, 0], color="tab:blue", lw=1.2, gid="base-attitude",
                label=rf"$\theta_1$, change {dth:+.3f} rad ({math.degrees(dth):+.1f}°)")
    a_base.set_ylabel("base attitude [rad]")
    a_base.legend(loc="best", fontsize=7)

    controls = plan.get("controls") or []
    limits = [b.torque_limit for b in sc.model.bodies[1:]]
    if controls:
        edges = np.concatenate([[0.0], np.cumsum([int(c["steps"]) for c in controls])])
        edges = edges * float(plan["dt"])
        taus = np.array([np.asarray(c["tau"], dtype=float) for c in controls])
        for j in range(taus.shape[1]):
            a_tau.stairs(taus[:, j], edges, lw=1.2, label=rf"$\tau_{j + 2}$",
                         gid=f"tau-{j + 2}", baseline=None)
    for i, lim in enumerate(sorted({lim for lim in limits if lim is not None})):
        for sign in (-1, 1):
            a_tau.axhline(sign * lim, color="0.4", ls=":", lw=0.9,
                          label="torque limit" if i == 0 and sign > 0 else None)
    a_tau.set_ylabel("torque [N m]")
    a_tau.legend(loc="best", fontsize=7, ncol=len(limits) + 1)

    h = dem_angular_momentum(sc.dem, X)
    h0 = float(h[0])
    drift = float(np.abs(h - h0).max())
    a_h.plot(t, h, color="tab:purple", lw=1.2, gid="angular-momentum",
             label=f"max |h - h(0)| = {drift:.1e} kg m²/s")
    # a conserved quantity: show it on the scale of the momenta that make it up
    scale = _momentum_scale(sc.dem, X)
    half = max(0.05 * scale, 5 * drift, 1e-12)
    a_h.set_ylim(h0 - half, h0 + half)
    a_h.set_ylabel("angular momentum\n[kg m²/s]")
    a_h.set_xlabel("time [s]")
    a_h.legend(loc="best", fontsize=7)
    for a in axes:
        a.grid(True, lw=0.3, alpha=0.5)
    fig.suptitle(f"Time series ({plan.get('integrator', '?')}, dt = {float(plan['dt']):g} s)",
                 fontsize=10)
    fig.align_ylabels(axes)
    fig.tight_layout()
    return fig


def _momentum_scale(dem: DEMParameters, X: np.ndarray) -> float:
    """Typical size [kg m^2/s] of the links' own momentum terms (max over time of I_i |w_i|
    summed, plus m_i |c_i| |v_i|); a scale for the conserved total."""
    n1 = dem.n_joints
    w = np.abs(np.cumsum(X[:, n1:], axis=-1))
    return float((w * (dem.inertia + dem.mass * (np.cumsum(dem.W) ** 2))).sum(axis=-1).max())


# ----------------------------------------------------------------------------- files


def _save(fig: Figure, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    log.info("wrote %s", path)
    return path


def save_figures(plan: PlanDict, out_dir: str | Path) -> list[Path]:
    """Write ``trees.png``, ``path.png`` and ``timeseries.png`` into ``out_dir`` (and
    ``refine.png``, torques and joint paths before and after, for a refined plan)."""
    out = Path(out_dir)
    files = []
    ax = plot_trees(plan)
    ax.figure.tight_layout()
    files.append(_save(ax.figure, out / "trees.png"))
    ax = plot_path(plan)
    ax.figure.tight_layout()
    files.append(_save(ax.figure, out / "path.png"))
    files.append(_save(plot_time_series(plan), out / "timeseries.png"))
    if (plan.get("stats") or {}).get("refine") and plan.get("refined_from"):
        from .refine.figure import refinement_figure  # before / after: refine.png

        files.append(_save(refinement_figure(plan), out / "refine.png"))
    return files


def plan_figure(plan: PlanDict, path: str | Path) -> Path:
    """One PNG with the trees (Fig. 6/7, left) and the path (Fig. 8, right)."""
    fig = Figure(figsize=(12.0, 6.0), dpi=DPI)
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    plot_trees(plan, ax=left)
    plot_path(plan, ax=right)
    fig.suptitle(f"{plan.get('scenario', {}).get('name', 'plan')}: "
                 f"{plan.get('status', '?')}, seed {plan.get('seed')}", fontsize=11)
    fig.tight_layout()
    return _save(fig, Path(path))
