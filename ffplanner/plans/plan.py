"""The plan: one type whether a search succeeds or not, its file ``ffplanner.plan/1``, its
re-simulation and its verification.

A :class:`Plan` is what every planner returns (ours, OMPL's, the fixed-base baseline), what
the refinement and the random tasks write, and what tracking, the viewer, the figures, the
exports and bench read: ``Plan.load(path)`` / ``plan.save(path)``, the controls as arrays
(``plan.taus`` (K, n) [N m], ``plan.steps`` (K,)), ``plan.rollout()`` (the forward
re-simulation, every step) and ``plan.verify(scenario=None)`` (every check of a solved plan,
named; :mod:`ffplanner.plans.verify`).

The file is JSON and never holds ``inf`` or ``NaN``: a non-finite number is written as
``null``; a clearance written as ``null`` (no obstacle at all: free space) reads back as
``inf`` (docs/plan-format.md).
"""

from __future__ import annotations

import copy
import hashlib
import json
import logging
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.loading import finite_number
from ffplanner.output import dumps
from ffplanner.plans.controls import Control, as_arrays, from_arrays
from ffplanner.plans.rollout import Rollout, rollout
from ffplanner.plans.verify import Verdict, outside_joint_limits, start_failures, verify_plan
from ffplanner.problem.scenario import Scenario, scenario_from_dict

__all__ = ["Plan", "PlanLike", "PLAN_FORMAT", "TIMING_FIELDS", "Control",
           "as_rollout", "read_json"]

log = logging.getLogger(__name__)

#: verdicts of :meth:`Plan.verify` by plan content (bounded, oldest dropped first)
_VERDICTS: dict[str, Verdict] = {}
_VERDICT_CACHE_SIZE = 64

PLAN_FORMAT = "ffplanner.plan/1"

#: fields of ``stats`` that are timings (they differ run to run; all else is reproducible)
TIMING_FIELDS = ("time_s",)


@dataclass
class Plan:
    """A plan: ``status`` is ``"solved"`` or ``"failed"`` (or what a file says).

    ``scenario`` is the problem (a :class:`Scenario`; a mapping, the file's resolved
    scenario, is parsed into one); ``controls`` are in forward time from ``start_state``
    (2(n+1),) [rad, rad/s]; ``states`` (K, 2(n+1)) the planner's own state after each
    control (None when unknown); ``checks`` come from re-simulating ``controls`` forward,
    never from the trees; ``trees`` maps a tree name to its nodes' end-effector points
    (P, 2) [m, inertial frame]; ``source`` is the file it was read from.
    """

    status: str
    scenario: Scenario
    integrator: str
    dt: float
    start_state: np.ndarray
    controls: list[Control] = field(default_factory=list)
    states: np.ndarray | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    checks: dict[str, Any] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)
    seed: int | None = None
    message: str = ""
    trees: dict[str, np.ndarray] = field(default_factory=dict)
    #: a refined plan: the plan it was refined from (dt, integrator, controls, checks)
    refined_from: dict[str, Any] | None = None
    source: str = "<plan>"
    #: the scenario as the file wrote it (kept so that a loaded plan saves unchanged)
    _scenario_doc: dict[str, Any] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if isinstance(self.scenario, Mapping):
            self._scenario_doc = dict(self.scenario)
            self.scenario = _scenario(self.scenario, self.source)
        self.start_state = np.asarray(self.start_state, dtype=float)

    # ------------------------------------------------------------------ properties
    @property
    def solved(self) -> bool:
        return self.status == "solved"

    @property
    def taus(self) -> np.ndarray:
        """(K, n) [N m]: control k's actuated torques."""
        return as_arrays(self.controls, self.scenario.model.n_actuated)[0]

    @property
    def steps(self) -> np.ndarray:
        """(K,): the steps of ``dt`` each control is held for."""
        return as_arrays(self.controls)[1]

    @property
    def total_steps(self) -> int:
        return int(sum(c.steps for c in self.controls))

    @property
    def duration(self) -> float:
        """Seconds of motion."""
        return float(self.total_steps * self.dt)

    @property
    def obstacle_labels(self) -> tuple[str, ...]:
        if self._scenario_doc is not None:
            obs = self._scenario_doc.get("obstacles") or []
            return tuple(str(o.get("label", f"obstacle {i}")) if isinstance(o, Mapping)
                         else f"obstacle {i}" for i, o in enumerate(obs))
        return tuple(o.label for o in self.scenario.obstacles)

    # ------------------------------------------------------------------ re-simulation
    def rollout(self) -> Rollout:
        """The forward re-simulation with the plan's integrator and step, every step kept
        (a :class:`Rollout`: ``times`` [s], ``states``).  Controls whose re-simulation
        diverges raise :class:`InputError` (field ``controls``)."""
        states = rollout(self.scenario.dem, self.start_state, self.taus, self.steps, self.dt,
                         self.integrator)
        if not np.all(np.isfinite(states)):
            raise InputError("the controls' re-simulation diverges (non-finite states)",
                             source=self.source, field="controls")
        if self.states is not None and len(self.states) == len(self.controls) > 0:
            err = float(np.max(np.abs(states[np.cumsum(self.steps)] - self.states)))
            (log.warning if err > 1e-6 else log.debug)(
                "%s: re-simulated states differ from the planner's by %.3g at most",
                self.source, err)
        return Rollout(plan=self, times=np.arange(states.shape[0]) * self.dt, states=states)

    def verify(self, scenario: Scenario | str | os.PathLike | None = None, *,
               continuous: bool = True) -> Verdict:
        """Every check of the plan (:mod:`ffplanner.plans.verify`: ``start``, ``steps``,
        ``goal``, ``torque``, ``continuous``, and ``status``: the plan says ``solved``),
        against ``scenario`` (a Scenario, a file or a built-in name; default the plan's
        own).  The step, integrator, rate bound and margin are the plan's (its
        ``options``, when a planner made it: ``clearance`` grows the obstacles of the step
        check, ``max_speed`` bounds the rates; none without), the torque limits the
        model's.  Returns a :class:`Verdict` (a copy of the cached one when a plan of the
        same file content was verified against its own scenario before in this process:
        the viewer and the figures read a plan file many times, DOP853 runs once)."""
        key = self._verdict_key(continuous) if scenario is None else None
        hit = _VERDICTS.get(key) if key is not None else None
        if hit is not None:
            return copy.deepcopy(hit)
        v = self._verify(scenario, continuous)
        if key is not None:
            if len(_VERDICTS) >= _VERDICT_CACHE_SIZE:
                _VERDICTS.pop(next(iter(_VERDICTS)))
            _VERDICTS[key] = copy.deepcopy(v)
        return v

    def _verdict_key(self, continuous: bool) -> str | None:
        """The cache key of :meth:`verify` against the plan's own scenario: a digest of the
        plan file's text (everything the verdict depends on), or None for a plan whose
        scenario was not read from a document (it may hold what a file cannot say)."""
        if self._scenario_doc is None:
            return None
        try:
            text = self.to_json(include_trees=False, indent=None)
        except (TypeError, ValueError):
            return None
        return hashlib.sha256(f"{continuous}\0{text}".encode()).hexdigest()

    def _verify(self, scenario: Scenario | str | os.PathLike | None,
                continuous: bool) -> Verdict:
        """:meth:`verify`, uncached."""
        from ffplanner.collision.tree_world import make_sat_world
        from ffplanner.collision.world import inflate_polygon
        from ffplanner.problem.scenario import load_scenario

        sc = (self.scenario if scenario is None else
              scenario if isinstance(scenario, Scenario) else load_scenario(scenario))
        opts = self.options or {}  # the planner's margins, when a planner made it
        clearance = float(opts.get("clearance") or 0.0)
        limit_margin = float(opts.get("limit_margin") or 0.0)
        max_speed = float(opts.get("max_speed") or math.inf)
        polys = list(sc.obstacle_polygons)
        true_world = make_sat_world(sc.model, sc.dem, polys)  # a chain's or a tree's
        world = (true_world if clearance == 0 and limit_margin == 0 else
                 make_sat_world(sc.model, sc.dem, [inflate_polygon(o, clearance) for o in polys],
                                self_margin=clearance, limit_margin=limit_margin))
        if sc.path_attitude is not None:  # path: {base_attitude: [lo, hi]}
            from ffplanner.plans.band import BandWorld

            world = BandWorld(world, sc.path_attitude)
            true_world = BandWorld(true_world, sc.path_attitude, margin=0.0)
        start = start_failures(self.start_state, sc)
        if start:  # nothing to re-simulate from
            v = Verdict(ok=False, sim=None)
            v.fail("start", "start", start)
        else:
            v = verify_plan(sc, self.controls, world, true_world, self.dt, self.integrator,
                            max_speed, start_state=self.start_state,
                            torque_limits=sc.model.torque_limits, continuous=continuous,
                            margin=clearance)
            v.checks = {"start": True, **v.checks}
        v.checks["status"] = self.solved
        if not self.solved:
            v.fail("status", "status", [f"the plan says {self.status!r}"])
        v.ok = not v.kinds
        return v

    # ------------------------------------------------------------------ file form
    def to_dict(self, include_trees: bool = True) -> dict[str, Any]:
        """The plan file's document (numbers as they are; :meth:`to_json` makes it valid
        JSON)."""
        d: dict[str, Any] = {
            "format": PLAN_FORMAT,
            "status": self.status,
            "message": self.message,
            "seed": self.seed,
            "scenario": (self._scenario_doc if self._scenario_doc is not None
                         else self.scenario.to_dict()),
            "integrator": self.integrator,
            "dt": self.dt,
            "start_state": [float(v) for v in self.start_state],
            "controls": [c.to_dict() for c in self.controls],
            "states": [] if self.states is None else [[float(v) for v in s]
                                                      for s in self.states],
            "stats": self.stats,
            "checks": self.checks,
            "options": self.options,
        }
        if self.refined_from is not None:
            d["refined_from"] = self.refined_from
        if include_trees:
            d["trees"] = {k: [[float(x), float(y)] for x, y in v] for k, v in self.trees.items()}
        return d

    def to_json(self, include_trees: bool = True, indent: int | None = 1) -> str:
        """The plan file's text: valid JSON (non-finite numbers written as null)."""
        return dumps(self.to_dict(include_trees), indent=indent)

    def save(self, path: str | os.PathLike, include_trees: bool = True) -> Path:
        """Write the plan file ``path`` (``ffplanner.plan/1``); returns the path."""
        out = Path(path)
        try:
            out.write_text(self.to_json(include_trees) + "\n", encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot write file ({exc.strerror})", source=str(out)) from None
        return out

    @classmethod
    def load(cls, path: str | os.PathLike) -> Plan:
        """Read and validate a plan file; anything malformed raises :class:`InputError`
        naming the file and the field."""
        return cls.from_dict(read_json(path), source=str(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<plan>") -> Plan:
        """A plan from its file document (validated like :meth:`load`)."""
        return _from_dict(data, source)

    @classmethod
    def coerce(cls, plan: PlanLike, source: str | None = None) -> Plan:
        """``plan`` as a Plan: a Plan (as it is), a :class:`Rollout` (its plan), a plan
        file's path or its parsed document."""
        if isinstance(plan, Plan):
            return plan
        if isinstance(plan, Rollout):
            return plan.plan
        if isinstance(plan, (str, os.PathLike)):
            return cls.from_dict(read_json(plan), source=source or str(plan))
        if isinstance(plan, Mapping):
            return cls.from_dict(plan, source=source or "<plan>")
        raise InputError(f"a plan must be a Plan, a mapping or a file (got "
                         f"{type(plan).__name__})", source=source or "<plan>")


#: what the readers of plans accept
PlanLike = Plan | Rollout | Mapping[str, Any] | str | os.PathLike


# ----------------------------------------------------------------------------- JSON

def read_json(path: str | os.PathLike) -> dict[str, Any]:
    """The document of the plan file ``path`` (its format tag checked)."""
    from ffplanner.model.loading import read_text

    path = Path(path)
    try:
        data = json.loads(read_text(path))
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg} at line {exc.lineno}", source=str(path)) from None
    if not isinstance(data, dict) or data.get("format") != PLAN_FORMAT:
        raise InputError(f"not a plan file (format must be {PLAN_FORMAT!r})", source=str(path),
                         field="format")
    return data


# ----------------------------------------------------------------------------- parsing

_num = finite_number


def _vec(value: Any, n: int, src: str, fld: str) -> np.ndarray:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InputError(f"must be {n} numbers (got {value!r})", source=src, field=fld)
    return np.array([_num(v, src, fld) for v in value], dtype=float)


def _plain(value: Any) -> Any:
    """Nested numpy arrays / scalars as lists and floats (the scenario loader wants those)."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _scenario(scn: Any, src: str) -> Scenario:
    """The plan's ``scenario`` (``Scenario.to_dict()``) back as a validated Scenario."""
    if not isinstance(scn, Mapping):
        raise InputError("must be a mapping (the resolved scenario)", source=src,
                         field="scenario")
    data = {k: v for k, v in _plain(scn).items() if k != "source"}
    obstacles = data.get("obstacles", []) or []
    if isinstance(obstacles, list):
        data["obstacles"] = [{"polygon": o["polygon"]}
                             if isinstance(o, Mapping) and "polygon" in o else o
                             for o in obstacles]  # anything else: the validation names it
    try:
        return scenario_from_dict(data, source=f"{src}: scenario")
    except InputError:  # already names the file and the field
        raise
    except (TypeError, KeyError, ValueError, AttributeError) as exc:
        raise InputError(f"malformed ({exc})", source=src, field="scenario") from None


def _controls(raw: Any, n: int, src: str) -> list[Control]:
    if not isinstance(raw, list):
        raise InputError("must be a list of {tau: [...], steps: N}", source=src,
                         field="controls")
    taus = np.zeros((len(raw), n))
    steps = np.zeros(len(raw), dtype=np.int64)
    for i, c in enumerate(raw):
        fld = f"controls[{i}]"
        if not isinstance(c, Mapping) or "tau" not in c or "steps" not in c:
            raise InputError("must be {tau: [...], steps: N}", source=src, field=fld)
        taus[i] = _vec(c["tau"], n, src, f"{fld}.tau")
        k = c["steps"]
        if isinstance(k, np.integer):
            k = int(k)
        if isinstance(k, bool) or not isinstance(k, int) or k < 0:
            raise InputError(f"must be a whole number >= 0 (got {k!r})", source=src,
                             field=f"{fld}.steps")
        steps[i] = k
    return from_arrays(taus, steps)


def _trees(raw: Any, src: str) -> dict[str, np.ndarray]:
    raw = raw or {}
    if not isinstance(raw, Mapping):
        raise InputError("must be a mapping of tree name to [[x, y], ...]", source=src,
                         field="trees")
    trees: dict[str, np.ndarray] = {}
    for name, pts in raw.items():
        fld = f"trees.{name}"
        if isinstance(pts, np.ndarray):
            pts = pts.tolist()
        if not isinstance(pts, list):
            raise InputError("must be a list of [x, y] points", source=src, field=fld)
        trees[str(name)] = np.array([_vec(p, 2, src, fld) for p in pts],
                                    dtype=float).reshape(-1, 2)
    return trees


def _planned_states(raw: Any, k: int, width: int) -> np.ndarray | None:
    """The planner's states after each control, if the file has them in the right shape."""
    if not isinstance(raw, (list, np.ndarray)) or len(raw) != k or k == 0:
        return None
    try:
        ref = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        return None
    return ref if ref.shape == (k, width) else None


def _start_state(raw: Any, scenario: Scenario, src: str) -> np.ndarray:
    """The start state: 2(n+1) finite numbers, its joint angles within the joint limits."""
    x0 = _vec(raw, 2 * scenario.model.n_bodies, src, "start_state")
    for i, why in outside_joint_limits(x0, scenario.model)[:1]:
        raise InputError(why, source=src, field=f"start_state[{i}]")
    return x0


def _mapping(data: Mapping[str, Any], key: str, src: str) -> dict[str, Any]:
    value = data.get(key) or {}
    if not isinstance(value, Mapping):
        raise InputError("must be a mapping", source=src, field=key)
    return dict(value)


def _from_dict(data: Mapping[str, Any], src: str) -> Plan:
    from ffplanner.core.integrators import METHODS

    if not isinstance(data, Mapping):
        raise InputError("a plan must be a mapping", source=src)
    if data.get("format") != PLAN_FORMAT:
        raise InputError(f"not a plan file (format must be {PLAN_FORMAT!r})", source=src,
                         field="format")
    for key in ("scenario", "integrator", "dt", "start_state", "controls"):
        if key not in data:
            raise InputError("missing", source=src, field=key)
    scenario = _scenario(data["scenario"], src)
    n1 = scenario.model.n_bodies
    integrator = data["integrator"]
    if integrator not in METHODS:
        raise InputError(f"unknown integrator {integrator!r} (one of {sorted(METHODS)})",
                         source=src, field="integrator")
    dt = _num(data["dt"], src, "dt")
    if dt <= 0:
        raise InputError(f"must be > 0 (got {dt})", source=src, field="dt")
    x0 = _start_state(data["start_state"], scenario, src)
    controls = _controls(data["controls"], n1 - 1, src)
    seed = data.get("seed")
    refined = data.get("refined_from")
    plan = Plan(status=str(data.get("status", "solved")), scenario=scenario,
                integrator=str(integrator), dt=dt, start_state=x0, controls=controls,
                states=_planned_states(data.get("states"), len(controls), 2 * n1),
                stats=_mapping(data, "stats", src),
                checks=_mapping(data, "checks", src),
                options=_mapping(data, "options", src),
                seed=seed if isinstance(seed, int) and not isinstance(seed, bool) else None,
                message=str(data.get("message") or ""), trees=_trees(data.get("trees"), src),
                refined_from=(dict(refined)
                              if isinstance(refined, Mapping) else None),
                source=src)
    plan._scenario_doc = dict(data["scenario"])
    return plan


def as_rollout(plan: PlanLike, source: str | None = None) -> Rollout:
    """``plan`` re-simulated (:meth:`Plan.rollout`); a :class:`Rollout` is returned as it
    is (nothing re-simulated)."""
    if isinstance(plan, Rollout):
        return plan
    return Plan.coerce(plan, source).rollout()
