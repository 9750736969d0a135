"""``ffplanner.trajopt``: a solved plan in, a smooth certified plan out (or a reason why not).

Objectives:

* ``"effort"`` -- the least integral of squared torques at a fixed duration (the plan's,
  or ``duration``);
* ``"time"`` -- the shortest duration found with a certified plan within the torque
  limits: first the effort refinement at the plan's duration (or ``duration``), then
  shorter durations, each a feasibility solve (the effort problem at that duration,
  certified or not).  A next duration is the current best *time-scaled* until its largest
  torque reaches 90 % of its limit (``T sqrt(max |u_j| / (0.9 limit_j))``; time scaling is
  exact for the same path in zero gravity); once that no longer shortens it (or a
  duration fails), bisection between the longest failed and the shortest certified
  duration, to one optimiser step or 2 %.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.plans.plan import Plan
from ffplanner.problem.scenario import Scenario
from ffplanner.trajopt.inputs import PlanLike, RefineInput, read_plan
from ffplanner.trajopt.solver import SOLVER_NAME, Attempts, RefineOptions, Solution, solve_duration
from ffplanner.trajopt.stats import comparison, torque_profile
from ffplanner.trajopt.warmstart import Guess

__all__ = ["refine", "RefinementFailed"]

log = logging.getLogger(__name__)

#: objective "time": a time-scaled duration is aimed at this share of the torque limits
#: (the rest is slack for the path to change at the new duration)
TORQUE_SHARE = 0.9


class RefinementFailed(RuntimeError):
    """No valid (certified) refined plan was found; ``reason`` says why (one line)."""

    def __init__(self, reason: str, stats: dict[str, Any] | None = None):
        super().__init__(reason)
        self.reason = reason
        self.stats = stats or {}


def refine(plan: PlanLike, scenario: Scenario | str | Path | None = None,
           objective: str = "effort", duration: float | None = None,
           **options: Any) -> Plan:
    """Refine a solved plan into a smooth, minimum-effort (or shortest) motion.

    ``plan``: a :class:`Plan`, a plan dict or a plan file; ``scenario``: what the
    refined plan must satisfy (default: the plan's own; it must be for the same model and
    start).  ``options``: fields of :class:`RefineOptions` (``step``, ``margin``, ...).
    The refined plan keeps the plan's dt, integrator and planner options; its controls
    change every optimiser step.  It is certified exactly like a planned one.

    Raises :class:`ffplanner.errors.InputError` on bad input and :class:`RefinementFailed`
    when no certified plan was found.
    """
    opts = RefineOptions(objective=objective, duration=duration, **options)
    opts.validate()
    inp = read_plan(plan, scenario)
    t0 = time.perf_counter()
    k = max(1, round(opts.step / inp.dt))
    h = k * inp.dt
    T = opts.duration if opts.duration is not None else inp.duration
    nodes = max(2, round(T / h))
    attempts = Attempts()
    plan_motion = Guess(torque_profile(inp.controls), inp.trajectory, inp.dt)
    sol = solve_duration(inp, opts, nodes, k, plan_motion, attempts)
    _note(attempts, sol)
    if not sol.certificate.ok:
        raise RefinementFailed(
            f"no certified refinement at {sol.duration:.2f} s: "
            + "; ".join(sol.certificate.reasons),
            {"solves": attempts.solves, "iterations": attempts.iterations,
             "time_s": time.perf_counter() - t0})
    if opts.objective == "time":
        sol = _shortest(inp, opts, sol, k, attempts)
    elapsed = time.perf_counter() - t0
    return _result(inp, opts, sol, attempts, elapsed)


def _note(attempts: Attempts, sol: Solution) -> None:
    attempts.log.append({"duration_s": sol.duration, "certified": sol.certificate.ok})


def _shortest(inp: RefineInput, opts: RefineOptions, best: Solution, k: int,
              attempts: Attempts) -> Solution:
    """The shortest certified duration (see the module); ``best`` is certified."""
    lim = inp.scenario.model.torque_limits
    # a trial duration gets half the iterations: one that fails early is not worth more
    trial_opts = dataclasses.replace(opts, max_iterations=max(opts.chunk,
                                                              opts.max_iterations // 2))
    failed = 0  # the most nodes known to fail (0: none yet)
    for _ in range(opts.time_solves):
        n_best = len(best.profile)
        rho = float((np.abs(best.profile) / lim).max())
        scaled = math.ceil(n_best * math.sqrt(rho / TORQUE_SHARE) - 1e-9)
        if failed == 0 and scaled < n_best - 1:
            trial = scaled
        else:
            lo = failed if failed else n_best // 2
            if n_best - lo <= max(1, round(0.02 * n_best)):
                break
            trial = (lo + n_best) // 2
        if trial < 2 or trial <= failed:
            break
        sol = solve_duration(inp, trial_opts, trial, k, best.guess, attempts, max_solves=2,
                             like=best.spec)
        _note(attempts, sol)
        log.debug("time: %d nodes (%.2f s) %s", trial, sol.duration,
                  "certified" if sol.certificate.ok else "failed")
        if sol.certificate.ok:
            best = sol
        else:
            failed = max(failed, trial)
    return best


def _result(inp: RefineInput, opts: RefineOptions, sol: Solution, attempts: Attempts,
            elapsed: float) -> Plan:
    data = inp.data
    stats = dict(data.get("stats") or {})
    stats["refine"] = {
        "objective": opts.objective,
        "solver": SOLVER_NAME,
        "iterations": attempts.iterations,
        "solves": attempts.solves,
        "time_s": elapsed,
        "step_s": sol.step,
        "margin_m": sol.spec.margin - inp.clearance,  # as tightened
        **comparison(inp.controls, inp.dt, sol.controls, inp.dt),
        "durations_tried": attempts.log,
    }
    trees = {str(name): np.asarray(pts, dtype=float).reshape(-1, 2)
             for name, pts in (data.get("trees") or {}).items()}
    refined_from = {
        "dt": inp.dt,
        "integrator": inp.integrator,
        "controls": [c.to_dict() for c in inp.controls],
        "checks": data.get("checks", {}),
        "stats": data.get("stats", {}),
    }
    return Plan(status="solved", scenario=inp.scenario,
                      integrator=inp.integrator, dt=inp.dt, start_state=inp.start_state.copy(),
                      controls=sol.controls, states=sol.certificate.states, stats=stats,
                      checks=sol.certificate.checks, options=dict(data.get("options") or {}),
                      seed=data.get("seed"), message=f"refined ({opts.objective})",
                      trees=trees, refined_from=refined_from)

