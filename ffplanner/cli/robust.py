"""``ffplanner plan --robust E [--robust-trials N]``: the robustness check on the command line.

Registered on the ``plan`` parser by :func:`add_plan_robust_options`; imports nothing heavy
(the check itself, :mod:`ffplanner.tracking.robustness`, is imported when it runs).
"""

from __future__ import annotations

import argparse

from ffplanner.errors import InputError

__all__ = ["add_plan_robust_options", "check_robust_options", "robust_planned"]


def add_plan_robust_options(plan_parser: argparse.ArgumentParser) -> None:
    """``--robust E`` and ``--robust-trials N`` on ``ffplanner plan``."""
    plan_parser.add_argument(
        "--robust", type=float, metavar="E", default=None,
        help="after verification, fly the plan with the ddp controller on --robust-trials "
        "robots with mass and inertia error E (e.g. 0.1) and 0.01 rad start error; "
        "recorded in checks.robustness")
    plan_parser.add_argument("--robust-trials", dest="robust_trials", type=int, default=10,
                             metavar="N", help="executions of --robust (default 10)")


def check_robust_options(args: argparse.Namespace) -> None:
    """``--robust`` / ``--robust-trials`` checked before any search (InputError: exit 2)."""
    if getattr(args, "robust", None) is None:
        return
    from ffplanner.tracking.perturbation import check_levels

    try:
        check_levels(args.robust)
    except InputError as exc:
        raise InputError(str(exc), field="--robust") from None
    if args.robust_trials < 1:
        raise InputError(f"must be >= 1 (got {args.robust_trials})", field="--robust-trials")


def robust_planned(result, args: argparse.Namespace) -> None:
    """Record ``checks.robustness`` in the solved ``result`` and print one line."""
    from ffplanner.tracking.robustness import with_robustness

    r = with_robustness(result, args.robust, args.robust_trials).checks["robustness"]
    clear = ("" if r["min_clearance_m"] is None
             else f", smallest clearance {1000 * r['min_clearance_m']:.1f} mm")
    print(f"robustness: {r['succeeded']}/{r['trials']} {r['controller']} executions succeed "
          f"at {100 * r['model_error']:g} % mass and inertia error and "
          f"{r['state_error_rad']:g} rad start error, {r['collisions']} collide{clear} "
          f"({r['cpu_s']:.1f} s CPU)")
