"""A plan's re-simulated time series as a CSV file.

One row per integration step of the forward re-simulation
(:func:`ffplanner.plans.plan.as_rollout`),
the start included: time ``t`` [s], the DEM state (relative joint angles ``theta_1`` (the
base attitude) .. ``theta_{n+1}`` [rad] and their rates [rad/s]) and the actuated torques
``tau_2`` .. ``tau_{n+1}`` [N m] held from ``t`` to ``t + dt``.  On the last row (the end of
the motion) the controls are over: its torques are 0.  The header row names each column
with its unit; numbers are written as the shortest decimal that reads back exactly
(Python's ``repr``: ``0.6``, not ``0.59999999999999998``).
"""

from __future__ import annotations

import io
import logging
import os
from pathlib import Path
from typing import TYPE_CHECKING

from ffplanner.errors import InputError
from ffplanner.output import write_text

if TYPE_CHECKING:  # keep the import light (the command line loads this module)
    import numpy as np

    from ffplanner.plans.plan import PlanLike, Rollout

__all__ = ["csv_columns", "time_series", "write_csv"]

log = logging.getLogger(__name__)


def csv_columns(n_bodies: int) -> list[str]:
    """The header: ``t [s]``, ``theta_i [rad]``, ``dtheta_i [rad/s]``, ``tau_j [N m]``."""
    return (["t [s]"] + [f"theta_{i} [rad]" for i in range(1, n_bodies + 1)]
            + [f"dtheta_{i} [rad/s]" for i in range(1, n_bodies + 1)]
            + [f"tau_{j} [N m]" for j in range(2, n_bodies + 1)])


def time_series(view: Rollout) -> np.ndarray:
    """(N+1, 1 + 2(n+1) + n): the rows of the CSV file (see the module docstring)."""
    import numpy as np

    n = view.model.n_bodies - 1
    tau = np.zeros((len(view.times), n))
    tau[:-1] = view.step_torques()
    return np.column_stack([view.times, view.states, tau])


def write_csv(plan: PlanLike, path: str | os.PathLike) -> Path:
    """Write the plan's time series (:func:`time_series`) as CSV; returns the path."""
    from ffplanner.plans.plan import as_rollout

    view = as_rollout(plan)
    out = Path(path)
    buf = io.StringIO()
    buf.write(",".join(csv_columns(view.model.n_bodies)) + "\n")
    for row in time_series(view).tolist():  # Python floats: repr is the shortest exact
        buf.write(",".join(map(repr, row)) + "\n")
    try:
        write_text(out, buf.getvalue())  # whole or not at all
    except OSError as exc:
        raise InputError(f"cannot write file ({exc.strerror})", source=str(out)) from None
    log.info("wrote %s (%d rows)", out, len(view.times))
    return out
