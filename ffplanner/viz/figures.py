"""Figures of a plan, after the paper's Figs. 6-8, from the plan alone.

Every function takes a plan as :func:`ffplanner.plans.plan.as_rollout` does (a plan file's
path, its parsed JSON, a :class:`~ffplanner.plans.plan.Plan`, or a
:class:`~ffplanner.plans.rollout.Rollout`): the scenario (model, start, goal, obstacles) comes
from the plan's ``scenario``, the motion from re-simulating its ``controls`` forward from
its ``start_state`` with the plan's integrator and step.  Pass a Rollout to draw several
figures from one re-simulation (:func:`ffplanner.viz.files.save_figures` does).  Coordinates are
the inertial
frame (origin = system CoM) in metres, angles in radians, time in seconds.

* :func:`plot_trees` — Fig. 6/7: end-effector points of both trees, obstacles, goal region;
* :func:`plot_path` — Fig. 8: the space manipulator's bodies and its DEM along the path,
  light grey to black towards the goal;
* :func:`plot_time_series` — joint angles, base attitude (with the goal's attitude band),
  joint rates (with the goal's rest band), torques, angular momentum;
* :func:`plan_figure` — one PNG (:mod:`ffplanner.viz.files` writes the set) (``ffplanner plan
--plot``).

Colours are the Okabe-Ito palette (:data:`OKABE_ITO`), told apart with any colour vision.
Figures are plain :class:`matplotlib.figure.Figure` objects drawn with the Agg canvas: no
pyplot state, no display, safe in scripts, tests and notebooks alike.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ffplanner.collision.world import body_polygons
from ffplanner.core.kinematics import dem_joint_positions, end_effector
from ffplanner.model.dem import DEMParameters
from ffplanner.model.treedem import TreeDEM
from ffplanner.output import atomic_path
from ffplanner.plans.plan import PlanLike, Rollout, as_rollout
from ffplanner.problem.scenario import Scenario
from ffplanner.viz.tree_drawing import (
    arm_polylines,
    goal_discs,
    is_tree_scenario,
    leaf_traces,
    tree_momentum_scale,
)

__all__ = [
    "OKABE_ITO",
    "dem_angular_momentum",
    "goal_region",
    "plot_trees",
    "plot_path",
    "plot_time_series",
    "save_png",
    "plan_figure",
]

log = logging.getLogger(__name__)

#: The Okabe-Ito colour-blind-safe palette (Okabe & Ito, 2002).
OKABE_ITO: dict[str, str] = {
    "orange": "#E69F00",
    "sky blue": "#56B4E9",
    "bluish green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish purple": "#CC79A7",
    "black": "#000000",
}

DPI = 120
FORWARD_COLOR = OKABE_ITO["blue"]
BACKWARD_COLOR = OKABE_ITO["vermillion"]
GOAL_COLOR = OKABE_ITO["bluish green"]
OBSTACLE_COLOR = "black"
EE_TRACE_COLOR = OKABE_ITO["orange"]
DEM_COLOR = OKABE_ITO["reddish purple"]
BAND_COLOR = OKABE_ITO["bluish green"]  # the goal's bands in the time series
POSE_GREY_START = 0.78  # grey level of the first pose (1 = white); the last is 0 (black)
#: s: the rates inset shows at least this much of the end of the motion
RATE_INSET_S = 1.0


# ----------------------------------------------------------------------------- data


def dem_angular_momentum(dem: DEMParameters, X: np.ndarray) -> np.ndarray:
    """z angular momentum of the DEM about its fixed origin (the system CoM) [kg m^2/s].

    ``X`` (..., 2(n+1)) DEM states.  The first row of M(q) dq (the passive joint's
    generalized momentum; M from the kinematics core's CoM Jacobians), which equals the
    SM's angular momentum about its CoM; conserved.
    """
    from ffplanner.core.dynamics import mass_matrix

    X = np.asarray(X, dtype=float)
    n1 = dem.n_joints
    return np.einsum("...j,...j->...", mass_matrix(dem, X[..., :n1])[..., 0, :], X[..., n1:])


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
    for leaf, c, r in goal_discs(sc)[1:]:  # a tree: the other named leaves' goals
        ax.add_patch(Circle(tuple(c), r, facecolor=GOAL_COLOR, alpha=0.25, edgecolor="none",
                            zorder=2, gid=f"goal-region-fill-{leaf}"))
        ax.add_patch(Circle(tuple(c), r, fill=False, edgecolor=GOAL_COLOR, lw=1.2, zorder=4,
                            gid=f"goal-region-{leaf}"))
    ax.plot([0.0], [0.0], marker="+", color="0.3", ms=8, ls="none", zorder=2,
            label="system CoM (origin)")


def _finish(ax: Axes, title: str) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.autoscale_view()


def _label(view: Rollout) -> str:
    """``<scenario>, seed <seed>`` (figure titles name both)."""
    return f"{view.scenario.name}, seed {'?' if view.seed is None else view.seed}"


def plot_trees(plan: PlanLike, ax: Axes | None = None) -> Axes:
    """Fig. 6/7: both trees' end-effector points, obstacles, goal region; metres, equal axes.

    Forward tree (rooted at the start) Okabe-Ito blue, backward tree (rooted at the goal)
    vermillion, one dot per node; the start and goal end-effectors marked.
    """
    ax = _new_axes(ax)
    view = as_rollout(plan)
    sc = view.scenario
    empty = np.zeros((0, 2))
    fwd, bwd = view.trees.get("forward", empty), view.trees.get("backward", empty)
    dot = dict(s=7.0, marker="o", linewidths=0, alpha=0.7, zorder=1, rasterized=True)
    ax.scatter(fwd[:, 0], fwd[:, 1], color=FORWARD_COLOR, label=f"forward tree ({len(fwd)})",
               gid="tree-forward", **dot)
    if len(bwd):
        ax.scatter(bwd[:, 0], bwd[:, 1], color=BACKWARD_COLOR,
                   label=f"backward tree ({len(bwd)})", gid="tree-backward", **dot)
    _draw_scene(ax, sc)
    start_ee = end_effector(sc.dem, view.states[0, : sc.model.n_bodies])
    centre, _ = goal_region(sc)
    ax.plot(*start_ee, marker="o", ms=8, color=FORWARD_COLOR, mec="white", mew=1.2, ls="none",
            zorder=5, label="start end-effector", gid="start-ee")
    ax.plot(*centre, marker="*", ms=10, color=GOAL_COLOR, mec="black", mew=0.6, ls="none",
            zorder=5, label="goal end-effector", gid="goal-ee")
    ax.legend(loc="best", fontsize=7, markerscale=1.5, framealpha=0.85)
    nodes = view.stats.get("nodes")
    extra = f", {nodes} nodes grown" if nodes is not None else ""
    _finish(ax, f"Trees, {_label(view)} ({view.label}{extra})")
    return ax


def _pose_indices(K: int, n_poses: int) -> np.ndarray:
    return np.unique(np.linspace(0, K - 1, max(1, min(n_poses, K))).round().astype(int))


def pose_grey(k: int, count: int) -> float:
    """Grey level (1 = white, 0 = black) of pose ``k`` of ``count``: darker to the goal."""
    return POSE_GREY_START * (1.0 - k / (count - 1)) if count > 1 else 0.0


def plot_path(plan: PlanLike, ax: Axes | None = None, n_poses: int = 9) -> Axes:
    """Fig. 8: the arm at ``n_poses`` instants along the path, light grey (start) to black.

    At each instant the space manipulator's bodies (their collision polygons, gid
    ``sm-pose-<k>-<body>``) are outlined in the pose's grey and its DEM is drawn from the CoM
    origin through its joints to the end-effector (gid ``dem-pose-<k>``, purple, stronger
    towards the goal); k = 0 at the start.  With the obstacles, the goal region and the
    end-effector trace (orange).
    """
    ax = _new_axes(ax)
    view = as_rollout(plan)
    sc = view.scenario
    n1 = sc.model.n_bodies
    Q = view.states[:, :n1]
    _draw_scene(ax, sc)
    idx = _pose_indices(len(Q), n_poses)
    if is_tree_scenario(sc):
        _plot_tree_path(ax, sc, Q, idx)
        return _path_title(ax, view)
    ee = end_effector(sc.dem, Q)
    ax.plot(ee[:, 0], ee[:, 1], color=EE_TRACE_COLOR, lw=1.6, zorder=20,
            label="end-effector trace", gid="ee-trace")
    joints = dem_joint_positions(sc.dem, Q[idx])
    last = len(idx) - 1
    for k, (i, J) in enumerate(zip(idx, joints)):
        g = pose_grey(k, len(idx))
        z = 7 + 2 * k / len(idx)
        _draw_bodies(ax, sc, Q[i], k, last, g, z)
        alpha = 0.35 + 0.65 * k / last if last else 1.0
        ax.plot(J[:, 0], J[:, 1], color=DEM_COLOR, alpha=alpha, lw=1.2, marker="o", ms=2.5,
                zorder=z + 0.5,
                label="its DEM" if k == last else None, gid=f"dem-pose-{k}")
    return _path_title(ax, view)


def _draw_bodies(ax: Axes, sc: Scenario, q: np.ndarray, k: int, last: int, g: float,
                 z: float) -> None:
    """The bodies at pose ``k`` of ``last + 1`` (grey ``g``, z-order ``z``; gid
    ``sm-pose-<k>-<body>``), the last one labelled and less transparent."""
    for b, poly in enumerate(body_polygons(sc.model, sc.dem, q)):
        ax.add_patch(Polygon(poly, closed=True, facecolor=(g, g, g, 0.2 if k == last else 0.04),
                             edgecolor=(g, g, g), lw=0.9, zorder=z,
                             label="space manipulator (darker towards the goal)"
                             if k == last and b == 0 else None, gid=f"sm-pose-{k}-{b}"))


def _plot_tree_path(ax: Axes, sc: Scenario, Q: np.ndarray, idx: np.ndarray) -> None:
    """plot_path of a tree: each leaf's end-effector trace (gid ``ee-trace-<leaf>``), the
    bodies at the chosen instants and each arm's skeleton (gid ``arm-pose-<k>-<leaf>``:
    base CoM, joints, end-effector; a tree's DEM is no polyline)."""
    for j, (leaf, ee) in enumerate(leaf_traces(sc, Q)):
        ax.plot(ee[:, 0], ee[:, 1], color=EE_TRACE_COLOR, lw=1.6, zorder=20,
                ls="-" if j == 0 else "--", label=f"end-effector trace ({leaf})",
                gid=f"ee-trace-{leaf}")
    last = len(idx) - 1
    arms = arm_polylines(sc, Q[idx])
    for k, i in enumerate(idx):
        g = pose_grey(k, len(idx))
        z = 7 + 2 * k / len(idx)
        _draw_bodies(ax, sc, Q[i], k, last, g, z)
        alpha = 0.35 + 0.65 * k / last if last else 1.0
        for j, (leaf, pts) in enumerate(arms):
            ax.plot(pts[k, :, 0], pts[k, :, 1], color=DEM_COLOR, alpha=alpha, lw=1.2,
                    marker="o", ms=2.5, zorder=z + 0.5, gid=f"arm-pose-{k}-{leaf}",
                    label="the arms' joints" if k == last and j == 0 else None)


def _path_title(ax: Axes, view: Rollout) -> Axes:
    """plot_path's legend (below the axes: the arm sweeps most of the picture), title."""
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=7,
              frameon=False)
    checks = view.checks
    parts = [f"{view.duration:.1f} s", f"{len(view.plan.steps)} controls"]
    if "goal_error_m" in checks:
        parts.append(f"goal error {1000 * float(checks['goal_error_m']):.1f} mm")
    if (checks.get("min_clearance_m") is not None
            and math.isfinite(float(checks["min_clearance_m"]))):
        parts.append(f"clearance {100 * float(checks['min_clearance_m']):.1f} cm")
    _finish(ax, f"Path, {_label(view)} ({view.label})\n" + ", ".join(parts))
    return ax


def _wrapped_near(target: float, value: float) -> float:
    """``target`` [rad] shifted by the multiple of 2 pi that brings it nearest ``value``."""
    return target + 2 * math.pi * round((value - target) / (2 * math.pi))


def _plot_base(a: Axes, view: Rollout) -> None:
    """Base attitude theta_1 [rad]; the goal's band base_attitude +- attitude_tolerance
    (gid ``attitude-band``, at the 2 pi turn nearest the final attitude) when asked."""
    t, X = view.times, view.states
    dth = X[-1, 0] - X[0, 0]
    a.plot(t, X[:, 0], color=OKABE_ITO["blue"], lw=1.2, gid="base-attitude",
           label=rf"$\theta_1$, change {dth:+.3f} rad ({math.degrees(dth):+.1f}°)")
    goal = view.scenario.goal
    if goal.base_attitude is not None:
        from ffplanner.plans.checks import goal_report

        err = goal_report(view.scenario, X[-1]).attitude_error
        c = _wrapped_near(goal.base_attitude, float(X[-1, 0]))
        tol = float(goal.attitude_tolerance)
        a.axhspan(c - tol, c + tol, color=BAND_COLOR, alpha=0.25, lw=0, gid="attitude-band",
                  label=f"goal {goal.base_attitude:g} ± {tol:g} rad (final error {err:.2g} "
                  f"{'≤' if err <= tol else '>'} {tol:g})")
    band = view.scenario.path_attitude
    if band is not None:  # path: {base_attitude: [lo, hi]}, kept over the whole motion
        lo, hi = band
        a.axhspan(lo, hi, color=OKABE_ITO["bluish green"], alpha=0.15, lw=0, gid="path-band",
                  label=f"path constraint [{lo:g}, {hi:g}] rad (motion in "
                  f"[{X[:, 0].min():.3f}, {X[:, 0].max():.3f}])")
    a.set_ylabel("base attitude [rad]")
    a.legend(loc="best", fontsize=7)


def _plot_rates(a: Axes, view: Rollout) -> None:
    """The DEM rates [rad/s]; with a rest goal, the band +-max_rate (gid ``rate-limit``) and
    an inset (gid ``rate-inset``) zoomed on the end of the motion, where the band applies."""
    t, X = view.times, view.states
    n1 = view.model.n_bodies
    dq = X[:, n1:2 * n1]
    names = [r"$\dot\theta_1$ (base)"] + [rf"$\dot\theta_{j + 1}$" for j in range(1, n1)]
    for j in range(n1):
        a.plot(t, dq[:, j], lw=1.1, ls="--" if j == 0 else "-", label=names[j],
               gid=f"dq-{j}")
    r = view.scenario.goal.max_rate
    final = float(np.abs(dq[-1]).max())
    if r is not None:
        ok = "≤" if final <= r else ">"
        a.axhspan(-r, r, color=BAND_COLOR, alpha=0.3, lw=0, gid="rate-limit",
                  label=f"goal: |rate| ≤ {r:g} rad/s (final {final:.2g} {ok} {r:g})")
        if view.duration > 0:
            ins = a.inset_axes((0.70, 0.50, 0.28, 0.44))
            ins.set_gid("rate-inset")
            t0 = max(0.0, view.duration - max(RATE_INSET_S, 0.1 * view.duration))
            sel = t >= t0
            ins.axhspan(-r, r, color=BAND_COLOR, alpha=0.3, lw=0)
            for j in range(n1):
                ins.plot(t[sel], dq[sel, j], lw=1.0, ls="--" if j == 0 else "-")
            ins.set_xlim(t0, view.duration)
            ins.set_ylim(-3 * r, 3 * r)
            ins.tick_params(labelsize=6)
            ins.set_title(f"last {view.duration - t0:.2g} s", fontsize=6, pad=2)
    a.set_ylabel("joint rate [rad/s]")
    a.legend(loc="lower left", fontsize=7, ncol=n1 + 1)


def _plot_torques(a: Axes, view: Rollout) -> None:
    """The actuated torques [N m], a step plot of the controls, with the limits dotted."""
    limits = [b.torque_limit for b in view.model.bodies[1:]]
    pf = view.plan
    if len(pf.steps):
        edges = np.concatenate([[0.0], np.cumsum(pf.steps)]) * view.dt
        for j in range(pf.taus.shape[1]):
            a.stairs(pf.taus[:, j], edges, lw=1.2, label=rf"$\tau_{j + 2}$",
                     gid=f"tau-{j + 2}", baseline=None)
    for i, lim in enumerate(sorted({lim for lim in limits if lim is not None})):
        for sign in (-1, 1):
            a.axhline(sign * lim, color="0.4", ls=":", lw=0.9,
                      label="torque limit" if i == 0 and sign > 0 else None)
    a.set_ylabel("torque [N m]")
    a.legend(loc="best", fontsize=7, ncol=len(limits) + 1)


def plot_time_series(plan: PlanLike, fig: Figure | None = None) -> Figure:
    """Joint angles, base attitude, joint rates, torques and angular momentum over time [s].

    Five panels sharing the time axis, from the re-simulated states: (1) the relative
    joint angles, base attitude first [rad]; (2) the base attitude theta_1 [rad], with the
    goal's attitude band when it asks for one; (3) the rates [rad/s], with the goal's rest
    band +-max_rate and a zoom on the end when it asks for rest; (4) the actuated torques,
    a step plot of the controls [N m], with the limits dotted; (5) the DEM angular momentum
    about the origin [kg m^2/s] (gid ``angular-momentum``), which is conserved.  The title
    names the scenario and the seed.
    """
    if fig is None:
        fig = Figure(figsize=(8.0, 11.0), dpi=DPI)
        FigureCanvasAgg(fig)
    view = as_rollout(plan)
    sc = view.scenario
    n1 = sc.model.n_bodies
    t, X = view.times, view.states
    axes = fig.subplots(5, 1, sharex=True)
    a_q, a_base, a_rate, a_tau, a_h = axes

    for j in range(n1):
        name = r"$\theta_1$ (base)" if j == 0 else rf"$\theta_{j + 1}$"
        a_q.plot(t, X[:, j], lw=1.2, ls="--" if j == 0 else "-", label=name, gid=f"q-{j}")
    a_q.set_ylabel("joint angle [rad]")
    a_q.legend(loc="best", fontsize=7, ncol=n1)
    _plot_base(a_base, view)
    _plot_rates(a_rate, view)
    _plot_torques(a_tau, view)

    h = dem_angular_momentum(sc.dem, X)
    h0 = float(h[0])
    drift = float(np.abs(h - h0).max())
    a_h.plot(t, h, color=OKABE_ITO["reddish purple"], lw=1.2, gid="angular-momentum",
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
    fig.suptitle(f"{_label(view)} ({view.label}): time series ({view.integrator}, "
                 f"dt = {view.dt:g} s)", fontsize=10)
    fig.align_ylabels(axes)
    fig.tight_layout()
    return fig


def _momentum_scale(dem: DEMParameters, X: np.ndarray) -> float:
    """Typical size [kg m^2/s] of the links' own momentum terms (max over time of I_i |w_i|
    summed, plus m_i |c_i| |v_i|); a scale for the conserved total."""
    if isinstance(dem, TreeDEM):
        return tree_momentum_scale(dem, X)
    n1 = dem.n_joints
    w = np.abs(np.cumsum(X[:, n1:], axis=-1))
    return float((w * (dem.inertia + dem.mass * (np.cumsum(dem.W) ** 2))).sum(axis=-1).max())


# ----------------------------------------------------------------------------- files


def save_png(fig: Figure, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:  # whole or not at all
        fig.savefig(tmp, dpi=DPI)
    log.info("wrote %s", path)
    return path


def plan_figure(plan: PlanLike, path: str | Path) -> Path:
    """One PNG with the trees (Fig. 6/7, left) and the path (Fig. 8, right)."""
    view = as_rollout(plan)
    fig = Figure(figsize=(12.0, 6.0), dpi=DPI)
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    plot_trees(view, ax=left)
    plot_path(view, ax=right)
    fig.suptitle(f"{_label(view)}: {view.label}", fontsize=11)
    fig.tight_layout()
    return save_png(fig, Path(path))
