"""Plan files and their forward re-simulation: the one place a plan is read and replayed.

* :func:`rollout` integrates piecewise-constant torques forward from a start state with the
  compiled :class:`~ffplanner.core.integrators.BatchPropagator`, every step kept;
* :func:`read_plan` validates a plan (a plan file's path, its parsed JSON, or a
  :class:`~ffplanner.plans.result.PlanResult`) into a :class:`PlanFile`: scenario,
  integrator, step, start state, controls, trees; anything malformed raises
  :class:`~ffplanner.errors.InputError` naming the file and the field;
* :func:`plan_view` = :func:`read_plan` + :func:`rollout`: a :class:`PlanView`, what the
  viewer, the figures and the exports draw from.

States are DEM states ``x = [q, dq]``: relative joint angles [rad] with the base attitude
theta_1 first, and their rates [rad/s]; torques [N m] are those of the actuated joints;
time [s] starts at 0 at the start state.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ffplanner.errors import InputError
from ffplanner.model.dem import DEMParameters
from ffplanner.model.loading import finite_number
from ffplanner.plans.result import PLAN_FORMAT, PlanResult, load_plan_json
from ffplanner.problem.scenario import Scenario, scenario_from_dict

__all__ = ["PlanFile", "PlanView", "PlanLike", "rollout", "read_plan", "plan_view"]

log = logging.getLogger(__name__)

#: steps integrated per compiled call (keeps the temporary arrays small for long controls)
_CHUNK = 200_000


def rollout(dem: DEMParameters, start_state: np.ndarray, taus: np.ndarray, steps: np.ndarray,
            dt: float, integrator: str = "rk4") -> np.ndarray:
    """Every DEM state of the motion under piecewise-constant torques, the start included.

    ``taus`` (K, n) [N m]: control k's actuated torques, held for ``steps[k]`` steps of
    ``dt`` [s] (a step count of 0 is skipped); ``integrator`` "rk4" or "euler".  Returns
    the (sum(steps) + 1, 2(n+1)) trajectory: row i is the state at time i * dt.
    """
    from ffplanner.core.integrators import BatchPropagator

    x = np.asarray(start_state, dtype=float)
    taus = np.asarray(taus, dtype=float).reshape(len(steps), dem.n_joints - 1)
    prop = BatchPropagator(dem, dt=float(dt), method=integrator)
    out = np.empty((int(np.sum(steps)) + 1, x.shape[0]))
    out[0] = x
    row = 1
    for tau, k in zip(taus, steps):
        done = 0
        while done < k:
            m = min(int(k) - done, _CHUNK)
            out[row:row + m] = prop.propagate(x, tau[None], m)[0]
            x = out[row + m - 1]
            row += m
            done += m
    return out


@dataclass(frozen=True)
class PlanFile:
    """A plan, validated, not simulated.

    ``taus`` (K, n) [N m] and ``steps`` (K,) are the controls in forward time from
    ``start_state`` (2(n+1),); ``planned_states`` (K, 2(n+1)) the planner's own state after
    each control (None when the file has none); ``trees`` maps a tree name to its nodes'
    end-effector points (P, 2) [m, inertial frame].
    """

    scenario: Scenario
    dt: float
    integrator: str
    start_state: np.ndarray = field(repr=False)
    taus: np.ndarray = field(repr=False)
    steps: np.ndarray = field(repr=False)
    status: str = "solved"
    seed: int | None = None
    trees: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    planned_states: np.ndarray | None = field(default=None, repr=False)
    checks: dict[str, Any] = field(default_factory=dict, repr=False)
    stats: dict[str, Any] = field(default_factory=dict, repr=False)
    source: str = "<memory>"
    obstacle_labels: tuple[str, ...] = ()

    @property
    def total_steps(self) -> int:
        return int(self.steps.sum())

    @property
    def duration(self) -> float:
        """Seconds of motion."""
        return self.total_steps * self.dt


@dataclass(frozen=True)
class PlanView:
    """A plan and its re-simulated motion.

    ``times`` [s] (N+1,) and ``states`` (N+1, 2(n+1)) cover every integration step, the start
    included (N = total steps).  The plan's fields are reachable as attributes too
    (``view.scenario``, ``view.dt``, ``view.trees``, ...).
    """

    plan: PlanFile
    times: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)

    def __getattr__(self, name: str) -> Any:  # the plan's fields
        if name.startswith("__") or name == "plan":
            raise AttributeError(name)
        return getattr(self.plan, name)

    @property
    def duration(self) -> float:
        """Seconds of motion."""
        return float(self.times[-1])

    @property
    def model(self):
        return self.plan.scenario.model

    @property
    def dem(self) -> DEMParameters:
        return self.plan.scenario.dem

    def step_torques(self) -> np.ndarray:
        """(N, n) [N m]: the torque held over each step, from ``times[i]`` to ``times[i+1]``."""
        n = self.model.n_bodies - 1
        return np.repeat(self.plan.taus.reshape(-1, n), self.plan.steps, axis=0)


#: what the functions here accept as a plan
PlanLike = PlanView | PlanFile | PlanResult | Mapping[str, Any] | str | os.PathLike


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


def _scenario(scn: Any, src: str) -> tuple[Scenario, tuple[str, ...]]:
    """The plan's ``scenario`` (``Scenario.to_dict()``) back as a validated Scenario."""
    if not isinstance(scn, Mapping):
        raise InputError("must be a mapping (the resolved scenario)", source=src,
                         field="scenario")
    data = {k: v for k, v in _plain(scn).items() if k != "source"}
    labels: list[str] = []
    obstacles = data.get("obstacles", []) or []
    if isinstance(obstacles, list):
        conv = []
        for i, o in enumerate(obstacles):
            if isinstance(o, Mapping) and "polygon" in o:
                conv.append({"polygon": o["polygon"]})
                labels.append(str(o.get("label", f"obstacle {i}")))
            else:
                conv.append(o)  # let the scenario validation name the problem
                labels.append(f"obstacle {i}")
        data["obstacles"] = conv
    try:
        scenario = scenario_from_dict(data, source=f"{src}: scenario")
    except InputError:  # already names the file and the field
        raise
    except (TypeError, KeyError, ValueError, AttributeError) as exc:
        raise InputError(f"malformed ({exc})", source=src, field="scenario") from None
    return scenario, tuple(labels)


def _controls(raw: Any, n: int, src: str) -> tuple[np.ndarray, np.ndarray]:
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
    return taus, steps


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


def _as_mapping(plan: Any, source: str | None) -> tuple[Mapping[str, Any], str]:
    if isinstance(plan, PlanResult):
        return plan.to_dict(), source or "<plan>"
    if isinstance(plan, (str, os.PathLike)):
        return load_plan_json(plan), source or str(plan)
    if not isinstance(plan, Mapping):
        raise InputError("a plan must be a mapping", source=source or "<plan>")
    return plan, source or "<plan>"


def read_plan(plan: PlanLike, source: str | None = None) -> PlanFile:
    """Validate a plan (a path, the parsed plan JSON or a PlanResult) without simulating it.

    Raises :class:`InputError` naming the file (``source``, default the path or
    ``<plan>``) and the field on anything malformed.
    """
    from ffplanner.core.integrators import METHODS

    if isinstance(plan, PlanView):
        return plan.plan
    if isinstance(plan, PlanFile):
        return plan
    data, src = _as_mapping(plan, source)
    if data.get("format") != PLAN_FORMAT:
        raise InputError(f"not a plan file (format must be {PLAN_FORMAT!r})", source=src,
                         field="format")
    for key in ("scenario", "integrator", "dt", "start_state", "controls"):
        if key not in data:
            raise InputError("missing", source=src, field=key)
    scenario, labels = _scenario(data["scenario"], src)
    n1 = scenario.model.n_bodies
    integrator = data["integrator"]
    if integrator not in METHODS:
        raise InputError(f"unknown integrator {integrator!r} (one of {sorted(METHODS)})",
                         source=src, field="integrator")
    dt = _num(data["dt"], src, "dt")
    if dt <= 0:
        raise InputError(f"must be > 0 (got {dt})", source=src, field="dt")
    x0 = _vec(data["start_state"], 2 * n1, src, "start_state")
    taus, steps = _controls(data["controls"], n1 - 1, src)
    seed = data.get("seed")
    return PlanFile(scenario=scenario, dt=dt, integrator=str(integrator), start_state=x0,
                    taus=taus, steps=steps, status=str(data.get("status", "solved")),
                    seed=seed if isinstance(seed, int) and not isinstance(seed, bool) else None,
                    trees=_trees(data.get("trees"), src),
                    planned_states=_planned_states(data.get("states"), len(steps), 2 * n1),
                    checks=dict(data.get("checks") or {}), stats=dict(data.get("stats") or {}),
                    source=src, obstacle_labels=labels)


def plan_view(plan: PlanLike, source: str | None = None) -> PlanView:
    """Read a plan (see :func:`read_plan`) and re-simulate its controls (:func:`rollout`).

    A PlanView is returned as it is (nothing re-simulated).  Controls whose re-simulation
    diverges raise :class:`InputError` (field ``controls``).
    """
    if isinstance(plan, PlanView):
        return plan
    pf = read_plan(plan, source)
    states = rollout(pf.scenario.dem, pf.start_state, pf.taus, pf.steps, pf.dt, pf.integrator)
    if not np.all(np.isfinite(states)):
        raise InputError("the controls' re-simulation diverges (non-finite states)",
                         source=pf.source, field="controls")
    if pf.planned_states is not None:
        err = float(np.max(np.abs(states[np.cumsum(pf.steps)] - pf.planned_states)))
        (log.warning if err > 1e-6 else log.debug)(
            "%s: re-simulated states differ from the planner's by %.3g at most", pf.source,
            err)
    return PlanView(plan=pf, times=np.arange(states.shape[0]) * pf.dt, states=states)
