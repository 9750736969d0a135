"""All cores on one plan: N independent searches from one seed stream (``plan(jobs=N)``).

Search j runs :class:`~.kinodynamic.KinodynamicRRT` with the generator of
``np.random.SeedSequence(seed).spawn(N)[j]`` in its own process.  The plan returned is that
of the **lowest-index search that solves**: once search j has solved, the searches after
it are stopped (they cannot win), the ones before it run to their end.  With a node budget
(not a time or CPU cap) every search is deterministic, so the same scenario, options, seed
and N give the same plan, whatever the load.  ``jobs=1`` is the plain search of
``default_rng(seed)`` (not the spawned stream).  If none solves, the result is the failure
of search 0.

Processes are forked where the platform can (a user's parts, even unpicklable ones, are
inherited), spawned otherwise (the parts must then pickle).  Ctrl-C in the parent stops
every search.  The result's ``stats`` gain ``jobs``, ``search`` (the winner's index) and
``nodes_all`` (the nodes of every search that reported; stopped ones count as None).
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import signal
from multiprocessing.connection import wait

import numpy as np

from ffplanner.planners.parts import PlannerParts
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
from ffplanner.plans.plan import Plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.problem.scenario import Scenario

log = logging.getLogger(__name__)

__all__ = ["plan_jobs", "search_generators"]


def search_generators(seed: int, jobs: int) -> list[np.random.Generator]:
    """The generators of the ``jobs`` searches of ``seed`` (spawned from one SeedSequence)."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(jobs)]


def _search(j: int, seed: int, jobs: int, scenario: Scenario, opts: PlannerOptions,
            parts: PlannerParts | None, out) -> None:
    """Worker: search j; sends its result (or an error text) through ``out``, its own
    pipe (a search stopped mid-send corrupts no one else's)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops us
    try:
        rng = search_generators(seed, jobs)[j]
        result = KinodynamicRRT(scenario, opts, rng, parts=parts).solve()
        out.send(result)
    except BaseException as exc:  # reported to the parent, re-raised there
        out.send(f"{type(exc).__name__}: {exc}")


def _context() -> mp.context.BaseContext:
    return mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")


def plan_jobs(scenario: Scenario, seed: int, opts: PlannerOptions, jobs: int,
              parts: PlannerParts | None = None) -> Plan:
    """The plan of the lowest-index solving search of ``jobs`` (module docstring)."""
    ctx = _context()
    pipes = [ctx.Pipe(duplex=False) for _ in range(jobs)]
    procs = [ctx.Process(target=_search, args=(j, seed, jobs, scenario, opts, parts, w),
                         daemon=True) for j, (_, w) in enumerate(pipes)]
    results: dict[int, Plan] = {}
    try:
        for p, (_, w) in zip(procs, pipes):
            p.start()
            w.close()  # the child's end
        winner = _collect(procs, [r for r, _ in pipes], results, jobs)
    finally:
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join()
    chosen = results[winner if winner is not None else 0]
    chosen.stats["jobs"] = jobs
    chosen.stats["search"] = winner if winner is not None else 0
    chosen.stats["nodes_all"] = [results[j].stats["nodes"] if j in results else None
                                 for j in range(jobs)]
    return chosen


def _collect(procs, readers, results: dict[int, Plan], jobs: int) -> int | None:
    """Gather results until the lowest-index solver is known; stop the searches after a
    solver.  Returns the winner's index (None: none solved)."""
    best = jobs  # lowest solved index so far
    while not all(j in results for j in range(best)):
        waiting = {readers[j]: j for j in range(best) if j not in results}
        for conn in wait(list(waiting)):
            j = waiting[conn]
            try:
                res = conn.recv()
            except EOFError:
                raise RuntimeError(f"search {j} died (exit code {procs[j].exitcode})") from None
            if isinstance(res, str):
                raise RuntimeError(f"search {j} failed: {res}")
            results[j] = res
            if res.solved and j < best:
                best = j
                for k in range(j + 1, jobs):
                    if procs[k].is_alive():
                        procs[k].terminate()
                log.debug("search %d solved; searches %d.. stopped", j, j + 1)
    return best if best < jobs else None
