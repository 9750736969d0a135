"""The funnel: every trial's end-effector path, per controller, around the plan's.

Paths are drawn in the plan's (world) frame [m]: the obstacles and the goal where the
plan has them, each trial's end-effector shifted back from its robot's own inertial frame
(:meth:`ffplanner.tracking.simulate.Trial.end_effector_world`).  The top row shows the whole
motion, the bottom row the goal region, with each trial's final point (green: the trial
succeeded, red: it failed).  Plain Agg figures (no pyplot state).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ffplanner.core.kinematics import end_effector
from ffplanner.output import atomic_path
from ffplanner.tracking.reference import Reference
from ffplanner.tracking.trials import Outcome
from ffplanner.viz.figures import GOAL_COLOR, _draw_scene, _finish, goal_region

__all__ = ["funnel_figure"]

TRACE_COLOR = "#0072B2"  # Okabe-Ito blue
OK_COLOR = "#009E73"
FAIL_COLOR = "#D55E00"


def funnel_figure(reference: Reference, outcomes: Mapping[str, Sequence[Outcome]],
                  title: str = "", path: str | Path | None = None, zoom: float = 0.03
                  ) -> Figure:
    """One column per controller: the end-effector funnel (top) and the goal region
    (bottom, +-``zoom`` m around the goal).  Written to ``path`` (PNG) if given."""
    sc = reference.scenario
    n1 = sc.model.n_bodies
    plan_ee = end_effector(sc.dem, reference.x[: reference.plan_steps + 1, :n1])
    centre, radius = goal_region(sc)
    cols = len(outcomes)
    fig = Figure(figsize=(4.2 * cols, 8.4), dpi=120)
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, cols, squeeze=False)
    for c, (name, rows) in enumerate(outcomes.items()):
        ok = sum(o.success for o in rows)
        for r, ax in enumerate(axes[:, c]):
            _draw_scene(ax, sc)
            for o in rows:
                ax.plot(o.trace[:, 0], o.trace[:, 1], color=TRACE_COLOR, lw=0.6, alpha=0.35,
                        zorder=5)
            ax.plot(plan_ee[:, 0], plan_ee[:, 1], color="black", lw=1.0, ls="--", zorder=6,
                    label="plan (nominal robot)")
            if r == 1:
                for o in rows:
                    ax.plot(*o.trace[-1], marker="o", ms=3, ls="none", zorder=7,
                            color=OK_COLOR if o.success else FAIL_COLOR)
                ax.add_patch(Circle(tuple(centre), radius, fill=False, edgecolor=GOAL_COLOR,
                                    lw=1.2, zorder=8))
                ax.set_xlim(centre[0] - zoom, centre[0] + zoom)
                ax.set_ylim(centre[1] - zoom, centre[1] + zoom)
                ax.set_aspect("equal")
                ax.set_title(f"{name}: goal region, {ok}/{len(rows)} succeed", fontsize=9)
                ax.set_xlabel("x [m]")
                ax.set_ylabel("y [m]")
                ax.grid(True, lw=0.3, alpha=0.5)
            else:
                _finish(ax, f"{name}: {len(rows)} end-effector paths")
                ax.legend(loc="lower left", fontsize=7, framealpha=0.85)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    if path is not None:
        with atomic_path(path) as tmp:  # whole or not at all
            fig.savefig(tmp)
    return fig

