"""``ffplanner export``: a plan's re-simulated time series as a CSV file.

One row per integration step of the forward re-simulation (:func:`ffplanner.rollout.plan_view`),
the start included: time ``t`` [s], the DEM state (relative joint angles ``theta_1`` (the
base attitude) .. ``theta_{n+1}`` [rad] and their rates [rad/s]) and the actuated torques
``tau_2`` .. ``tau_{n+1}`` [N m] held from ``t`` to ``t + dt``.  On the last row (the end of
the motion) the controls are over: its torques are 0.  The header row names each column
with its unit; numbers are written with 17 significant digits (they read back exactly).
"""

from __future__ import annotations

import argparse
import io
import logging
import os
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:  # the command line imports this module: keep it light
    import numpy as np

    from .rollout import PlanLike, PlanView

__all__ = ["csv_columns", "time_series", "write_csv", "cli_export", "add_export_command"]

log = logging.getLogger(__name__)


def csv_columns(n_bodies: int) -> list[str]:
    """The header: ``t [s]``, ``theta_i [rad]``, ``dtheta_i [rad/s]``, ``tau_j [N m]``."""
    return (["t [s]"] + [f"theta_{i} [rad]" for i in range(1, n_bodies + 1)]
            + [f"dtheta_{i} [rad/s]" for i in range(1, n_bodies + 1)]
            + [f"tau_{j} [N m]" for j in range(2, n_bodies + 1)])


def time_series(view: PlanView) -> np.ndarray:
    """(N+1, 1 + 2(n+1) + n): the rows of the CSV file (see the module docstring)."""
    import numpy as np

    n = view.model.n_bodies - 1
    tau = np.zeros((len(view.times), n))
    tau[:-1] = view.step_torques()
    return np.column_stack([view.times, view.states, tau])


def write_csv(plan: PlanLike, path: str | os.PathLike) -> Path:
    """Write the plan's time series (:func:`time_series`) as CSV; returns the path."""
    import numpy as np

    from .rollout import plan_view

    view = plan_view(plan)
    out = Path(path)
    buf = io.StringIO()
    np.savetxt(buf, time_series(view), delimiter=",", fmt="%.17g",
               header=",".join(csv_columns(view.model.n_bodies)), comments="")
    try:
        out.write_text(buf.getvalue(), encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot write file ({exc.strerror})", source=str(out)) from None
    log.info("wrote %s (%d rows)", out, len(view.times))
    return out


def cli_export(args: argparse.Namespace) -> int:
    """``ffplanner export PLAN --csv FILE``; returns 0 (bad input: InputError, nothing
    written)."""
    from .cli import _writable

    out = _writable(args.csv, "--csv")
    write_csv(args.plan, out)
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
    e.set_defaults(func=cli_export)
    return e
