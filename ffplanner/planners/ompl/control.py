"""OMPL's kinodynamic (control-based) planners on our problems: RRT, KPIECE1 and EST.

The problem is ours; only the search is OMPL's (ompl >= 2.0.1, nanobind bindings).  Two
setups (``setup``), the state layouts and goals of :mod:`.ompl_spaces`:

* ``fair`` (``bench --planner ompl-RRT``, issue 13): the base attitude as SO(2) in a compound
  state space weighted like our default metric; a ``GoalSampleableRegion`` whose samples
  are our own IK goal roots (at rest, at the asked attitude), drawn by RRT with our goal
  bias (``goal_bias``, 0.15) and by EST with its own (0.05: the bindings expose no setter);
  goals checked along every edge, at every integration step, as our planner's mid-edge
  goal stop does (an edge that enters the goal region with every tolerance scaled by 0.9
  ends there: the propagator returns that state and the solution's last control is cut
  at that step);
* ``basic`` (``ompl-RRT-v1``, the first baseline): one real vector, theta_1 on
  [-4 pi, 4 pi] in a plain Euclidean distance, a ``GoalRegion`` OMPL cannot sample, goals
  checked at edge ends only.

Both: controls are continuous torques within the limits (``quantize`` snaps them to ``k``
levels); the state propagator is our DEM integrated by
:class:`~ffplanner.core.integrators.BatchPropagator` (same integrator and ``dt`` as ours), one
OMPL control = one of our edges (``steps * dt`` seconds); it checks every intermediate step
with the SAT world (a tree's for two arms: :func:`~ffplanner.collision.tree_world.make_sat_world`;
theta_1 kept in a path band when the scenario has one) and the rate bound and returns a state
flagged invalid (rates far out of bounds) when one fails; the goal region holds exactly
when every goal condition does.  OMPL's directed control sampler draws ONE random control
per expansion (our planner integrates 9 and keeps the best): the 2.0.x bindings have no
constructor for ``SimpleDirectedControlSampler(si, k)`` nor a ``DirectedControlSampler`` to
subclass, so k cannot be raised from Python (docs/ompl-fair.md; the ablation's ``m: 1`` gives
ours one candidate per expansion instead).  A solution passes the same verification as our
plans: the forward re-simulation, the DOP853 re-simulation and the clearance certificate;
one that fails is demoted as ours are (OMPL's search goes on in the same tree for the time
left).

Work per trial (``stats``): ``steps_propagated`` (integration steps of one state, the unit
shared with our planner), ``callback_time_s`` and ``callback_share`` (the wall time OMPL
spent in our Python callbacks — propagation, validity, goal distance and samples,
projection — over the search's wall time).
"""

from __future__ import annotations

import logging
import math
import time
import weakref
from contextlib import contextmanager
from typing import Any

import numpy as np

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.core.integrators import BatchPropagator
from ffplanner.errors import InputError
from ffplanner.planners.ompl.spaces import (
    SETUPS,
    StateLayout,
    ee_projection_class,
    goal_class,
    scaled_goal_distance,
)
from ffplanner.plans.band import BandWorld
from ffplanner.plans.checks import goal_error, goal_met_steps
from ffplanner.plans.plan import Control, Plan
from ffplanner.plans.verify import verify_plan
from ffplanner.problem.options import DEFAULTS
from ffplanner.problem.scenario import Scenario, load_scenario

__all__ = ["OMPL_PLANNERS", "SETUPS", "OmplProblem", "solve_ompl"]

log = logging.getLogger("ffplanner.planners.ompl.ompl")

#: planners supported (SST and PDST have no constructor in the 2.0.1 bindings)
OMPL_PLANNERS = ("RRT", "KPIECE1", "EST")

#: rates of a state flagged invalid by the propagator (far outside the +-max_speed bounds)
INVALID_RATE = 1.0e6

#: KPIECE1 projection cell size [m] (end-effector plane)
EE_CELL = 0.05

#: an edge of the fair setup that enters the goal region with every tolerance times this
#: ends there (our planner's mid-edge stop uses the same margin for fly-through goals)
GOAL_STOP_MARGIN = 0.9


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
    leaked at exit).  ``seed`` seeds the draws among the goal samples.
    """

    def __init__(self, scenario: Scenario, planner: str = "RRT", dt: float = DEFAULTS.dt,
                 steps: int = DEFAULTS.steps, max_speed: float = DEFAULTS.max_speed,
                 integrator: str = DEFAULTS.integrator, quantize: int | None = None,
                 setup: str = "fair", goal_bias: float = DEFAULTS.goal_bias,
                 velocity_weight: float = DEFAULTS.velocity_weight,
                 attitude_weight: float = DEFAULTS.attitude_weight,
                 goal_samples: int = 16, seed: int = 0):
        if planner not in OMPL_PLANNERS:
            raise InputError(f"unknown OMPL planner {planner!r} (one of "
                             f"{', '.join(OMPL_PLANNERS)})", field="planner")
        if setup not in SETUPS:
            raise InputError(f"unknown OMPL setup {setup!r} (one of {', '.join(SETUPS)})",
                             field="setup")
        ob, oc, _ = _import_ompl()
        self.scenario, self.planner_name, self.setup = scenario, planner, setup
        self.fair = setup == "fair"
        self.dt, self.steps = float(dt), int(steps)
        self.max_speed, self.integrator, self.quantize = float(max_speed), integrator, quantize
        model = scenario.model
        self.n1, self.n = model.n_bodies, model.n_actuated
        self.limits = np.asarray(model.torque_limits, dtype=float)
        # a tree's SAT world for two arms; a path band kept at every step (the proof
        # between the samples is the verification's, as for our planner)
        self.world = make_sat_world(model, scenario.dem, scenario.obstacle_polygons)
        if scenario.path_attitude is not None:
            self.world = BandWorld(self.world, scenario.path_attitude)
        self.prop = BatchPropagator(scenario.dem, dt=self.dt, method=integrator)
        self.goal_tol = float(scenario.goal.position_tolerance)
        self.callback_time = 0.0
        self.propagations = 0
        self.goal_samples = 0
        self.layout = StateLayout(ob, setup, self.n1, model.joint_lower, model.joint_upper,
                                  self.max_speed, velocity_weight, attitude_weight)
        self.lo, self.hi = self.layout.lo, self.layout.hi
        space = self.space = self.layout.space
        cspace = self.cspace = oc.RealVectorControlSpace(space, self.n)
        cbounds = ob.RealVectorBounds(self.n)
        for i in range(self.n):
            cbounds.setLow(i, -float(self.limits[i]))
            cbounds.setHigh(i, float(self.limits[i]))
        cspace.setBounds(cbounds)
        self.projection = None
        # KPIECE1's grid, and EST's in the compound space (which has no default projection)
        if planner == "KPIECE1" or (planner == "EST" and self.fair):
            self.projection = ee_projection_class(ob)(space, weakref.proxy(self))
            space.registerDefaultProjection(self.projection)

        ss = oc.SimpleSetup(cspace)
        ss.setStatePropagator(weak_callback(self, "propagate_state"))
        ss.setStateValidityChecker(weak_callback(self, "state_valid"))
        si = ss.getSpaceInformation()
        si.setPropagationStepSize(self.steps * self.dt)
        si.setMinMaxControlDuration(1, 1)
        self.ss, self.si = ss, si

        start = si.allocState()
        self.layout.write(start, scenario.start_state)
        ss.addStartState(start)
        if self.fair:  # our goal roots: IK solutions at rest, collision-free
            from ffplanner.planners.rrt import KinodynamicRRT, PlannerOptions

            rng = np.random.default_rng(seed)
            # OMPL's planners plan and are verified without our margins (docs/ompl-fair.md)
            bare = PlannerOptions(goal_roots=goal_samples, clearance=0.0, limit_margin=0.0)
            roots = KinodynamicRRT(scenario, bare, rng)
            self.goal_pool = roots.goal_states()
            self.goal_rng = rng
        self.goal = goal_class(ob, sampleable=self.fair)(si, weakref.proxy(self))
        ss.setGoal(self.goal)
        self.planner = {"RRT": oc.RRT, "KPIECE1": oc.KPIECE1, "EST": oc.EST}[planner](si)
        if self.fair and planner == "RRT":
            self.planner.setGoalBias(float(goal_bias))
        ss.setPlanner(self.planner)

    # ------------------------------------------------------------ state <-> numpy
    def _read(self, state: Any) -> np.ndarray:
        return self.layout.read(state)

    def _write(self, state: Any, x: np.ndarray) -> None:
        self.layout.write(state, x)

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

    def edge(self, x: np.ndarray, tau: np.ndarray, duration: float
             ) -> tuple[np.ndarray, bool, int]:
        """Integrate ``tau`` from ``x`` for ``duration`` [s]: (end state, every step valid,
        steps taken).  In the fair setup a valid edge that enters the goal region (every
        tolerance times ``GOAL_STOP_MARGIN``) ends at the first step inside it."""
        steps = max(1, int(round(abs(duration) / self.dt)))
        traj = self.prop.propagate(x, tau[None], steps)[0]
        ok = bool(np.all(np.isfinite(traj)))
        ok = ok and bool(np.all(np.abs(traj[:, self.n1:]) <= self.max_speed))
        ok = ok and bool(self.world.valid_paths(traj[None, :, :self.n1])[0])
        if ok and self.fair:
            inside = goal_met_steps(self.scenario, traj, GOAL_STOP_MARGIN)
            if inside.any():
                first = int(np.argmax(inside))
                return traj[first], True, first + 1
        return traj[-1], ok, steps

    def propagate_state(self, state: Any, control: Any, duration: float, result: Any) -> None:
        """OMPL StatePropagator: one edge of our dynamics, flagged invalid if any step is."""
        t0 = time.perf_counter()
        self.propagations += 1
        x_end, ok, _ = self.edge(self._read(state), self.torques(control), duration)
        if not ok:
            x_end = x_end.copy()
            x_end[self.n1:] = INVALID_RATE
        self._write(result, x_end)
        self.callback_time += time.perf_counter() - t0

    def valid_array(self, x: np.ndarray) -> bool:
        """Validity of one state: within the bounds and collision-free."""
        if (not np.all(np.isfinite(x)) or np.any(x[1:] < self.lo[1:])
                or np.any(x[1:] > self.hi[1:])
                or (not self.fair and not self.lo[0] <= x[0] <= self.hi[0])):
            return False
        return bool(self.world.valid(x[None, :self.n1])[0])

    def state_valid(self, state: Any) -> bool:
        """OMPL StateValidityChecker."""
        t0 = time.perf_counter()
        ok = self.valid_array(self._read(state))
        self.callback_time += time.perf_counter() - t0
        return ok

    def goal_distance(self, x: np.ndarray) -> float:
        """Distance to the goal region (<= the position tolerance iff every goal condition
        holds): :func:`~ffplanner.planners.ompl.spaces.scaled_goal_distance`."""
        return scaled_goal_distance(self.scenario, x)

    # ------------------------------------------------------------ solution
    def solution(self) -> tuple[list[Control], np.ndarray]:
        """The controls and OMPL's states (after each control) of the solution path; in
        the fair setup the last control is cut where its edge entered the goal region."""
        path = self.ss.getSolutionPath()
        controls = [Control(tau=self.torques(path.getControl(i)),
                            steps=max(1, int(round(path.getControlDuration(i) / self.dt))))
                    for i in range(path.getControlCount())]
        states = np.array([self._read(path.getState(i))
                           for i in range(path.getStateCount())]).reshape(-1, 2 * self.n1)
        if self.fair and controls:
            last, counted = controls[-1], self.prop.steps_propagated
            _, _, taken = self.edge(states[-2], last.tau, last.steps * self.dt)
            controls[-1] = Control(tau=last.tau, steps=taken)
            self.prop.steps_propagated = counted  # not the search's work
        return controls, states[1:]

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


def _set_cell_size(projection: Any, size: float) -> None:
    """Scale the (inferred) cell sizes of a 2-D projection to ``size`` per dimension."""
    cells = list(projection.getCellSizes())
    if cells and cells[0] > 0:
        projection.mulCellSizes(size / cells[0])
        cells = list(projection.getCellSizes())
    log.debug("KPIECE1 projection cell sizes %s", cells)


def solve_ompl(scenario: Scenario | str | None = None, planner: str = "RRT", seed: int = 0,
               time_budget: float | None = 10.0, dt: float = DEFAULTS.dt,
               steps: int = DEFAULTS.steps, max_speed: float = DEFAULTS.max_speed,
               integrator: str = DEFAULTS.integrator, quantize: int | None = None,
               ompl_log: bool = False, setup: str = "fair",
               goal_bias: float = DEFAULTS.goal_bias,
               velocity_weight: float = DEFAULTS.velocity_weight,
               attitude_weight: float = DEFAULTS.attitude_weight,
               cpu_limit: float | None = None) -> Plan:
    """Plan with OMPL's control ``planner`` ("RRT", "KPIECE1" or "EST") in ``time_budget`` s
    of OMPL's search (``setup`` "fair" or "basic", see the module).

    ``cpu_limit`` [s] caps the trial's process CPU time instead (counted from this call, the
    set-up and the goal samples' IK included, as our planner's ``cpu_limit`` counts its
    IK): OMPL's search stops on a ``PlannerTerminationCondition`` that reads
    ``time.process_time()``, independent of the machine's load.  With both, the first to
    run out stops the search; ``time_budget=None`` needs a ``cpu_limit``.

    ``seed`` seeds OMPL's generator (``RNG.setSeed(seed + 1)``; OMPL rejects 0) and the goal
    samples' draws: a trial that ends with an exact solution is reproducible, one that runs
    out of time depends on the machine's speed.  ``stats["time_s"]`` is the wall time of
    the set-up (the goal samples' IK included) and the search, ``stats["cpu_s"]`` its
    process CPU time.  OMPL's own log is silenced unless ``ompl_log``.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if time_budget is None and cpu_limit is None:
        raise InputError("needs a time budget or a CPU limit", field="--time-budget")
    for flag, cap in (("--time-budget", time_budget), ("--cpu-limit", cpu_limit)):
        if cap is not None and (not math.isfinite(cap) or cap <= 0):
            raise InputError(f"must be finite and > 0 (got {cap!r})", field=flag)
    with ompl_session(seed, ompl_log):
        t0, cpu0 = time.perf_counter(), time.process_time()
        problem = OmplProblem(scenario, planner, dt=dt, steps=steps, max_speed=max_speed,
                              integrator=integrator, quantize=quantize, setup=setup,
                              goal_bias=goal_bias, velocity_weight=velocity_weight,
                              attitude_weight=attitude_weight, seed=seed)
        base = {"status": "failed", "scenario": scenario, "integrator": integrator,
                "dt": dt, "start_state": scenario.start_state,
                "options": {"ompl": planner, "setup": setup, "time_budget": time_budget,
                            "cpu_limit": cpu_limit,
                            "dt": dt, "steps": steps, "max_speed": max_speed,
                            "integrator": integrator, "quantize": quantize,
                            "goal_bias": goal_bias if problem.fair and planner == "RRT"
                            else None},
                "seed": seed}
        if not problem.valid_array(scenario.start_state):
            return Plan(**base, message="start state is invalid")
        problem.ss.setup()
        if problem.projection is not None:  # the registered copy is the one used
            _set_cell_size(problem.space.getDefaultProjection(), EE_CELL)
        result = Plan(**base, stats={})
        cpu_deadline = None if cpu_limit is None else cpu0 + float(cpu_limit)
        status, search, demoted = _search(problem, result, time_budget, cpu_deadline)
        elapsed, cpu = time.perf_counter() - t0, time.process_time() - cpu0
        result.stats = {
            "nodes": problem.planner_nodes(), "iterations": problem.propagations,
            "restarts": 0, "time_s": elapsed, "cpu_s": cpu, "search_time_s": search,
            "steps_propagated": problem.prop.steps_propagated, "demoted": demoted,
            "callback_time_s": problem.callback_time,
            "callback_share": problem.callback_time / search if search > 0 else None,
            "goal_samples": problem.goal_samples, "ompl_status": str(status),
            "planner": f"ompl-{planner}"}
        if result.solved:
            result.message = f"solved by OMPL {planner} in {elapsed:.2f} s"
        elif problem.ss.haveExactSolutionPath():
            log.warning("%s", result.message)
        else:
            cap = (f"{time_budget:g} s" if cpu_limit is None
                   else f"{cpu_limit:g} s of CPU time" if time_budget is None
                   else f"{time_budget:g} s or {cpu_limit:g} s of CPU time")
            result.message = f"no exact solution in {cap} ({status})"
            if problem.ss.haveSolutionPath():
                _, states = problem.solution()
                if len(states):
                    result.checks["best_goal_error"] = goal_error(scenario, states[-1])
        return result


def _search(problem: OmplProblem, result: Plan, budget: float | None,
            cpu_deadline: float | None = None):
    """OMPL's search within ``budget`` wall seconds (None: no wall cap) and until the
    process CPU time ``time.process_time()`` reaches ``cpu_deadline`` (None: no CPU cap);
    each exact solution is verified (into ``result``), and one that fails is demoted as our
    planner's are: its solution is cleared and the search goes on in the same tree for the
    time left.  Returns (OMPL's last status, the search's wall time [s], solutions
    demoted)."""
    t0 = time.perf_counter()
    demoted, status = 0, "Timeout"  # a cap spent before the search began
    while True:
        left = math.inf if budget is None else budget - (time.perf_counter() - t0)
        if left <= 0.0 or (cpu_deadline is not None and time.process_time() >= cpu_deadline):
            break
        status = problem.ss.solve(_termination(left, cpu_deadline))
        if not problem.ss.haveExactSolutionPath() or _verify(problem, result):
            break
        demoted += 1
        problem.ss.getProblemDefinition().clearSolutionPaths()
    return status, time.perf_counter() - t0, demoted


def _termination(wall_left: float, cpu_deadline: float | None):
    """OMPL's termination condition: ``wall_left`` seconds of wall time (inf: none) or the
    process CPU time past ``cpu_deadline`` (None: none), whichever comes first.  The CPU
    condition is a Python function OMPL calls at every check (no thread of its own)."""
    ob, _, _ = _import_ompl()
    if cpu_deadline is None:
        return ob.timedPlannerTerminationCondition(float(wall_left))
    cpu = ob.PlannerTerminationCondition(lambda: time.process_time() >= cpu_deadline)
    if math.isinf(wall_left):
        return cpu
    return ob.plannerOrTerminationCondition(
        ob.timedPlannerTerminationCondition(float(wall_left)), cpu)


def _verify(problem: OmplProblem, result: Plan) -> bool:
    """Whether OMPL's exact solution passes our verification (into ``result``): the one
    every solved plan passes (:func:`~ffplanner.plans.verify.verify_plan`, as our
    planner's)."""
    scenario, planner = problem.scenario, problem.planner_name
    controls, _ = problem.solution()
    v = verify_plan(scenario, controls, problem.world, problem.world, problem.dt,
                    problem.integrator, max_speed=problem.max_speed)
    result.controls, result.states = controls, v.sim.states
    result.checks = v.sim.checks(problem.world)
    if v.continuous is not None:
        result.checks["continuous"] = v.continuous
        result.checks["certified_clearance_m"] = v.continuous.get("certified_clearance_m")
        if "base_attitude_range" in v.continuous:
            result.checks["base_attitude_range"] = v.continuous["base_attitude_range"]
    if v.ok:
        result.status = "solved"
        return True
    result.status = "failed"
    result.controls, result.states = [], None
    result.message = f"OMPL {planner} solution fails the verification ({'; '.join(v.reasons)})"
    log.debug("%s", result.message)
    return False
