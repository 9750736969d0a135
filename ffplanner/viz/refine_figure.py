"""The before / after figure of a refined plan (``ffplanner plot`` draws it as refine.png).

Four panels, from the plan dict alone (both motions are re-simulated from their controls,
:func:`ffplanner.plans.plan.as_rollout`): the actuated torques over time [N m] with the
limits; the joint angles over time [rad]; the end-effector paths in the inertial frame [m]
with the obstacles and the goal region; the joint-space paths (theta_2, theta_3, ...).
The plan before refinement is thin and light, the refined one bold.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from ffplanner.core.kinematics import end_effector
from ffplanner.plans.plan import as_rollout
from ffplanner.trajopt.plans import original_plan, refined_plan
from ffplanner.viz.figures import DPI, goal_region

__all__ = ["refinement_figure", "refinement_png"]

BEFORE = dict(lw=0.9, alpha=0.55)
AFTER = dict(lw=1.8)
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def _stairs(ax, plan: Mapping[str, Any], style: dict, which: str) -> None:
    controls = plan.get("controls") or []
    if not controls:
        return
    edges = np.concatenate([[0.0], np.cumsum([int(c["steps"]) for c in controls])])
    edges = edges * float(plan["dt"])
    taus = np.array([np.asarray(c["tau"], dtype=float) for c in controls])
    for j in range(taus.shape[1]):
        ax.stairs(taus[:, j], edges, color=COLORS[(j + 1) % len(COLORS)], baseline=None,
                  label=rf"$\tau_{j + 2}$ {which}", gid=f"tau-{which}-{j + 2}", **style)


def refinement_figure(plan: Mapping[str, Any], fig: Figure | None = None) -> Figure:
    """The torques and the joint paths before and after refinement, in one figure."""
    if fig is None:
        fig = Figure(figsize=(12.0, 9.0), dpi=DPI)
        FigureCanvasAgg(fig)
    before = original_plan(plan)
    view0, view1 = as_rollout(before), as_rollout(plan)
    sc = view1.scenario
    n1 = sc.model.n_bodies
    t0, X0 = view0.times, view0.states
    t1, X1 = view1.times, view1.states
    (a_tau, a_q), (a_ee, a_js) = fig.subplots(2, 2)

    _stairs(a_tau, before, BEFORE, "before")
    _stairs(a_tau, plan, AFTER, "after")
    for lim in sorted({b.torque_limit for b in sc.model.bodies[1:] if b.torque_limit}):
        for sign in (-1, 1):
            a_tau.axhline(sign * lim, color="0.4", ls=":", lw=0.9)
    a_tau.set_xlabel("time [s]")
    a_tau.set_ylabel("torque [N m]")
    a_tau.set_title("actuated torques (dotted: limits)", fontsize=10)

    for j in range(n1):
        name = r"$\theta_1$ (base)" if j == 0 else rf"$\theta_{j + 1}$"
        color = COLORS[j % len(COLORS)]
        a_q.plot(t0, X0[:, j], color=color, label=f"{name} before", gid=f"q-before-{j}",
                 **BEFORE)
        a_q.plot(t1, X1[:, j], color=color, label=f"{name} after", gid=f"q-after-{j}",
                 **AFTER)
    a_q.set_xlabel("time [s]")
    a_q.set_ylabel("joint angle [rad]")
    a_q.set_title("joint angles", fontsize=10)

    for i, o in enumerate(sc.obstacle_polygons):
        a_ee.add_patch(Polygon(np.asarray(o), closed=True, color="black", zorder=3,
                               label="obstacle" if i == 0 else None))
    centre, radius = goal_region(sc)
    a_ee.add_patch(Circle(tuple(centre), radius, color="green", alpha=0.3, label="goal"))
    for X, style, which in ((X0, BEFORE, "before"), (X1, AFTER, "after")):
        ee = end_effector(sc.dem, X[:, :n1])
        a_ee.plot(ee[:, 0], ee[:, 1], color="0.45" if which == "before" else "tab:orange",
                  label=f"end-effector {which}", gid=f"ee-{which}", **style)
    a_ee.set_aspect("equal", adjustable="datalim")
    a_ee.set_xlabel("x [m]")
    a_ee.set_ylabel("y [m]")
    a_ee.set_title("end-effector paths (inertial frame)", fontsize=10)

    if n1 >= 3:
        lo, hi = sc.model.joint_lower, sc.model.joint_upper
        a_js.add_patch(Polygon([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]],
                                [lo[0], hi[1]]], fill=False, ls=":", color="0.4",
                               label="joint limits"))
        for X, style, which in ((X0, BEFORE, "before"), (X1, AFTER, "after")):
            a_js.plot(X[:, 1], X[:, 2], color="0.45" if which == "before" else "tab:orange",
                      label=which, gid=f"joints-{which}", **style)
        a_js.set_xlabel(r"$\theta_2$ [rad]")
        a_js.set_ylabel(r"$\theta_3$ [rad]")
    a_js.set_title("joint-space path", fontsize=10)
    for a in (a_tau, a_q, a_ee, a_js):
        a.grid(True, lw=0.3, alpha=0.5)
        a.legend(loc="best", fontsize=7, ncol=2)
    st = (plan.get("stats") or {}).get("refine") or {}
    if st:
        share = st["effort_after"] / st["effort_before"] if st["effort_before"] else float("nan")
        fig.suptitle(
            f"Refinement ({st.get('objective', '?')}): effort x {share:.2f}, largest torque "
            f"jump {st['max_torque_jump_before']:.3g} -> {st['max_torque_jump_after']:.3g} "
            f"N m, duration {st['duration_before']:.2f} -> {st['duration_after']:.2f} s",
            fontsize=11)
    fig.tight_layout()
    return fig


def refinement_png(plan: Any, view: Any, path: Path,
                   save: Callable[[Figure, Path], Path]) -> list[Path]:
    """``ffplanner plot``'s hook: ``[path]`` with the figure of a refined plan saved by
    ``save``, or ``[]`` when the plan (or its file, ``view.source``) has no
    ``refined_from``."""
    data = refined_plan(plan, getattr(view, "source", None))
    return [] if data is None else [save(refinement_figure(data), path)]
