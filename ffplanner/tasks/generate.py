"""Random tasks, solvable by construction: :func:`generate_tasks`.

One task: a witness first (:mod:`.witness`: a smooth rest-to-rest motion, replayed
open-loop with the planner's integrator), the goal where its replay ends, then 1-3 boxes
clear of it that block the straight joint-space path where possible (:mod:`.obstacles`),
then every check of :func:`.writer.verify_task` on the task as read back from its own
text.  Task ``i`` of seed ``s`` draws from ``numpy.random.default_rng([s, i])``: the same
seed gives the same files, and task ``i`` does not depend on how many are made.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.model.dem import DEMParameters, compute_dem
from ffplanner.errors import InputError
from ffplanner.output import atomic_path
from ffplanner.core.kinematics import end_effector
from ffplanner.core.treekin import tree_end_effectors
from ffplanner.model.loading import ArmModel, builtin_model_path, load_model
from ffplanner.plans.plan import Plan
from ffplanner.tasks.obstacles import Box, ObstacleOptions, place_obstacles, survey
from ffplanner.tasks.witness import Witness, WitnessOptions, build_witness, sample_path
from ffplanner.tasks.writer import TaskCheckError, load_task_text, model_reference, task_yaml, verify_task
from ffplanner.tasks.writer import witness_result as make_result

log = logging.getLogger(__name__)

__all__ = ["TaskOptions", "Task", "generate_task", "generate_tasks", "parse_obstacle_range",
           "blocked_share", "MAX_OBSTACLES"]

MAX_OBSTACLES = 10


@dataclass(frozen=True)
class TaskOptions:
    """What a task asks and how hard the generator tries (SI units)."""

    obstacles: tuple[int, int] = (1, 3)  # boxes per task, drawn uniformly in this range
    fly_through: bool = False  # goal without max_rate (any speed in the goal disc)
    tolerance: float = 0.01  # m, goal disc radius
    block_tries: int = 12  # witnesses drawn to find one whose straight path can be blocked
    attempts: int = 40  # whole-task attempts before giving up
    witness: WitnessOptions = field(default_factory=WitnessOptions)
    placement: ObstacleOptions = field(default_factory=ObstacleOptions)


@dataclass
class Task:
    """A generated, verified task: its file text and its witness plan."""

    index: int
    name: str  # file stem, task_000
    yaml_text: str
    witness: Plan
    blocking: list[bool]  # per obstacle: blocks the straight joint-space path
    time_s: float  # generation time (not written to the files)

    @property
    def blocked(self) -> bool:
        """The straight joint-space path collides with some obstacle."""
        return any(self.blocking)

    def write(self, out_dir: Path) -> tuple[Path, Path]:
        """Write ``NAME.yaml`` and ``NAME.witness.json`` into ``out_dir``."""
        out_dir = Path(out_dir)
        y, w = out_dir / f"{self.name}.yaml", out_dir / f"{self.name}.witness.json"
        # both whole or neither: written to temporary files, renamed together at the end
        with atomic_path(y) as ty, atomic_path(w) as tw:
            ty.write_text(self.yaml_text, encoding="utf-8")
            tw.write_text(self.witness.to_json() + "\n", encoding="utf-8")
        return y, w


def _draw(rng: np.random.Generator, model: ArmModel, dem: DEMParameters, count: int,
          opts: TaskOptions) -> tuple[Witness, list[Box], list[bool]] | None:
    """A witness and ``count`` boxes: the first of ``block_tries`` draws where a box blocks
    the straight path, else the first draw with all its boxes; None if none has them."""
    fallback = None
    for _ in range(opts.block_tries):
        theta1, path = sample_path(rng, model, dem, opts.witness)
        w = build_witness(model, dem, theta1, path, opts.witness)
        if w is None:
            continue
        site = survey(rng, model, dem, w.trajectory[:, :model.n_bodies], path.end,
                      opts.placement)
        boxes, blocking = place_obstacles(rng, model, dem, site, count, opts.placement)
        if len(boxes) < count:
            continue
        if any(blocking):
            return w, boxes, blocking
        fallback = fallback or (w, boxes, blocking)
    return fallback


def _clear(value: float | None) -> str:
    """A clearance [m] for the text; None: no obstacles."""
    return "none to keep: no obstacles" if value is None else f"{value:.4f} m"


def _plural(k: int, word: str) -> str:
    return f"{k} {word}" + ("" if k == 1 else "es" if word.endswith("x") else "s")


def _header(index: int, seed: int, model: ArmModel, w: Witness, name: str,
            blocking: list[bool], opts: TaskOptions, checks: dict[str, Any]) -> list[str]:
    """The comment lines of a task file: where it comes from and how it was made."""
    wo, po = opts.witness, opts.placement
    goal = ("at any speed (fly-through)" if opts.fly_through else
            f"at rest (every rate <= {wo.max_rate:g} rad/s)")
    k = sum(blocking)
    text = (
        f"Witness ({name}.witness.json): a smooth rest-to-rest motion -- a minimum-jerk "
        "joint path bent through a via point, the base reacting with zero angular momentum "
        f"-- of {w.duration:g} s with torques at most {100 * wo.torque_share:g} % of the "
        f"limits, replayed open-loop as {len(w.controls)} piecewise-constant controls of "
        f"{wo.control_s:g} s (RK4, dt = {wo.dt:g} s), the last {wo.settle_controls} "
        f"corrected to end at rest. The goal: where that replay ends, reached {goal}. "
        f"Obstacles: {_plural(len(blocking), 'box')}, each at least {po.margin:g} m from "
        f"every body along the witness (clearance {_clear(checks['dense_clearance_m'])}, "
        f"checked every {checks['dense_dt']:g} s; DOP853 re-simulation passed); "
        f"{k} of them {'blocks' if k == 1 else 'block'} the straight joint-space path (the "
        "joints linearly from their start to their end angles, the base reacting).")
    return [f"Random task {index} of `ffplanner tasks --seed {seed}` ({model.name}), "
            "solvable by construction.", *textwrap.wrap(text, 96)]


def _compose(index: int, seed: int, model: ArmModel, dem: DEMParameters, model_ref: str,
             out_dir: Path, w: Witness, boxes: list[Box], blocking: list[bool],
             opts: TaskOptions) -> Task:
    """The task text, read back and verified, and its witness plan (TaskCheckError)."""
    name = f"task_{index:03d}"
    n1 = model.n_bodies
    final = w.final_state
    if model.is_tree:  # a tree: every end-effector where the replay ends
        ee_goal: Any = {k: [round(float(v), 5) for v in p] for k, p in
                        zip(model.leaf_names, tree_end_effectors(dem, final[:n1]))}
    else:
        ee_goal = [round(float(v), 5) for v in end_effector(dem, final[:n1])]
    goal: dict[str, Any] = {"end_effector": ee_goal, "tolerance": opts.tolerance}
    if not opts.fly_through:
        goal["max_rate"] = opts.witness.max_rate
    task = {"generator": "ffplanner tasks", "seed": seed, "index": index,
            "witness": f"{name}.witness.json", "duration_s": w.duration,
            "via_q": [float(v) for v in w.path.via],
            "end_q": [round(float(v), 6) for v in final[:n1]],
            "margin_m": opts.placement.margin,
            "straight_path_blocked": any(blocking),
            "blocking_obstacles": [i for i, b in enumerate(blocking) if b]}
    specs = [b.to_spec() for b in boxes]
    probe = task_yaml([], model_ref, w.start_state[:n1], goal, specs, task)
    scenario = load_task_text(probe, f"{name}.yaml", out_dir)
    checks = verify_task(scenario, w.controls, w.dt, opts.placement.margin,
                         opts.witness.rest_share * opts.witness.max_rate)
    header = _header(index, seed, model, w, name, blocking, opts, checks)
    text = task_yaml(header, model_ref, w.start_state[:n1], goal, specs, task)
    stats = {"duration_s": w.duration, "controls": len(w.controls),
             "control_s": opts.witness.control_s, "max_torque_share": w.torque_share,
             "settled_controls": opts.witness.settle_controls,
             "via_q": task["via_q"], "end_q": task["end_q"]}
    result = make_result(scenario, w.start_state, w.controls, w.states, w.dt, checks, seed,
                         stats)
    return Task(index=index, name=name, yaml_text=text, witness=result, blocking=blocking,
                time_s=0.0)


def generate_task(index: int, seed: int, model: ArmModel, model_ref: str, out_dir: Path,
                  opts: TaskOptions | None = None) -> Task:
    """Task ``index`` of ``seed``: witness, goal, obstacles, verified (not yet written)."""
    opts = opts or TaskOptions()
    t0 = time.perf_counter()
    rng = np.random.default_rng([seed, index])
    dem = compute_dem(model)
    lo, hi = opts.obstacles
    for attempt in range(opts.attempts):
        drawn = _draw(rng, model, dem, int(rng.integers(lo, hi + 1)), opts)
        if drawn is None:
            continue
        w, boxes, blocking = drawn
        try:
            task = _compose(index, seed, model, dem, model_ref, out_dir, w, boxes,
                            blocking, opts)
        except TaskCheckError as exc:  # rare: the exact checks are stricter than placement
            log.warning("task %d of seed %d, attempt %d rejected: %s", index, seed, attempt,
                        exc)
            continue
        task.time_s = time.perf_counter() - t0
        return task
    raise RuntimeError(f"task {index} of seed {seed}: no verified task in {opts.attempts} "
                       "attempts")


def parse_obstacle_range(text: str) -> tuple[int, int]:
    """``"2"`` -> (2, 2), ``"1-3"`` -> (1, 3); 1 <= low <= high <= MAX_OBSTACLES."""
    parts = str(text).split("-")
    try:
        lo, hi = (int(parts[0]), int(parts[-1])) if len(parts) in (1, 2) else (0, -1)
    except ValueError:
        lo, hi = 0, -1
    if not 1 <= lo <= hi <= MAX_OBSTACLES:
        raise InputError(f"must be N or LOW-HIGH with 1 <= LOW <= HIGH <= {MAX_OBSTACLES} "
                         f"(got {text!r})", field="--obstacles")
    return lo, hi


def _check_inputs(n: Any, seed: Any, model: str, out_dir: Path | None) -> ArmModel:
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InputError(f"must be an integer >= 1 (got {n!r})", field="--n")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"must be an integer >= 0 (got {seed!r})", field="--seed")
    if out_dir is not None and Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise InputError("is not a directory", source=str(out_dir), field="--out-dir")
    if builtin_model_path(str(model)) is None and not Path(model).is_file():
        raise InputError("unknown model: a built-in name (uarm-e) or a model file",
                         source=str(model), field="--model")
    arm = load_model(model)
    if any(b.joint_limits is None or b.torque_limit is None for b in arm.bodies[1:]):
        raise InputError("every link needs joint_limits and torque_limit", source=str(model),
                         field="--model")
    return arm


def generate_tasks(n: int, seed: int, model: str = "uarm-e", out_dir: str | Path | None = None,
                   obstacles: tuple[int, int] | str = (1, 3), fly_through: bool = False,
                   options: TaskOptions | None = None,
                   progress: Callable[[Task], None] | None = None) -> list[Task]:
    """``n`` random tasks of ``seed`` for ``model`` (a built-in name or a model file),
    each written to ``out_dir`` (created if missing) as soon as it is verified, then
    passed to ``progress``.

    Bad input (n < 1, negative seed, unknown model, ``out_dir`` a file, a bad obstacle
    range) raises :class:`~ffplanner.errors.InputError` before anything is written.
    """
    if isinstance(obstacles, str):
        obstacles = parse_obstacle_range(obstacles)
    else:
        obstacles = parse_obstacle_range(f"{obstacles[0]}-{obstacles[1]}")
    arm = _check_inputs(n, seed, model, None if out_dir is None else Path(out_dir))
    opts = options or TaskOptions()
    opts = dataclasses.replace(opts, obstacles=obstacles, fly_through=fly_through)
    out = Path(out_dir) if out_dir is not None else Path(".")
    if out_dir is not None:  # first: a model path relative to it must resolve
        out.mkdir(parents=True, exist_ok=True)
    model_ref = model_reference(model, out)
    tasks = []
    for i in range(n):
        task = generate_task(i, seed, arm, model_ref, out, opts)
        if out_dir is not None:
            task.write(out)
        log.debug("%s: %d obstacle(s), straight path %s, %.1f s", task.name,
                  len(task.blocking), "blocked" if task.blocked else "free", task.time_s)
        if progress is not None:
            progress(task)
        tasks.append(task)
    return tasks


def blocked_share(tasks: list[Task]) -> float:
    """Share of ``tasks`` whose straight joint-space path is blocked."""
    return sum(t.blocked for t in tasks) / len(tasks) if tasks else math.nan
