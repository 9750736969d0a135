"""Local steering of the planner: the tight connection (bridge) and the goal steering /
final repair, each a bounded least-squares shooting problem over constant-torque segments.

Both integrate with the planner's :class:`~.parts.StatePropagator` and aim at the
:class:`~.parts.GoalRegion`; the Jacobians are forward differences in one batched
integration per segment (:func:`~.lsq.least_squares_batched`).  Collisions are checked by
the caller's re-simulation of the joined plan.
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.angles import wrap_angle
from ffplanner.planners.parts import GoalRegion, StatePropagator
from ffplanner.planners.rrt.lsq import least_squares_batched as _least_squares
from ffplanner.plans.controls import Control, as_arrays, propagate_controls
from ffplanner.problem.options import PlannerOptions

__all__ = ["Steering"]


class Steering:
    """Steering functions of one problem: ``propagator`` and ``goal`` as the planner's,
    torque ``limits`` [N m] (headroom taken), ``start`` the start state."""

    def __init__(self, propagator: StatePropagator, goal: GoalRegion, limits: np.ndarray,
                 options: PlannerOptions, start: np.ndarray):
        self.prop = propagator
        self.goal = goal
        self.limits = np.asarray(limits, dtype=float)
        self.opts = options
        self.start = np.asarray(start, dtype=float)
        self.n = len(self.limits)
        self.n1 = self.n + 1

    def bridge(self, x_from: np.ndarray, x_to: np.ndarray, tau0: np.ndarray
               ) -> list[Control] | None:
        """Tight connection: constant-torque segments taking the actuated joints of
        ``x_from`` exactly onto those of ``x_to`` (angles and rates), or None.

        With ``bridge_attitude`` the base attitude is matched too (5 conditions for two
        joints), so that the joined path retraces the backward tree onto its root exactly;
        otherwise it is left free: the DEM dynamics do not depend on it (a rotation of
        the whole arm about the CoM is a symmetry), so an attitude offset only rotates the
        rest of the motion, which the final repair corrects.  The passive rate follows
        from the conserved angular momentum.
        """
        opts = self.opts
        S, n, n1 = opts.bridge_segments, self.n, self.n1
        lim = np.tile(self.limits, S)
        u = np.clip(np.tile(tau0, S), -lim, lim)
        idx = np.r_[0 if opts.bridge_attitude else 1:n1, n1 + 1:2 * n1]

        def shoot(U: np.ndarray) -> np.ndarray:
            X = np.broadcast_to(x_from, (U.shape[0], 2 * n1)).copy()
            for k in range(S):
                X = self.prop.propagate(X, U[:, k * n:(k + 1) * n], opts.steps)[:, -1]
            r = X[:, idx] - x_to[idx]
            if opts.bridge_attitude:
                r[:, 0] = wrap_angle(r[:, 0])
            return r

        u, r = _least_squares(shoot, u, lim, opts.bridge_iterations)
        if np.abs(r).max() > 1e-7:
            return None
        return [Control(tau=u[k * n:(k + 1) * n].copy(), steps=opts.steps) for k in range(S)]

    def steer_to_goal(self, x0: np.ndarray, taus: np.ndarray, steps: list[int]
                      ) -> list[Control] | None:
        """Local steering onto the goal from state ``x0``: every goal condition.

        Adjusts the torques ``taus`` (R, n) of R constant-torque segments (``steps`` each),
        by ``steer_knots`` piecewise-constant offsets per joint, with bounded least squares
        on the goal's scaled residual (:meth:`~.parts.GoalRegion.residual`): the
        end-effector onto the goal point (joint goals: the goal angles), at rest for goals
        at rest, at the asked base attitude.  Torques stay within limits.  Returns the
        controls, or None unless every condition holds with half its tolerance.
        """
        n, n1 = self.n, self.n1
        base = np.asarray(taus, dtype=float)
        R = len(steps)
        K = min(self.opts.steer_knots, R)
        group = (np.arange(R) * K) // R  # control k moves with knot group[k]
        lim = self.limits
        rate_weight = self.opts.goal_rate_weight

        def torques(C: np.ndarray) -> np.ndarray:  # (B, K n) -> (B, R, n)
            return np.clip(base[None] + C.reshape(-1, K, n)[:, group], -lim, lim)

        def shoot(C: np.ndarray) -> np.ndarray:
            U = torques(C)
            X = np.broadcast_to(x0, (C.shape[0], 2 * n1)).copy()
            for k in range(R):
                X = self.prop.propagate(X, U[:, k], steps[k])[:, -1]
            return self.goal.residual(X, rate_weight)

        c, r = _least_squares(shoot, np.zeros(K * n), np.tile(2 * lim, K),
                              self.opts.repair_iterations)
        if not self.goal.residual_ok(r):
            return None
        U = torques(c[None])[0]
        return [Control(tau=U[k].copy(), steps=steps[k]) for k in range(R)]

    def repair(self, controls: list[Control], first: int) -> list[Control] | None:
        """The final repair: re-steer the last controls (from index ``first`` on, at most
        ``repair_controls`` of them) of a joined sequence onto the goal."""
        first = max(first, len(controls) - self.opts.repair_controls)
        if first >= len(controls):
            return None
        head = controls[:first]
        x0 = propagate_controls(self.prop, self.start, *as_arrays(head, len(self.limits)))[-1]
        tail = controls[first:]
        steered = self.steer_to_goal(x0, np.array([c.tau for c in tail]),
                                     [c.steps for c in tail])
        return None if steered is None else controls[:first] + steered
