"""The solver driver: warm start, coarse-to-fine BoxFDDP solves, certify and tighten.

One refinement at a fixed duration T (:func:`solve_duration`):

1. the warm start is the source torque profile (the plan's, or an earlier solution's)
   *time-scaled* to T: ``u(t) = (T_src / T)^2 tau_src(t T_src / T)``, clipped to the
   limits (for a mechanical system in zero gravity this is exact: the same path, traversed
   faster or slower);
2. coarse problems (``coarse`` = (8,): 8 times fewer, longer steps, RK4 at a
   tenth of their step) are solved first, each warm-starting the next, then the fine
   problem at the optimiser step with the plan's integrator and dt (Crocoddyl's
   ``SolverBoxFDDP``, torque boxes; a solve stops when ten iterations lower its cost by
   less than ``rtol``);
3. the fine solution is certified (:func:`ffplanner.refine.certify.certify`); when a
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

from ..errors import InputError
from ..planner.result import Control
from .certify import Certificate, certify
from .inputs import RefineInput
from .problem import ProblemSpec, build_problem

__all__ = ["RefineOptions", "Solution", "Attempts", "resample", "solve_duration",
           "attitude_target", "SOLVER_NAME"]

log = logging.getLogger(__name__)

SOLVER_NAME = "crocoddyl.SolverBoxFDDP"
OBJECTIVES = ("effort", "time")


@dataclass(frozen=True)
class RefineOptions:
    """Options of a refinement (SI units)."""

    objective: str = "effort"  # "effort" (fixed duration) or "time" (shortest duration)
    duration: float | None = None  # s: the motion's duration (effort) or the longest one
    #                                tried (time); None: the plan's
    step: float = 0.05  # s: optimiser step (rounded to a multiple of the plan's dt)
    coarse: tuple[int, ...] = (8,)  # coarse levels first: this many times fewer steps
    margin: float = 0.005  # m: clearance the costs keep beyond the planner's clearance
    max_iterations: int = 200  # per solve
    chunk: int = 10  # iterations between two convergence checks
    rtol: float = 0.005  # stop when a chunk lowers the cost by less than this share
    attempts: int = 4  # fine solves at one duration (tightening the failed penalties)
    time_solves: int = 8  # objective "time": durations tried after the first
    w_goal: float = 10.0
    w_clearance: float = 1.0e5
    w_bounds: float = 1.0e4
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
        for fld in ("step", "margin", "w_goal", "w_clearance", "w_bounds", "th_stop", "rtol"):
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
    """A certified (or not) solution at one duration."""

    controls: list[Control]
    profile: np.ndarray  # (nodes, n) torques [N m], one row per optimiser step
    step: float  # s
    certificate: Certificate
    iterations: int
    cost: float

    @property
    def duration(self) -> float:
        return len(self.profile) * self.step


@dataclass
class Attempts:
    """Bookkeeping over every solve of a refinement."""

    iterations: int = 0
    solves: int = 0
    log: list[dict] = field(default_factory=list)  # one entry per certified duration tried


def resample(profile: np.ndarray, step_src: float, duration: float, nodes: int,
             limits: np.ndarray) -> np.ndarray:
    """Time-scale a piecewise-constant torque profile (rows held ``step_src`` s) to
    ``duration`` and average it over ``nodes`` equal steps; torques scaled by
    ``(T_src / T)^2``, clipped to the limits [N m]."""
    profile = np.asarray(profile, dtype=float)
    T_src = len(profile) * step_src
    s = T_src / duration
    # integral of the source torque at the source times of the new step edges
    edges_src = np.linspace(0.0, T_src, nodes + 1)
    cum = np.vstack([np.zeros(profile.shape[1]), np.cumsum(profile * step_src, axis=0)])
    grid = np.arange(len(profile) + 1) * step_src
    integ = np.stack([np.interp(edges_src, grid, cum[:, j]) for j in range(profile.shape[1])],
                     axis=1)
    mean = np.diff(integ, axis=0) / (T_src / nodes)
    return np.clip(mean * s * s, -limits, limits)


def attitude_target(inp: RefineInput, final_attitude: float) -> float | None:
    """The goal's base attitude unwrapped next to ``final_attitude`` [rad] (None: none)."""
    g = inp.scenario.goal
    goal = g.base_attitude if g.base_attitude is not None else (
        None if g.q is None else float(g.q[0]))
    if goal is None:
        return None
    return goal + 2 * math.pi * round((final_attitude - goal) / (2 * math.pi))


def _solve(spec: ProblemSpec, x0: np.ndarray, us0: np.ndarray, opts: RefineOptions,
           attempts: Attempts) -> tuple[np.ndarray, float]:
    """BoxFDDP from the rollout of ``us0``, in chunks of ``chunk`` iterations until a chunk
    lowers the cost by less than ``rtol`` (relative) or ``max_iterations`` are done;
    returns the controls and the cost."""
    ocp = build_problem(spec, x0)
    solver = crocoddyl.SolverBoxFDDP(ocp.problem)
    solver.th_stop = opts.th_stop
    us = [np.array(u, dtype=float) for u in us0]
    xs = ocp.problem.rollout(us)
    prev = ocp.problem.calc(xs, us)
    done = 0
    while done < opts.max_iterations:
        n = min(opts.chunk, opts.max_iterations - done)
        converged = solver.solve(xs, us, n, True)
        done += max(int(solver.iter), 1)
        xs, us = list(solver.xs), list(solver.us)
        cost = float(solver.cost)
        if converged or prev - cost <= opts.rtol * abs(cost):
            break
        prev = cost
    attempts.iterations += done
    attempts.solves += 1
    log.debug("solve: %d nodes of %.3f s, %d iterations, cost %.6g", spec.nodes, spec.step,
              done, solver.cost)
    return np.array(us), float(solver.cost)


def _base_spec(inp: RefineInput, opts: RefineOptions, nodes: int, k: int,
               target: float | None) -> ProblemSpec:
    return ProblemSpec(scenario=inp.scenario, dt=inp.dt, integrator=inp.integrator,
                       substeps=k, nodes=nodes, margin=inp.clearance + opts.margin,
                       self_margin=opts.margin, max_speed=inp.max_speed,
                       attitude_target=target, w_goal=opts.w_goal,
                       w_clearance=opts.w_clearance, w_bounds=opts.w_bounds)


def _tighten(spec: ProblemSpec, cert: Certificate, inp: RefineInput) -> ProblemSpec:
    """The penalties of the failed conditions tightened."""
    changes: dict = {}
    if "goal" in cert.kinds or "continuous" in cert.kinds:
        changes["w_goal"] = spec.w_goal * 10
    if "collision" in cert.kinds or "continuous" in cert.kinds:
        extra = 2 * (spec.margin - inp.clearance)
        changes.update(margin=inp.clearance + extra, self_margin=2 * spec.self_margin,
                       w_clearance=spec.w_clearance * 10, band=spec.band + extra)
    if "limits" in cert.kinds:
        changes.update(w_bounds=spec.w_bounds * 10, limit_margin=2 * spec.limit_margin,
                       speed_margin=0.9 * spec.speed_margin)
    return dataclasses.replace(spec, **changes)


def solve_duration(inp: RefineInput, opts: RefineOptions, nodes: int, k: int,
                   warm: np.ndarray, warm_step: float, attempts: Attempts,
                   max_solves: int | None = None) -> Solution:
    """Refine at ``nodes`` optimiser steps of ``k dt`` from the torque profile ``warm``
    (rows held ``warm_step`` s); returns the last solution, certified or not."""
    h = k * inp.dt
    T = nodes * h
    lim = inp.scenario.model.torque_limits
    x0 = inp.start_state
    us = resample(warm, warm_step, T, nodes, lim)
    target = attitude_target(inp, _final_attitude(inp, us, k))
    spec = _base_spec(inp, opts, nodes, k, target)
    src, src_step = warm, warm_step
    for factor in opts.coarse:  # coarse levels: RK4 at a tenth of their step
        nc = round(nodes / factor)
        if nc < 4:
            continue
        hc = T / nc
        level = dataclasses.replace(spec, dt=hc / 10, integrator="rk4", substeps=10, nodes=nc)
        src, _ = _solve(level, x0, resample(src, src_step, T, nc, lim), opts, attempts)
        src_step = hc
    us = resample(src, src_step, T, nodes, lim)
    cert = None
    cost = math.nan
    for _ in range(max_solves or opts.attempts):
        us, cost = _solve(spec, x0, us, opts, attempts)
        controls = [Control(np.array(u), k) for u in us]
        cert = certify(inp.scenario, controls, inp.dt, inp.integrator, inp.clearance,
                       inp.max_speed, start_state=x0)
        log.debug("duration %.3f s: %s", T, "certified" if cert.ok else "; ".join(cert.reasons))
        if cert.ok:
            break
        spec = _tighten(spec, cert, inp)
        if spec.attitude_target is not None:
            spec = dataclasses.replace(spec, attitude_target=attitude_target(
                inp, float(cert.trajectory[-1][0])))
    assert cert is not None
    return Solution(controls=controls, profile=us, step=h, certificate=cert,
                    iterations=attempts.iterations, cost=cost)


def _final_attitude(inp: RefineInput, us: np.ndarray, k: int) -> float:
    """Final base attitude [rad] of the rollout of ``us`` (held ``k`` steps each)."""
    from ..integrators import BatchPropagator

    prop = BatchPropagator(inp.scenario.dem, dt=inp.dt, method=inp.integrator)
    x = inp.start_state
    for u in us:
        x = prop.propagate(x, u[None], k)[0, -1]
    return float(x[0])

