"""``ffplanner track``: a plan flown by controllers on perturbed robots, trial by trial.

Registered by :func:`add_track_command` from :func:`ffplanner.cli.build_parser`; this module
imports nothing heavy (the command's work is imported when it runs).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ffplanner.errors import InputError

__all__ = ["add_track_command"]

CONTROLLER_NAMES = ("open-loop", "pd", "ddp")


def add_track_command(subparsers) -> argparse.ArgumentParser:
    """Add the ``track`` sub-command to ``subparsers`` (of ``ffplanner``'s parser)."""
    t = subparsers.add_parser(
        "track", help="execute a plan with a controller on perturbed robots (seeded trials)")
    t.add_argument("plan", help="a solved plan file (ffplanner.plan/1)")
    t.add_argument("--model-error", dest="model_error", type=float, required=True,
                   metavar="E", help="every mass and inertia scaled by a factor from "
                   "U[1-E, 1+E] (e.g. 0.1)")
    t.add_argument("--state-error", dest="state_error", type=float, default=0.0,
                   metavar="RAD", help="start angles off by U[-RAD, RAD] each (default 0)")
    t.add_argument("--torque-noise", dest="torque_noise", type=float, default=0.0,
                   metavar="NM", help="Gaussian motor noise, std in N m, per controller tick")
    t.add_argument("--trials", type=int, required=True, help="trials (robots) per controller")
    t.add_argument("--controller", nargs="+", action="extend", choices=CONTROLLER_NAMES,
                   metavar="NAME", help="open-loop, pd, ddp (several: one table row each, "
                   "the same robots; default open-loop)")
    t.add_argument("--seed", type=int, default=0, help="seed of the robots (trial i: [seed, i])")
    t.add_argument("--settle", type=float, default=None, metavar="S",
                   help="seconds after the plan the controller holds the final pose before "
                   "the goal is judged (default 2; goals without max_rate: none)")
    t.add_argument("--period", type=float, default=0.01, metavar="S",
                   help="controller period [s] (default 0.01)")
    t.add_argument("--out-dir", dest="out_dir", required=True, metavar="DIR",
                   help="trial files DIR/trial_000.json ... (several controllers: "
                   "DIR/<controller>/trial_000.json ...)")
    t.add_argument("--json", action="store_true", help="print a JSON document of the stats")
    t.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    t.add_argument("--force", action="store_true",
                   help="track a plan that fails its verification (INVALID) anyway")
    t.set_defaults(func=_cmd_track)
    return t


def _check_args(args: argparse.Namespace) -> Path:
    """Every option checked before anything is read or written; returns the out dir."""
    from ffplanner.tracking.perturbation import check_levels

    if args.trials < 1:
        raise InputError(f"must be >= 1 (got {args.trials})", field="--trials")
    check_levels(args.model_error, args.state_error, args.torque_noise)
    if args.settle is not None and (not math.isfinite(args.settle) or args.settle < 0):
        raise InputError(f"must be finite and >= 0 (got {args.settle!r})", field="--settle")
    if not math.isfinite(args.period) or args.period <= 0:
        raise InputError(f"must be finite and > 0 (got {args.period!r})", field="--period")
    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise InputError("is not a directory", source=str(out), field="--out-dir")
    return out


def _cmd_track(args: argparse.Namespace) -> int:
    from ffplanner.cli.verdicts import refuse_invalid
    from ffplanner.plans.plan import Plan
    from ffplanner.tracking.reference import make_reference
    from ffplanner.tracking.trials import format_table, run_trials, summarize

    out = _check_args(args)
    plan = Plan.load(args.plan)
    if refuse_invalid(plan, args.force, "track"):
        return 1
    try:
        ref = make_reference(plan, settle=args.settle, period=args.period)
    except InputError as exc:  # name the plan file in every message
        if exc.source is None:
            raise InputError(str(exc), source=args.plan) from None
        raise
    controllers = list(dict.fromkeys(args.controller or ["open-loop"]))

    def progress(name: str, i: int, trial) -> None:
        if not args.quiet and (i + 1 == args.trials or (i + 1) % 10 == 0):
            sys.stderr.write(f"ffplanner: {name}: {i + 1}/{args.trials} trials\n")

    out.mkdir(parents=True, exist_ok=True)
    results = run_trials(ref, controllers, args.trials, args.model_error, args.state_error,
                         args.torque_noise, seed=args.seed, out_dir=out, source=args.plan,
                         progress=progress)
    summaries = {name: summarize(rows) for name, rows in results.items()}
    unit = "m" if ref.scenario.goal.end_effector is not None else "rad"
    if args.json:
        from ffplanner.output import dumps

        print(dumps({
            "plan": args.plan, "trials": args.trials, "model_error": args.model_error,
            "state_error_rad": args.state_error, "torque_noise_nm": args.torque_noise,
            "seed": args.seed, "settle_s": ref.settle, "period_s": ref.period,
            "dt_s": ref.dt, "plan_duration_s": ref.duration,
            "plan_torque_share": ref.plan_torque_share, "at_rest": ref.at_rest,
            "error_unit": unit, "out_dir": str(out), "controllers": summaries}, indent=2))
        return 0
    goal = "at rest" if ref.at_rest else "fly-through (position only, judged at the end)"
    print(f"{args.plan}: {args.trials} trials per controller, mass and inertia error "
          f"+-{100 * args.model_error:g} %, start error +-{args.state_error:g} rad, torque "
          f"noise {args.torque_noise:g} N m, seed {args.seed}; plan {ref.duration:.2f} s "
          f"(torques up to {100 * ref.plan_torque_share:.0f} % of the limits), goal {goal}, "
          f"settle {ref.settle:g} s, controller period {1000 * ref.period:g} ms")
    print(format_table(summaries, unit))
    print(f"trial files in {out}")
    return 0
