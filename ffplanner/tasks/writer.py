"""Verification and files of a random task: ``task_000.yaml`` and ``task_000.witness.json``.

Nothing is written before the task, read back from its own YAML text, passes every check
with its witness (:func:`verify_task`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.collision.world import min_clearance
from ffplanner.core.integrators import BatchPropagator
from ffplanner.output import finite_or_none
from ffplanner.problem.options import DEFAULTS
from ffplanner.plans.verify import verify_plan
from ffplanner.problem.options import PlannerOptions
from ffplanner.plans.plan import Control, Plan
from ffplanner.problem.scenario import Scenario, scenario_from_dict

__all__ = ["TaskCheckError", "dense_configurations", "verify_task", "model_reference",
           "task_yaml", "load_task_text", "witness_result"]


class TaskCheckError(RuntimeError):
    """A generated task failed its verification (it is then not written)."""


def dense_configurations(scenario: Scenario, trajectory: np.ndarray, controls: list[Control],
                         dt: float, sub: int) -> np.ndarray:
    """Configurations every ``dt / sub`` seconds along a replay: each RK4 step of
    ``trajectory`` (steps + 1, 2(n+1)) re-integrated from its start state in ``sub`` RK4
    steps under its control's torque; shape (steps * sub + 1, n+1)."""
    n1 = scenario.model.n_bodies
    taus = np.repeat(np.array([c.tau for c in controls]), [c.steps for c in controls], axis=0)
    prop = BatchPropagator(scenario.dem, dt=dt / sub, method="rk4")
    inner = prop.propagate(trajectory[:-1], taus, sub)  # (steps, sub, 2(n+1))
    return np.concatenate([trajectory[:1, :n1], inner[:, :, :n1].reshape(-1, n1)])


def verify_task(scenario: Scenario, controls: list[Control], dt: float, margin: float,
                rest_bound: float, sub: int = 5) -> dict[str, Any]:
    """Every check of a task and its witness; the plan-file ``checks`` or TaskCheckError.

    * the RK4 re-simulation (the planner's, dt, joint-rate bound of the planner's default
      options) is valid at every step (joint limits, obstacles, self-collision) and meets
      every goal condition (:func:`~ffplanner.plans.checks.goal_report`);
    * it ends with every DEM rate at most ``rest_bound`` [rad/s];
    * every body keeps at least ``margin`` [m] from every obstacle at every ``dt / sub``;
    * DOP853 re-simulation (:func:`~ffplanner.plans.checks.continuous_check`) passes.
    """
    world = make_sat_world(scenario.model, scenario.dem, scenario.obstacle_polygons)
    # the verification of every solved plan (re-simulation, then DOP853 + certificate)
    v = verify_plan(scenario, controls, world, world, dt, "rk4", DEFAULTS.max_speed)
    sim, report = v.sim, v.sim.report
    problems = [("replay " + r) if r.startswith("invalid") else r for r in v.reasons]
    if report.final_max_rate > rest_bound:
        problems.append(f"final rate {report.final_max_rate:.3g} rad/s > {rest_bound:g}")
    dense = dense_configurations(scenario, sim.trajectory, controls, dt, sub)
    dense_ok = bool(np.all(world.valid(dense)))
    dense_clear = min_clearance(world, dense) if dense_ok else 0.0
    if dense_clear < margin:
        problems.append(f"clearance {dense_clear:.4f} m < margin {margin:g} m")
    cont = v.continuous
    if problems:
        raise TaskCheckError(f"{scenario.source}: " + "; ".join(problems))
    # None: no obstacles, nothing to be clear of (JSON has no inf)
    return {**sim.checks(world), **report.checks(), "dense_clearance_m": finite_or_none(dense_clear),
            "dense_dt": dt / sub, "margin_m": margin, "continuous": cont}


def model_reference(model: str, out_dir: Path) -> str:
    """What the task file's ``model:`` says: a built-in name as given, a file as a path
    relative to the output folder (where the task file lives)."""
    from ffplanner.model.loading import builtin_model_path

    if builtin_model_path(model) is not None:
        return model
    return Path(os.path.relpath(Path(model).resolve(), Path(out_dir).resolve())).as_posix()


def _num(v: float) -> str:
    return repr(float(v) + 0.0)  # + 0.0: no "-0.0"


def _list(values) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def task_yaml(header: list[str], model_ref: str, start_q: np.ndarray, goal: dict[str, Any],
              obstacles: list[dict[str, Any]], task: dict[str, Any]) -> str:
    """The scenario text: comment lines ``header``, then the fields in flow style."""
    lines = [f"# {h}" if h else "#" for h in header]
    def value(v) -> str:
        if isinstance(v, dict):  # a tree's goal: {leaf: [x, y], ...}
            return "{" + ", ".join(f"{k}: {_list(p)}" for k, p in v.items()) + "}"
        return _list(v) if isinstance(v, (list, tuple)) else _num(v)

    g = ", ".join(f"{k}: {value(v)}" for k, v in goal.items())
    lines += [f"model: {model_ref}", f"start: {{q: {_list(start_q)}}}", f"goal: {{{g}}}",
              "obstacles:"]
    for o in obstacles:
        b = o["box"]
        lines.append(f"  - box: {{center: {_list(b['center'])}, size: {_list(b['size'])}, "
                     f"angle: {_num(b['angle'])}}}")
    lines.append("task:")
    lines += ["  " + yaml.safe_dump({k: v}, default_flow_style=True, width=1000).strip()[1:-1]
              for k, v in task.items()]
    return "\n".join(lines) + "\n"


def load_task_text(text: str, name: str, out_dir: Path) -> Scenario:
    """The scenario of a task text as ``load_scenario`` reads it from ``out_dir / name``
    (its source is ``name``: the witness file does not depend on where it is written)."""
    return scenario_from_dict(yaml.safe_load(text), source=name, base_dir=Path(out_dir))


def witness_result(scenario: Scenario, start_state: np.ndarray, controls: list[Control],
                   states: np.ndarray, dt: float, checks: dict[str, Any], seed: int,
                   stats: dict[str, Any]) -> Plan:
    """The witness as an ``ffplanner.plan/1`` result (status solved, ``stats.planner``
    ``witness``; no timings, so the same seed gives the same file)."""
    return Plan(status="solved", scenario=scenario, integrator="rk4", dt=dt,
                      start_state=np.asarray(start_state, dtype=float), controls=controls,
                      states=states, stats={"planner": "witness", **stats}, checks=checks,
                      options={}, seed=seed,
                      message="witness: a smooth rest-to-rest motion replayed open-loop")
