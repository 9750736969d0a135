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

from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.core.integrators import METHODS
from ffplanner.core.kinematics import end_effector, end_effector_jacobian
from ffplanner.core.treekin import tree_end_effector_jacobians
from ffplanner.problem.scenario import Scenario
from ffplanner.problem.tree_goal import leaf_errors, leaf_rows
from ffplanner.trajopt.clearance import ClearanceTerms
from ffplanner.trajopt.kernels import step_calc, step_calc_diff
from ffplanner.trajopt.tree_step import TreeStepModel

__all__ = ["ProblemSpec", "Problem", "build_problem", "terminal_residuals", "step_cost"]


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
    terms: ClearanceTerms | None = field(repr=False)  # None on a tree (its world's pairs)


class _StepData(crocoddyl.ActionDataAbstract):
    """Action data keeping numpy views of its Eigen arrays (written by the kernels)."""

    def __init__(self, model: crocoddyl.ActionModelAbstract):
        crocoddyl.ActionDataAbstract.__init__(self, model)
        self.views = (self.Fx, self.Fu, self.Lx, self.Lu, self.Lxx, self.Luu, self.Lxu)
        self.next = self.xnext


def step_cost(spec: ProblemSpec, n_obstacle_pairs: int, n_terms: int) -> tuple:
    """The running cost's parameters (the kernels' ``cost`` tuple): torque limits [N m],
    weights, the step h [s], state bounds (joint limits less ``limit_margin``, the rate
    bound, and a path band on theta_1 shrunk by ``limit_margin``), the pair margins [m]
    (``n_obstacle_pairs`` obstacle pairs first, then self pairs), band, samples, softness."""
    sc = spec.scenario
    n1 = sc.model.n_bodies
    lo = np.full(2 * n1, -np.inf)
    hi = np.full(2 * n1, np.inf)
    lo[1:n1] = sc.model.joint_lower + spec.limit_margin
    hi[1:n1] = sc.model.joint_upper - spec.limit_margin
    if sc.path_attitude is not None:  # path: {base_attitude: [lo, hi]}
        lo[0] = sc.path_attitude[0] + spec.limit_margin
        hi[0] = sc.path_attitude[1] - spec.limit_margin
    if math.isfinite(spec.max_speed):
        lo[n1:] = -spec.speed_margin * spec.max_speed
        hi[n1:] = spec.speed_margin * spec.max_speed
    lb = np.full(n_terms, spec.self_margin)
    lb[:n_obstacle_pairs] = spec.margin
    lim = np.ascontiguousarray(sc.model.torque_limits, np.float64)
    return (lim, float(spec.w_effort), float(spec.step), lo, hi, float(spec.w_bounds), lb,
            float(spec.w_clearance), float(spec.band), int(spec.samples), float(spec.softness))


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
        self.cost = step_cost(spec, terms.n_obstacle_pairs, terms.n_terms)
        self.ct = (terms.W, terms.lengths, terms.shapes, terms.shape_n, terms.obst,
                   terms.obst_n, terms.pairs, terms.self_pairs)
        self.u_lb = -self.cost[0]
        self.u_ub = self.cost[0]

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
    if g.points is not None:  # a tree: every named leaf on its point
        k = leaf_rows(sc)
        rows.append(leaf_errors(sc, q).ravel() / g.tolerance)
        J = np.zeros((2 * len(k), nx))
        J[:, :n1] = tree_end_effector_jacobians(sc.dem, q)[k].reshape(-1, n1)
        jac.append(J / g.tolerance)
    elif g.end_effector is not None:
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
    if sc.model.is_tree:  # two arms: the tree's kernels (ffplanner.trajopt.tree_step)
        world = TreeSATWorld(sc.model, sc.dem, sc.obstacle_polygons)
        n_obs = sc.model.n_bodies * len(sc.obstacle_polygons)
        running = TreeStepModel(spec, world, step_cost(spec, n_obs,
                                                       n_obs + len(world.self_pairs)))
        terminal = GoalModel(spec)
        problem = crocoddyl.ShootingProblem(np.asarray(x0, dtype=float),
                                            [running] * spec.nodes, terminal)
        return Problem(spec=spec, problem=problem, running=running, terminal=terminal,
                       terms=None)
    terms = ClearanceTerms(sc.model, sc.dem, sc.obstacle_polygons)
    running = StepModel(spec, terms)
    terminal = GoalModel(spec)
    problem = crocoddyl.ShootingProblem(np.asarray(x0, dtype=float), [running] * spec.nodes,
                                        terminal)
    return Problem(spec=spec, problem=problem, running=running, terminal=terminal, terms=terms)

