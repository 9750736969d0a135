"""The figure files of one plan: ``trees.png``, ``path.png``, ``timeseries.png`` and, for a
refined plan, ``refine.png`` (``ffplanner plot``)."""

from __future__ import annotations

from pathlib import Path

from ffplanner.plans.plan import PlanLike, as_rollout
from ffplanner.viz.figures import plot_path, plot_time_series, plot_trees, save_png
from ffplanner.viz.refine_figure import refinement_png

__all__ = ["save_figures"]


def save_figures(plan: PlanLike, out_dir: str | Path) -> list[Path]:
    """Write ``trees.png``, ``path.png`` and ``timeseries.png`` into ``out_dir``
    (one re-simulation for the three), and ``refine.png`` for a refined plan."""
    view = as_rollout(plan)
    out = Path(out_dir)
    files = []
    ax = plot_trees(view)
    ax.figure.tight_layout()
    files.append(save_png(ax.figure, out / "trees.png"))
    ax = plot_path(view)
    ax.figure.tight_layout()
    files.append(save_png(ax.figure, out / "path.png"))
    files.append(save_png(plot_time_series(view), out / "timeseries.png"))
    if view.stats.get("refine"):  # a refined plan: torques and joint paths before and after
        files += refinement_png(plan, view, out / "refine.png", save_png)
    return files
