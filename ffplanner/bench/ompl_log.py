"""OMPL's benchmark log format for a campaign, so Planner Arena's tools can read it.

:func:`write_ompl_log` writes the trials of :func:`ffplanner.bench.campaign.run_campaign` as one
OMPL benchmark *experiment*: one planner block per planner (named ``ffplanner_<planner>``,
e.g. ``ffplanner_birrt``, ``ffplanner_ompl-RRT``) and one run per trial.  OMPL's
``ompl_benchmark_statistics`` script (installed by the ``ompl`` package) turns the log into
the SQLite database that Planner Arena (``plannerarena``) reads; the format is the one its
parser, ``ompl._benchmark_statistics.readBenchmarkLog``, reads.

The run properties (columns of the ``runs`` table, spaces become ``_``):

========================  =======  =================================================
property                  type     value
========================  =======  =================================================
``time``                  REAL     planning time [s] (``time_s``)
``solved``                BOOLEAN  1 when the status is ``solved``
``status``                ENUM     ``failed`` 0, ``solved`` 1, ``collided`` 2, ``missed`` 3
``approximate solution``  BOOLEAN  always 0: a trial is solved only by an exact solution
``solution length``       REAL     the motion's duration [s] (``motion_s``; what OMPL's
                                   ``PathControl::length`` is for control planners);
                                   empty when unsolved and for ``fixed-base`` (a
                                   geometric path, no controls)
``graph states``          INTEGER  tree nodes (``nodes``)
``nodes``                 INTEGER  tree nodes
``iterations``            INTEGER  iterations (propagations for the OMPL planners)
``restarts``              INTEGER  restarts
``controls``              INTEGER  controls of the solution (0 when unsolved)
``motion duration``       REAL     the motion's duration [s] (``motion_s``)
``goal error``            REAL     goal error [m] (``goal_error_m``)
``seed``                  INTEGER  the trial's seed
========================  =======  =================================================

A missing value (``None``, NaN, infinite) is written empty and parsed as NULL.  The
planner's options (``max_nodes`` for ours, ``time_budget`` for ``ompl-*`` and
``fixed-base``) are its *common properties* (``plannerConfigs.settings``).

The header is per experiment, so there is one time limit: by default the largest
``time_budget`` of the campaign's time-budgeted planners, or, when every planner is
node-budgeted, the longest trial time seen.  ``seconds spent to collect the data`` is by
default the sum of the trial times (the same whatever the workers, and for a resumed
campaign).  No memory limit: ``0 MB per run``.

Caution: the parser stores an enum's labels only when the database has no enum of that
name yet, so a database that already holds OMPL's own ``status`` enum (``Exact
solution``, ``Timeout``, ...) shows our status codes with OMPL's labels.  Load ffplanner
logs first, or into their own database.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import socket
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ffplanner._version import __version__
from ffplanner.bench.campaign import check_db_path
from ffplanner.errors import InputError

__all__ = ["STATUSES", "RUN_PROPERTIES", "write_ompl_log", "check_log_path", "format_ompl_log"]

#: the ``status`` enum: its values in order (index = the value stored in ``runs.status``)
STATUSES = ("failed", "solved", "collided", "missed")

#: (property name, OMPL type) of every run, in the column order of the log
RUN_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("time", "REAL"),
    ("solved", "BOOLEAN"),
    ("status", "ENUM"),
    ("approximate solution", "BOOLEAN"),
    ("solution length", "REAL"),
    ("graph states", "INTEGER"),
    ("nodes", "INTEGER"),
    ("iterations", "INTEGER"),
    ("restarts", "INTEGER"),
    ("controls", "INTEGER"),
    ("motion duration", "REAL"),
    ("goal error", "REAL"),
    ("seed", "INTEGER"),
)

_FIELD = "--ompl-log"


def check_log_path(path: str | Path) -> Path:
    """The log path, checked before any search (its folder must exist and be writable)."""
    p = check_db_path(path, field=_FIELD)
    assert p is not None
    return p


def _value(v: Any) -> str:
    """One run value as the parser reads it: empty (NULL) for None, NaN and infinities."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _block(text: str) -> str:
    """A ``<<<| ... |>>>`` block; a line of ``text`` starting with ``|>>>`` is indented."""
    lines = [(" " + ln if ln.startswith("|>>>") else ln) for ln in str(text).splitlines()]
    return "<<<|\n" + "".join(ln + "\n" for ln in lines) + "|>>>\n"


def _cpu_info() -> str:
    model = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "\n".join(x for x in (
        model or platform.processor() or platform.machine(),
        f"{os.cpu_count() or 0} CPUs, {platform.machine()}",
        platform.platform(),
        f"Python {platform.python_version()}",
    ) if x)


def _options(trial: dict[str, Any]) -> dict[str, Any]:
    opts = trial.get("options")
    if isinstance(opts, str):
        return json.loads(opts or "{}")
    return dict(opts or {})


def _setting(v: Any) -> str:
    return v if isinstance(v, str) else json.dumps(v, sort_keys=True)


def _run(trial: dict[str, Any], statuses: list[str]) -> list[Any]:
    motion = trial.get("motion_s")
    return [
        trial.get("time_s"),
        trial["status"] == "solved",
        statuses.index(trial["status"]),
        False,
        motion,
        trial.get("nodes"),
        trial.get("nodes"),
        trial.get("iterations"),
        trial.get("restarts"),
        trial.get("controls"),
        motion,
        trial.get("goal_error_m"),
        trial.get("seed"),
    ]


def format_ompl_log(scenario_name: str, trials: Sequence[dict[str, Any]], *,
                    experiment: str | None = None, time_limit: float | None = None,
                    seed0: int | None = None, setup_text: str | None = None,
                    total_time: float | None = None, hostname: str | None = None,
                    date: _dt.datetime | str | None = None, cpu_info: str | None = None
                    ) -> str:
    """The text of :func:`write_ompl_log` (see there)."""
    trials = list(trials)
    if not trials:
        raise InputError("no trials to write", field=_FIELD)
    others = sorted({str(t["scenario"]) for t in trials if t.get("scenario") != scenario_name})
    if others:
        raise InputError(f"trials of other scenarios than {scenario_name!r}: "
                         f"{', '.join(others)}", field=_FIELD)
    if experiment is None:
        experiment = "_".join(str(scenario_name).split()) or "ffplanner"
    elif not experiment or experiment != _one_line(experiment) or " " in experiment:
        raise InputError(f"experiment name must be one word (got {experiment!r})", field=_FIELD)
    by_planner: dict[str, list[dict[str, Any]]] = {}
    for t in trials:
        by_planner.setdefault(str(t["planner"]), []).append(t)
    statuses = list(STATUSES)
    for t in trials:  # a status of some future planner: appended, never an error
        if t["status"] not in statuses:
            statuses.append(str(t["status"]))
    times = [float(t["time_s"]) for t in trials
             if t.get("time_s") is not None and math.isfinite(t["time_s"])]
    if time_limit is None:
        budgets = [float(_options(t)["time_budget"]) for t in trials
                   if "time_budget" in _options(t)]
        time_limit = max(budgets) if budgets else max(times, default=0.0)
    if total_time is None:
        total_time = math.fsum(times)
    if seed0 is None:
        seed0 = min(int(t["seed"]) for t in trials)
    if isinstance(date, _dt.datetime):
        date = date.strftime("%Y-%m-%d %H:%M:%S")
    elif date is None:
        date = _dt.datetime.now().strftime("%Y-%m-%d %H:%M:%S")
    host = "_".join((hostname or socket.gethostname() or "localhost").split())
    if setup_text is None:
        seeds = sorted(int(t["seed"]) for t in trials)
        setup_text = (f"ffplanner bench: scenario {scenario_name}\n"
                      f"planners: {' '.join(by_planner)}\n"
                      f"seeds {seeds[0]}..{seeds[-1]}")
    counts = {len(rows) for rows in by_planner.values()}

    out = [f"ffplanner version {__version__}\n",
           f"Experiment {experiment}\n",
           f"Running on {host}\n",
           f"Starting at {_one_line(date)}\n",
           _block(setup_text),
           _block(_cpu_info() if cpu_info is None else cpu_info),
           f"{int(seed0)} is the random seed\n",
           f"{float(time_limit)!r} seconds per run\n",
           "0 MB per run\n"]
    if len(counts) == 1:  # optional in the format; left out when the planners differ
        out.append(f"{counts.pop()} runs per planner\n")
    out += [f"{float(total_time)!r} seconds spent to collect the data\n",
            "1 enum types\n",
            "|".join(["status", *statuses]) + "\n",
            f"{len(by_planner)} planners\n"]
    for name, rows in by_planner.items():
        settings = {"ffplanner.planners.rrt": name, **_options(rows[0])}
        out.append(f"ffplanner_{_one_line(name).replace(' ', '_')}\n")
        out.append(f"{len(settings)} common properties\n")
        out += [f"{k} = {_one_line(_setting(v))}\n" for k, v in settings.items()]
        out.append(f"{len(RUN_PROPERTIES)} properties for each run\n")
        out += [f"{prop} {kind}\n" for prop, kind in RUN_PROPERTIES]
        out.append(f"{len(rows)} runs\n")
        out += ["".join(_value(v) + "; " for v in _run(t, statuses)) + "\n" for t in rows]
        out.append(".\n")
    return "".join(out)


def write_ompl_log(path: str | Path, scenario_name: str, trials: Sequence[dict[str, Any]], *,
                   experiment: str | None = None, time_limit: float | None = None,
                   seed0: int | None = None, setup_text: str | None = None,
                   total_time: float | None = None, hostname: str | None = None,
                   date: _dt.datetime | str | None = None, cpu_info: str | None = None
                   ) -> Path:
    """Write ``trials`` (of the scenario ``scenario_name``) as an OMPL benchmark log.

    ``trials`` are the rows of :func:`ffplanner.bench.campaign.run_campaign` (planners in their
    first-seen order).  ``experiment`` is one word (default: the scenario name, blanks as
    ``_``); ``time_limit`` [s], ``seed0`` (default: the smallest seed), ``total_time`` [s],
    ``hostname``, ``date`` (default: now) and ``cpu_info`` fill the header (defaults in the
    module docstring); ``setup_text`` is the free-text setup block.  The file is written
    atomically (a temporary file in the same folder, then renamed): on any error nothing is
    left at ``path``.  Returns the path.  Bad input raises :class:`InputError`
    (``--ompl-log: ...``).
    """
    target = check_log_path(path)
    text = format_ompl_log(scenario_name, trials, experiment=experiment,
                           time_limit=time_limit, seed0=seed0, setup_text=setup_text,
                           total_time=total_time, hostname=hostname, date=date,
                           cpu_info=cpu_info)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 -> what open() would have made
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return target
