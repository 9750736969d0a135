"""Scenario helpers for the command line: a commented template (``ffplanner new``) and a
validation summary without planning (``ffplanner check``).

The template is written from an existing scenario (a built-in by default) with every field
commented, and with a model reference that loads from anywhere: a built-in name, an
absolute path, or the model written out in full.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ffplanner.model.loading import MODEL_NAMES, builtin_model_path
from ffplanner.problem.scenario import Scenario

__all__ = ["scenario_template", "check_scenario"]


def _flow(value: Any) -> str:
    """``value`` as one line of YAML (flow style)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=10**6, sort_keys=False)
    return text.removesuffix("\n...\n").strip()  # a scalar ends its document with "..."


def _model_lines(scenario: Scenario) -> list[str]:
    """The ``model:`` entry: the built-in name when the model is a built-in file, else the
    file's absolute path, else (a model given inline) the model in full."""
    source = Path(scenario.model.source)
    if source.is_file():
        for name in MODEL_NAMES:
            if builtin_model_path(name).resolve() == source.resolve():
                return [f"model: {name}"]
        return [f"model: {_flow(str(source.resolve()))}"]
    body = yaml.safe_dump({"model": scenario.model.to_dict()}, sort_keys=False,
                          default_flow_style=None, width=100)
    return body.rstrip("\n").splitlines()


def _obstacle_lines(obstacle) -> list[str]:
    """One obstacle as a list item: ``- box: {...}`` or ``- polygon: [...]``, its label."""
    spec = dict(obstacle.spec) if obstacle.spec else {
        "polygon": [[float(x), float(y)] for x, y in obstacle.polygon]}
    lines = [f"  - {kind}: {_flow(value)}" for kind, value in spec.items()]
    lines[1:] = [f"    {line[4:]}" for line in lines[1:]]
    if not obstacle.label.startswith("obstacle "):
        lines.append(f"    label: {_flow(obstacle.label)}")
    return lines


_HEADER = """\
# A planning problem for ffplanner: the arm, its start, the goal region, the obstacles.
# Made by `ffplanner new` from {origin}.
# Format: docs/scenario-format.md of the ffplanner project.  Check it with
# `ffplanner check FILE` (no planning), then plan it with `ffplanner plan FILE`.
# SI units: m, rad, s, N m.  Positions are in the inertial frame, whose origin is the
# system's centre of mass (it stays put: no external force acts on a free-floating arm).
"""

_MODEL = """
# The arm: a built-in model name ({builtins}), or the path of a model YAML or URDF
# file (relative to this file), or the model itself as a mapping (docs/model-format.md).
"""

_START = """
# The start state: relative joint angles q [rad], the base attitude theta_1 first, then
# one angle per link (each within its joint limits); at rest unless dq [rad/s] is given.
"""

_GOAL = """
# The goal region: the end-effector within `tolerance` m of `end_effector` [x, y] m
# (a model with several end-effectors: {leaf: [x, y], ...}, a leaf not named is free),
# or (instead) the joint angles within `q_tolerance` rad of `q: [...]` (every joint).
# Optional conditions on the final state:
#   max_rate: rad/s, arrive at rest: every rate, the base attitude rate included, is at
#             most this at the end (omit it: the end-effector may fly through the goal)
#   base_attitude: rad, the final base attitude theta_1 (compared wrapped to +-pi),
#             with attitude_tolerance: rad (required with base_attitude)
"""

_PATH = """
# A constraint on the whole motion: the base attitude theta_1 [rad] stays within
# [lo, hi] (continuous, between the integration steps too; the start inside it).
"""

_OBSTACLES = """
# Obstacles: convex, fixed in the inertial frame.  Touching counts as a collision.
#   - box: {center: [x, y], size: [width, height], angle: rad}
#   - polygon: [[x, y], [x, y], ...]            # counter-clockwise
#   either may have a `label: text`
"""

_PLANNER = """
# Planner options (docs/options.md), e.g. {max_nodes: 25000, clearance: 0.01};
# `ffplanner plan --set KEY=VALUE` overrides them for one run.
"""


def scenario_template(scenario: Scenario, origin: str) -> str:
    """A commented scenario file equal to ``scenario`` (``origin`` names where it came from,
    for the header)."""
    lines = [_HEADER.format(origin=origin).rstrip("\n")]
    lines += [_MODEL.format(builtins=", ".join(MODEL_NAMES)).rstrip("\n"),
              *_model_lines(scenario)]
    start: dict[str, Any] = {"q": [float(v) for v in scenario.start_q]}
    if scenario.start_dq is not None:
        start["dq"] = [float(v) for v in scenario.start_dq]
    lines += [_START.rstrip("\n"), f"start: {_flow(start)}"]
    lines += [_GOAL.rstrip("\n"), "goal:"]
    lines += [f"  {key}: {_flow(value)}" for key, value in scenario.goal.to_dict().items()]
    if scenario.path_attitude is not None:
        lines += [_PATH.rstrip("\n"), "path:",
                  f"  base_attitude: {_flow([float(v) for v in scenario.path_attitude])}"]
    lines.append(_OBSTACLES.rstrip("\n"))
    if scenario.obstacles:
        lines.append("obstacles:")
        for o in scenario.obstacles:
            lines += _obstacle_lines(o)
    else:
        lines.append("obstacles: []")
    lines += [_PLANNER.rstrip("\n"), f"planner: {_flow(dict(scenario.planner))}"]
    return "\n".join(lines) + "\n"


def _vector(v: np.ndarray) -> str:
    return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"


def _goal_words(scenario: Scenario) -> str:
    g = scenario.goal
    if g.points is not None:  # a tree: each named leaf, the others free
        free = [k for k in scenario.model.leaf_names if k not in g.leaves]
        words = ("end-effectors within " + f"{g.tolerance:g} m of " + ", ".join(
            f"{k} {_vector(p)}" for k, p in zip(g.leaves, g.points)) + " m"
            + (f" ({', '.join(free)} free)" if free else ""))
    elif g.end_effector is not None:
        words = f"end-effector within {g.tolerance:g} m of {_vector(g.end_effector)} m"
    else:
        words = f"joint angles within {g.q_tolerance:g} rad of {_vector(g.q)} rad"
    words += (f", at rest (every rate <= {g.max_rate:g} rad/s)" if g.max_rate is not None
              else ", at any speed (fly-through)")
    if g.base_attitude is not None:
        words += (f", base attitude {g.base_attitude:g} +- {g.attitude_tolerance:g} rad")
    return words


def check_scenario(scenario: Scenario, options, rng: np.random.Generator) -> list[str]:
    """Validate ``scenario`` as the planner does before it searches (start valid, goal
    reachable with collision-free goal configurations), without searching; the summary
    lines.  Raises :class:`~ffplanner.errors.InputError` (naming file and field) if not."""
    from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT

    planner = KinodynamicRRT(scenario, options, rng)
    planner.check_start()
    roots = planner.goal_states()
    model = scenario.model
    clearance = planner.true_world.clearance(scenario.start_q)
    rest = "at rest" if scenario.start_dq is None or not np.any(scenario.start_dq) else \
        f"with rates {_vector(scenario.start_dq)} rad/s"
    start = f"q = {_vector(scenario.start_q)} rad {rest}: valid"
    if math.isfinite(clearance):
        start += f", {clearance:.3f} m from the nearest obstacle"
    if scenario.path_attitude is not None:
        lo, hi = scenario.path_attitude
        start += f"; the base attitude kept within [{lo:g}, {hi:g}] rad over the motion"
    roots_line = (f"{len(roots)} collision-free inverse-kinematics solutions (at rest) root "
                  "the backward tree" if scenario.goal.q is None else
                  "the goal configuration is collision-free (it roots the backward tree)")
    labels = ", ".join(o.label for o in scenario.obstacles) or "none"
    o = options
    default = type(options)()
    changed = ", ".join(f"{k}={v}" for k, v in options.to_dict().items()
                        if v != getattr(default, k)) or "none"
    return [
        f"{scenario.name} ({scenario.source}): valid, ready to plan",
        f"  model      {model.name}: base + {model.n_actuated} links, "
        f"{model.total_mass:.3f} kg, reach {scenario.dem.reach:.3f} m",
        f"  start      {start}",
        f"  goal       {_goal_words(scenario)}",
        f"             {roots_line}",
        f"  obstacles  {len(scenario.obstacles)}: {labels}",
        f"  planner    {o.algorithm}, {o.metric} metric, {o.integrator} at dt = {o.dt:g} s, "
        f"budget {o.max_nodes} nodes; not default: {changed}",
    ]
