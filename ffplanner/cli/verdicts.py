"""Readers of plan files never overstate: the plan is verified again before it is shown
or used (``view``, ``plot``, ``export``, ``track``, ``refine``).

A plan that says ``solved`` and fails a check (:meth:`ffplanner.plans.plan.Plan.verify`) is
``INVALID: <what failed>``: the displays (``view``, ``plot``) still draw it, titled so, print
the line on stderr and exit 1; the users of a plan (``export``, ``track``, ``refine``) print
it, write nothing and exit 1, unless ``--force`` (then they go on, after the same line).
"""

from __future__ import annotations

import argparse
import sys

from ffplanner.plans.plan import Plan, Rollout

__all__ = ["invalid_line", "report_display", "refuse_invalid", "add_force_option"]


def invalid_line(source: str, label: str) -> str:
    """The one line a reader prints for an invalid plan."""
    return f"ffplanner: {source}: {label}"


def report_display(view: Rollout) -> int:
    """After a display of ``view``: 1 (and the INVALID line on stderr) for an invalid
    plan, else 0."""
    if view.invalid:
        sys.stderr.write(invalid_line(view.source, view.label) + "\n")
        return 1
    return 0


def refuse_invalid(plan: Plan, force: bool, what: str) -> bool:
    """True (the command stops: exit 1) when ``plan`` says solved and fails its
    verification and ``force`` is not set; the INVALID line goes to stderr either way."""
    if plan.status != "solved":
        return False  # the commands' own checks say what a failed plan cannot do
    verdict = plan.verify()
    if verdict.ok:
        return False
    line = invalid_line(plan.source, verdict.summary())
    if force:
        sys.stderr.write(f"{line} ({what} anyway: --force)\n")
        return False
    sys.stderr.write(f"{line}; nothing written (--force to {what} anyway)\n")
    return True


def add_force_option(parser: argparse.ArgumentParser, what: str) -> None:
    """``--force``: use a plan that fails its verification anyway."""
    parser.add_argument("--force", action="store_true",
                        help=f"{what} a plan that fails its verification (INVALID) anyway")
