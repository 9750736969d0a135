"""The computed-torque tracking of the arrival and the reorientation, compiled (issue 22).

:func:`~.arrive.track_reference` holds, every ``h = steps * dt`` s, the DEM's passive
inverse dynamics for the reference acceleration plus PD feedback (clipped to the limits)
and integrates it.  Through numpy that was one ``passive_inverse_dynamics`` (einsum) and one
propagator call per control, about half of a reorientation's CPU.  :func:`track_chain` runs
the same loop in one numba call for a chain's DEM and the built-in propagator: the
reference is evaluated beforehand at every control time (its callers' paths are
vectorised), the mass matrix and bias are those of the forward-dynamics kernel
(:func:`ffplanner.core.dynamics.mass_bias_core`), the integration is the propagator's own
step (:func:`ffplanner.core.integrators.dem_step`, bitwise the same states for the same
torques).  The loop returns to Python when the rates first settle after the tracked part,
where the caller's ``settled`` predicate (e.g. the goal check) decides; a ``False`` there
resumes it.

Angles [rad], rates [rad/s], accelerations [rad/s^2], torques [N m], times [s]; states
``[q, dq]`` with relative angles.
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core.dynamics import WORK_EXTRA_ROWS, mass_bias_core
from ffplanner.core.integrators import BatchPropagator, dem_step, step_scratch

__all__ = ["passive_torques", "track_chain", "compiled_tracking"]


@numba.njit(cache=True, nogil=True)
def passive_torques(x, dda, W, lc, m, I, work, tau):  # pragma: no cover - compiled
    """Actuated torques into ``tau`` (n) for actuated accelerations ``dda`` at state ``x``
    with the passive base free: the first row of ``M ddq + h = tau`` (tau_1 = 0) fixes the
    base acceleration, the other rows give the torques (as
    :func:`ffplanner.core.dynamics.passive_inverse_dynamics`)."""
    n1 = W.shape[0]
    mass_bias_core(x, 0, x, n1, W, lc, m, I, work)
    h = work[n1 + 5]
    s = 0.0
    for j in range(1, n1):
        s += work[j, 0] * dda[j - 1]  # M[0, j] = M[j, 0] (lower triangle)
    dd0 = -(s + h[0]) / work[0, 0]
    for i in range(1, n1):
        v = 0.0
        for j in range(1, n1):
            v += (work[i, j] if j <= i else work[j, i]) * dda[j - 1]
        tau[i - 1] = (work[i, 0] * dd0 + v) + h[i]


@numba.njit(cache=True, nogil=True)
def track_chain(x, ref, k0, n_track, steps, dt, method, limits, kp, kd, rate_tol,
                W, lc, m, I, taus, traj):  # pragma: no cover - compiled
    """Controls ``k0 ..`` of the tracking loop from state ``x`` (updated in place): the
    reference ``ref`` (K, 3, n) [angles, rates, accelerations at t = k h], the PD gains
    ``kp`` [1/s^2] and ``kd`` [1/s]; torques into ``taus[k]``, the states of control k's
    steps into ``traj[1 + k steps ..]``.  Returns the number of controls done: after the
    first control k >= n_track whose end rates are all <= ``rate_tol``, or K."""
    n1 = W.shape[0]
    n = n1 - 1
    K = ref.shape[0]
    work = np.empty((n1 + WORK_EXTRA_ROWS, n1))
    acc = np.empty(n)
    tau = np.empty(n)
    X = np.empty((1, 2 * n1))
    TAU = np.zeros((1, n1))
    rows = np.zeros(1, dtype=np.int64)
    Ks, XT, ACC, wk = step_scratch(1, n1)
    for k in range(k0, K):
        for j in range(n):
            acc[j] = (ref[k, 2, j] + kd * (ref[k, 1, j] - x[n1 + 1 + j])) \
                + kp * (ref[k, 0, j] - x[1 + j])
        passive_torques(x, acc, W, lc, m, I, work, tau)
        for j in range(n):
            t = tau[j]
            if t < -limits[j]:
                t = -limits[j]
            if t > limits[j]:
                t = limits[j]
            taus[k, j] = t
            TAU[0, j + 1] = t
        for i in range(2 * n1):
            X[0, i] = x[i]
        for st in range(steps):
            # rows.shape[0] (1), not a literal 1: numba would type it Literal[int](1) and
            # compile every unrolled step kernel a second time for that signature
            dem_step(X, TAU, rows, rows.shape[0], W, lc, m, I, dt, method, Ks, XT, ACC, wk)
            for i in range(2 * n1):
                traj[1 + k * steps + st, i] = X[0, i]
        for i in range(2 * n1):
            x[i] = X[0, i]
        if k >= n_track:
            top = 0.0
            for i in range(n1, 2 * n1):
                top = max(top, abs(x[i]))
            if top <= rate_tol:
                return k + 1
    return K


def compiled_tracking(prop, dem) -> bool:
    """Whether :func:`track_chain` reproduces ``prop``: the built-in propagator on a chain."""
    return type(prop) is BatchPropagator and prop._tree is None and prop.dem is dem
