"""``ffplanner workspace``: the workspaces, the attitude range at the goal and the
curvature map of a scenario's arm (docs/workspace.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ffplanner.errors import output_file


def _cmd_workspace(args: argparse.Namespace) -> int:
    from ffplanner.model.loading import read_text
    from ffplanner.plans.plan import as_rollout
    from ffplanner.problem.scenario import load_scenario
    from ffplanner.viz.workspace import attitude_range, workspace_figure, workspace_maps

    out = output_file(args.out, "--out")
    sc = load_scenario(args.scenario)
    maps = workspace_maps(sc)
    states = times = None
    if args.plan:
        if Path(args.plan).is_file():
            read_text(Path(args.plan))  # a binary file: one-line error
        view = as_rollout(args.plan)
        states, times = view.states, view.times
    workspace_figure(sc, maps, states, times).savefig(out, dpi=110)
    r = maps.radii[1] - maps.radii[0]
    pi = maps.radii[maps.path_independent]
    print(f"path-independent workspace: {pi.min() - r / 2:.3f}..{pi.max() + r / 2:.3f} m"
          if pi.size else "path-independent workspace: empty")
    if sc.goal.end_effector is not None:
        th = attitude_range(maps, sc.goal.end_effector)
        print(f"goal {sc.goal.end_effector}: base attitudes {th.size} of {maps.angles.size} "
              f"bins reach it" + (f" ({th.min():.2f}..{th.max():.2f} rad)" if th.size else ""))
    print(out)
    return 0


def add_workspace_command(sub, scenarios: str) -> None:
    """The ``workspace`` subcommand."""
    ws = sub.add_parser("workspace", help="path-independent / path-dependent workspaces, the "
                        "attitude range at the goal and the curvature map (docs/workspace.md)")
    ws.add_argument("scenario", nargs="?", default=None,
                    help=f"scenario YAML or built-in name ({scenarios}; default paper_task)")
    ws.add_argument("--out", default="workspace.png", help="the figure (PNG)")
    ws.add_argument("--plan", help="a plan file: its joint path over the curvature map and "
                    "its base attitude over time")
    ws.set_defaults(func=_cmd_workspace)
