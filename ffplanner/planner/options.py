"""Planner options: one frozen dataclass, validated, with one-line errors naming the field."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ..errors import InputError

__all__ = ["PlannerOptions", "ALGORITHMS", "METRICS"]

ALGORITHMS = ("birrt", "rrt")
METRICS = ("default", "paper")


@dataclass(frozen=True)
class PlannerOptions:
    """Options of the kinodynamic RRT (SI units).

    Inputs follow the paper's Table 1: per actuated joint ``k`` torques evenly spread over
    ``[tau - delta_torque, tau + delta_torque]`` around the node's torque (clipped to the
    limits); the Input Sampler draws ``m < k`` of them per joint, and ``m**n`` sets (at
    most ``max_input_sets``, drawn at random among them) are integrated per expansion,
    each for ``steps`` steps of ``dt`` seconds.
    """

    algorithm: str = "birrt"  # "birrt" (Algorithm 2) or "rrt" (Algorithm 1)
    metric: str = "default"  # "default" (weighted state distance) or "paper" (eq. 4-5)
    sampling: str = "workspace"  # "state" (random states) or "workspace" (end-effector points)
    integrator: str = "rk4"  # "rk4" or "euler" (the paper's)
    dt: float = 0.005  # s, integration step (also the collision-check resolution)
    steps: int = 80  # integration steps per edge (edge duration = steps * dt = 0.4 s)
    k: int = 5  # discrete torques per joint (Table 1 columns)
    m: int = 3  # torques sampled per joint per expansion (m < k)
    max_input_sets: int = 9  # input sets integrated per expansion: all m**n when at most
    #                          this many, else this many of them drawn at random
    delta_torque: float = 0.3  # Delta_i as a fraction of each joint's torque limit
    goal_bias: float = 0.15  # p: probability of aiming at the other end
    connect_bias: float = 0.2  # probability of aiming at the other tree's newest node
    max_nodes: int = 25000  # node budget, both trees and restarts included
    reset_iterations: int = 1000  # Reset block: iterations before judging an attempt
    reset_distance: float = 0.08  # m: restart if trees got no closer (end-effectors)
    reset_patience: int = 500  # restart when the forward tree's best goal distance has not
    #                            improved for this many iterations (0: never)
    reset_min_growth: int = 50  # restart if the forward tree grew fewer nodes per
    #                             reset_iterations (a stalled tree: every node too fast or
    #                             dead; 0: never)
    connect_delta: float = 0.1  # delta: try a connection when rho < delta
    connect_tries: int = 3  # connection attempts per node as the other tree's target (0: no
    #                         limit, the paper's)
    goal_roots: int = 4  # IK goal states (at rest) rooting the backward tree
    cvf_exhausted_share: float = 0.5  # tried share after which an all-failed node is dead
    sample_speed: float = 0.4  # rad/s: sampled joint rates in +-sample_speed
    velocity_weight: float = 0.25  # default metric: weight of joint-rate differences [s]
    attitude_weight: float = 1.0  # default metric: weight of the base attitude (chord)
    max_speed: float = 2.0  # rad/s: joint-rate bound (a state constraint)
    clearance: float = 0.0  # m: plan with the obstacles grown by this margin (0: touching
    #                         is the only collision); checks report the true clearance
    bridge: bool = True  # a connection first bridges the actuated-joint gap exactly (false:
    #                      the halves are joined as they are, the paper's Build Path)
    repair: bool = True  # a joined path that misses the goal gets its last controls re-steered
    #                      onto it (false: it is rejected)
    bridge_segments: int = 3  # tight connection: constant-torque segments of `steps` each
    bridge_iterations: int = 12  # Jacobian evaluations of the bridge's least squares
    bridge_attitude: bool = False  # the bridge matches the base attitude too (the joined
    #   path then retraces the backward tree onto its root; rarely converges with 3
    #   segments, so off: the final repair takes the end onto every goal condition)
    time_limit: float = 0.0  # s: wall-clock limit of the search (0: none)
    cpu_limit: float = 0.0  # s: limit of the search in this process's CPU time
    #                         (time.process_time; independent of the machine's load; 0: none)
    torque_headroom: float = 0.0  # share of every torque limit kept free for feedback:
    #   the plan's torques stay within (1 - torque_headroom) x the limits (tracking, docs)
    arrive: bool = True  # arrival at rest (goals with max_rate): steer forward nodes near the
    #   goal onto it at rest (the steering function of planner/arrive.py; false: goals at
    #   rest are reached only by a connection or by a node that meets them)
    arrive_radius: float = 0.15  # m (rad for q goals): steer to rest from forward nodes
    #                              whose end-effector is this close to the goal
    arrive_stop: float = 0.03  # m (rad for q goals): a forward edge that passes this
    #                            close to a goal at rest ends there (an arrival starts)
    goal_stop: bool = True  # a forward edge that passes through the goal region (within
    #   arrive_stop of a goal at rest) ends there, at the step it entered (false: goals are
    #   checked at edge ends only, the paper's)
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
    goal_dive: int = 10  # greedy edges towards the goal after a goal-biased expansion (0:
    #                      none)
    goal_steer_radius: float = 0.05  # m (rad for joint goals): steer onto the goal from here
    goal_steer: str = "none"  # local steering onto the goal from forward nodes within
    #   goal_steer_radius: "none", "tail" (new controls from the node), "repair" (re-steer the
    #   path's last controls) or "both" (the tail, then the repair); see BENCHMARKS.md
    #   (bench:tuning) for why "none" is the default with 0.4 s edges
    goal_tail_controls: int = 3  # controls appended by the "tail" goal steering
    goal_rate_weight: float = 0.002  # s: weight of final joint rates in goal steering
    steer_knots: int = 5  # goal steering / repair: torque offsets per joint over the tail
    repair_controls: int = 8  # final repair: how many of the last controls it may adjust
    repair_iterations: int = 20  # Jacobian evaluations of the repair's least squares
    progress_interval: float = 1.0  # s between progress callbacks

    @classmethod
    def from_dict(cls, data: dict[str, Any] | None, source: str = "planner options"
                  ) -> PlannerOptions:
        """Options from a mapping (e.g. a scenario's ``planner:`` block), validated."""
        data = dict(data or {})
        names = {f.name: f for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise InputError(f"unknown planner option (known: {', '.join(sorted(names))})",
                             source=source, field=unknown[0])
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
        if self.goal_steer not in ("none", "tail", "repair", "both"):
            bad("goal_steer", "must be none, tail, repair or both")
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
        if not 0 <= self.torque_headroom < 1:
            bad("torque_headroom", "must be in [0, 1)")
        if not math.isfinite(self.time_limit) or self.time_limit < 0:
            bad("time_limit", "must be finite and >= 0 (0: no limit)")
        if not math.isfinite(self.cpu_limit) or self.cpu_limit < 0:
            bad("cpu_limit", "must be finite and >= 0 (0: no limit)")
        for fld, zero in (("reset_patience", "never"), ("reset_min_growth", "never"),
                          ("goal_dive", "none"), ("connect_tries", "no limit")):
            if getattr(self, fld) < 0:
                bad(fld, f"must be >= 0 (0: {zero})")
        if self.k < 2:
            bad("k", "must be >= 2")
        if not 1 <= self.m < self.k:
            bad("m", "must satisfy 1 <= m < k")
        for fld in ("arrive_every", "arrive_tries", "arrive_iterations",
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
