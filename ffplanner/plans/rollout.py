"""The forward re-simulation of a plan: :func:`rollout` and what it returns, :class:`Rollout`.

* :func:`rollout` integrates piecewise-constant torques forward from a start state with the
  compiled :class:`~ffplanner.core.integrators.BatchPropagator`, every step kept
  (:func:`~ffplanner.plans.controls.propagate_controls`);
* :class:`Rollout` is a plan with its re-simulated motion (what
  :meth:`ffplanner.plans.plan.Plan.rollout` returns): what the viewer, the figures and the
  exports draw from.

States are DEM states ``x = [q, dq]``: relative joint angles [rad] with the base attitude
theta_1 first, and their rates [rad/s]; torques [N m] are those of the actuated joints;
time [s] starts at 0 at the start state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ffplanner.model.dem import DEMParameters
from ffplanner.plans.controls import propagate_controls

if TYPE_CHECKING:  # pragma: no cover - types only
    from ffplanner.plans.plan import Plan

__all__ = ["Rollout", "rollout"]


def rollout(dem: DEMParameters, start_state: np.ndarray, taus: np.ndarray, steps: np.ndarray,
            dt: float, integrator: str = "rk4") -> np.ndarray:
    """Every DEM state of the motion under piecewise-constant torques, the start included.

    ``taus`` (K, n) [N m]: control k's actuated torques, held for ``steps[k]`` steps of
    ``dt`` [s] (a step count of 0 is skipped); ``integrator`` "rk4" or "euler".  Returns
    the (sum(steps) + 1, 2(n+1)) trajectory: row i is the state at time i * dt.
    """
    from ffplanner.core.integrators import BatchPropagator

    taus = np.asarray(taus, dtype=float).reshape(len(steps), dem.n_joints - 1)
    prop = BatchPropagator(dem, dt=float(dt), method=integrator)
    return propagate_controls(prop, start_state, taus, steps)


@dataclass(frozen=True)
class Rollout:
    """A plan and its re-simulated motion.

    ``times`` [s] (N+1,) and ``states`` (N+1, 2(n+1)) cover every integration step, the start
    included (N = total steps).  The plan's fields are reachable as attributes too
    (``r.scenario``, ``r.dt``, ``r.trees``, ...), except ``states``: here every step's, on
    the plan the planner's state after each control.
    """

    plan: Plan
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
    def verdict(self):
        """The plan's :class:`~ffplanner.plans.verify.Verdict`
        (:meth:`~ffplanner.plans.plan.Plan.verify`, run once, on first use)."""
        cached = self.__dict__.get("_verdict")
        if cached is None:
            cached = self.plan.verify()
            object.__setattr__(self, "_verdict", cached)
        return cached

    @property
    def label(self) -> str:
        """What a display calls the plan: ``failed`` (or what a failed plan says), ``solved``
        only when the plan says so and passes every check again, else
        ``INVALID: <what failed>`` — never more than the plan is."""
        if self.plan.status != "solved":
            return self.plan.status
        return "solved" if self.verdict.ok else self.verdict.summary()

    @property
    def invalid(self) -> bool:
        """The plan says ``solved`` and fails its verification."""
        return self.plan.status == "solved" and not self.verdict.ok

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
