"""``ffplanner refine PLAN.json --out REFINED.json`` and the ``plan --refine`` hook.

Exit status: 0 refined and certified; 1 no valid refinement (the input plan is written to
``--out`` unchanged and the reason printed); 2 bad input (one line, nothing written).
"""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import Any

from ffplanner.trajopt.inputs import OBJECTIVES

__all__ = ["add_refine_command", "add_plan_refine_options", "refine_planned", "summary"]

log = logging.getLogger("ffplanner")


def summary(result) -> str:
    """One line: what the refinement changed (from ``stats.refine``)."""
    st = result.stats["refine"]
    e0, e1 = st["effort_before"], st["effort_after"]
    share = f" ({100 * e1 / e0:.0f} %)" if e0 > 0 else ""
    cert = result.checks.get("certified_clearance_m")
    line = (f"refined ({st['objective']}): effort {e0:.4g} -> {e1:.4g} N^2 m^2 s{share}, "
            f"largest torque jump {st['max_torque_jump_before']:.3g} -> "
            f"{st['max_torque_jump_after']:.3g} N m, duration {st['duration_before']:.2f} -> "
            f"{st['duration_after']:.2f} s; {st['solves']} solves, {st['iterations']} "
            f"iterations, {st['time_s']:.2f} s")
    if cert is not None:
        line += f"; certified clearance {1000 * cert:.1f} mm"
    return line


def _options(args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if getattr(args, "step", None) is not None:
        out["step"] = args.step
    if getattr(args, "margin", None) is not None:
        out["margin"] = args.margin
    return out


def _cmd_refine(args: argparse.Namespace) -> int:
    from ffplanner.cli.verdicts import refuse_invalid
    from ffplanner.errors import InputError, output_file
    from ffplanner.output import write_bytes, write_text
    from ffplanner.plans.plan import Plan
    from ffplanner.trajopt import RefinementFailed, refine
    from ffplanner.trajopt.inputs import read_plan

    out = output_file(args.out, "--out")
    plan = Plan.load(args.plan)
    read_plan(plan, args.scenario)  # bad input (exit 2) before the verdict (exit 1)
    if refuse_invalid(plan, args.force, "refine"):
        return 1
    try:
        raw = Path(args.plan).read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read file ({exc.strerror})", source=args.plan) from None
    try:
        result = refine(plan, scenario=args.scenario, objective=args.objective,
                        duration=args.duration, **_options(args))
    except RefinementFailed as exc:
        write_bytes(out, raw)
        print(f"not refined: {exc.reason}; wrote the input plan unchanged to {out}")
        return 1
    write_text(out, result.to_json() + "\n")  # whole or not at all
    print(summary(result))
    log.info("wrote %s", out)
    return 0


def add_refine_command(subparsers) -> argparse.ArgumentParser:
    """Register ``ffplanner refine`` on the CLI's sub-parsers."""
    r = subparsers.add_parser(
        "refine", help="optimise a solved plan into a smooth, minimum-effort (or shortest) "
        "certified motion (Crocoddyl)")
    r.add_argument("plan", help="a solved plan file (ffplanner.plan/1)")
    r.add_argument("--out", required=True, help="write the refined plan here (on failure: "
                   "the input plan, unchanged)")
    r.add_argument("--objective", choices=OBJECTIVES, default="effort",
                   help="effort: least integral of squared torques at a fixed duration "
                   "(default); time: the shortest duration within the torque limits; "
                   "robust: least effort with the clearance costs asking for 1 cm more "
                   "(room for the tracking funnel)")
    r.add_argument("--duration", type=float, help="seconds of motion (effort) or the longest "
                   "duration tried (time); default: the plan's")
    r.add_argument("--scenario", help="refine for this scenario (same model and start; "
                   "default: the plan's own)")
    r.add_argument("--step", type=float, help="optimiser step [s] (default 0.1)")
    r.add_argument("--margin", type=float, help="clearance [m] the optimiser keeps beyond "
                   "the planner's (default 0.005)")
    r.add_argument("--force", action="store_true",
                   help="refine a plan that fails its verification (INVALID) anyway")
    r.set_defaults(func=_cmd_refine)
    return r


def add_plan_refine_options(plan_parser: argparse.ArgumentParser) -> None:
    """``ffplanner plan --refine [--refine-objective time]``."""
    plan_parser.add_argument("--refine", action="store_true",
                             help="refine the solved plan (ffplanner refine) before writing")
    plan_parser.add_argument("--refine-objective", dest="refine_objective",
                             choices=OBJECTIVES, default="effort",
                             help="objective of --refine (default effort)")


def refine_planned(result, scenario, args: argparse.Namespace):
    """``plan --refine``: the refined result, or the planned one (and exit status 1) when
    no valid refinement is found.  Returns ``(result, exit_status)``."""
    from ffplanner.trajopt import RefinementFailed, refine

    try:
        refined = refine(result, scenario=scenario, objective=args.refine_objective)
    except RefinementFailed as exc:
        print(f"not refined: {exc.reason}; writing the planned plan unchanged")
        return result, 1
    print(summary(refined))
    return refined, 0
