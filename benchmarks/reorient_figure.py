"""The reorientation figure of docs/workspace.md: a plan whose base is turned by joint loops.

    python benchmarks/reorient_figure.py [--attitude -1.0] [--seed 0] [--grid 161]
        [--out docs/reorient.png]

Plans the paper task with a final base attitude a direct swing does not give
(``--attitude`` [rad], tolerance 0.05 rad; the default options, ``--seed``), checks that
the plan is solved and used the reorientation (loops), and draws it with
:func:`ffplanner.viz.workspace.workspace_figure`: the workspaces, the attitude range at the
goal, the plan's joint path over the curvature map and its base attitude over time.
``--grid`` is the curvature map's grid (the tests run it small).  Prints the plan's
motion duration, loop turns and final attitude; exit 1 if the plan is not a reorienting
solved plan.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ffplanner.planners.rrt import plan
from ffplanner.plans.plan import as_rollout
from ffplanner.problem.scenario import load_scenario, scenario_from_dict
from ffplanner.viz.workspace import workspace_figure, workspace_maps


def reorienting_scenario(attitude: float):
    """The paper task asking for final base attitude ``attitude`` [rad] (tol. 0.05 rad)."""
    d = load_scenario("paper_task").to_dict()
    d["goal"] = {**d["goal"], "base_attitude": float(attitude), "attitude_tolerance": 0.05}
    return scenario_from_dict(d)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--attitude", type=float, default=-1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--grid", type=int, default=161)
    ap.add_argument("--out", type=Path, default=Path("docs/reorient.png"))
    args = ap.parse_args(argv)
    sc = reorienting_scenario(args.attitude)
    result = plan(sc, seed=args.seed)
    turns = result.stats.get("reorient_turns", 0)
    if not result.solved or not result.stats.get("reorient_successes"):
        print(f"not a reorienting plan: {result.status}, {result.message}", file=sys.stderr)
        return 1
    view = as_rollout(result)
    fig = workspace_figure(sc, workspace_maps(sc, grid=args.grid), view.states, view.times)
    fig.savefig(args.out, dpi=90)
    print(f"solved: motion {result.duration:.1f} s, {turns} loop turns, final base attitude "
          f"{view.states[-1, 0]:.3f} rad (asked {args.attitude:g}); {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
