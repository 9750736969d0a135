"""The workspace of a free-floating arm, and where joint loops turn its base.

With zero angular momentum the end-effector's distance from the system CoM depends on
the joint angles only, its direction also on the base attitude, which the joints cannot
set directly (:mod:`ffplanner.core.momentum`).  For a distance r let ``S(r)`` be the set of
directions of the end-effector **in the base frame** (its inertial angle minus theta_1)
over the joint configurations within the limits and free of self-collision with that
reach.  Then

* the **path-independent workspace** is the set of radii where ``S(r)`` is the whole
  circle: a point there is reached whatever attitude earlier motions left the base in;
* the **path-dependent workspace** is where ``S(r)`` is a proper part of the circle: a
  point there is reached only with the base attitude in ``angle(p) - S(r)``, which the
  joint path has to produce (a direct swing, or loops that turn the base);
* the **attitude range at a goal point** p is that set ``angle(p) - S(|p|)``;
* the **curvature map** is ``F_12`` over the (q_2, q_3) plane
  (:func:`ffplanner.curvature.curvature_12`; other joints at 0): a loop run
  counter-clockwise there turns the base by the integral of F over its area.

Obstacles are not in these maps (they depend on where the base points); the planner's
validity checker handles them.  Lengths [m], angles [rad].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.collision.world import SATWorld
from ffplanner.core.curvature import curvature_12
from ffplanner.core.kinematics import end_effector
from ffplanner.problem.scenario import Scenario

__all__ = ["WorkspaceMaps", "workspace_maps", "attitude_range", "workspace_figure"]


@dataclass(frozen=True)
class WorkspaceMaps:
    """Sampled maps: ``radii`` (R,) bin centres [m], ``angles`` (A,) base-frame direction
    bin centres [rad], ``occupied`` (R, A) reachable directions per radius, ``q2``,
    ``q3`` (G,) joint grid [rad] and ``F`` (G, G) the curvature on it [rad/rad^2]."""

    radii: np.ndarray
    angles: np.ndarray
    occupied: np.ndarray
    q2: np.ndarray
    q3: np.ndarray
    F: np.ndarray

    @property
    def path_independent(self) -> np.ndarray:
        """Radii bins (R,) where every base-frame direction is reachable."""
        return self.occupied.all(axis=1)

    @property
    def reachable(self) -> np.ndarray:
        """Radii bins (R,) where some direction is reachable."""
        return self.occupied.any(axis=1)


def workspace_maps(scenario: Scenario, grid: int = 161, bins: tuple[int, int] = (60, 120),
                   rng: np.random.Generator | None = None) -> WorkspaceMaps:
    """The maps of the module docstring for ``scenario``'s arm: joint configurations on a
    ``grid``-per-axis grid (two joints; random samples, ``grid**2`` of them, for more)
    sorted into ``bins`` = (radius, direction) bins; the curvature on a grid**2 grid
    over (q_2, q_3)."""
    model, dem = scenario.model, scenario.dem
    n = model.n_actuated
    lo, hi = model.joint_lower, model.joint_upper
    if n == 2:
        g2, g3 = np.linspace(lo[0], hi[0], grid), np.linspace(lo[1], hi[1], grid)
        Qa = np.stack(np.meshgrid(g2, g3, indexing="ij"), -1).reshape(-1, 2)
    else:
        rng = np.random.default_rng(0) if rng is None else rng
        Qa = rng.uniform(lo, hi, (grid * grid, n))
    Q = np.column_stack([np.zeros(len(Qa)), Qa])
    ok = SATWorld(model, dem, []).valid(Q)
    ee = end_effector(dem, Q[ok])
    r = np.hypot(*ee.T)
    ang = np.arctan2(ee[:, 1], ee[:, 0])
    r_max = float(np.sum(dem.W))
    R, A = bins
    ri = np.clip((r / r_max * R).astype(int), 0, R - 1)
    ai = np.clip(((ang + np.pi) / (2 * np.pi) * A).astype(int), 0, A - 1)
    occ = np.zeros((R, A), bool)
    occ[ri, ai] = True
    q2 = np.linspace(lo[0], hi[0], grid // 2)
    q3 = np.linspace(lo[1], hi[1], grid // 2)
    P = np.zeros((len(q2), len(q3), n))
    P[..., 0], P[..., 1] = np.meshgrid(q2, q3, indexing="ij")
    return WorkspaceMaps(radii=(np.arange(R) + 0.5) * r_max / R,
                         angles=(np.arange(A) + 0.5) * 2 * np.pi / A - np.pi,
                         occupied=occ, q2=q2, q3=q3, F=curvature_12(dem, P))


def attitude_range(maps: WorkspaceMaps, point: np.ndarray) -> np.ndarray:
    """Base attitudes [rad, wrapped] (bin centres) with which ``point`` [m] is reachable:
    ``angle(point) - S(|point|)``; empty outside the workspace."""
    r = float(np.hypot(*point))
    dr = maps.radii[1] - maps.radii[0]
    i = int(r / dr)
    if i >= len(maps.radii):
        return np.empty(0)
    th = np.arctan2(point[1], point[0]) - maps.angles[maps.occupied[i]]
    return np.sort((th + np.pi) % (2 * np.pi) - np.pi)


def workspace_figure(scenario: Scenario, maps: WorkspaceMaps | None = None,
                     plan_states: np.ndarray | None = None, plan_times: np.ndarray | None = None):
    """A matplotlib Figure: the workspaces (base frame), the attitude range at the
    scenario's goal point, the curvature map (with a plan's joint path over it, if
    ``plan_states`` (K, 2(n+1)) are given) and, with ``plan_times`` [s], the base
    attitude of that plan over time."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    maps = workspace_maps(scenario) if maps is None else maps
    panels = 4 if plan_times is not None else 3
    fig = Figure(figsize=(5.2 * panels, 5.0))
    FigureCanvasAgg(fig)
    ax = fig.subplots(1, panels)
    # (1) workspaces in the base frame
    Rg, Ag = np.meshgrid(maps.radii, maps.angles, indexing="ij")
    pi_r = maps.path_independent[:, None] & maps.occupied
    pd = maps.occupied & ~pi_r
    for mask, colour, label in ((pi_r, "tab:green", "path-independent"),
                                (pd, "tab:orange", "path-dependent")):
        ax[0].scatter((Rg * np.cos(Ag))[mask], (Rg * np.sin(Ag))[mask], s=2, c=colour,
                      label=label)
    ax[0].set_aspect("equal")
    ax[0].set_title("end-effector workspace (base frame, x along the base)")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend(loc="upper right", markerscale=4)
    # (2) attitude range at the goal point
    g = scenario.goal
    if g.end_effector is not None:
        th = attitude_range(maps, g.end_effector)
        ax[1].scatter(th, np.ones_like(th), s=6, c="tab:blue")
        ax[1].set_title(f"base attitudes that reach the goal {np.round(g.end_effector, 3)}")
        if g.base_attitude is not None:
            ax[1].axvline(g.base_attitude, color="k", ls="--", label="asked")
            ax[1].legend()
    ax[1].set_xlim(-np.pi, np.pi)
    ax[1].set_yticks([])
    ax[1].set_xlabel("base attitude theta_1 [rad]")
    # (3) the curvature map
    lim = float(np.abs(maps.F).max())
    im = ax[2].pcolormesh(maps.q2, maps.q3, maps.F.T, cmap="RdBu_r", vmin=-lim, vmax=lim,
                          shading="auto")
    fig.colorbar(im, ax=ax[2], label="F_12 [rad/rad^2] (counter-clockwise loops)")
    ax[2].set_xlabel("q_2 [rad]")
    ax[2].set_ylabel("q_3 [rad]")
    ax[2].set_title("curvature of the momentum form")
    n1 = scenario.model.n_bodies
    if plan_states is not None:
        ax[2].plot(plan_states[:, 1], plan_states[:, 2], "k-", lw=0.8, label="plan")
        ax[2].plot(*plan_states[0, 1:3], "go", label="start")
        ax[2].plot(*plan_states[-1, 1:3], "r*", ms=10, label="end")
        ax[2].legend(loc="upper right")
    if plan_times is not None and plan_states is not None:
        ax[3].plot(plan_times, plan_states[:, 0], "k-")
        ax[3].plot(plan_times, plan_states[:, n1], "tab:gray", lw=0.8, label="rate [rad/s]")
        if g.base_attitude is not None:
            ax[3].axhline(g.base_attitude, color="k", ls="--", label="asked")
        ax[3].set_xlabel("t [s]")
        ax[3].set_ylabel("base attitude theta_1 [rad]")
        ax[3].set_title("base attitude over the plan")
        ax[3].legend()
    fig.tight_layout()
    return fig
