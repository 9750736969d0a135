"""The explicit Euler and RK4 step arithmetic, once, as inline numba helpers.

A state is ``x = [q, dq]`` (relative angles [rad], rates [rad/s]) of length 2N; the
derivative of stage s is ``k[s] = [dq, ddq]``.  The helpers cost nothing inside the step
kernels (``inline="always"``): the generic one of :mod:`ffplanner.core.integrators` and the
unrolled ones of :mod:`ffplanner.core.dem_unrolled`.  The arithmetic and its order are fixed
(bitwise reproducible), and the same as :func:`ffplanner.core.integrators.step`'s.
"""

from __future__ import annotations

import numba

__all__ = ["stage_state", "store_stage", "rk4_update", "euler_update"]

_jit = numba.njit(cache=True, nogil=True, inline="always")


@_jit
def stage_state(x, k, stage, dt, xt):  # pragma: no cover - compiled
    """The state where RK4 stage ``stage`` evaluates the dynamics, into ``xt``."""
    n2 = x.shape[0]
    if stage == 0:
        for i in range(n2):
            xt[i] = x[i]
    elif stage == 3:
        for i in range(n2):
            xt[i] = x[i] + dt * k[2, i]
    else:
        half = 0.5 * dt
        for i in range(n2):
            xt[i] = x[i] + half * k[stage - 1, i]


@_jit
def store_stage(xt, acc, stage, k):  # pragma: no cover - compiled
    """``k[stage] = [dq, ddq]`` from the stage state ``xt`` and its accelerations ``acc``."""
    n = acc.shape[0]
    for i in range(n):
        k[stage, i] = xt[n + i]
        k[stage, n + i] = acc[i]


@_jit
def rk4_update(x, k, dt):  # pragma: no cover - compiled
    """x += dt/6 (k1 + 2 k2 + 2 k3 + k4), in place."""
    sixth = dt / 6.0
    for i in range(x.shape[0]):
        x[i] += sixth * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])


@_jit
def euler_update(x, acc, dt):  # pragma: no cover - compiled
    """Explicit Euler: q += dt dq, dq += dt ddq, in place."""
    n = acc.shape[0]
    for i in range(n):
        x[i] += dt * x[n + i]
        x[n + i] += dt * acc[i]
