"""The certificate a refined plan must hold, exactly as a planned one.

A torque sequence is valid when its forward re-simulation at the plan's ``dt`` with the
plan's integrator

* meets every goal condition at the final state (:func:`~ffplanner.planner.checks.goal_report`),
* stays within the joint limits and the joint-rate bound and is collision-free at every step
  against the obstacles grown by the planner's ``clearance`` (self-collision included),
* keeps every torque within its limit,
* passes the DOP853 re-simulation (:func:`~ffplanner.planner.checks.continuous_check`), and
* has a positive continuous-time clearance certificate (``certified_clearance_m``).

``kinds`` says what failed, so the driver knows what to tighten: ``goal``, ``collision``
(including a non-positive clearance certificate), ``limits`` (joint limits or rate bound),
``torque``, ``continuous``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..collision.world import SATWorld, inflate_polygon
from ..planner.checks import continuous_check, goal_report, resimulate
from ..planner.result import Control
from ..scenario import Scenario
from .clearance import ClearanceTerms

__all__ = ["Certificate", "certify", "certified_clearance_bound"]


@dataclass
class Certificate:
    """Outcome of :func:`certify`: ``ok`` only if every condition holds."""

    ok: bool
    checks: dict
    reasons: list[str] = field(default_factory=list)  # one line per failed condition
    kinds: set[str] = field(default_factory=set)
    states: np.ndarray | None = None  # state after each control
    trajectory: np.ndarray | None = None  # every step, the start included


def _lever(terms: ClearanceTerms) -> float:
    """An upper bound L [m/rad] on |d p / d q_j| for any point p of any body (see
    :mod:`ffplanner.refine.clearance`): |dp/dt| <= L sum_j |dq_j|."""
    a_max = np.maximum(np.abs(terms.W), np.abs(terms.W - terms.lengths))
    radius = max(float(np.hypot(*terms.shapes[i, : terms.shape_n[i]].T).max())
                 for i in range(len(terms.shape_n)))
    return float(a_max.sum() + radius)


def certified_clearance_bound(scenario: Scenario, obstacles: Sequence[np.ndarray],
                              trajectory: np.ndarray, dt: float) -> float:
    """A lower bound [m] on the clearance (obstacles and non-adjacent bodies) over the
    continuous motion through the samples ``trajectory`` (K, 2(n+1)) taken every ``dt``.

    Between two samples a body point moves at most ``L |dq|_1`` per second (``L`` from
    :func:`_lever`; twice that for a pair of bodies), with the rate taken as the larger of
    the two samples' plus 10 %: the distance of each pair is at least the mean of its two
    sampled values minus ``v dt / 2``.
    """
    n1 = scenario.model.n_bodies
    terms = ClearanceTerms(scenario.model, scenario.dem, obstacles)
    if terms.n_terms == 0:
        return math.inf
    D = np.array([terms.distances(x[:n1]) for x in trajectory])  # (K, P)
    speed = np.abs(trajectory[:, n1:]).sum(axis=1)
    v = 1.1 * _lever(terms) * np.maximum(speed[:-1], speed[1:])  # (K-1,) m/s
    factor = np.ones(terms.n_terms)
    factor[terms.n_obstacle_pairs:] = 2.0  # both bodies move
    if len(D) == 1:
        return float(D.min())
    low = 0.5 * (D[:-1] + D[1:]) - 0.5 * dt * v[:, None] * factor
    return float(min(low.min(), D.min()))


def _step_failure(scenario: Scenario, world: SATWorld, x: np.ndarray, max_speed: float
                  ) -> tuple[str, str]:
    n1 = scenario.model.n_bodies
    if not world.within_limits(x[:n1]):
        return "limits", "joint limit exceeded"
    if np.abs(x[n1:]).max() > max_speed:
        return "limits", f"joint rate {np.abs(x[n1:]).max():.3g} rad/s > {max_speed:g}"
    return "collision", "collision"


def certify(scenario: Scenario, controls: list[Control], dt: float, integrator: str,
            clearance: float, max_speed: float, start_state: np.ndarray | None = None,
            continuous: bool = True) -> Certificate:
    """Check ``controls`` as the planner checks a solved plan (see the module)."""
    obstacles = [inflate_polygon(o, clearance) for o in scenario.obstacle_polygons]
    world = SATWorld(scenario.model, scenario.dem, obstacles)
    true_world = (world if clearance == 0 else
                  SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons))
    sim = resimulate(scenario, world, controls, dt, integrator, max_speed, start_state)
    checks = sim.checks(true_world)
    report = goal_report(scenario, sim.trajectory[-1])
    checks.update(report.checks())
    reasons: list[str] = []
    kinds: set[str] = set()
    if not sim.valid:
        step = sim.first_invalid_step
        kind, why = _step_failure(scenario, world, sim.trajectory[step], max_speed)
        kinds.add(kind)
        reasons.append(f"{why} at t = {step * dt:.3f} s")
    if not report.met:
        kinds.add("goal")
        reasons += report.missed()
    lim = scenario.model.torque_limits
    over = [c for c in controls if np.any(np.abs(c.tau) > lim * (1 + 1e-12))]
    checks["torque_within_limits"] = not over
    if over:
        kinds.add("torque")
        reasons.append(f"{len(over)} controls beyond the torque limits")
    if continuous and not kinds:
        cont = continuous_check(scenario, world, controls, dt)
        checks["continuous"] = cont
        if not cont["ok"]:
            kinds.add("continuous")
            reasons.append("the DOP853 re-simulation "
                           + ("collides" if not cont["collision_free"] else "misses the goal"))
    if not kinds:
        # SWAP: ffplanner.collision.certificate.certified_clearance(world, trajectory, dt,
        # taus) when it lands on main (this local bound stands in for it)
        cert = certified_clearance_bound(scenario, obstacles, sim.trajectory, dt)
        checks["certified_clearance_m"] = cert
        if not cert > 0:
            kinds.add("collision")
            reasons.append(f"clearance certificate {cert:.4g} m is not positive")
    return Certificate(ok=not kinds, checks=checks, reasons=reasons, kinds=kinds,
                       states=sim.states, trajectory=sim.trajectory)
