"""The Crocoddyl optimal-control problem of a refinement.

State ``x = [q, dq]``: the DEM's relative angles [rad] (base attitude first) and rates
[rad/s]; control ``u``: the n actuated torques [N m], held over each optimiser step of
``h = k dt`` seconds (the plan format's piecewise-constant controls).  The passive first
joint gets no torque: the dynamics is the DEM's with ``tau = [0, u]``.

The action models are written here, on Crocoddyl's core (``ActionModelAbstract``, a
``StateVector``): the step is the project's compiled DEM integrator
(:mod:`ffplanner.trajopt.kernels`) -- the plan's own (integrator and dt) or RK4 at a
coarser step whose motion differs from the plan's by far less than any tolerance -- and
the certificate re-simulates the result at the plan's dt.  Crocoddyl's multibody layer
(``StateMultibody``, ``DifferentialActionModelFreeFwdDynamics``, frame residuals) is *not*
used: the
``crocoddyl`` 3.2.1 wheel was built against an older Pinocchio than ``pin`` 4.1 and its
frame placements read the wrong memory (garbage residuals, then segmentation faults).

Costs (weights dimensionless after the scaling shown; running costs are per second):

* running: see :mod:`ffplanner.trajopt.kernels` (effort, joint limits and rate bound,
  clearance at every integration step of the motion);
* terminal, each term times ``w_goal``: end-effector ``(|p - p_goal| / tolerance)^2`` or the
  joint goal ``((q - q_goal) / q_tolerance)^2``; at rest ``(dq_i / max_rate)^2``; the base
  attitude ``((theta_1 - target) / attitude_tolerance)^2`` with the target unwrapped to the
  multiple of 2 pi nearest the warm start's final attitude (goals compare wrapped angles).

Torque limits are boxes on the controls (``u_lb``, ``u_ub``: BoxFDDP).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import crocoddyl
import numpy as np

from ffplanner.core.integrators import METHODS
from ffplanner.core.kinematics import end_effector, end_effector_jacobian
from ffplanner.problem.scenario import Scenario
from ffplanner.trajopt.clearance import ClearanceTerms
from ffplanner.trajopt.kernels import step_calc, step_calc_diff

__all__ = ["ProblemSpec", "Problem", "build_problem", "terminal_residuals"]


@dataclass(frozen=True)
class ProblemSpec:
    """What one problem is built from (SI units; weights dimensionless, see the module).

    ``margin`` [m] is the clearance the costs keep from the obstacles, ``self_margin``
    between non-adjacent bodies; ``obstacles`` are the true obstacle polygons.
    """

    scenario: Scenario
    dt: float  # s, the optimiser's integration step
    integrator: str  # "rk4" or "euler"
    substeps: int  # integration steps per optimiser step (h = substeps dt)
    nodes: int  # number of controls N (duration N h)
    samples: int  # clearance samples per optimiser step (the plan's steps per control)
    margin: float  # m
    self_margin: float  # m
    max_speed: float  # rad/s: joint-rate bound along the motion (inf: none)
    attitude_target: float | None = None  # rad, unwrapped (None: no attitude goal)
    w_effort: float = 1.0
    w_goal: float = 100.0
    w_bounds: float = 1.0e4  # per rad^2 (rad/s)^2 beyond the limits
    w_clearance: float = 1.0e5  # per m^2 inside the margin
    band: float = 0.02  # m: pairs farther than margin + band cost nothing (skipped)
    softness: float = 0.0  # m: smoothing of the clearance barrier (0: max(0, z))
    limit_margin: float = 0.01  # rad kept inside the joint limits
    speed_margin: float = 0.9  # share of max_speed the bound allows

    @property
    def step(self) -> float:
        """Optimiser step h [s]."""
        return self.substeps * self.dt

    @property
    def duration(self) -> float:
        return self.nodes * self.step


@dataclass
class Problem:
    """A Crocoddyl shooting problem with the action models it is made of."""

    spec: ProblemSpec
    problem: crocoddyl.ShootingProblem
    running: crocoddyl.ActionModelAbstract
    terminal: crocoddyl.ActionModelAbstract
    terms: ClearanceTerms = field(repr=False)


class _StepData(crocoddyl.ActionDataAbstract):
    """Action data keeping numpy views of its Eigen arrays (written by the kernels)."""

    def __init__(self, model: crocoddyl.ActionModelAbstract):
        crocoddyl.ActionDataAbstract.__init__(self, model)
        self.views = (self.Fx, self.Fu, self.Lx, self.Lu, self.Lxx, self.Luu, self.Lxu)
        self.next = self.xnext


class StepModel(crocoddyl.ActionModelAbstract):
    """One optimiser step: ``substeps`` integration steps, torques held (see kernels)."""

    def __init__(self, spec: ProblemSpec, terms: ClearanceTerms):
        sc = spec.scenario
        n1 = sc.model.n_bodies
        nu = sc.model.n_actuated
        crocoddyl.ActionModelAbstract.__init__(self, crocoddyl.StateVector(2 * n1), nu, 0)
        dem = sc.dem
        f64 = np.float64
        self.dyn = (np.ascontiguousarray(dem.W, f64), np.ascontiguousarray(dem.lc, f64),
                    np.ascontiguousarray(dem.mass, f64), np.ascontiguousarray(dem.inertia, f64),
                    float(spec.dt), int(spec.substeps), int(METHODS[spec.integrator]))
        lo = np.full(2 * n1, -np.inf)
        hi = np.full(2 * n1, np.inf)
        lo[1:n1] = sc.model.joint_lower + spec.limit_margin
        hi[1:n1] = sc.model.joint_upper - spec.limit_margin
        if math.isfinite(spec.max_speed):
            lo[n1:] = -spec.speed_margin * spec.max_speed
            hi[n1:] = spec.speed_margin * spec.max_speed
        lb = np.full(terms.n_terms, spec.self_margin)
        lb[: terms.n_obstacle_pairs] = spec.margin
        lim = np.ascontiguousarray(sc.model.torque_limits, f64)
        self.cost = (lim, float(spec.w_effort), float(spec.step), lo, hi,
                     float(spec.w_bounds), lb, float(spec.w_clearance), float(spec.band),
                     int(spec.samples), float(spec.softness))
        self.ct = (terms.W, terms.lengths, terms.shapes, terms.shape_n, terms.obst,
                   terms.obst_n, terms.pairs, terms.self_pairs)
        self.u_lb = -lim
        self.u_ub = lim

    def calc(self, data, x, u=None):
        if u is None:  # pragma: no cover - running models always get a control
            raise ValueError("a step model needs a control")
        data.cost = step_calc(np.asarray(x), np.asarray(u), self.dyn, self.cost, self.ct,
                              data.next)

    def calcDiff(self, data, x, u=None):
        step_calc_diff(np.asarray(x), np.asarray(u), self.dyn, self.cost, self.ct, *data.views)

    def createData(self):
        return _StepData(self)


def terminal_residuals(spec: ProblemSpec, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The scaled goal residuals at the final state ``x`` and their Jacobian (R, nx).

    Rows: end-effector x, y over the tolerance (or q over q_tolerance); the base attitude
    over its tolerance; every rate over max_rate.  The terminal cost is
    ``0.5 w_goal |r|^2``.
    """
    sc = spec.scenario
    g = sc.goal
    n1 = sc.model.n_bodies
    nx = 2 * n1
    q = np.asarray(x[:n1], dtype=float)
    rows: list[np.ndarray] = []
    jac: list[np.ndarray] = []
    if g.end_effector is not None:
        rows.append((end_effector(sc.dem, q) - g.end_effector) / g.tolerance)
        J = np.zeros((2, nx))
        J[:, :n1] = end_effector_jacobian(sc.dem, q)
        jac.append(J / g.tolerance)
    else:
        target = np.array(g.q, dtype=float)
        target[0] = spec.attitude_target
        rows.append((q - target) / g.q_tolerance)
        jac.append(np.eye(n1, nx) / g.q_tolerance)
    if g.base_attitude is not None:
        rows.append(np.array([(q[0] - spec.attitude_target) / g.attitude_tolerance]))
        J = np.zeros((1, nx))
        J[0, 0] = 1.0 / g.attitude_tolerance
        jac.append(J)
    if g.max_rate is not None:
        rows.append(np.asarray(x[n1:], dtype=float) / g.max_rate)
        jac.append(np.eye(n1, nx, n1) / g.max_rate)
    return np.concatenate(rows), np.vstack(jac)


class GoalModel(crocoddyl.ActionModelAbstract):
    """The terminal node: the goal conditions as penalties (see :func:`terminal_residuals`)."""

    def __init__(self, spec: ProblemSpec):
        sc = spec.scenario
        n1 = sc.model.n_bodies
        crocoddyl.ActionModelAbstract.__init__(self, crocoddyl.StateVector(2 * n1),
                                               sc.model.n_actuated, 0)
        self.spec = spec
        self.w = float(spec.w_goal)

    def calc(self, data, x, u=None):
        r, _ = terminal_residuals(self.spec, x)
        data.cost = 0.5 * self.w * float(r @ r)

    def calcDiff(self, data, x, u=None):
        r, J = terminal_residuals(self.spec, x)
        data.Lx[:] = self.w * (J.T @ r)
        data.Lxx[:, :] = self.w * (J.T @ J)


def build_problem(spec: ProblemSpec, x0: np.ndarray) -> Problem:
    """The shooting problem of ``spec`` from the DEM state ``x0`` = [q, dq]."""
    sc = spec.scenario
    terms = ClearanceTerms(sc.model, sc.dem, sc.obstacle_polygons)
    running = StepModel(spec, terms)
    terminal = GoalModel(spec)
    problem = crocoddyl.ShootingProblem(np.asarray(x0, dtype=float), [running] * spec.nodes,
                                        terminal)
    return Problem(spec=spec, problem=problem, running=running, terminal=terminal, terms=terms)

