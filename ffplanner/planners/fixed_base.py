"""The fixed-base baseline: plan in joint space as if the base did not turn, then execute.

Issue 5 ("Why free-floating planning matters"): a planner that ignores the base's reaction
plans the task geometrically, and the joint path it returns is executed on the
free-floating arm, whose base turns under zero angular momentum.

* planning (OMPL geometric ``RRTConnect``, ompl >= 2.0.1): state space
  ``RealVectorStateSpace(n)`` of the actuated joints within their limits; the base attitude
  is held at the start attitude ``theta1_0 = start_q[0]`` (the fixed-base assumption).  The
  configurations are the DEM's ``[theta1_0, q_a]`` (system CoM fixed at the origin), so the
  planner ignores the *rotational* reaction of the base only; the translational one is the
  DEM's and is kept.  Validity: :class:`~ffplanner.collision.world.SATWorld` (joint limits,
  obstacles, self-collision) of ``[theta1_0, q_a]``; motions are checked every
  ``resolution / 2`` rad (Euclidean, ``setLongestValidSegmentFraction``);
* goal: OMPL ``GoalStates``.  For an end-effector goal, the inverse-kinematics solutions
  with the base held at ``theta1_0`` (the last two DEM links in closed form, both elbows;
  the relative angles before them, for arms of more than two links, sampled from
  ``np.random.default_rng(seed)``), kept when valid.  Why goal states and not a
  ``GoalRegion`` on the end-effector distance: RRTConnect grows a second tree from the
  goal, so it needs a goal it can sample states from, and a fixed-base planner would reach
  the goal point itself (the tolerance is there for the free-floating planners, which
  cannot steer exactly).  For a joint goal the goal state is ``goal.q[1:]`` (a fixed-base
  planner cannot aim at a base attitude; the executed motion is judged on the full goal);
* no simplification: RRTConnect's path as found, interpolated linearly (as OMPL does in
  a real vector space) so that no joint moves more than ``resolution`` rad between samples;
* execution: the free base reacts with the attitude of
  :func:`ffplanner.core.momentum.attitude_along` (zero angular momentum from rest: the exact
  reaction to a perfectly tracked joint path, whatever its timing), and every sample
  ``[theta1(s), q_a(s)]`` is checked with the same world.

Outcomes (``Plan.status``): ``"solved"`` when the executed motion is collision-free
and ends in the scenario's goal region (luck), ``"collided"`` when a sample of it is
invalid, ``"missed"`` when it is collision-free but ends outside the goal region, and
``"failed"`` when RRTConnect finds no fixed-base path in the time budget.  A geometric path
has no torques: ``controls`` is empty (``duration`` 0) and ``states`` is ``None``; the
arrays are in :class:`FixedBaseMotion` (from :func:`fixed_base_motion`).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ffplanner.collision.world import SATWorld, min_clearance
from ffplanner.core.kinematics import end_effector, ik_last_two, workspace_radii
from ffplanner.core.momentum import attitude_along
from ffplanner.errors import InputError
from ffplanner.planners.ompl.control import ompl_session, planner_vertex_count, weak_callback
from ffplanner.plans.checks import goal_error, in_goal
from ffplanner.plans.plan import Plan
from ffplanner.problem.scenario import Scenario, load_scenario

__all__ = ["FIXED_BASE_PLANNERS", "FixedBaseMotion", "FixedBaseProblem", "fixed_base_ik",
           "fixed_base_motion", "interpolate_path", "solve_fixed_base"]

log = logging.getLogger("ffplanner.planners.fixed_base")

#: OMPL geometric planners supported
FIXED_BASE_PLANNERS = ("RRTConnect",)


def _import_ompl():
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"the fixed-base baseline needs the ompl package (pip install ompl): "
                         f"{exc}") from None
    return ob, og, ou


def fixed_base_ik(scenario: Scenario, theta1: float, rng: np.random.Generator,
                  count: int = 8, max_tries: int = 20000, batch: int = 256) -> np.ndarray:
    """Actuated-joint solutions (k, n), k <= ``count``, of the end-effector goal.

    The base attitude is ``theta1`` (fixed); the last two DEM links are solved in closed
    form (both elbow branches), the relative angles before them (arms of more than two
    links) are drawn from ``rng``.  Only solutions within the joint limits and valid in
    :class:`SATWorld` are kept, duplicates dropped.  An arm of two links has at most two
    solutions and uses no random numbers.  Returns an empty array when none is found.
    """
    model, dem = scenario.model, scenario.dem
    world = SATWorld(model, dem, scenario.obstacle_polygons)
    goal = np.asarray(scenario.goal.end_effector, dtype=float)
    n1 = model.n_bodies
    lo, hi = model.joint_lower, model.joint_upper
    n_free = n1 - 3  # relative angles between the base and the last two links
    found: list[np.ndarray] = []
    tries = 0
    while len(found) < count and tries < max_tries:
        k = 1 if n_free == 0 else min(batch, max_tries - tries)
        tries += k
        free = rng.uniform(lo[:n_free], hi[:n_free], size=(k, n_free))
        q_free = np.column_stack([np.full(k, theta1), free])
        for sign in (1.0, -1.0):  # both elbows, closed form (core.kinematics.ik_last_two)
            q, reach = ik_last_two(dem, q_free, goal, np.full(k, sign))
            qa = q[:, 1:]
            ok = reach & np.all((qa >= lo) & (qa <= hi), axis=1)
            for sol in qa[ok]:
                full = np.concatenate(([theta1], sol))
                if any(np.allclose(sol, f, atol=1e-9) for f in found):
                    continue
                if world.is_valid(full) and np.hypot(*(end_effector(dem, full) - goal)) < 1e-9:
                    found.append(sol)
                if len(found) >= count:
                    break
            if len(found) >= count:
                break
        if n_free == 0:
            break  # closed form: nothing more to sample
    return np.array(found, dtype=float).reshape(-1, n1 - 1)


def interpolate_path(waypoints: np.ndarray, step: float) -> np.ndarray:
    """Linear interpolation of joint ``waypoints`` (K, n): no joint moves more than ``step``.

    Each segment is cut into ``ceil(max |dq| / step)`` equal pieces; the waypoints are kept.
    """
    W = np.atleast_2d(np.asarray(waypoints, dtype=float))
    pieces = [W[:1]]
    for p, q in zip(W[:-1], W[1:]):
        m = max(1, math.ceil(float(np.abs(q - p).max()) / step))
        t = np.arange(1, m + 1)[:, None] / m
        pieces.append(p + t * (q - p))
    return np.concatenate(pieces, axis=0)


@dataclass
class FixedBaseMotion:
    """A fixed-base plan and its execution on the free-floating arm (arrays in rad).

    ``waypoints`` (K, n): RRTConnect's joint path (empty when it failed); ``qa`` (N, n): the
    interpolated joint path; ``planned`` and ``executed`` (N, n+1): the DEM configurations
    the planner assumed (``[theta1_0, qa]``) and the free-floating arm's
    (``[attitude_along, qa]``); ``executed_valid`` (N,): SATWorld validity of each executed
    sample.  ``result`` is the :class:`Plan` (its status and checks).
    """

    result: Plan
    theta1_0: float
    goal_states: np.ndarray
    waypoints: np.ndarray
    qa: np.ndarray
    planned: np.ndarray
    executed: np.ndarray
    executed_valid: np.ndarray


class FixedBaseProblem:
    """The OMPL geometric setup of one scenario with the base attitude held at the start's.

    Kept as an object so the Python callables OMPL holds stay alive as long as the setup.
    Raises :class:`InputError` (naming the scenario file and field) when the start is not
    at rest or invalid with the fixed base, or when no valid goal state exists.
    """

    def __init__(self, scenario: Scenario, planner: str = "RRTConnect", seed: int = 0,
                 resolution: float = 0.005, goal_count: int = 8):
        if planner not in FIXED_BASE_PLANNERS:
            raise InputError(f"unknown fixed-base planner {planner!r} (one of "
                             f"{', '.join(FIXED_BASE_PLANNERS)})", field="planner")
        if not math.isfinite(resolution) or resolution <= 0:
            raise InputError(f"must be finite and > 0 (got {resolution!r})", field="resolution")
        if scenario.model.n_actuated < 2:
            raise InputError("the fixed-base baseline needs at least two actuated joints",
                             source=scenario.source, field="model")
        ob, og, _ = _import_ompl()
        self.scenario = scenario
        self.planner_name = planner
        self.resolution = float(resolution)
        model = scenario.model
        self.n = model.n_actuated
        src = scenario.source
        self.world = SATWorld(model, scenario.dem, scenario.obstacle_polygons)
        if scenario.start_dq is not None and np.any(scenario.start_dq != 0):
            raise InputError("the fixed-base baseline needs a start at rest (zero momentum)",
                             source=src, field="start.dq")
        self.theta1_0 = float(scenario.start_q[0])
        self.start_qa = np.asarray(scenario.start_q[1:], dtype=float)
        if not self.world.is_valid(scenario.start_q):
            raise InputError("start configuration is in collision (or outside the joint "
                             "limits)", source=src, field="start.q")
        self.goal_states = self._goal_states(np.random.default_rng(seed), goal_count)
        self.checks = 0

        space = ob.RealVectorStateSpace(self.n)
        bounds = ob.RealVectorBounds(self.n)
        for i in range(self.n):
            bounds.setLow(i, float(model.joint_lower[i]))
            bounds.setHigh(i, float(model.joint_upper[i]))
        space.setBounds(bounds)
        # motion checks every resolution / 2 rad (Euclidean), finer than the execution's
        space.setLongestValidSegmentFraction(0.5 * self.resolution / space.getMaximumExtent())
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(weak_callback(self, "state_valid"))  # no cycle via C++
        si = ss.getSpaceInformation()
        self.space, self.ss, self.si = space, ss, si
        start = si.allocState()
        self._write(start, self.start_qa)
        ss.addStartState(start)
        goal = ob.GoalStates(si)
        for g in self.goal_states:
            s = si.allocState()
            self._write(s, g)
            goal.addState(s)
        self.goal = goal
        ss.setGoal(goal)
        self.planner = og.RRTConnect(si)
        ss.setPlanner(self.planner)

    def _goal_states(self, rng: np.random.Generator, count: int) -> np.ndarray:
        sc = self.scenario
        g = sc.goal
        if g.q is not None:
            qa = np.asarray(g.q[1:], dtype=float)
            if not self.world.is_valid(np.concatenate(([self.theta1_0], qa))):
                raise InputError("goal joint angles are in collision (or outside the limits) "
                                 f"with the base held at the start attitude {self.theta1_0:g}",
                                 source=sc.source, field="goal.q")
            return qa[None]
        ee = np.asarray(g.end_effector, dtype=float)
        r_min, r_max = workspace_radii(sc.dem)
        r = float(np.hypot(*ee))
        if not r_min <= r <= r_max:
            raise InputError(f"end-effector goal [{ee[0]:.4f}, {ee[1]:.4f}] is out of reach: "
                             f"distance {r:.4f} m from the CoM, workspace {r_min:.4f}.."
                             f"{r_max:.4f} m", source=sc.source, field="goal.end_effector")
        sols = fixed_base_ik(sc, self.theta1_0, rng, count=count)
        if not len(sols):
            raise InputError(f"end-effector goal [{ee[0]:.4f}, {ee[1]:.4f}]: no valid "
                             "inverse-kinematics solution with the base held at the start "
                             f"attitude {self.theta1_0:g}", source=sc.source,
                             field="goal.end_effector")
        return sols

    # ------------------------------------------------------------ state <-> numpy
    def _read(self, state: Any) -> np.ndarray:
        return np.array([state[i] for i in range(self.n)], dtype=float)

    def _write(self, state: Any, x: np.ndarray) -> None:
        for i, v in enumerate(x):
            state[i] = float(v)

    def fixed(self, qa: np.ndarray) -> np.ndarray:
        """DEM configurations ``[theta1_0, qa]`` (..., n+1) of joint configurations ``qa``."""
        qa = np.asarray(qa, dtype=float)
        return np.concatenate([np.full(qa.shape[:-1] + (1,), self.theta1_0), qa], axis=-1)

    def state_valid(self, state: Any) -> bool:
        """OMPL StateValidityChecker: SATWorld validity with the base at ``theta1_0``."""
        self.checks += 1
        return self.world.is_valid(self.fixed(self._read(state)))

    # ------------------------------------------------------------ planning, execution
    def plan(self, time_budget: float) -> tuple[np.ndarray | None, str, float]:
        """RRTConnect for ``time_budget`` s: (joint waypoints (K, n) or None, status, s)."""
        t0 = time.perf_counter()
        self.ss.setup()
        status = self.ss.solve(float(time_budget))
        elapsed = time.perf_counter() - t0
        if not self.ss.haveExactSolutionPath():
            return None, str(status), elapsed
        path = self.ss.getSolutionPath()
        waypoints = np.array([self._read(s) for s in path.getStates()]).reshape(-1, self.n)
        return waypoints, str(status), elapsed

    def execute(self, qa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The free-floating execution of joint path ``qa`` (N, n): (configs, validity)."""
        theta = attitude_along(self.scenario.dem, self.theta1_0, qa)
        Q = np.column_stack([theta, qa])
        return Q, self.world.valid(Q)

    def planner_nodes(self) -> int:
        """States in both RRTConnect trees (-1 if PlannerData is unavailable)."""
        return planner_vertex_count(self.si, self.planner)

    def collision_kind(self, q: np.ndarray) -> str:
        """What an invalid configuration violates: joint limit, self-collision or obstacle."""
        if not bool(self.world.within_limits(q)):
            return "joint limit"
        if not SATWorld(self.scenario.model, self.scenario.dem).is_valid(q):
            return "self"
        return "obstacle"


def _options(scenario: Scenario) -> tuple[str, float]:
    """The scenario's integrator and dt (recorded in the result; a path has no dynamics)."""
    from ffplanner.planners.rrt import PlannerOptions

    opts = PlannerOptions.from_dict(scenario.planner, source=scenario.source)
    return opts.integrator, opts.dt


def fixed_base_motion(scenario: Scenario | str | None = None, seed: int = 0,
                      time_budget: float = 10.0, planner: str = "RRTConnect",
                      resolution: float = 0.005, goal_count: int = 8,
                      ompl_log: bool = False) -> FixedBaseMotion:
    """Plan with the base fixed (RRTConnect, ``time_budget`` s), execute on the free base.

    ``seed`` seeds OMPL (``RNG.setSeed(seed + 1)``; OMPL rejects 0) and the goal states'
    generator; a trial that finds a path within the budget is reproducible.
    ``resolution`` [rad] is the largest joint step between the executed (and checked)
    samples.  See the module docstring for the outcomes.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if (isinstance(time_budget, bool) or not isinstance(time_budget, (int, float))
            or not math.isfinite(time_budget) or time_budget <= 0):
        raise InputError(f"must be finite and > 0 (got {time_budget!r})", field="--time-budget")
    integrator, dt = _options(scenario)
    with ompl_session(seed, ompl_log):
        problem = FixedBaseProblem(scenario, planner, seed=seed, resolution=resolution,
                                   goal_count=goal_count)
        waypoints, ompl_status, elapsed = problem.plan(time_budget)
        nodes = problem.planner_nodes()
    n = problem.n
    stats: dict[str, Any] = {
        "nodes": nodes, "iterations": problem.checks, "restarts": 0, "time_s": elapsed,
        "ompl_status": ompl_status, "planner": f"fixed-base-{planner}",
        "goal_states": len(problem.goal_states)}
    result = Plan(
        status="failed", scenario=scenario, integrator=integrator, dt=dt,
        start_state=scenario.start_state, stats=stats, seed=seed,
        options={"fixed_base": planner, "time_budget": time_budget, "resolution": resolution,
                 "goal_count": goal_count})
    empty = np.zeros((0, n))
    motion = FixedBaseMotion(result=result, theta1_0=problem.theta1_0,
                             goal_states=problem.goal_states, waypoints=empty, qa=empty,
                             planned=np.zeros((0, n + 1)), executed=np.zeros((0, n + 1)),
                             executed_valid=np.zeros(0, dtype=bool))
    if waypoints is None:
        result.message = f"no fixed-base path in {time_budget:g} s ({ompl_status})"
        return motion

    qa = interpolate_path(waypoints, problem.resolution)
    planned = problem.fixed(qa)
    executed, valid = problem.execute(qa)
    motion.waypoints, motion.qa, motion.planned = waypoints, qa, planned
    motion.executed, motion.executed_valid = executed, valid
    seg = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    stats["path_length_rad"] = float(seg.sum())
    stats["waypoints"] = int(len(waypoints))
    stats["samples"] = int(len(qa))

    bad = np.flatnonzero(~valid)
    collision_free = bad.size == 0
    final = executed[-1]
    err = goal_error(scenario, final)
    reached = in_goal(scenario, final)
    dtheta = executed[:, 0] - problem.theta1_0
    checks: dict[str, Any] = {
        "goal_error_m": err,
        "collision_free": bool(collision_free),
        "reached_goal": bool(reached),
        "min_clearance_m": (float(min_clearance(problem.world, executed))
                            if collision_free else 0.0),
        "resimulated": False,
        "executed": "free-floating, zero angular momentum (ffplanner.core.momentum.attitude_along)",
        "fixed_base_valid": bool(np.all(problem.world.valid(planned))),
        "fixed_base_goal_error_m": goal_error(scenario, planned[-1]),
        "theta1_fixed_rad": problem.theta1_0,
        "theta1_final_rad": float(final[0]),
        "attitude_change_rad": float(dtheta[-1]),
        "max_attitude_change_rad": float(np.abs(dtheta).max()),
        "first_invalid_sample": int(bad[0]) if bad.size else -1,
        "first_invalid_fraction": float(bad[0] / (len(qa) - 1)) if bad.size else None,
        "collision": problem.collision_kind(executed[bad[0]]) if bad.size else None,
    }
    if not math.isfinite(checks["min_clearance_m"]):
        checks["min_clearance_m"] = None  # no obstacles (JSON has no inf)
    result.checks = checks
    if not collision_free:
        result.status = "collided"
        result.message = (f"fixed-base path executed on the free base collides "
                          f"({checks['collision']}) at sample {bad[0]} of {len(qa)} "
                          f"(base turned {dtheta[bad[0]]:+.3f} rad)")
    elif not reached:
        result.status = "missed"
        result.message = (f"fixed-base path executed on the free base misses the goal by "
                          f"{err:.4g} (base turned {dtheta[-1]:+.3f} rad)")
    else:
        result.status = "solved"
        result.message = (f"fixed-base path executed on the free base reaches the goal "
                          f"(error {err:.4g}, base turned {dtheta[-1]:+.3f} rad)")
    return motion


def solve_fixed_base(scenario: Scenario | str | None = None, seed: int = 0,
                     time_budget: float = 10.0, planner: str = "RRTConnect",
                     resolution: float = 0.005, goal_count: int = 8,
                     ompl_log: bool = False) -> Plan:
    """The :class:`Plan` of :func:`fixed_base_motion` (same arguments)."""
    return fixed_base_motion(scenario, seed=seed, time_budget=time_budget, planner=planner,
                             resolution=resolution, goal_count=goal_count,
                             ompl_log=ompl_log).result
