"""Benchmark campaigns: many seeded trials per planner, stored in SQLite, summarised.

A campaign runs trial ``(planner, seed)`` for seeds ``seed0 .. seed0 + trials - 1`` of every
planner.  Each finished trial is written to the ``trials`` table and committed at once, so
a killed campaign loses no finished trial; re-running the same campaign skips the
``(scenario, planner, seed)`` already stored and duplicates none.  With ``workers > 1`` the
trials run in a process pool and the parent writes the results as they arrive; a trial's
result (all but its timing) depends only on the scenario, the options and the seed, so it
is the same whatever the number of workers.  With ``dask="tcp://host:port"`` the trials run
on an existing Dask cluster instead (one task per trial, ``distributed`` needed), stored the
same way as they arrive.
"""

from __future__ import annotations

import json
import logging
import math
import os
import sqlite3
import statistics
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import as_completed
from pathlib import Path
from typing import Any, TextIO

from ffplanner.bench.tables import PAPER, format_table
from ffplanner.bench.workers import start_pool, stop_pool
from ffplanner.errors import InputError
from ffplanner.output import dumps
from ffplanner.planners.registry import (
    Budget,
    PlannerEntry,
    SettingsView,
    _run_ompl,
    get_planner,
)
from ffplanner.problem.scenario import Scenario, load_scenario

__all__ = ["PLANNERS", "PAPER", "BENCH_FORMAT", "planner_options", "run_campaign",
           "campaign_stats", "format_table", "stats_document", "check_db_path"]

log = logging.getLogger("ffplanner.bench.campaign")

BENCH_FORMAT = "ffplanner.bench.campaign/1"

#: planner name -> its settings, for every registered planner (:mod:`ffplanner.planners.registry`:
#: ours on top of the scenario's ``planner:`` block, OMPL's control planners, fixed-base)
PLANNERS = SettingsView()

_COLUMNS = ("scenario", "planner", "seed", "status", "nodes", "iterations", "restarts",
            "time_s", "controls", "motion_s", "goal_error_m", "options", "cpu_s",
            "final_max_rate", "attitude_error_rad", "certified_clearance_m",
            "steps_propagated", "callback_share")
#: columns added after the first results databases (added to an older file on opening)
_LATER_COLUMNS = {"cpu_s": "REAL", "final_max_rate": "REAL", "attitude_error_rad": "REAL",
                  "certified_clearance_m": "REAL", "steps_propagated": "INT",
                  "callback_share": "REAL"}

_SCHEMA = """
CREATE TABLE IF NOT EXISTS trials (
    scenario TEXT NOT NULL,
    planner TEXT NOT NULL,
    seed INT NOT NULL,
    status TEXT NOT NULL,
    nodes INT,
    iterations INT,
    restarts INT,
    time_s REAL,
    controls INT,
    motion_s REAL,
    goal_error_m REAL,
    cpu_s REAL,
    final_max_rate REAL,
    attitude_error_rad REAL,
    certified_clearance_m REAL,
    steps_propagated INT,
    callback_share REAL,
    options TEXT,
    PRIMARY KEY (scenario, planner, seed)
)
"""


def planner_options(name: str, max_nodes: int, time_budget: float = 10.0,
                    time_limit: float | None = None, cpu_limit: float | None = None
                    ) -> dict[str, Any]:
    """The options of the registered planner ``name`` with the node budget ``max_nodes``
    and, for ours, the wall-clock cap ``time_limit`` [s] (None: none).

    OMPL planners (``ompl-*`` and ``fixed-base``) get the time budget ``time_budget`` [s]
    instead; ours ignore it.  ``cpu_limit`` [s] (None: none) caps the process CPU time of
    every trial: ours as the planner option ``cpu_limit`` (beside the node budget), OMPL's
    control planners in place of the wall-clock ``time_budget``; ``fixed-base`` has none.
    """
    return get_planner(name).options(Budget(max_nodes=max_nodes, time_limit=time_limit,
                                            cpu_limit=cpu_limit, time_budget=time_budget))


#: an OMPL trial (kept for the benchmark scripts)
_run_ompl_trial = _run_ompl


def check_db_path(path: str | Path | None, field: str = "--db") -> Path | None:
    """An output path, checked before anything is written (its folder must be writable).

    ``field`` names the option in the :class:`InputError` (``--db``, ``--ompl-log``).
    """
    if path is None:
        return None
    p = Path(path)
    folder = p.parent
    if not folder.is_dir():
        raise InputError(f"folder {str(folder)!r} does not exist", source=str(p), field=field)
    if p.is_dir():
        raise InputError("is a directory", source=str(p), field=field)
    if not os.access(folder, os.W_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise InputError("is not writable", source=str(p), field=field)
    return p


def _check_int(value: Any, flag: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InputError(f"must be an integer >= 1 (got {value!r})", field=flag)
    return value


def _run_trial(scenario: Scenario, planner: str | PlannerEntry, options: dict[str, Any],
               seed: int) -> dict[str, Any]:
    """One trial of ``planner`` (a registry entry, or its name) with ``options``; runs in a
    worker process when ``workers > 1``, on a Dask worker with ``dask`` (the entry travels
    with the task, so planners registered at run time work there too)."""
    entry = get_planner(planner) if isinstance(planner, str) else planner
    planner = entry.name
    cpu0 = time.process_time()
    result = entry.run(scenario, seed, options)
    cpu = time.process_time() - cpu0
    solved = result.solved
    checks = result.checks if solved else {}
    # a fixed-base motion that misses the goal has a goal error too (how far it misses);
    # a geometric path has no controls, hence no motion time
    with_error = solved or result.status == "missed"
    timed = solved and entry.family != "fixed-base"
    return {
        "scenario": scenario.name,
        "planner": planner,
        "seed": int(seed),
        "status": result.status,
        "nodes": int(result.stats.get("nodes", 0)),
        "iterations": int(result.stats.get("iterations", 0)),
        "restarts": int(result.stats.get("restarts", 0)),
        "time_s": float(result.stats.get("time_s", 0.0)),
        "controls": len(result.controls),
        "motion_s": float(result.duration) if timed else None,
        "goal_error_m": (float(result.checks["goal_error_m"])
                         if with_error and result.checks.get("goal_error_m") is not None
                         else None),
        "options": dumps(options, sort_keys=True),
        "cpu_s": float(cpu),
        "final_max_rate": _maybe_float(checks.get("final_max_rate")),
        "attitude_error_rad": _maybe_float(checks.get("base_attitude_error_rad")),
        "certified_clearance_m": _maybe_float(checks.get("certified_clearance_m")),
        # the common unit of work: integration steps of one state (ours and OMPL's)
        "steps_propagated": (None if result.stats.get("steps_propagated") is None
                             else int(result.stats["steps_propagated"])),
        # OMPL trials: the share of the search's wall time spent in our Python callbacks
        "callback_share": _maybe_float(result.stats.get("callback_share")),
    }


_warm = False


def _warm_up() -> None:
    """Load the compiled kernels into this process once (one small solved plan, ~0.5 s of
    CPU), before its first trial or before it forks workers that inherit them: otherwise
    the first trial of every process pays numba's cache load (~0.5 s) inside its time and
    CPU caps and its measured times."""
    global _warm
    if not _warm:
        from ffplanner.planners.rrt import plan

        _warm = True
        plan("paper_task_attitude", seed=1, options={"max_nodes": 2000})


def _maybe_float(value: Any) -> float | None:
    return None if value is None else float(value)


def _dask_client(address: str, timeout: float = 5.0):
    """A ``distributed.Client`` of the cluster at ``address``; :class:`InputError` otherwise."""
    if not isinstance(address, str) or not address.strip():
        raise InputError(f"must be a scheduler address (got {address!r})", field="--dask")
    try:
        from distributed import Client
    except ImportError:
        raise InputError('needs the distributed package (pip install "dask[distributed]")',
                         field="--dask") from None
    try:
        from distributed.comm import parse_address
        from distributed.comm.registry import get_backend

        get_backend(parse_address(address)[0])  # a bad scheme before any Client exists
    except (ValueError, TypeError) as exc:
        raise InputError(f"not a Dask scheduler address {address!r} ({exc})",
                         field="--dask") from None
    try:
        return Client(address, timeout=f"{timeout}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise InputError(f"cannot connect to the Dask scheduler {address!r} ({reason})",
                         field="--dask") from None


def _run_dask(client, scenario: Scenario, pending: list[tuple[str, int]],
              options: dict[str, dict[str, Any]], finish) -> None:
    """Run ``pending`` on ``client``'s cluster, one task per trial, each finished on arrival."""
    from distributed import as_completed as dask_completed

    remote = client.scatter(scenario, broadcast=True, hash=False)
    futures = [client.submit(_run_trial, remote, get_planner(name), options[name], seed,
                             pure=False)
               for name, seed in pending]
    try:
        for fut in dask_completed(futures, loop=client.loop):
            finish(fut.result())
    except BaseException:
        client.cancel(futures)
        raise


class _Store:
    """The ``trials`` table of a SQLite file, or an in-memory stand-in when there is no file."""

    def __init__(self, path: Path | None):
        self.path = path
        self.conn = sqlite3.connect(":memory:" if path is None else str(path))
        try:
            self.conn.execute(_SCHEMA)
            have = {row[1] for row in self.conn.execute("PRAGMA table_info(trials)")}
            for name, kind in _LATER_COLUMNS.items():
                if have and name not in have:
                    self.conn.execute(f"ALTER TABLE trials ADD COLUMN {name} {kind}")
            self.conn.execute(f"SELECT {', '.join(_COLUMNS)} FROM trials LIMIT 1").fetchall()
            self.conn.commit()
        except sqlite3.DatabaseError as exc:
            self.conn.close()
            raise InputError(f"not a ffplanner results database ({exc})",
                             source=str(path), field="--db") from None

    def existing(self, scenario: str, planner: str, seeds: Iterable[int]
                 ) -> dict[int, dict[str, Any]]:
        seeds = list(seeds)
        cur = self.conn.execute(
            f"SELECT {', '.join(_COLUMNS)} FROM trials WHERE scenario = ? AND planner = ? "
            "AND seed BETWEEN ? AND ?", (scenario, planner, min(seeds), max(seeds)))
        return {row[2]: dict(zip(_COLUMNS, row)) for row in cur.fetchall()}

    def add(self, trial: dict[str, Any]) -> None:
        self.conn.execute(
            f"INSERT OR IGNORE INTO trials ({', '.join(_COLUMNS)}) "
            f"VALUES ({', '.join('?' for _ in _COLUMNS)})", [trial[c] for c in _COLUMNS])
        self.conn.commit()

    def close(self) -> None:
        self.conn.close()


class _Progress:
    """A one-line ``\\r`` counter on a TTY stderr; a log line every ``every`` trials otherwise."""

    def __init__(self, total: int, enabled: bool = True, stream: TextIO | None = None,
                 name: str = ""):
        self.name = name  # the scenario (several maps in one run: which one this is)
        self.total = total
        self.done = 0
        self.solved = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and total > 0
        self.tty = self.enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.every = max(1, total // 10)
        self.t0 = time.perf_counter()

    def update(self, trial: dict[str, Any]) -> None:
        self.done += 1
        self.solved += trial["status"] == "solved"
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.t0
        text = (f"bench {self.name}: {self.done}/{self.total} trials, {self.solved} solved, "
                f"{elapsed:.0f} s")
        if self.tty:
            self.stream.write("\r" + text)
            self.stream.flush()
        elif self.done % self.every == 0 or self.done == self.total:
            log.info("%s", text)

    def close(self) -> None:
        if self.tty and self.done:
            self.stream.write("\n")
            self.stream.flush()


def run_campaign(scenario: Scenario | str | Path | None, planners: Sequence[str], trials: int,
                 db_path: str | Path | None = None, workers: int = 1, max_nodes: int = 25000,
                 seed0: int = 0, progress: bool = True, time_budget: float = 10.0,
                 dask: str | None = None, time_limit: float | None = None,
                 cpu_limit: float | None = None) -> list[dict[str, Any]]:
    """Run (or resume) a campaign; return every trial of it, stored ones included.

    ``time_budget`` [s] is the budget of each OMPL trial (``ompl-*`` and ``fixed-base``);
    ours use ``max_nodes`` and, when given, the wall-clock cap ``time_limit`` [s].
    ``cpu_limit`` [s], when given, caps every trial's process CPU time (independent of the
    machine's load), ours and OMPL's alike (OMPL's then in place of ``time_budget``).
    Trials are ordered by planner (in the order given) then seed.
    ``dask`` is the address of a running Dask scheduler to run the trials on (exclusive with
    ``workers > 1``); the results are the same as a local run's.  Bad input, an unreachable
    scheduler included, raises :class:`InputError` before anything is written.
    """
    trials = _check_int(trials, "--trials")
    workers = _check_int(workers, "--workers")
    max_nodes = _check_int(max_nodes, "--max-nodes")
    if isinstance(seed0, bool) or not isinstance(seed0, int) or seed0 < 0:
        raise InputError(f"must be an integer >= 0 (got {seed0!r})", field="--seed0")
    if (isinstance(time_budget, bool) or not isinstance(time_budget, (int, float))
            or not math.isfinite(time_budget) or time_budget <= 0):
        raise InputError(f"must be finite and > 0 (got {time_budget!r})", field="--time-budget")
    for flag, cap in (("--time-limit", time_limit), ("--cpu-limit", cpu_limit)):
        if cap is not None and (isinstance(cap, bool) or not isinstance(cap, (int, float))
                                or not math.isfinite(cap) or cap <= 0):
            raise InputError(f"must be finite and > 0 (got {cap!r})", field=flag)
    planners = list(dict.fromkeys(planners)) or ["birrt"]
    options = {name: planner_options(name, max_nodes, float(time_budget), time_limit,
                                     cpu_limit)
               for name in planners}
    db = check_db_path(db_path)
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    for name, opts in options.items():  # validate every planner before any search
        get_planner(name).check(scenario, opts)
    if dask is not None and workers != 1:
        raise InputError("cannot be used with --workers (they are mutually exclusive)",
                         field="--dask")
    seeds = range(seed0, seed0 + trials)

    client = _dask_client(dask) if dask is not None else None  # before anything is written
    try:
        return _campaign(scenario, planners, options, seeds, db, workers, progress, client)
    finally:
        if client is not None:
            client.close()


def _campaign(scenario: Scenario, planners: list[str], options: dict[str, dict[str, Any]],
              seeds: range, db: Path | None, workers: int, progress: bool, client
              ) -> list[dict[str, Any]]:
    """The checked campaign of :func:`run_campaign`: resume, run what is missing, store it."""
    trials = len(seeds)
    store = _Store(db)
    try:
        results: dict[tuple[str, int], dict[str, Any]] = {}
        for name in planners:
            stored = store.existing(scenario.name, name, seeds)
            for seed, row in stored.items():
                if json.loads(row["options"] or "{}") != options[name]:
                    # never mix: a planner name that changed meaning (birrt-paper is the
                    # paper's algorithm since the eq45 rename) or another budget
                    raise InputError(
                        f"planner {name} seed {seed} of {scenario.name} is stored with other "
                        f"options ({row['options']}) than this run's "
                        f"({json.dumps(options[name], sort_keys=True)}); use another --db",
                        source=str(db), field="--planner")
                results[(name, seed)] = row
        pending = [(name, seed) for seed in seeds for name in planners
                   if (name, seed) not in results]
        if results:
            log.info("%d of %d trials already in %s; %d to run", len(results),
                     len(planners) * trials, db, len(pending))
        bar = _Progress(len(pending), enabled=progress, name=scenario.name)

        def finish(trial: dict[str, Any]) -> None:
            store.add(trial)
            results[(trial["planner"], trial["seed"])] = trial
            bar.update(trial)

        if pending and client is None:
            _warm_up()
        try:
            if client is not None and pending:
                _run_dask(client, scenario, pending, options, finish)
            elif workers == 1 or len(pending) <= 1:
                for name, seed in pending:
                    finish(_run_trial(scenario, get_planner(name), options[name], seed))
            else:
                pool = start_pool(min(workers, len(pending)))
                try:
                    futures = [pool.submit(_run_trial, scenario, get_planner(name),
                                           options[name], seed)
                               for name, seed in pending]
                    for fut in as_completed(futures):
                        finish(fut.result())
                except BaseException:  # Ctrl-C, SIGTERM, a failed trial: no worker left
                    stop_pool(pool)
                    raise
                pool.shutdown()
        finally:
            bar.close()
        return [results[(name, seed)] for name in planners for seed in seeds]
    finally:
        store.close()


def _median(values: list[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def _percentile(values: list[float], q: float) -> float | None:
    """Linear-interpolation percentile (``q`` in [0, 100])."""
    if not values:
        return None
    v = sorted(values)
    pos = (len(v) - 1) * q / 100.0
    lo, hi = math.floor(pos), math.ceil(pos)
    return float(v[lo] + (v[hi] - v[lo]) * (pos - lo))


def campaign_stats(trials: Iterable[dict[str, Any]], within: Sequence[float] = ()
                   ) -> dict[str, dict[str, Any]]:
    """Statistics per planner (in first-seen order).

    Node and path figures are over solved trials; planning times over all trials.
    ``solved_within`` maps each budget ``B`` of ``within`` [s] (as the string ``f"{B:g}"``)
    to the number of solved trials whose planning time is at most ``B``: the success at an
    equal wall-time budget.  This is exact after the fact for every planner whose search
    stops at its first solution and does not depend on the clock (ours, and OMPL's with a
    seeded RNG): with a time limit ``B`` it would have found the same plan iff it found it
    within ``B``.  Budgets above a time-budgeted planner's own budget count only what it
    found within its own.
    ``collided`` and ``missed`` count the fixed-base trials whose executed motion hits
    something or ends outside the goal (0 for the other planners); ``path_nodes_*`` and
    ``motion_s_*`` leave out the fixed-base trials (geometric paths, no controls).
    """
    by_planner: dict[str, list[dict[str, Any]]] = {}
    for t in trials:
        by_planner.setdefault(t["planner"], []).append(t)
    out: dict[str, dict[str, Any]] = {}
    for name, rows in by_planner.items():
        options = [json.loads(r["options"] or "{}") for r in rows]
        solved = [r for r in rows if r["status"] == "solved"]
        nodes = [r["nodes"] for r in solved]
        path = [r["controls"] for r, o in zip(rows, options)
                if r["status"] == "solved" and "fixed_base" not in o]
        motion = [r["motion_s"] for r in solved if r["motion_s"] is not None]
        times = [r["time_s"] for r in rows if r["time_s"] is not None]
        budgets = {o.get("max_nodes") for o in options}
        seconds = {o.get("time_budget") for o in options}
        counts = {f"{b:g}": sum(r["time_s"] is not None and r["time_s"] <= b for r in solved)
                  for b in within}
        out[name] = {
            "planner": name,
            "trials": len(rows),
            "solved": len(solved),
            "success_rate": len(solved) / len(rows),
            "nodes_mean": float(statistics.fmean(nodes)) if nodes else None,
            "nodes_median": _median(nodes),
            "nodes_min": min(nodes) if nodes else None,
            "nodes_max": max(nodes) if nodes else None,
            "path_nodes_median": _median(path),
            "path_nodes_min": min(path) if path else None,
            "path_nodes_max": max(path) if path else None,
            "motion_s_median": _median(motion),
            "time_s_median": _median(times),
            "time_s_p90": _percentile(times, 90),
            "max_nodes": budgets.pop() if len(budgets) == 1 else None,
            "time_budget": seconds.pop() if len(seconds) == 1 else None,
            "solved_within": counts,
            "collided": sum(r["status"] == "collided" for r in rows),
            "missed": sum(r["status"] == "missed" for r in rows),
            "cpu_s_median": _median([r["cpu_s"] for r in rows if r.get("cpu_s") is not None]),
            "steps_propagated_median": _median([r["steps_propagated"] for r in rows
                                                if r.get("steps_propagated") is not None]),
            "callback_share_median": _median([r["callback_share"] for r in rows
                                              if r.get("callback_share") is not None]),
            **_arrival_stats(solved),
        }
    return out


def _arrival_stats(solved: list[dict[str, Any]]) -> dict[str, Any]:
    """How the solved plans end: final rate, goal and attitude error, certified clearance."""
    def col(name: str) -> list[float]:
        return [r[name] for r in solved if r.get(name) is not None]

    rate, err, att, cert = (col(c) for c in ("final_max_rate", "goal_error_m",
                                              "attitude_error_rad", "certified_clearance_m"))
    return {
        "final_max_rate_median": _median(rate), "final_max_rate_max": max(rate, default=None),
        "goal_error_m_median": _median(err), "attitude_error_rad_median": _median(att),
        "certified_clearance_m_median": _median(cert),
        "certified_clearance_m_min": min(cert, default=None),
    }


def stats_document(scenario: str, stats: dict[str, dict[str, Any]],
                   trials: list[dict[str, Any]]) -> dict[str, Any]:
    """The JSON document of ``ffplanner bench --json``."""
    return {
        "format": BENCH_FORMAT,
        "scenario": scenario,
        "stats": stats,
        "paper": PAPER,
        "trials": [{**t, "options": json.loads(t["options"] or "{}")} for t in trials],
    }
