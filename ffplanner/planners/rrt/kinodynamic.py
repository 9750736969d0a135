"""The kinodynamic RRT of the paper (Fig. 5): Algorithm 1 (``rrt``) and 2 (``birrt``).

Blocks of Fig. 5 and where they live:

* Init Parameters / Init Map — :class:`PlannerOptions`,
:class:`~ffplanner.problem.scenario.Scenario`;
* IK Solver — :func:`ffplanner.core.kinematics.solve_ik` (goal roots, at rest, collision-free);
* Random Sampler — the injected sampler part (:mod:`~ffplanner.planners.rrt.samplers`);
* Closest Neighbor — :meth:`KinodynamicRRT.nearest` (CVF rejection, dead nodes skipped);
* Input Sampler — :func:`~ffplanner.planners.rrt.inputs.sample_columns` over Table 1
  (all m**n sets, or ``max_input_sets`` of them drawn at random);
* Model Integration — :class:`~ffplanner.core.integrators.BatchPropagator` (all sets at once);
* Build SM / Collision Detection — :class:`~ffplanner.collision.world.SATWorld` (with the
  integration and the rate check in one compiled call per expansion for the built-in parts:
  :mod:`~ffplanner.planners.rrt.expansion`);
* Update Info — :meth:`Tree.add_cvf` and the tried inputs (:meth:`Tree.mark_tried`);
* Select Best Set / Add to Tree — :meth:`KinodynamicRRT.extend`;
* Check Connection — :meth:`KinodynamicRRT.try_connect` (rho < delta, re-simulate, repair);
* Build Path — :func:`~ffplanner.planners.rrt.tree.build_controls`;
* Reset — the restart in :meth:`KinodynamicRRT.solve`.

The backward tree is integrated with dt' = -dt: a child c of node p satisfies
"c under tau_c for T seconds forward reaches p".  A connection closes the remaining state
gap is not closed exactly: the joined torque sequence is re-simulated forward from the start
and, if it misses the goal region, its last controls are repaired by Levenberg-Marquardt
shooting onto the goal; only a sequence whose re-simulation passes is returned.
"""

from __future__ import annotations

import copy
import logging
import math
import time
from collections.abc import Callable

import numpy as np

from ffplanner.core.kinematics import end_effector
from ffplanner.errors import InputError
from ffplanner.planners.margin import closest_pair, largest_margin, margin_advice, search_note
from ffplanner.planners.parts import PlannerParts, PointTarget, default_parts
from ffplanner.planners.rrt.arrive import ArrivalSteer
from ffplanner.planners.rrt.expansion import Expander
from ffplanner.planners.rrt.inputs import input_scale
from ffplanner.planners.rrt.metric import Metric
from ffplanner.planners.rrt.nearest import nearest_euclidean
from ffplanner.planners.rrt.reorient import ReorientSteer
from ffplanner.planners.rrt.reorienting import ReorientingSearch
from ffplanner.planners.rrt.samplers import configuration_bounds
from ffplanner.planners.rrt.steering import Steering
from ffplanner.planners.rrt.tree import Tree, backward_controls, build_controls, forward_controls
from ffplanner.plans.checks import collision_report
from ffplanner.plans.plan import Control, Plan
from ffplanner.plans.verify import verify_plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.problem.scenario import Scenario

log = logging.getLogger(__name__)

__all__ = ["KinodynamicRRT", "PointTarget", "collision_report"]


class KinodynamicRRT(ReorientingSearch):
    """One planning problem: the scenario, the options and a seeded random generator."""

    def __init__(self, scenario: Scenario, options: PlannerOptions, rng: np.random.Generator,
                 parts: PlannerParts | None = None):
        self.scenario = scenario
        self.opts = options
        self.rng = rng
        self.model = scenario.model
        self.dem = scenario.dem
        self.n1 = self.model.n_bodies
        self.n = self.model.n_actuated
        #: the parts (:mod:`.parts`): propagator, validity checkers, metric, sampler, goal
        self.parts = parts = default_parts(scenario, options) if parts is None else parts
        #: the world plans are checked in (obstacles grown by ``clearance``) ...
        self.world = parts.validity
        #: ... and the true one, for the reported checks
        self.true_world = parts.true_validity
        self.prop = parts.propagator
        self.metric = parts.metric
        self.sampler = parts.sampler
        #: the built-in default metric: nearest neighbours by the compiled pass
        self._compiled_nn = isinstance(self.metric, Metric) and self.metric.name == "default"
        self.goal = parts.goal
        #: the torque limits the planner uses: the model's, less the headroom kept for
        #: feedback (``torque_headroom``; a tracking controller may use the rest)
        self.limits = self.model.torque_limits * (1.0 - options.torque_headroom)
        #: Table 1 scaled to the robot (1 for the UARM-E): the search's torques are within
        #: these; steering and the arrival may use all of ``limits``
        self.input_scale = input_scale(self.dem, self.limits) if options.scale_inputs else 1.0
        self.search_limits = self.input_scale * self.limits
        self.delta = options.delta_torque * self.search_limits
        self.n_inputs = options.k**self.n  # eq. 3 index space (a Python int)
        if self.n_inputs >= 2**63:
            raise InputError(f"k**n = {options.k}**{self.n} input sets overflow the int64 "
                             "indices of eq. 3", source="planner options", field="k")
        #: the candidates of an expansion (compiled for the built-in parts)
        self.expander = Expander(options, self.n, self.delta, self.search_limits)
        self.lo, self.hi = configuration_bounds(scenario)
        #: the goal point as a target (end-effector goals aimed at with the default metric)
        self._goal_point = (PointTarget(self.goal.point)
                            if self.goal.point is not None and options.metric == "default"
                            else None)
        self.goal_tol = self.goal.position_tolerance
        #: the goal asks to arrive at rest: plans end by a connection to the backward
        #: tree (rooted at rest) or by the rest-steering repair, never in passing
        self.rest = self.goal.at_rest
        #: arrivals are tried from forward nodes this close to the goal; with a path
        #: constraint from any node (the arrival's shape keeps the band, random edges
        #: rarely get near the goal inside it)
        self.arrive_radius = (options.arrive_radius if scenario.path_attitude is None
                              else math.inf)
        self.steering = Steering(self.prop, self.goal, self.limits, options,
                                 scenario.start_state)
        # the arrival and the verification integrate with copies of the propagator (their
        # own step counters: the verification's steps are not search work)
        self.arrival = ArrivalSteer(scenario, self.world, options, options.max_speed,
                                    propagator=copy.copy(self.prop), goal=self.goal)
        self._verify_prop = copy.copy(self.prop)
        #: the largest certificate of the candidates demoted for the margin [m]
        self.best_short = -math.inf
        #: the reorientation (.reorienting) and its own spawned stream (the search's
        #: stream is not advanced by it); needs_reorient is set by reorient_from_start
        self.reorient, self.needs_reorient = ReorientSteer(self.arrival), False
        self.loops_from_nodes = False
        self._reorient_rng = rng.spawn(1)[0]
        self.stats = {"nodes": 0, "iterations": 0, "restarts": 0, "expansions": 0,
                      "connection_attempts": 0, "connection_failures": 0, "goal_steer_attempts": 0,
                      "goal_steer_successes": 0,
                      "repairs": 0, "arrive_attempts": 0, "arrive_successes": 0, "demoted": 0,
                      "margin_demoted": 0,
                      "tree_nodes": [0, 0], "steps_propagated": 0, "reorient_attempts": 0,
                      "reorient_successes": 0, "reorient_turns": 0}

    # ------------------------------------------------------------------ set-up checks
    def _why(self, q: np.ndarray) -> str:
        """Why ``q`` is invalid in the planning world: a limit or a collision, or (valid
        in the true world) the margin it cannot keep, by how much, and the option."""
        why = collision_report(self.true_world, q)
        if why != "valid" or self.true_world is self.world:
            return why
        if not self.world.within_limits(np.asarray(q)[None])[0]:
            return (f"a joint is within {self.opts.limit_margin:g} rad of its limit (planner "
                    "option limit_margin)")
        return margin_advice(*closest_pair(self.scenario, q), self.opts.clearance,
                             largest_margin(self.scenario, q, self.opts.validity))

    def check_start(self) -> None:
        q0 = self.scenario.start_q
        if not self.world.is_valid(q0):
            raise InputError(f"start configuration is invalid: {self._why(q0)}",
                             source=self.scenario.source, field="start.q")

    def goal_states(self) -> np.ndarray:
        """Goal roots at rest (:meth:`~.parts.GoalRegion.roots`): ``goal_roots`` of them,
        valid in the planning world.  When none keeps the clearance margin but some are
        collision-free, the error says by how much the best of them falls short."""
        try:
            return self.goal.roots(self.rng, self.opts.goal_roots, self.world, why=self._why)
        except InputError as exc:
            if self.opts.clearance == 0 or self.true_world is self.world:
                raise
            try:  # collision-free goal configurations, if any (a separate generator)
                free = self.goal.roots(np.random.default_rng(0), self.opts.goal_roots,
                                       self.true_world)
            except InputError:
                raise exc from None
            keeps, q = max((largest_margin(self.scenario, g[: self.n1], self.opts.validity),
                            tuple(g[: self.n1])) for g in free)
            raise InputError(f"no goal configuration keeps the clearance margin: the best "
                             f"of {len(free)} collision-free ones found: "
                             + margin_advice(*closest_pair(self.scenario, np.array(q)),
                                             self.opts.clearance, keeps),
                             source=exc.source, field=exc.field) from None

    # ------------------------------------------------------------------ blocks
    def new_tree(self, direction: int) -> Tree:
        feat_dim = self.metric.features(np.zeros(2 * self.n1), np.zeros(self.n)).shape[-1]
        return Tree(2 * self.n1, self.n, self.n_inputs, feat_dim, direction)

    def add_node(self, tree: Tree, state: np.ndarray, tau: np.ndarray, parent: int,
                 steps: int | None = None, feat: np.ndarray | None = None,
                 ee: np.ndarray | None = None) -> int:
        """Add to Tree; ``feat`` and ``ee`` (the node's metric features and end-effector
        [m]) when the caller computed them already."""
        feat = self.metric.features(state, tau) if feat is None else feat
        ee = end_effector(self.dem, state[: self.n1]) if ee is None else ee
        self.stats["nodes"] += 1
        return tree.add(state, tau, parent, feat, ee, self.opts.steps if steps is None else steps)

    def target_features(self, state: np.ndarray, tau: np.ndarray | None = None) -> np.ndarray:
        if tau is None:
            tau = self.rng.uniform(-self.search_limits, self.search_limits)
        return self.metric.features(state, tau)

    def _rho(self, tree: Tree, target) -> np.ndarray:
        """rho from every node to ``target`` (features, or a :class:`PointTarget`)."""
        N = tree.size
        if isinstance(target, PointTarget):
            return np.hypot(*(tree.ee[:N] - target.point).T)
        return self.metric.distance(tree.feats[:N], target)

    def nearest(self, tree: Tree, target: np.ndarray | None, use_cvf: bool = True) -> int:
        """Closest Neighbor: the nearest alive node, each rejected with prob. CVF.

        ``target`` None aims at the end-effector goal point (end-effector distance).  The
        rejections are drawn lazily, in the order (rho, index), only for the nodes that
        would otherwise be taken and have CVF > 0 (:mod:`.nearest`; the same law as one
        draw per node).  The built-in default metric runs compiled, other metrics and
        targets through their ``distance``."""
        N = tree.size
        if self._compiled_nn and not isinstance(target, PointTarget):
            return int(nearest_euclidean(tree.feats, np.asarray(target, dtype=float),
                                         tree.alive, tree.cvf, N, use_cvf, self.rng))
        d = np.where(tree.alive[:N], self._rho(tree, target), np.inf)
        cvf = tree.cvf[:N]
        while True:
            i = int(np.argmin(d))
            if not np.isfinite(d[i]):
                return -1
            if not use_cvf or cvf[i] <= 0.0 or not self.rng.random() < cvf[i]:
                return i
            d[i] = np.inf

    def extend(self, tree: Tree, target: np.ndarray | None) -> int:
        """Create_State: expand the nearest node towards ``target``; new index or -1.

        ``target`` None means the end-effector goal region (forward tree, goal bias)."""
        i = self.nearest(tree, target)
        if i < 0:
            return -1
        return self.expand_node(tree, i, target)

    def expand_node(self, tree: Tree, i: int, target: np.ndarray | None) -> int:
        """Input Sampler, Model Integration, Collision Detection, Update Info, Select Best
        Set and Add to Tree for node ``i``; returns the new node or -1."""
        opts = self.opts
        cand = self.expander.candidates(tree, i, self.rng, self.prop, self.world)
        if cand is None:
            tree.alive[i] = False
            return -1
        idx, taus, traj, ok = cand.idx, cand.taus, cand.traj, cand.ok
        self.stats["expansions"] += 1
        # Update Info: tried inputs and the CVF
        tree.mark_tried(i, idx)
        c = int((~ok).sum())
        tree.add_cvf(i, c, len(ok))
        tree.n_failed[i] += c
        n_tried = int(tree.n_tried[i])
        if (n_tried >= opts.cvf_exhausted_share * self.n_inputs
                and tree.n_failed[i] >= n_tried):
            tree.alive[i] = False
        if not ok.any():
            return -1
        if tree.direction > 0 and opts.goal_stop:
            # a forward edge that passes through the goal region ends there; for goals at
            # rest (never reached in passing), one that passes within ``arrive_stop`` of
            # the goal ends there, to start an arrival
            hit = self.goal.hits(traj[ok], opts.arrive_stop if self.rest else
                                  0.9 * self.goal_tol)
            if hit is not None:
                b, step = hit
                return self.add_node(tree, traj[ok][b, step], taus[ok][b], i, steps=step + 1)
        # Select Best Set, Add to Tree
        ends = traj[ok, -1]
        if isinstance(target, PointTarget):
            ee = end_effector(self.dem, ends[:, : self.n1])
            b = int(np.argmin(np.hypot(*(ee - target.point).T)))
            return self.add_node(tree, ends[b], taus[ok][b], i, ee=ee[b])
        feats = self.metric.features(ends, taus[ok])
        b = int(np.argmin(self.metric.distance(feats, target)))
        return self.add_node(tree, ends[b], taus[ok][b], i, feat=feats[b])

    # ------------------------------------------------------------------ connection
    def try_goal(self, fwd: Tree, i: int):
        """Goal steering for a forward node whose end-effector passes near the goal.

        ``goal_steer`` "tail": append ``goal_tail_controls`` new controls to node i whose
        torques (free within the limits) put the end-effector on the goal; "repair":
        re-steer the last controls of the path to node i instead; "both": the tail, then
        the repair if the tail fails.  The joined sequence must pass the re-simulation."""
        self.stats["goal_steer_attempts"] += 1
        opts = self.opts
        controls = self.forward_controls(fwd, i)
        if opts.goal_steer in ("tail", "both"):
            K = opts.goal_tail_controls
            tail = self.steering.steer_to_goal(fwd.states[i], np.tile(fwd.taus[i], (K, 1)),
                                      [opts.steps] * K)
            if tail is not None:
                sim = self.verify(controls + tail)
                if sim is not None:
                    self.stats["goal_steer_successes"] += 1
                    return controls + tail, sim
            if opts.goal_steer == "tail":
                return None
        steered = self.steering.repair(controls, 0)
        if steered is None:
            return None
        sim = self.verify(steered)
        if sim is None:
            return None
        self.stats["goal_steer_successes"] += 1
        return steered, sim

    def try_arrive(self, fwd: Tree, k: int, err: float):
        """Steer forward node ``k`` to rest on the goal (:mod:`.arrive`) when it is the
        closest node tried so far or ``arrive_every`` nodes have passed since the last
        attempt; the joined plan must pass the verification."""
        opts = self.opts
        if not (err < 0.9 * self.arrive_best or
                self.stats["nodes"] - self.arrive_last >= opts.arrive_every):
            return None
        self.arrive_best = min(self.arrive_best, err)
        self.arrive_last = self.stats["nodes"]
        self.stats["arrive_attempts"] += 1
        shapes = self.arrival.failures["shape"]
        arrival = self.arrival.steer(fwd.states[k], self.rng, tries=opts.arrive_tries)
        if arrival is None:
            # no direct swing from this node meets the goal: turn the base first
            unshaped = self.arrival.failures["shape"] > shapes
            return self.reorient_unshaped(fwd, k) if unshaped else None
        controls = self.forward_controls(fwd, k) + arrival.controls
        sim = self.verify(controls)
        if sim is None:
            return None
        self.stats["arrive_successes"] += 1
        return controls, sim

    forward_controls = staticmethod(forward_controls)
    backward_controls = staticmethod(backward_controls)
    build_controls = staticmethod(build_controls)

    def try_connect(self, fwd: Tree, i: int, bwd: Tree, j: int):
        """Check Connection: bridge the actuated-joint gap (``bridge``), join the halves,
        re-simulate, and repair the end if it misses the goal (``repair``)."""
        opts = self.opts
        self.stats["connection_attempts"] += 1
        bridge = (self.steering.bridge(fwd.states[i], bwd.states[j], fwd.taus[i])
                  if opts.bridge else [])
        if bridge is None:
            self.stats["connection_failures"] += 1
            return None
        controls = self.forward_controls(fwd, i) + bridge + self.backward_controls(bwd, j)
        sim = self.verify(controls)
        if sim is not None:
            return controls, sim
        n_fwd = int(fwd.depth[i]) + len(bridge)
        repaired = self.steering.repair(controls, n_fwd) if opts.repair else None
        if repaired is not None:
            sim = self.verify(repaired)
            if sim is not None:
                self.stats["repairs"] += 1
                return repaired, sim
        self.stats["connection_failures"] += 1
        return None

    def verify(self, controls: list[Control]):
        """The plan passes only if it passes :func:`~.verify.verify_plan`: its forward
        re-simulation with the injected propagator is valid (every step, in the world grown
        by ``clearance``) and meets every goal condition, and then its independent DOP853
        re-simulation does too in the true world, with a positive continuous-time
        clearance certificate (a plan that fails the second is demoted: the search goes
        on).  Returns the re-simulation, or None."""
        opts = self.opts
        v = verify_plan(self.scenario, controls, self.world, self.true_world, opts.dt,
                        opts.integrator, opts.max_speed, propagator=self._verify_prop,
                        goal=self.goal, margin=opts.clearance)
        if not v.ok:
            if "continuous" in v.kinds:
                self.stats["demoted"] += 1
                log.debug("candidate demoted by the DOP853 check: %s", v.reasons)
            if "margin" in v.kinds:  # certified clear, but closer than the margin
                self.stats["margin_demoted"] += 1
                self.best_short = max(self.best_short,
                                      float(v.continuous["certified_clearance_m"]))
            return None
        v.sim.continuous = v.continuous
        return v.sim

    # ------------------------------------------------------------------ search
    def on_new_node(self, tree: Tree, k: int, fwd: Tree, bwd: Tree | None):
        """Goal check, goal steering and Check Connection for a new node; a plan or None."""
        opts = self.opts
        if tree is fwd:
            report = self.goal.report(fwd.states[k])
            err = report.goal_error
            if report.met:
                controls = self.forward_controls(fwd, k)
                sim = self.verify(controls)
                if sim is not None:
                    return controls, sim
            if (opts.goal_steer != "none" and err < self.best_goal
                    and err <= opts.goal_steer_radius):
                found = self.try_goal(fwd, k)
                if found is not None:
                    return found
            if err < self.best_goal:
                self.best_goal = err
                if err < self.closest.goal_error:
                    self.closest = report
            if self.rest and opts.arrive and err <= self.arrive_radius:
                found = self.try_arrive(fwd, k, err)
                if found is not None:
                    return found
            found = self.reorient_node(fwd, k)
            if found is not None:
                return found
        if bwd is None:
            return None
        other = bwd if tree is fwd else fwd
        j = self.nearest(other, tree.feats[k], use_cvf=False)
        gap = float(np.hypot(*(other.ee[j] - tree.ee[k])))
        self.best_gap = min(self.best_gap, gap)
        rho = float(self.metric.distance(other.feats[j:j + 1], tree.feats[k])[0])
        if rho < opts.connect_delta and (not opts.connect_tries
                                         or other.connect_tries[j] < opts.connect_tries):
            other.connect_tries[j] += 1  # a node that keeps failing as a target is skipped
            a, b = (k, j) if tree is fwd else (j, k)
            return self.try_connect(fwd, a, bwd, b)
        return None

    def dive(self, fwd: Tree, k: int, bwd: Tree | None, target):
        """Greedy descent to the goal: keep expanding the newest node while it gets
        closer to ``target`` (the goal point, or a goal root's features for goals at
        rest; up to ``goal_dive`` edges)."""
        for _ in range(self.opts.goal_dive):
            before = float(self._rho_rows(fwd, k, target))
            k2 = self.expand_node(fwd, k, target)
            if k2 < 0:
                return None
            found = self.on_new_node(fwd, k2, fwd, bwd)
            if found is not None:
                return found
            if float(self._rho_rows(fwd, k2, target)) >= before:
                return None
            k = k2
        return None

    def _rho_rows(self, tree: Tree, i: int, target) -> float:
        """rho from node ``i`` to ``target`` (features, or a :class:`PointTarget`)."""
        if isinstance(target, PointTarget):
            return float(np.hypot(*(tree.ee[i] - target.point)))
        return float(self.metric.distance(tree.feats[i:i + 1], target)[0])

    def solve(self, progress: Callable[[dict], None] | None = None) -> Plan:
        """Run the search until a verified plan is found or the budget is spent: attempts
        (fresh trees) until one finds a plan, the node budget is spent or a time cap hits."""
        opts = self.opts
        self._t0 = t0 = time.perf_counter()
        self.check_start()
        goals = self.goal_states()
        self.closest = self.goal.report(self.scenario.start_state)
        # the wall-clock cap, and the load-independent one: this process's CPU time
        self._deadline = t0 + opts.time_limit if opts.time_limit > 0 else math.inf
        self._cpu_deadline = (time.process_time() + opts.cpu_limit if opts.cpu_limit > 0
                              else math.inf)
        self._last_report = t0
        self.goal_roots = goals
        self.reorient_last = -opts.reorient_every
        found, out_of_time = self.reorient_from_start(), False
        if found is not None:
            fwd, bwd = self._new_trees(goals)
        while found is None and self.stats["nodes"] < opts.max_nodes and not out_of_time:
            fwd, bwd = self._new_trees(goals)
            found, out_of_time = self._attempt(fwd, bwd, goals, progress)
        return self._result(found or self.fallback(), out_of_time, fwd, bwd, goals)

    def _new_trees(self, goals: np.ndarray) -> tuple[Tree, Tree | None]:
        """The trees of a new attempt: the start, and (birrt) the goal roots."""
        fwd = self.new_tree(+1)
        self.add_node(fwd, self.scenario.start_state, np.zeros(self.n), -1)
        bwd = None
        if self.opts.algorithm == "birrt":
            bwd = self.new_tree(-1)
            for gs in goals:
                self.add_node(bwd, gs, np.zeros(self.n), -1)
        self.best_gap = math.inf
        self.best_goal = math.inf
        self.arrive_best, self.arrive_last = math.inf, -self.opts.arrive_every
        return fwd, bwd

    def _targets(self, fwd: Tree, bwd: Tree | None, goals: np.ndarray) -> tuple[tuple, bool]:
        """The iteration's targets (one per tree) and whether it aims at the goal: the goal
        (with ``goal_bias``), the other tree's newest node (``connect_bias``) or a sample.

        End-effector goals are aimed at as the goal point (at rest too: the arrival
        steering stops the arm); joint goals and the paper's metric at a goal root."""
        opts, zeros = self.opts, np.zeros(self.n)
        u = self.rng.random()
        if u < opts.goal_bias:
            g = goals[self.rng.integers(len(goals))]
            aim = (self._goal_point if self._goal_point is not None
                   else self.target_features(g, zeros))
            return (aim, self.target_features(self.scenario.start_state, zeros)), True
        if bwd is not None and u < opts.goal_bias + opts.connect_bias:
            return (bwd.feats[bwd.size - 1], fwd.feats[fwd.size - 1]), False
        f = self.sampler.sample(self.rng)
        if not isinstance(f, PointTarget):
            f = self.target_features(f)
        return (f, f), False

    def _attempt(self, fwd: Tree, bwd: Tree | None, goals: np.ndarray,
                 progress: Callable[[dict], None] | None):
        """One attempt: iterate until a plan (``(found, False)``), a time cap
        (``(None, True)``), the node budget or a Reset (``(None, False)``)."""
        opts = self.opts
        it = fwd_size_then = improved_at = 0
        goal_then = math.inf
        while self.stats["nodes"] < opts.max_nodes:
            it += 1
            self.stats["iterations"] += 1
            targets, goal_aim = self._targets(fwd, bwd, goals)
            for tree, target in zip((fwd, bwd) if bwd is not None else (fwd,), targets):
                k = self.extend(tree, target)
                if k < 0:
                    continue
                found = self.on_new_node(tree, k, fwd, bwd)
                if found is None and tree is fwd and goal_aim:
                    found = self.dive(fwd, k, bwd, target)
                if found is not None:
                    return found, False
            now = time.perf_counter()
            if now > self._deadline or time.process_time() > self._cpu_deadline:
                return None, True
            if progress is not None and now - self._last_report >= opts.progress_interval:
                self._last_report = now
                progress({**self.stats, "best_gap_m": self.best_gap,
                          "best_goal_m": self.best_goal, "elapsed_s": now - self._t0})
            if self.best_goal < goal_then:
                goal_then, improved_at = self.best_goal, it
            if self.stats["nodes"] >= opts.max_nodes:
                break
            if opts.reset_patience and it - improved_at >= opts.reset_patience:
                # a stagnating attempt: its best approach to the goal has not improved
                self.stats["restarts"] += 1
                log.debug("reset after %d iterations: goal %.4f m not improved since %d",
                          it, self.best_goal, improved_at)
                break
            if it % opts.reset_iterations == 0:
                # Reset: no fair approximation after the first reset_iterations, or a
                # forward tree that stopped growing
                far = (it == opts.reset_iterations
                       and min(self.best_gap, self.best_goal) > opts.reset_distance)
                stalled = fwd.size - fwd_size_then < opts.reset_min_growth
                fwd_size_then = fwd.size
                if far or stalled:
                    self.stats["restarts"] += 1
                    log.debug("reset after %d iterations (gap %.3f m, goal %.3f m, forward "
                              "tree %d nodes)", it, self.best_gap, self.best_goal, fwd.size)
                    break
        return None, False

    def _result(self, found, out_of_time: bool, fwd: Tree, bwd: Tree | None,
                goals: np.ndarray) -> Plan:
        """The search's :class:`Plan`: the verified plan, or why there is none."""
        opts = self.opts
        self.stats["tree_nodes"] = [int(fwd.size), int(bwd.size) if bwd is not None else 0]
        # integration steps of the search (expansions, bridges, repairs, arrivals; not the
        # verification's re-simulations): the unit of work shared with the OMPL baselines
        self.stats["steps_propagated"] = (self.prop.steps_propagated
                                          + self.arrival.prop.steps_propagated)
        if self.rest:
            self.stats["arrive_failures"] = dict(sorted(self.arrival.failures.items()))
            if self.needs_reorient:
                self.stats["reorient_failures"] = dict(sorted(self.reorient.failures.items()))
        stats = {**self.stats, "time_s": time.perf_counter() - self._t0}
        trees = {"forward": fwd.ee[: fwd.size].copy()}
        if bwd is not None:
            trees["backward"] = bwd.ee[: bwd.size].copy()
        common = dict(scenario=self.scenario, integrator=opts.integrator, dt=opts.dt,
                      start_state=self.scenario.start_state.copy(), stats=stats,
                      options=opts.to_dict(), trees=trees)
        if found is None:
            budget = (f"the budget of {opts.max_nodes} nodes" + (
                          f" (the last iteration ended at {self.stats['nodes']})"
                          if self.stats["nodes"] > opts.max_nodes else "")
                      if not out_of_time
                      else f"the time limit of {opts.time_limit:g} s"
                      if time.perf_counter() > self._deadline
                      else f"the CPU limit of {opts.cpu_limit:g} s")
            missed = "; ".join(self.closest.missed()) or "all goal conditions met"
            return Plan(status="failed",
                              message=f"no path within {budget}; closest forward node: "
                                      f"{missed}; the goal is reachable ({len(goals)} "
                                      "collision-free goal configurations, at rest, root "
                                      "the backward tree)" + search_note(
                                          opts.clearance, self.stats["margin_demoted"],
                                          self.best_short), **common)
        controls, sim = found
        checks = sim.checks(self.true_world)
        checks["certified_clearance_m"] = sim.continuous["certified_clearance_m"]
        checks["clearance_margin_m"] = opts.clearance  # what the certificate proved it keeps
        return Plan(status="solved", controls=controls, states=sim.states, checks=checks,
                          message="solved", **common)
