"""The solver driver: warm start, coarse-to-fine BoxFDDP solves, certify and tighten.

One refinement at a fixed duration T (:func:`solve_duration`):

1. the warm start is the source motion (the plan's, or an earlier solution's) *time-scaled*
   to T (:class:`ffplanner.trajopt.warmstart.Guess`): its states and torques, so the first
   solve starts on the plan's own collision-free path (multiple shooting: the rollout of
   averaged torques would not follow it);
2. coarse problems (``coarse`` = (4,): 4 times fewer, longer steps, two RK4 steps each)
   are solved first, each warm-starting the next, then the fine problem at the optimiser
   step (RK4 at ``integration_step`` for RK4 plans, the plan's integrator and dt for
   Euler plans), with the clearance sampled at every plan step (Crocoddyl's
   ``SolverBoxFDDP``, torque boxes; a solve stops when ten iterations lower its cost by
   less than ``rtol``);
3. the fine solution is certified (:func:`ffplanner.trajopt.certify.certify`); when a
   condition fails, its penalty is tightened (goal weight x 10; clearance margin doubled
   and its weight x 10; bound weight x 10) and the fine problem re-solved from the last
   solution, up to ``attempts`` solves.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass, field

import crocoddyl
import numpy as np

from ffplanner.errors import InputError
from ffplanner.output.interrupts import native_section
from ffplanner.plans.plan import Control
from ffplanner.trajopt.certify import Certificate, certify
from ffplanner.trajopt.inputs import OBJECTIVES, RefineInput
from ffplanner.trajopt.problem import ProblemSpec, build_problem
from ffplanner.trajopt.warmstart import Guess

__all__ = ["RefineOptions", "Solution", "Attempts", "solve_duration", "attitude_target",
           "SOLVER_NAME"]

log = logging.getLogger(__name__)

SOLVER_NAME = "crocoddyl.SolverBoxFDDP"


@dataclass(frozen=True)
class RefineOptions:
    """Options of a refinement (SI units)."""

    objective: str = "effort"  # "effort" (fixed duration), "time" (shortest duration) or
    #                            "robust" (effort, the clearance costs asking for
    #                            robust_margin more: room for the tracking funnel)
    duration: float | None = None  # s: the motion's duration (effort) or the longest one
    #                                tried (time); None: the plan's
    step: float = 0.1  # s: optimiser step (rounded to a multiple of the plan's dt)
    integration_step: float = 0.05  # s: the optimiser's RK4 step for RK4 plans
    coarse: tuple[int, ...] = (4,)  # coarse levels first: this many times fewer steps
    margin: float = 0.005  # m: clearance the costs keep beyond the planner's clearance
    robust_margin: float = 0.01  # m: objective "robust": asked for beyond ``margin`` too
    max_iterations: int = 200  # per solve
    chunk: int = 10  # iterations between two convergence checks
    rtol: float = 0.05  # stop when a chunk lowers the cost by less than this share
    attempts: int = 4  # fine solves at one duration (tightening the failed penalties)
    time_solves: int = 8  # objective "time": durations tried after the first
    w_goal: float = 10.0
    w_clearance: float = 1.0e5
    w_bounds: float = 1.0e4
    softness: float = 0.001  # m: smoothing of the clearance barrier (see kernels)
    th_stop: float = 1e-7  # Crocoddyl's stopping threshold

    def validate(self) -> None:
        def bad(fld: str, why: str) -> None:
            raise InputError(f"{why} (got {getattr(self, fld)!r})", source="refine",
                             field=fld)

        if self.objective not in OBJECTIVES:
            bad("objective", f"must be one of {', '.join(OBJECTIVES)}")
        if self.duration is not None and not (math.isfinite(self.duration)
                                              and self.duration > 0):
            bad("duration", "must be finite and > 0")
        for fld in ("step", "integration_step", "margin", "robust_margin", "w_goal",
                    "w_clearance", "w_bounds",
                    "th_stop", "rtol"):
            v = getattr(self, fld)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                bad(fld, "must be finite and > 0")
        for fld in ("max_iterations", "attempts", "time_solves", "chunk"):
            if not isinstance(getattr(self, fld), int) or getattr(self, fld) < 1:
                bad(fld, "must be an integer >= 1")
        if not all(isinstance(c, int) and c > 1 for c in self.coarse):
            bad("coarse", "must be integers > 1")


@dataclass
class Solution:
    """The last solution at one duration, certified or not."""

    controls: list[Control]
    guess: Guess  # its torques and the solver's states, one row per optimiser step
    certificate: Certificate
    cost: float
    spec: ProblemSpec  # the last (tightened) problem: its penalties seed a next duration

    @property
    def step(self) -> float:
        return self.guess.step

    @property
    def profile(self) -> np.ndarray:
        return self.guess.taus

    @property
    def duration(self) -> float:
        return self.guess.duration


@dataclass
class Attempts:
    """Bookkeeping over every solve of a refinement."""

    iterations: int = 0
    solves: int = 0
    log: list[dict] = field(default_factory=list)  # one entry per certified duration tried


def attitude_target(inp: RefineInput, final_attitude: float) -> float | None:
    """The goal's base attitude unwrapped next to ``final_attitude`` [rad] (None: none)."""
    g = inp.scenario.goal
    goal = g.base_attitude if g.base_attitude is not None else (
        None if g.q is None else float(g.q[0]))
    if goal is None:
        return None
    return goal + 2 * math.pi * round((final_attitude - goal) / (2 * math.pi))


def _solve(spec: ProblemSpec, x0: np.ndarray, us0: np.ndarray, xs0: np.ndarray,
           opts: RefineOptions, attempts: Attempts) -> tuple[np.ndarray, np.ndarray, float]:
    """BoxFDDP from the states ``xs0`` and controls ``us0`` (gaps allowed), in chunks of
    ``chunk`` iterations until a chunk lowers the cost by less than ``rtol`` (relative) or
    ``max_iterations`` are done; returns the controls, the states and the cost."""
    ocp = build_problem(spec, x0)
    solver = crocoddyl.SolverBoxFDDP(ocp.problem)
    solver.th_stop = opts.th_stop
    us = [np.array(u, dtype=float) for u in us0]
    xs = [np.array(x0, dtype=float)] + [np.array(x, dtype=float) for x in xs0[1:]]
    feasible = False
    prev = math.inf
    done = 0
    reg = solver.reg_min
    while done < opts.max_iterations:
        n = min(opts.chunk, opts.max_iterations - done)
        # the regularisation carries over from chunk to chunk (a restart at reg_min would
        # cost several rejected iterations, ten rollouts each, to climb back)
        with native_section():  # Ctrl-C: raised after this chunk, never inside C++
            converged = solver.solve(xs, us, n, feasible, reg)
        reg = float(solver.preg)
        done += max(int(solver.iter), 1)
        xs, us = list(solver.xs), list(solver.us)
        feasible = bool(solver.isFeasible)
        cost = float(solver.cost)
        if feasible and (converged or prev - cost <= opts.rtol * abs(cost)):
            break
        prev = cost
    attempts.iterations += done
    attempts.solves += 1
    log.debug("solve: %d nodes of %.3f s, %d iterations, cost %.6g%s", spec.nodes, spec.step,
              done, solver.cost, "" if feasible else " (gaps left)")
    return np.array(us), np.array(xs), float(solver.cost)


def _integration(inp: RefineInput, opts: RefineOptions, k: int) -> tuple[str, float, int]:
    """Integrator, step [s] and steps per optimiser step of the fine problem: RK4 plans at
    ``opts.integration_step`` (RK4's error over a whole 0.05 s step is ~1e-6 rad here);
    Euler plans exactly as planned (Euler's own error is what the certificate sees)."""
    h = k * inp.dt
    if inp.integrator == "rk4":
        sub = max(1, round(h / opts.integration_step))
        return "rk4", h / sub, sub
    return inp.integrator, inp.dt, k


def _base_spec(inp: RefineInput, opts: RefineOptions, nodes: int, k: int,
               target: float | None) -> ProblemSpec:
    method, dt, sub = _integration(inp, opts, k)
    extra = opts.margin + (opts.robust_margin if opts.objective == "robust" else 0.0)
    return ProblemSpec(scenario=inp.scenario, dt=dt, integrator=method, substeps=sub,
                       samples=k, nodes=nodes, margin=inp.clearance + extra,
                       self_margin=inp.clearance + extra, max_speed=inp.max_speed,
                       attitude_target=target, w_goal=opts.w_goal,
                       w_clearance=opts.w_clearance, w_bounds=opts.w_bounds,
                       softness=opts.softness,
                       limit_margin=inp.limit_margin + ProblemSpec.limit_margin)


def _tighten(spec: ProblemSpec, cert: Certificate, inp: RefineInput) -> ProblemSpec:
    """The penalties of the failed conditions tightened."""
    changes: dict = {}
    if "goal" in cert.kinds:
        changes["w_goal"] = spec.w_goal * 10
    if cert.kinds & {"collision", "margin"}:
        extra = 2 * (spec.margin - inp.clearance)
        changes.update(margin=inp.clearance + extra,
                       self_margin=inp.clearance + 2 * (spec.self_margin - inp.clearance),
                       w_clearance=spec.w_clearance * 10, band=spec.band + extra)
    if "limits" in cert.kinds:
        changes.update(w_bounds=spec.w_bounds * 10, limit_margin=2 * spec.limit_margin,
                       speed_margin=0.9 * spec.speed_margin)
    return dataclasses.replace(spec, **changes)


#: the penalty fields a solution passes on to the next duration tried
TIGHTENED = ("margin", "self_margin", "w_clearance", "band", "w_goal", "w_bounds",
             "limit_margin", "speed_margin")


def solve_duration(inp: RefineInput, opts: RefineOptions, nodes: int, k: int,
                   warm: Guess, attempts: Attempts, max_solves: int | None = None,
                   like: ProblemSpec | None = None) -> Solution:
    """Refine at ``nodes`` optimiser steps of ``k dt`` from the motion ``warm``, with the
    penalties of ``like`` if given; returns the last solution, certified or not."""
    h = k * inp.dt
    T = nodes * h
    lim = inp.scenario.model.torque_limits
    x0 = inp.start_state
    target = attitude_target(inp, float(warm.states[-1][0]))
    spec = _base_spec(inp, opts, nodes, k, target)
    if like is not None:
        spec = dataclasses.replace(spec, **{f: getattr(like, f) for f in TIGHTENED})
    guess = warm
    for factor in opts.coarse:  # coarse levels: RK4, two steps per optimiser step
        nc = round(nodes / factor)
        if nc < 4:
            continue
        hc = T / nc
        level = dataclasses.replace(spec, dt=hc / 2, integrator="rk4", substeps=2, nodes=nc,
                                    samples=max(4, k))
        uc, xc, _ = _solve(level, x0, *guess.scaled(T, nc, lim), opts, attempts)
        guess = Guess(uc, xc, hc)
    us, xs = guess.scaled(T, nodes, lim)
    cert = None
    for _ in range(max_solves or opts.attempts):
        used = spec
        us, xs, cost = _solve(spec, x0, us, xs, opts, attempts)
        controls = [Control(np.array(u), k) for u in us]
        cert = certify(inp.scenario, controls, inp.dt, inp.integrator, inp.clearance,
                       inp.max_speed, start_state=x0, limit_margin=inp.limit_margin)
        log.debug("duration %.3f s: %s", T, "certified" if cert.ok else "; ".join(cert.reasons))
        if cert.ok:
            break
        spec = _tighten(spec, cert, inp)
        if spec.attitude_target is not None:
            spec = dataclasses.replace(spec, attitude_target=attitude_target(
                inp, float(cert.trajectory[-1][0])))
    assert cert is not None
    return Solution(controls=controls, guess=Guess(us, xs, h), certificate=cert, cost=cost,
                    spec=used)
