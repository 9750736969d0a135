"""The real robot a trial runs on: model error, start-state error and motor noise.

A :class:`Perturbation` fully determines one trial's robot and disturbances:

* every body's mass and inertia scaled by its own factor (lengths, shapes, joint and
  torque limits kept), drawn from U[1 - E, 1 + E] by :func:`sample_perturbation`; the
  DEM is recomputed from the scaled parameters (eq. 1: W, l_c and m' all move);
* an error added to the plan's start state (each angle from U[-s, s], the start still at
  rest; joint angles kept within their limits);
* Gaussian torque noise of standard deviation ``torque_noise`` [N m] per joint, drawn
  once per controller tick from ``noise_seed`` and added to the command before
  saturation.

Where the world is.  The DEM's inertial frame has its origin at the system CoM, which the
nominal model puts in the wrong place when the masses are wrong.  The obstacles and the
goal are fixed in the world, and the world is known relative to the robot's base (it is
what one measures): the real base CoM starts where the plan says it does.  So in the real
robot's own inertial frame (origin = its true CoM) every world point ``p`` of the plan is at
``p + offset`` with ``offset = B_true(q0_true) - B_nominal(q0_plan)``, ``B(q)`` the base CoM
position relative to the system CoM (:func:`world_offset`).  :func:`true_scenario` builds
that scenario: the perturbed model, the true start, the obstacles and the end-effector goal
shifted by ``offset``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ffplanner.core.kinematics import sm_body_frames
from ffplanner.errors import InputError
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import ArmModel
from ffplanner.problem.scenario import Scenario

__all__ = ["Perturbation", "sample_perturbation", "perturbed_model", "true_start",
           "world_offset", "true_scenario", "check_levels"]


@dataclass(frozen=True)
class Perturbation:
    """What differs between the plan and the robot it runs on (see the module doc).

    ``mass_factors`` and ``inertia_factors`` (n+1,) multiply each body's mass and inertia,
    base first; ``start_error`` (2(n+1),) is added to the plan's start state [rad, rad/s];
    ``torque_noise`` [N m] is the standard deviation of the motor noise, drawn per tick from
    ``numpy.random.default_rng(noise_seed)``.
    """

    mass_factors: np.ndarray
    inertia_factors: np.ndarray
    start_error: np.ndarray
    torque_noise: float = 0.0
    noise_seed: int = 0

    @classmethod
    def none(cls, n_bodies: int) -> Perturbation:
        """The nominal robot: factors 1, no start error, no noise."""
        return cls(mass_factors=np.ones(n_bodies), inertia_factors=np.ones(n_bodies),
                   start_error=np.zeros(2 * n_bodies))

    @property
    def is_zero(self) -> bool:
        return (bool(np.all(self.mass_factors == 1.0) and np.all(self.inertia_factors == 1.0)
                     and np.all(self.start_error == 0.0)) and self.torque_noise == 0.0)

    def to_dict(self) -> dict:
        return {"mass_factors": [float(v) for v in self.mass_factors],
                "inertia_factors": [float(v) for v in self.inertia_factors],
                "start_error": [float(v) for v in self.start_error],
                "torque_noise_nm": float(self.torque_noise), "noise_seed": int(self.noise_seed)}

    @classmethod
    def from_dict(cls, d: dict) -> Perturbation:
        return cls(mass_factors=np.asarray(d["mass_factors"], dtype=float),
                   inertia_factors=np.asarray(d["inertia_factors"], dtype=float),
                   start_error=np.asarray(d["start_error"], dtype=float),
                   torque_noise=float(d.get("torque_noise_nm", 0.0)),
                   noise_seed=int(d.get("noise_seed", 0)))


def check_levels(model_error: float, state_error: float = 0.0, torque_noise: float = 0.0
                 ) -> None:
    """Raise InputError naming the option when a level is out of range."""
    for name, value, top in (("--model-error", model_error, 1.0),
                             ("--state-error", state_error, math.pi),
                             ("--torque-noise", torque_noise, math.inf)):
        if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            raise InputError(f"must be a finite number >= 0 (got {value!r})", field=name)
        if value >= top:
            raise InputError(f"must be < {top:g} (got {value!r})", field=name)


def sample_perturbation(rng: np.random.Generator, n_bodies: int, model_error: float,
                        state_error: float = 0.0, torque_noise: float = 0.0) -> Perturbation:
    """A random robot: factors from U[1 - E, 1 + E], start angles off by U[-s, s] [rad]
    (rates unchanged: the start is at rest), noise of std ``torque_noise`` [N m]."""
    check_levels(model_error, state_error, torque_noise)
    mass = rng.uniform(1.0 - model_error, 1.0 + model_error, n_bodies)
    inertia = rng.uniform(1.0 - model_error, 1.0 + model_error, n_bodies)
    err = np.zeros(2 * n_bodies)
    err[:n_bodies] = rng.uniform(-state_error, state_error, n_bodies)
    seed = int(rng.integers(0, 2**63 - 1))
    return Perturbation(mass_factors=mass, inertia_factors=inertia, start_error=err,
                        torque_noise=float(torque_noise), noise_seed=seed)


def perturbed_model(model: ArmModel, p: Perturbation) -> ArmModel:
    """``model`` with every mass and inertia scaled by the factors of ``p``."""
    if len(p.mass_factors) != model.n_bodies or len(p.inertia_factors) != model.n_bodies:
        raise ValueError(f"the perturbation has {len(p.mass_factors)} factors, the model "
                         f"{model.n_bodies} bodies")
    if np.any(p.mass_factors <= 0) or np.any(p.inertia_factors <= 0):
        raise ValueError("mass and inertia factors must be > 0")
    bodies = tuple(dataclasses.replace(b, mass=b.mass * float(fm), inertia=b.inertia * float(fi))
                   for b, fm, fi in zip(model.bodies, p.mass_factors, p.inertia_factors))
    return dataclasses.replace(model, bodies=bodies)


def true_start(model: ArmModel, start_state: np.ndarray, p: Perturbation) -> np.ndarray:
    """The real start state: the plan's plus the error, joint angles clipped to the limits."""
    n1 = model.n_bodies
    x = np.asarray(start_state, dtype=float) + p.start_error
    x[1:n1] = np.clip(x[1:n1], model.joint_lower, model.joint_upper)
    return x


def _base_position(model: ArmModel, dem, q: np.ndarray) -> np.ndarray:
    """Base CoM [m] relative to the system CoM (the DEM's inertial frame)."""
    origins, _ = sm_body_frames(model, dem, np.asarray(q, dtype=float))
    return origins[0]


def world_offset(nominal: Scenario, true_model: ArmModel, q0_plan: np.ndarray,
                 q0_true: np.ndarray) -> np.ndarray:
    """``offset`` [m]: a world point at ``p`` in the plan's frame is at ``p + offset`` in the
    real robot's inertial frame (the base CoM starts where the plan puts it)."""
    b_true = _base_position(true_model, compute_dem(true_model), q0_true)
    return b_true - _base_position(nominal.model, nominal.dem, q0_plan)


def true_scenario(nominal: Scenario, start_state: np.ndarray, p: Perturbation
                  ) -> tuple[Scenario, np.ndarray]:
    """The scenario of the real robot and the world offset [m] (see the module doc).

    Its model is the perturbed one, its start the true start (with ``start.dq`` only if
    the rates are not zero), its obstacles and end-effector goal shifted by the offset.
    """
    model = perturbed_model(nominal.model, p)
    n1 = model.n_bodies
    x0 = true_start(model, start_state, p)
    offset = world_offset(nominal, model, np.asarray(start_state)[:n1], x0[:n1])
    goal = nominal.goal
    if goal.end_effector is not None:
        goal = dataclasses.replace(goal, end_effector=goal.end_effector + offset)
    if goal.points is not None:  # a tree: every named leaf's point
        goal = dataclasses.replace(goal, points=goal.points + offset)
    obstacles = tuple(dataclasses.replace(o, polygon=o.polygon + offset, spec={})
                      for o in nominal.obstacles)
    dq0 = x0[n1:]
    sc = dataclasses.replace(nominal, model=model, dem=compute_dem(model), start_q=x0[:n1],
                             start_dq=dq0.copy() if np.any(dq0 != 0) else None, goal=goal,
                             obstacles=obstacles, source=f"{nominal.source} (perturbed)")
    return sc, offset
