"""OMPL's kinodynamic (control-based) planners on our problems: RRT, KPIECE1 and EST.

The problem is ours; only the search is OMPL's (ompl >= 2.0.1, nanobind bindings):

* state space: ``RealVectorStateSpace(2(n+1))`` = ``[q, dq]``; the base attitude theta1
  within ``[-4 pi, 4 pi]`` (not wrapped: it is a relative angle of a free base and moves
  little), the actuated joints within their limits, every rate within ``+-max_speed``;
* control space: ``RealVectorControlSpace(n)`` within the torque limits (continuous
  torques; ``quantize`` snaps them to ``k`` evenly spread levels to mimic ours);
* state propagator: our DEM integrated by :class:`~ffplanner.integrators.BatchPropagator`
  (same integrator and ``dt``); one OMPL control is one of our edges (propagation step
  ``steps * dt``, control duration 1..1);
* validity: OMPL checks only the states an edge ends in, so the propagator checks every
  intermediate step of the edge with :class:`~ffplanner.collision.world.SATWorld` (and the
  rate bound) and returns a state flagged invalid (rates far out of bounds) when any step
  fails; the validity checker rejects flagged, out-of-bounds and colliding states;
* goal: a ``GoalRegion`` whose ``distanceGoal`` is :func:`ffplanner.planner.checks.goal_error`
  and whose threshold is the scenario's tolerance (the same region as ``in_goal``);
* budget: ``solve(time_budget)`` seconds of wall-clock time, seeded with ``RNG.setSeed``.

An exact solution's controls are re-simulated forward with
:func:`ffplanner.planner.checks.resimulate`; the result is ``"solved"`` only if that
verification passes.
"""

from __future__ import annotations

import logging
import math
import time
import weakref
from contextlib import contextmanager
from typing import Any

import numpy as np

from ..collision.world import SATWorld
from ..errors import InputError
from ..integrators import BatchPropagator
from ..kinematics import end_effector
from ..planner.checks import goal_error, in_goal, resimulate
from ..planner.result import Control, PlanResult
from ..scenario import Scenario, load_scenario

__all__ = ["OMPL_PLANNERS", "OmplProblem", "solve_ompl"]

log = logging.getLogger("ffplanner.baselines.ompl")

#: planners supported (SST and PDST have no constructor in the 2.0.1 bindings)
OMPL_PLANNERS = ("RRT", "KPIECE1", "EST")

#: rates of a state flagged invalid by the propagator (far outside the +-max_speed bounds)
INVALID_RATE = 1.0e6

#: KPIECE1 projection cell size [m] (end-effector plane)
EE_CELL = 0.05


def _import_ompl():
    try:
        from ompl import base as ob
        from ompl import control as oc
        from ompl import util as ou
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"the OMPL baselines need the ompl package (pip install ompl): {exc}"
                         ) from None
    return ob, oc, ou


class OmplProblem:
    """The OMPL setup of one scenario (state/control spaces, propagator, checker, goal).

    Kept as an object so the Python callables and subclass instances that OMPL holds stay
    alive as long as the setup does.  What OMPL holds refers back to the problem only
    weakly (:func:`weak_callback`), so no reference cycle runs through C++, where Python's
    garbage collector cannot see it: a dropped problem is freed (nanobind reports nothing
    leaked at exit).
    """

    def __init__(self, scenario: Scenario, planner: str = "RRT", dt: float = 0.005,
                 steps: int = 30, max_speed: float = 2.0, integrator: str = "rk4",
                 quantize: int | None = None):
        if planner not in OMPL_PLANNERS:
            raise InputError(f"unknown OMPL planner {planner!r} (one of "
                             f"{', '.join(OMPL_PLANNERS)})", field="planner")
        ob, oc, _ = _import_ompl()
        self.scenario = scenario
        self.planner_name = planner
        self.dt = float(dt)
        self.steps = int(steps)
        self.max_speed = float(max_speed)
        self.integrator = integrator
        self.quantize = quantize
        model = scenario.model
        self.n1 = model.n_bodies
        self.n = model.n_actuated
        self.limits = np.asarray(model.torque_limits, dtype=float)
        self.world = SATWorld(model, scenario.dem, scenario.obstacle_polygons)
        self.prop = BatchPropagator(scenario.dem, dt=self.dt, method=integrator)
        g = scenario.goal
        self.goal_tol = float(g.tolerance if g.end_effector is not None else g.q_tolerance)

        dim = 2 * self.n1
        self.lo = np.concatenate(([-4 * math.pi], model.joint_lower,
                                  np.full(self.n1, -self.max_speed)))
        self.hi = np.concatenate(([4 * math.pi], model.joint_upper,
                                  np.full(self.n1, self.max_speed)))
        space = ob.RealVectorStateSpace(dim)
        bounds = ob.RealVectorBounds(dim)
        for i in range(dim):
            bounds.setLow(i, float(self.lo[i]))
            bounds.setHigh(i, float(self.hi[i]))
        space.setBounds(bounds)
        cspace = oc.RealVectorControlSpace(space, self.n)
        cbounds = ob.RealVectorBounds(self.n)
        for i in range(self.n):
            cbounds.setLow(i, -float(self.limits[i]))
            cbounds.setHigh(i, float(self.limits[i]))
        cspace.setBounds(cbounds)
        self.space, self.cspace = space, cspace
        self.projection = None
        if planner == "KPIECE1":
            self.projection = _ee_projection_class(ob)(space, weakref.proxy(self))
            space.registerDefaultProjection(self.projection)

        ss = oc.SimpleSetup(cspace)
        ss.setStatePropagator(weak_callback(self, "propagate_state"))
        ss.setStateValidityChecker(weak_callback(self, "state_valid"))
        si = ss.getSpaceInformation()
        si.setPropagationStepSize(self.steps * self.dt)
        si.setMinMaxControlDuration(1, 1)
        self.ss, self.si = ss, si

        start = si.allocState()
        self._write(start, scenario.start_state)
        ss.addStartState(start)
        self.goal = _goal_class(ob)(si, weakref.proxy(self))
        ss.setGoal(self.goal)
        self.planner = {"RRT": oc.RRT, "KPIECE1": oc.KPIECE1, "EST": oc.EST}[planner](si)
        ss.setPlanner(self.planner)
        self.propagations = 0

    # ------------------------------------------------------------ state <-> numpy
    def _read(self, state: Any) -> np.ndarray:
        return np.array([state[i] for i in range(2 * self.n1)], dtype=float)

    def _write(self, state: Any, x: np.ndarray) -> None:
        for i, v in enumerate(x):
            state[i] = float(v)

    # ------------------------------------------------------------ callbacks
    def torques(self, control: Any) -> np.ndarray:
        """The torques of an OMPL control (snapped to ``quantize`` levels if set)."""
        tau = np.array([control[i] for i in range(self.n)], dtype=float)
        tau = np.clip(tau, -self.limits, self.limits)
        if self.quantize:
            levels = self.quantize - 1
            tau = np.round((tau + self.limits) / (2 * self.limits) * levels)
            tau = tau / levels * 2 * self.limits - self.limits
        return tau

    def edge(self, x: np.ndarray, tau: np.ndarray, duration: float) -> tuple[np.ndarray, bool]:
        """Integrate ``tau`` from ``x`` for ``duration`` [s]: (end state, every step valid)."""
        steps = max(1, int(round(abs(duration) / self.dt)))
        traj = self.prop.propagate(x, tau[None], steps)[0]
        ok = bool(np.all(np.isfinite(traj)))
        ok = ok and bool(np.all(np.abs(traj[:, self.n1:]) <= self.max_speed))
        ok = ok and bool(self.world.valid_paths(traj[None, :, :self.n1])[0])
        return traj[-1], ok

    def propagate_state(self, state: Any, control: Any, duration: float, result: Any) -> None:
        """OMPL StatePropagator: one edge of our dynamics, flagged invalid if any step is."""
        self.propagations += 1
        x_end, ok = self.edge(self._read(state), self.torques(control), duration)
        if not ok:
            x_end = x_end.copy()
            x_end[self.n1:] = INVALID_RATE
        self._write(result, x_end)

    def valid_array(self, x: np.ndarray) -> bool:
        """Validity of one state: within the bounds and collision-free."""
        if not np.all(np.isfinite(x)) or np.any(x < self.lo) or np.any(x > self.hi):
            return False
        return bool(self.world.valid(x[None, :self.n1])[0])

    def state_valid(self, state: Any) -> bool:
        """OMPL StateValidityChecker."""
        return self.valid_array(self._read(state))

    def goal_distance(self, x: np.ndarray) -> float:
        """Distance to the goal region's centre: end-effector [m] or max joint error [rad]."""
        return goal_error(self.scenario, x)

    # ------------------------------------------------------------ solution
    def solution(self) -> tuple[list[Control], np.ndarray]:
        """The controls and states (after each control) of the solution path."""
        path = self.ss.getSolutionPath()
        controls = [Control(tau=self.torques(path.getControl(i)),
                            steps=max(1, int(round(path.getControlDuration(i) / self.dt))))
                    for i in range(path.getControlCount())]
        states = np.array([self._read(path.getState(i))
                           for i in range(1, path.getStateCount())]).reshape(-1, 2 * self.n1)
        return controls, states

    def planner_nodes(self) -> int:
        """States in the planner's data structure (-1 if PlannerData is unavailable)."""
        return planner_vertex_count(self.si, self.planner)


def weak_callback(obj: Any, method: str):
    """``obj.method`` as a plain function that holds ``obj`` weakly, for OMPL to keep.

    A bound method handed to OMPL would make a reference cycle through C++ (the object
    holds the OMPL setup, which holds the method, which holds the object) that Python's
    garbage collector cannot break: the setup would live until exit, where nanobind
    reports it as leaked.
    """
    ref = weakref.ref(obj)

    def call(*args: Any) -> Any:
        return getattr(ref(), method)(*args)

    call.__name__ = method
    return call


@contextmanager
def ompl_session(seed: int, ompl_log: bool = False):
    """OMPL's global RNG seeded (``seed + 1``: OMPL reads 0 as "unseeded") and its log
    silenced unless ``ompl_log``, for the duration of a ``with`` block."""
    _, _, ou = _import_ompl()
    level = ou.getLogLevel()
    if not ompl_log:
        ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed) + 1)
        yield
    finally:
        ou.setLogLevel(level)


def planner_vertex_count(si, planner) -> int:
    """Vertices of an OMPL planner's PlannerData (-1 if the bindings cannot give it)."""
    ob, _, _ = _import_ompl()
    try:
        pd = ob.PlannerData(si)
        planner.getPlannerData(pd)
        return int(pd.numVertices())
    except Exception as exc:  # noqa: BLE001 - binding differences between versions
        log.debug("PlannerData unavailable: %s", exc)
        return -1


def _goal_class(ob):
    class EEGoal(ob.GoalRegion):
        """The scenario's goal region: ``goal_error(state) <= tolerance``."""

        def __init__(self, si, problem: OmplProblem):
            super().__init__(si)
            self.problem = problem
            self.setThreshold(problem.goal_tol)

        def distanceGoal(self, state) -> float:  # noqa: N802 - OMPL's name
            return self.problem.goal_distance(self.problem._read(state))

    return EEGoal


def _ee_projection_class(ob):
    class EEProjection(ob.ProjectionEvaluator):
        """KPIECE1's projection: the end-effector position (2-D, inertial frame).

        Why this one: the goal is a disc in the end-effector plane, so the end effector is
        the low-dimensional summary of progress that matters; KPIECE1 spreads exploration
        over grid cells of the projection, and cells of the end-effector plane make it
        cover the workspace (reaching round the obstacles) instead of the 2(n+1)-D state
        space, whose rates and redundant attitude say little about progress.  It is also
        what our own planner samples (``sampling: workspace``).  Cells: ``EE_CELL`` m.
        """

        def __init__(self, space, problem: OmplProblem):
            super().__init__(space)
            self.problem = problem

        def getDimension(self) -> int:  # noqa: N802 - OMPL's name
            return 2

        def project(self, state, projection) -> None:
            p = self.problem
            q = np.array([state[i] for i in range(p.n1)], dtype=float)
            ee = end_effector(p.scenario.dem, q)
            projection[0] = float(ee[0])
            projection[1] = float(ee[1])

    return EEProjection


def _set_cell_size(projection: Any, size: float) -> None:
    """Scale the (inferred) cell sizes of a 2-D projection to ``size`` per dimension."""
    cells = list(projection.getCellSizes())
    if cells and cells[0] > 0:
        projection.mulCellSizes(size / cells[0])
        cells = list(projection.getCellSizes())
    log.debug("KPIECE1 projection cell sizes %s", cells)


def solve_ompl(scenario: Scenario | str | None = None, planner: str = "RRT", seed: int = 0,
               time_budget: float = 10.0, dt: float = 0.005, steps: int = 30,
               max_speed: float = 2.0, integrator: str = "rk4", quantize: int | None = None,
               ompl_log: bool = False) -> PlanResult:
    """Plan with OMPL's control ``planner`` ("RRT", "KPIECE1" or "EST") in ``time_budget`` s.

    ``seed`` seeds OMPL's generator (``RNG.setSeed(seed + 1)``; OMPL rejects 0): a trial
    that ends with an exact solution is reproducible, one that runs out of time depends on
    the machine's speed.  OMPL's own log is silenced unless ``ompl_log``.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if not math.isfinite(time_budget) or time_budget <= 0:
        raise InputError(f"must be finite and > 0 (got {time_budget!r})", field="--time-budget")
    with ompl_session(seed, ompl_log):
        problem = OmplProblem(scenario, planner, dt=dt, steps=steps, max_speed=max_speed,
                              integrator=integrator, quantize=quantize)
        base = {"status": "failed", "scenario": scenario.to_dict(), "integrator": integrator,
                "dt": dt, "start_state": scenario.start_state,
                "options": {"ompl": planner, "time_budget": time_budget, "dt": dt,
                            "steps": steps, "max_speed": max_speed, "integrator": integrator,
                            "quantize": quantize},
                "seed": seed}
        if not problem.valid_array(scenario.start_state):
            return PlanResult(**base, message="start state is invalid")
        t0 = time.perf_counter()
        problem.ss.setup()
        if problem.projection is not None:  # the registered copy is the one KPIECE1 uses
            _set_cell_size(problem.space.getDefaultProjection(), EE_CELL)
        status = problem.ss.solve(float(time_budget))
        elapsed = time.perf_counter() - t0
        exact = bool(problem.ss.haveExactSolutionPath())
        nodes = problem.planner_nodes()
        stats = {"nodes": nodes, "iterations": problem.propagations, "restarts": 0,
                 "time_s": elapsed, "ompl_status": str(status), "planner": f"ompl-{planner}"}
        result = PlanResult(**base, stats=stats)
        if not exact:
            result.message = f"no exact solution in {time_budget:g} s ({status})"
            if problem.ss.haveSolutionPath():
                _, states = problem.solution()
                if len(states):
                    result.checks["best_goal_error"] = problem.goal_distance(states[-1])
            return result
        controls, states = problem.solution()
        result.controls, result.states = controls, states
        sim = resimulate(scenario, problem.world, controls, dt, integrator, max_speed=max_speed)
        result.checks = sim.checks(problem.world)
        if sim.valid and sim.reached and in_goal(scenario, sim.trajectory[-1]):
            result.status = "solved"
            result.message = f"solved by OMPL {planner} in {elapsed:.2f} s"
        else:
            why = (f"invalid at step {sim.first_invalid_step}" if not sim.valid
                   else f"misses the goal by {sim.goal_error:.4g}")
            result.message = f"OMPL {planner} solution fails re-simulation ({why})"
            log.warning("%s", result.message)
        return result
