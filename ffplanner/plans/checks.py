"""Re-simulation of a torque sequence: the checks a plan must pass to be ``solved``.

Two re-simulations from the start state, forward in time, under piecewise-constant torques:

* :func:`resimulate` — the planner's own integrator and step (the Model Integration block),
  every step checked for collision, joint limits and the joint-rate bound;
* :func:`continuous_check` — the real, continuous-time arm: DOP853 (scipy's algorithm,
  compiled for chains: :mod:`ffplanner.core.dop853`) with tight tolerances, sampled on
  the same time grid for the collision check, and the proven continuous-time clearance
  certificate of that motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ffplanner.collision.tree_world import TreeSATWorld, make_sat_world
from ffplanner.collision.world import SATWorld, collision_report, min_clearance
from ffplanner.core.angles import wrap_angle
from ffplanner.core.dop853 import dop853_controls
from ffplanner.core.integrators import BatchPropagator
from ffplanner.model.treedem import TreeDEM
from ffplanner.plans.band import band_report
from ffplanner.plans.controls import Control, as_arrays, propagate_controls
from ffplanner.problem.conditions import (
    GoalReport,
    goal_error,
    goal_met_steps,
    goal_report,
    in_goal,
    position_error,
)
from ffplanner.problem.scenario import Scenario

__all__ = ["collision_report", "Resimulation", "GoalReport", "goal_report", "goal_error",
           "position_error", "in_goal", "goal_met_steps", "resimulate", "continuous_check",
           "wrap_angle"]

# The goal conditions and the collision report live with the goal and the collision worlds;
# they are re-exported here, where the plan checks use them.


@dataclass
class Resimulation:
    """Outcome of a forward re-simulation."""

    states: np.ndarray  # (len(controls), 2(n+1)) state after each control
    trajectory: np.ndarray  # (total steps + 1, 2(n+1)) every step, the start included
    valid: bool  # no collision, within joint limits and the rate bound at every step
    first_invalid_step: int  # -1 if valid
    goal_error: float
    reached: bool

    report: GoalReport | None = None  # every goal condition at the final state
    continuous: dict | None = None  # the DOP853 re-simulation's checks, when run

    def checks(self, world: SATWorld, clearance_stride: int = 1) -> dict:
        n1 = world.model.n_bodies
        Q = self.trajectory[::clearance_stride, :n1]
        out = {
            "goal_error_m": self.goal_error,
            "min_clearance_m": _finite(min_clearance(world, Q)) if self.valid else 0.0,
            "collision_free": self.valid,
            "reached_goal": self.reached,
            "resimulated": True,
        }
        if self.report is not None:
            out.update(self.report.checks())
        if self.continuous is not None:
            out["continuous"] = self.continuous
            if "base_attitude_range" in self.continuous:
                out["base_attitude_range"] = self.continuous["base_attitude_range"]
        return out


def _finite(x: float) -> float | None:
    """``x``, or None where it is infinite (no obstacles: JSON has no inf)."""
    return x if math.isfinite(x) else None


def _step_ok(world: SATWorld, traj: np.ndarray, max_speed: float) -> np.ndarray:
    n1 = world.model.n_bodies
    ok = world.valid(traj[:, :n1])
    return ok & np.all(np.abs(traj[:, n1:]) <= max_speed, axis=1)


def resimulate(scenario: Scenario, world, controls: list[Control], dt: float,
               integrator: str, max_speed: float = math.inf,
               start_state: np.ndarray | None = None, propagator=None,
               goal=None) -> Resimulation:
    """Integrate ``controls`` forward from the start with the planner's integrator.

    ``world`` is the validity checker of every step (a :class:`~.parts.ValidityChecker`);
    ``propagator`` (a :class:`~.parts.StatePropagator`; default the DEM's
    ``integrator`` at ``dt``) integrates, ``goal`` (a :class:`~.parts.GoalRegion`;
    default the scenario's) judges the final state."""
    x = scenario.start_state if start_state is None else np.asarray(start_state, dtype=float)
    prop = (BatchPropagator(scenario.dem, dt=dt, method=integrator) if propagator is None
            else propagator)
    taus, steps = as_arrays(controls, scenario.model.n_actuated)
    trajectory = propagate_controls(prop, x, taus, steps)
    states = trajectory[np.cumsum(steps)] if len(steps) else np.empty((0, len(x)))
    ok = _step_ok(world, trajectory, max_speed)
    bad = np.flatnonzero(~ok)
    report = (goal_report(scenario, trajectory[-1]) if goal is None
              else goal.report(trajectory[-1]))
    return Resimulation(states=states, trajectory=trajectory, valid=bad.size == 0,
                        first_invalid_step=int(bad[0]) if bad.size else -1,
                        goal_error=report.goal_error, reached=report.met, report=report)


def _dop853(scenario: Scenario, x: np.ndarray, controls: list[Control], dt: float,
            rtol: float, atol: float) -> np.ndarray | str:
    """The DOP853 motion sampled every ``dt`` (``x`` first), or scipy's failure message:
    compiled for a chain (:mod:`ffplanner.core.dop853`, scipy's algorithm), through
    ``scipy.integrate.solve_ivp`` for a tree's dynamics."""
    if not isinstance(scenario.dem, TreeDEM):
        taus, steps = as_arrays(controls, scenario.model.n_actuated)
        traj = dop853_controls(scenario.dem, x, taus, steps, dt, rtol, atol)
        return "Required step size is less than spacing between numbers." if traj is None \
            else traj
    from scipy.integrate import solve_ivp

    from ffplanner.core.dynamics import DEMDynamics

    dyn = DEMDynamics(scenario.dem)
    n1 = scenario.model.n_bodies
    samples = [x[None]]
    for c in controls:
        tau = np.asarray(c.tau, dtype=float)

        def rhs(_t, s, tau=tau):
            return np.concatenate([s[n1:], dyn.forward_dynamics(s[:n1], s[n1:], tau)])

        T = c.steps * dt
        sol = solve_ivp(rhs, (0.0, T), x, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=np.linspace(dt, T, int(c.steps)))
        if not sol.success:  # pragma: no cover - DOP853 on a smooth ODE
            return sol.message
        samples.append(sol.y.T)
        x = sol.y[:, -1]
    return np.concatenate(samples, axis=0)


def continuous_check(scenario: Scenario, world: SATWorld, controls: list[Control], dt: float,
                     rtol: float = 1e-10, atol: float = 1e-12, certify: bool = True,
                     margin: float = 0.0, *, goal=None,
                     start_state: np.ndarray | None = None) -> dict:
    """Re-simulate with DOP853 (adaptive, 8th order) under the same piecewise torques, in
    ``world`` (the true obstacles), sampled every ``dt``; with ``certify``, also the
    continuous-time clearance certificate of that motion
    (:func:`ffplanner.collision.certificate.certify_clearance`: a proven lower bound on the
    clearance to obstacles and between the checked body pairs, between samples too).

    ``ok`` holds when the motion is collision-free at every sample, meets every goal
    condition at its end and, with ``certify``, its certified clearance is > 0 and at
    least ``margin`` [m] (the planner's ``clearance``: obstacles and self pairs alike).
    ``goal`` (a :class:`~ffplanner.planners.protocols.GoalRegion`; default the scenario's)
    judges the end, ``start_state`` (default the scenario's) is where the motion starts."""
    n1 = scenario.model.n_bodies
    x = (scenario.start_state if start_state is None
         else np.asarray(start_state, dtype=float)).copy()
    traj = _dop853(scenario, x, controls, dt, rtol, atol)
    if isinstance(traj, str):  # pragma: no cover - DOP853 on a smooth ODE
        return {"ok": False, "message": traj}
    valid = bool(np.all(world.valid(traj[:, :n1])))
    report = goal_report(scenario, traj[-1]) if goal is None else goal.report(traj[-1])
    out = {
        "method": "DOP853",
        "rtol": rtol,
        "atol": atol,
        "goal_error_m": report.goal_error,
        "final_max_rate": report.final_max_rate,
        "reached_goal": report.met,
        "collision_free": valid,
        "min_clearance_m": _finite(min_clearance(world, traj[:, :n1])) if valid else 0.0,
        "ok": bool(valid and report.met),
    }
    if report.attitude_error is not None:
        out["base_attitude_error_rad"] = report.attitude_error
    band_missed = None
    if certify and valid:
        from ffplanner.collision.certificate import ANGLE_ERROR, certify_clearance

        taus, steps = as_arrays(controls, scenario.model.n_actuated)
        taus = np.repeat(taus, steps, axis=0)
        # the certificate bounds the true geometry: the SAT world of the checker's
        # obstacles (a user's checker may add constraints, checked at the samples above)
        geometry = (world if isinstance(world, (SATWorld, TreeSATWorld))
                    else make_sat_world(world.model, world.dem, list(world.obstacles)))
        cert = certify_clearance(geometry, traj, dt, taus)
        out["certified_clearance_m"] = float(cert.clearance)
        if scenario.path_attitude is not None:  # proven between the samples
            out["base_attitude_range"], band_missed = band_report(
                traj[:, 0], cert.alpha, dt, ANGLE_ERROR, scenario.path_attitude)
            out["ok"] = bool(out["ok"] and band_missed is None)
        out["certified_weakest_pair"] = cert.weakest_pair
        out["certified_weakest_time_s"] = float(cert.weakest_interval * dt)
        out["margin_m"] = float(margin)
        out["ok"] = bool(out["ok"] and cert.clearance > 0 and cert.clearance >= margin)
    if not out["ok"]:
        out["missed"] = (([] if valid else ["collision"]) + report.missed()
                         + _certificate_missed(out.get("certified_clearance_m"), margin)
                         + ([band_missed] if band_missed else []))
    return out


def _certificate_missed(cert: float | None, margin: float) -> list[str]:
    """Why the certificate fails (none when it proves the margin, or was not run)."""
    if cert is None or (cert > 0 and cert >= margin):
        return []
    if cert <= 0:
        return ["certified clearance <= 0"]
    return [f"certified clearance {1000 * cert:.3f} mm < margin {1000 * margin:.3f} mm "
            f"(short by {1000 * (margin - cert):.3f} mm)"]


def cert_failed(checks: dict) -> bool:
    """The clearance certificate of ``checks`` is there and not > 0 (None: nothing to
    certify, no obstacle and no checked body pair)."""
    value = checks.get("certified_clearance_m")
    return value is not None and value <= 0
