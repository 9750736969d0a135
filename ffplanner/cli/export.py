"""``ffplanner export PLAN --csv FILE``: a plan's time series as CSV
(:mod:`ffplanner.viz.export`)."""

from __future__ import annotations

import argparse

from ffplanner.cli.verdicts import add_force_option
from ffplanner.errors import output_file
from ffplanner.viz.export import write_csv

__all__ = ["cli_export", "add_export_command"]


def cli_export(args: argparse.Namespace) -> int:
    """``ffplanner export PLAN --csv FILE``; returns 0, or 1 for an invalid plan (without
    ``--force``; nothing written); bad input: InputError, nothing written."""
    from ffplanner.cli.verdicts import refuse_invalid
    from ffplanner.plans.plan import Plan

    out = output_file(args.csv, "--csv")
    plan = Plan.load(args.plan)
    if refuse_invalid(plan, getattr(args, "force", False), "export"):
        return 1
    write_csv(plan, out)
    print(out)
    return 0


def add_export_command(subparsers) -> argparse.ArgumentParser:
    """Add the ``export`` subcommand (calling :func:`cli_export`) to an argparse subparsers."""
    e = subparsers.add_parser(
        "export", help="write a plan's torque and state time series (CSV)",
        description="One row per integration step: t [s], theta_i [rad], dtheta_i [rad/s], "
        "tau_j [N m] (the torque held from t to t + dt; 0 on the last row).")
    e.add_argument("plan", help="plan JSON written by `ffplanner plan --out`")
    e.add_argument("--csv", required=True, metavar="FILE", help="the CSV file to write")
    add_force_option(e, "export")
    e.set_defaults(func=cli_export)
    return e
