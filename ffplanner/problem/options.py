"""Planner options: one frozen dataclass, validated, with one-line errors naming the field."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ffplanner.errors import InputError, unknown_key

__all__ = ["PlannerOptions", "ALGORITHMS", "METRICS", "GROUPS", "DEFAULTS", "group_class",
           "flatten_groups",
           "SearchOptions", "InputsOptions", "LimitsOptions", "ResetOptions",
           "ConnectionOptions", "MetricOptions", "ArrivalOptions"]

ALGORITHMS = ("birrt", "rrt")
METRICS = ("default", "paper")
VALIDITY_CHECKERS = ("sat", "coal", "pinocchio")

#: the option groups, in order: group -> (what it holds, its options); every option is in
#: exactly one, in the order of the fields below
GROUPS: dict[str, tuple[str, tuple[str, ...]]] = {
    "search": ("what the trees grow towards, and the budget",
               ("algorithm", "sampling", "goal_bias", "connect_bias", "goal_dive",
                "sample_speed", "max_nodes", "time_limit", "cpu_limit", "progress_interval")),
    "inputs": ("Table 1 and the Model Integration",
               ("integrator", "dt", "steps", "k", "m", "max_input_sets", "delta_torque",
                "scale_inputs", "cvf_exhausted_share")),
    "limits": ("state and torque constraints of every plan, and who checks them",
               ("max_speed", "clearance", "limit_margin", "torque_headroom", "validity")),
    "reset": ("when an attempt restarts (the Reset block)",
              ("reset_iterations", "reset_distance", "reset_patience", "reset_min_growth")),
    "connection": ("joining the trees, and steering onto the goal",
                   ("connect_delta", "connect_tries", "connect_ends_search", "goal_roots", "bridge",
                    "bridge_segments", "bridge_iterations", "bridge_attitude", "repair",
                    "repair_controls", "repair_iterations", "goal_steer", "goal_steer_radius",
                    "goal_tail_controls", "goal_rate_weight", "steer_knots")),
    "metric": ("rho between nodes and targets", ("metric", "velocity_weight", "attitude_weight")),
    "arrival": ("reaching goals at rest (the arrival steering, planner/arrive.py)",
                ("goal_stop", "arrive", "arrive_radius", "arrive_stop", "arrive_every",
                 "arrive_tries", "arrive_period", "arrive_gain", "arrive_torque_share",
                 "arrive_min_time", "arrive_settle", "arrive_bump", "arrive_bump_weight",
                 "arrive_iterations", "reorient", "reorient_every", "reorient_backoff",
                 "reorient_start", "reorient_after")),
}


@dataclass(frozen=True)
class PlannerOptions:
    """Options of the kinodynamic RRT (SI units).

    Inputs follow the paper's Table 1: per actuated joint ``k`` torques evenly spread over
    ``[tau - delta_torque, tau + delta_torque]`` around the node's torque (clipped to the
    limits); the Input Sampler draws ``m < k`` of them per joint, and ``m**n`` sets (at
    most ``max_input_sets``, drawn at random among them) are integrated per expansion,
    each for ``steps`` steps of ``dt`` seconds.
    """

    # --- search (GROUPS)
    algorithm: str = "birrt"  # "birrt" (Algorithm 2) or "rrt" (Algorithm 1)
    sampling: str = "workspace"  # "state" (random states) or "workspace" (end-effector points)
    goal_bias: float = 0.15  # p: probability of aiming at the other end
    connect_bias: float = 0.2  # probability of aiming at the other tree's newest node
    goal_dive: int = 10  # greedy edges towards the goal after a goal-biased expansion (0:
    #                      none)
    sample_speed: float = 0.4  # rad/s: sampled joint rates in +-sample_speed
    max_nodes: int = 25000  # node budget, both trees and restarts included
    time_limit: float = 0.0  # s: wall-clock limit of the search (0: none)
    cpu_limit: float = 0.0  # s: limit of the search in this process's CPU time
    #                         (time.process_time; independent of the machine's load; 0: none)
    progress_interval: float = 1.0  # s between progress callbacks

    # --- inputs (GROUPS)
    integrator: str = "rk4"  # "rk4" or "euler" (the paper's)
    dt: float = 0.005  # s, integration step (also the collision-check resolution)
    steps: int = 80  # integration steps per edge (edge duration = steps * dt = 0.4 s)
    k: int = 5  # discrete torques per joint (Table 1 columns)
    m: int = 3  # torques sampled per joint per expansion (m < k)
    max_input_sets: int = 9  # input sets integrated per expansion: all m**n when at most
    #                          this many, else this many of them drawn at random
    delta_torque: float = 0.3  # Delta_i as a fraction of each joint's torque limit
    scale_inputs: bool = True  # Table 1 scaled to the robot: torques x min(1, 7.77 rad/s^2 /
    #   the arm's largest limit/inertia), 1 for the UARM-E (planners/rrt/inputs.py)
    cvf_exhausted_share: float = 0.5  # tried share after which an all-failed node is dead

    # --- limits (GROUPS)
    max_speed: float = 2.0  # rad/s: joint-rate bound (a state constraint)
    clearance: float = 0.01  # m: margin every plan keeps from the obstacles and between
    #   the arm's own non-adjacent bodies, proven over the continuous motion (a plan is
    #   solved only if checks.certified_clearance_m >= clearance); sized by the tracking
    #   funnel: executions at 10 % mass and inertia error lose up to this much clearance
    #   near obstacles in 97 % of trials (docs/options.md, *The clearance margin*); 0:
    #   touching is the only collision (the default before issue 23)
    limit_margin: float = 0.05  # rad: every actuated joint stays this far inside its limits
    #   (closed-loop executions at 10 % model error move the joints by up to 0.025 rad near
    #   a limit with the DDP controller, 0.08 rad at most; docs/options.md); 0: the limits
    torque_headroom: float = 0.0  # share of every torque limit kept free for feedback:
    #   the plan's torques stay within (1 - torque_headroom) x the limits (tracking, docs)
    validity: str = "sat"  # the validity checker: "sat" (the paper's SAT, compiled), "coal"
    #   (Coal's GJK on the same prisms) or "pinocchio" (Coal through Pinocchio's geometry
    #   model of the URDF); the slower two are for cross-checks

    # --- reset (GROUPS)
    reset_iterations: int = 1000  # Reset block: iterations before judging an attempt
    reset_distance: float = 0.08  # m: restart if trees got no closer (end-effectors)
    reset_patience: int = 500  # restart when the forward tree's best goal distance has not
    #                            improved for this many iterations (0: never)
    reset_min_growth: int = 50  # restart if the forward tree grew fewer nodes per
    #                             reset_iterations (a stalled tree: every node too fast or
    #                             dead; 0: never)

    # --- connection (GROUPS)
    connect_delta: float = 0.1  # delta: try a connection when rho < delta
    connect_tries: int = 3  # connection attempts per node as the other tree's target (0: no
    #                         limit, the paper's)
    connect_ends_search: bool = False  # the paper's count: the first pair with rho < delta
    #   ends the search (a plan only if its joined, re-simulated motion verifies); the state
    #   jump at the joint is in stats.paper_connection either way
    goal_roots: int = 4  # IK goal states (at rest) rooting the backward tree
    bridge: bool = True  # a connection first bridges the actuated-joint gap exactly (false:
    #                      the halves are joined as they are, the paper's Build Path)
    bridge_segments: int = 3  # tight connection: constant-torque segments of `steps` each
    bridge_iterations: int = 12  # Jacobian evaluations of the bridge's least squares
    bridge_attitude: bool = False  # the bridge matches the base attitude too (the joined
    #   path then retraces the backward tree onto its root; rarely converges with 3
    #   segments, so off: the final repair takes the end onto every goal condition)
    repair: bool = True  # a joined path that misses the goal gets its last controls re-steered
    #                      onto it (false: it is rejected)
    repair_controls: int = 8  # final repair: how many of the last controls it may adjust
    repair_iterations: int = 20  # Jacobian evaluations of the repair's least squares
    goal_steer: str = "none"  # local steering onto the goal from forward nodes within
    #   goal_steer_radius: "none", "tail" (new controls from the node), "repair" (re-steer the
    #   path's last controls) or "both" (the tail, then the repair); see BENCHMARKS.md
    #   (bench:tuning) for why "none" is the default with 0.4 s edges
    goal_steer_radius: float = 0.05  # m (rad for joint goals): steer onto the goal from here
    goal_tail_controls: int = 3  # controls appended by the "tail" goal steering
    goal_rate_weight: float = 0.002  # s: weight of final joint rates in goal steering
    steer_knots: int = 5  # goal steering / repair: torque offsets per joint over the tail

    # --- metric (GROUPS)
    metric: str = "default"  # "default" (weighted state distance) or "paper" (eq. 4-5)
    velocity_weight: float = 0.25  # default metric: weight of joint-rate differences [s]
    attitude_weight: float = 1.0  # default metric: weight of the base attitude (chord)

    # --- arrival (GROUPS)
    goal_stop: bool = True  # a forward edge that passes through the goal region (within
    #   arrive_stop of a goal at rest) ends there, at the step it entered (false: goals are
    #   checked at edge ends only, the paper's)
    arrive: bool = True  # arrival at rest (goals with max_rate): steer forward nodes near the
    #   goal onto it at rest (the steering function of planner/arrive.py; false: goals at
    #   rest are reached only by a connection or by a node that meets them)
    arrive_radius: float = 0.15  # m (rad for q goals): steer to rest from forward nodes
    #                              whose end-effector is this close to the goal
    arrive_stop: float = 0.03  # m (rad for q goals): a forward edge that passes this
    #                            close to a goal at rest ends there (an arrival starts)
    arrive_every: int = 20  # forward nodes between two arrival attempts (closer nodes
    #                         than every one tried before are always tried)
    arrive_tries: int = 2  # path shapes per attempt (the first with the smallest bend)
    arrive_period: float = 0.05  # s: control period of the arrival (torque held this long)
    arrive_gain: float = 4.0  # rad/s: natural frequency of the computed-torque tracking
    arrive_torque_share: float = 0.7  # the arrival's feed-forward uses at most this share
    #                                   of each torque limit (the rest is for feedback)
    arrive_min_time: float = 1.0  # s: shortest arrival motion tried
    arrive_settle: float = 2.0  # s: longest hold at the goal until the rates settle
    arrive_bump: float = 1.0  # rad: largest random path bend of the later tries
    arrive_bump_weight: float = 0.05  # weight of the bend in the shape's least squares
    arrive_iterations: int = 12  # Jacobian evaluations of the shape's least squares
    reorient: bool = True  # reorientation (planners/rrt/reorient.py): when no direct swing from
    #   the start reaches the goal's position and attitude within the joint limits, or every
    #   such swing collides, joint loops turn the base (from the start, then from forward
    #   nodes; see reorient_start); false: never
    reorient_every: int = 200  # forward nodes between two reorientations from tree nodes
    reorient_backoff: float = 2.0  # the gap between two reorientations from tree nodes grows
    #   by this factor after each one that finds no plan (1: a fixed reorient_every gap);
    #   keeps loops that cannot help from taking the search's CPU (docs/workspace.md)
    reorient_start: str = "defer"  # when the start's direct swing onto the goal exists but
    #   collides: "defer" (the search alone for reorient_after forward nodes, then loops from
    #   the start and from nodes: shorter motions where the search finds one), "now" (loops
    #   from the start at once), "fallback" (the loops' plan made at once, returned if the
    #   search alone finds none within reorient_after nodes); docs/workspace.md
    reorient_after: int = 3000  # forward nodes of reorient_start "defer" and "fallback"

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None, source: str = "planner options"
                  ) -> PlannerOptions:
        """Options from a mapping (e.g. a scenario's ``planner:`` block), validated.

        Keys are option names, or group names (:data:`GROUPS`) holding a mapping of that
        group's options (``reset: {reset_patience: 0}``); an option given twice is an
        error."""
        data = flatten_groups(dict(data or {}), source)
        names = {f.name: f for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - set(names), key=str)
        if unknown:
            raise unknown_key(unknown[0], names, source=source, what="planner option")
        kwargs: dict[str, Any] = {}
        for key, value in data.items():
            default = names[key].default
            if isinstance(default, str):
                if not isinstance(value, str):
                    raise InputError(f"must be a string (got {value!r})", source=source,
                                     field=key)
            elif isinstance(default, bool):
                if not isinstance(value, bool):
                    raise InputError(f"must be true or false (got {value!r})", source=source,
                                     field=key)
            elif isinstance(value, bool):
                raise InputError(f"must be a number (got {value!r})", source=source, field=key)
            elif isinstance(default, int):
                if not isinstance(value, int):
                    raise InputError(f"must be an integer (got {value!r})", source=source,
                                     field=key)
            elif not isinstance(value, (int, float)):
                raise InputError(f"must be a number (got {value!r})", source=source, field=key)
            kwargs[key] = float(value) if isinstance(default, float) else value
        opts = cls(**kwargs)
        opts.validate(source)
        return opts

    @classmethod
    def from_groups(cls, *groups: Any, **options: Any) -> PlannerOptions:
        """Options from group objects (:func:`group_class`, e.g. ``ResetOptions(...)``)
        and single options, the rest default; validated."""
        data: dict[str, Any] = {}
        for g in groups:
            data.update(dataclasses.asdict(g))
        data.update(options)
        opts = cls(**data)
        opts.validate()
        return opts

    def group(self, name: str) -> Any:
        """The options of group ``name`` (:data:`GROUPS`) as a frozen dataclass."""
        cls = group_class(name)
        return cls(**{f: getattr(self, f) for f in GROUPS[name][1]})

    def replace(self, **changes: Any) -> PlannerOptions:
        opts = dataclasses.replace(self, **changes)
        opts.validate()
        return opts

    def validate(self, source: str = "planner options") -> None:
        def bad(fld: str, why: str) -> None:
            raise InputError(f"{why} (got {getattr(self, fld)!r})", source=source, field=fld)

        if self.algorithm not in ALGORITHMS:
            bad("algorithm", f"must be one of {', '.join(ALGORITHMS)}")
        if self.metric not in METRICS:
            bad("metric", f"unknown metric; one of {', '.join(METRICS)}")
        if self.sampling not in ("state", "workspace"):
            bad("sampling", "must be state or workspace")
        if self.reorient_start not in ("now", "defer", "fallback"):
            bad("reorient_start", "must be now, defer or fallback")
        if self.goal_steer not in ("none", "tail", "repair", "both"):
            bad("goal_steer", "must be none, tail, repair or both")
        if self.validity not in VALIDITY_CHECKERS:
            bad("validity", f"must be one of {', '.join(VALIDITY_CHECKERS)}")
        if self.integrator not in ("rk4", "euler"):
            bad("integrator", "must be rk4 or euler")
        for fld in ("arrive_radius", "arrive_stop", "arrive_period", "arrive_gain",
                    "arrive_min_time", "arrive_settle", "arrive_bump", "arrive_bump_weight"):
            v = getattr(self, fld)
            if not math.isfinite(v) or v <= 0:
                bad(fld, "must be finite and > 0")
        if not 0 < self.arrive_torque_share <= 1:
            bad("arrive_torque_share", "must be in (0, 1]")
        for fld in ("dt", "delta_torque", "reset_distance", "connect_delta", "sample_speed",
                    "velocity_weight", "attitude_weight", "max_speed", "goal_steer_radius",
                    "goal_rate_weight", "progress_interval"):
            v = getattr(self, fld)
            if not math.isfinite(v) or v <= 0:
                bad(fld, "must be finite and > 0")
        if not math.isfinite(self.clearance) or self.clearance < 0:
            bad("clearance", "must be finite and >= 0")
        if not math.isfinite(self.limit_margin) or self.limit_margin < 0:
            bad("limit_margin", "must be finite and >= 0")
        if not 0 <= self.torque_headroom < 1:
            bad("torque_headroom", "must be in [0, 1)")
        if not math.isfinite(self.time_limit) or self.time_limit < 0:
            bad("time_limit", "must be finite and >= 0 (0: no limit)")
        if not math.isfinite(self.cpu_limit) or self.cpu_limit < 0:
            bad("cpu_limit", "must be finite and >= 0 (0: no limit)")
        for fld, zero in (("reset_patience", "never"), ("reset_min_growth", "never"),
                          ("goal_dive", "none"), ("connect_tries", "no limit"),
                          ("reorient_after", "at once")):
            if getattr(self, fld) < 0:
                bad(fld, f"must be >= 0 (0: {zero})")
        if not (math.isfinite(self.reorient_backoff) and self.reorient_backoff >= 1):
            bad("reorient_backoff", "must be finite and >= 1 (1: a fixed gap)")
        if self.k < 2:
            bad("k", "must be >= 2")
        if not 1 <= self.m < self.k:
            bad("m", "must satisfy 1 <= m < k")
        for fld in ("arrive_every", "arrive_tries", "arrive_iterations", "reorient_every",
                    "steps", "max_nodes", "max_input_sets", "reset_iterations", "goal_roots",
                    "goal_tail_controls",
                    "repair_controls", "steer_knots", "bridge_segments", "bridge_iterations",
                    "repair_iterations"):
            if getattr(self, fld) < 1:
                bad(fld, "must be >= 1")
        for fld in ("goal_bias", "connect_bias", "cvf_exhausted_share"):
            v = getattr(self, fld)
            if not 0 <= v <= 1:
                bad(fld, "must be in [0, 1]")
        if self.goal_bias + self.connect_bias > 1:
            bad("connect_bias", "goal_bias + connect_bias must be <= 1")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def flatten_groups(data: dict[str, Any], source: str) -> dict[str, Any]:
    """Group blocks of a mapping (``{"reset": {...}}``) merged into flat option names."""
    flat = {k: v for k, v in data.items() if not (k in GROUPS and isinstance(v, dict))}
    for name, block in data.items():
        if name not in GROUPS or not isinstance(block, dict):
            continue
        members = GROUPS[name][1]
        for key, value in block.items():
            if key not in members:
                raise unknown_key(key, members, source=source, field=f"{name}.{key}",
                                  what=f"option of the {name} group")
            if key in flat:
                raise InputError("is given twice (flat and in its group)", source=source,
                                 field=key)
            flat[key] = value
    return flat


_GROUP_CLASSES: dict[str, type] = {}


def group_class(name: str) -> type:
    """The frozen dataclass of group ``name`` (``SearchOptions``, ``ResetOptions``, ...):
    its fields, types and defaults are those of :class:`PlannerOptions` (one default per
    option)."""
    if name not in GROUPS:
        raise KeyError(f"unknown option group {name!r} (known: {', '.join(GROUPS)})")
    if name not in _GROUP_CLASSES:
        fields = {f.name: f for f in dataclasses.fields(PlannerOptions)}
        spec = [(n, fields[n].type, dataclasses.field(default=fields[n].default))
                for n in GROUPS[name][1]]
        cls = dataclasses.make_dataclass(f"{name.capitalize()}Options", spec, frozen=True)
        cls.__doc__ = f"The {name} options: {GROUPS[name][0]} (see PlannerOptions)."
        cls.__module__ = __name__
        _GROUP_CLASSES[name] = cls
    return _GROUP_CLASSES[name]


#: the defaults, one per option (functions taking an option as a parameter default to these)
DEFAULTS = PlannerOptions()

SearchOptions = group_class("search")
InputsOptions = group_class("inputs")
LimitsOptions = group_class("limits")
ResetOptions = group_class("reset")
ConnectionOptions = group_class("connection")
MetricOptions = group_class("metric")
ArrivalOptions = group_class("arrival")
