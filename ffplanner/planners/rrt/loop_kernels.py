"""Compiled numerics of the reorientation's loop search (:mod:`.reorient`), for chains and
trees alike.

A reorientation loop is sized by the path integral of the connection
``A(q_a) = -M_1a / M_11`` (:mod:`ffplanner.core.momentum`) along straight joint lines and
joint-space circles.  Each evaluation was a numpy call of a few microseconds of arithmetic
wrapped in ~100 us of glue; here the whole secant solve of one candidate (:func:`size_loop`)
is one call, on one model tuple (:func:`ffplanner.core.model_tuple.model_tuple`) that
holds a chain's DEM or a tree's tables: the connection comes from the first row of the
mass matrix only, through
:func:`ffplanner.core.momentum._gradient_kernel` (chains) or
:func:`ffplanner.core.tree_momentum.tree_gradient_kernel` (trees).

The arithmetic is the numpy code's, operation for operation (points
``a + s (b - a)``, circle points ``base + r ((cos phi - 1) u + sin phi v)``, the trapezoid
and the running sum of :func:`ffplanner.core.momentum.attitude_along`, sums left to right):
the same bits, so the same plans.  No fastmath; ``math.cos`` / ``math.sin`` are the C
library's, as :mod:`ffplanner.core.detmath` (docs/determinism.md).

Angles [rad], joint coordinates relative (the DEM's, without the base attitude).
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core.model_tuple import model_tuple
from ffplanner.core.momentum import _gradient_kernel, attitude_along
from ffplanner.core.tree_momentum import tree_gradient_kernel

__all__ = ["model_tuple", "screen_loops", "path_rotation", "line_rotation", "circle_rotation",
           "size_loop", "SIZE_OK", "SIZE_FLAT", "SIZE_MISS", "SIZE_LIMITS"]

#: :func:`size_loop` outcomes: sized; the secant met a flat miss; no radius within
#: 2e-3 rad; the sized circle leaves the joint box
SIZE_OK, SIZE_FLAT, SIZE_MISS, SIZE_LIMITS = 0, 1, 2, 3

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _connection(model, P, g):  # pragma: no cover - compiled
    """The connection ``-M_1a / M_11`` at each row of ``P`` (N, n) into ``g`` (N, n)."""
    kind, W, lc, m, I, parent, moff, O, anc, K, Mt = model
    if kind == 0:
        _gradient_kernel(P, W, lc, m, I, g)
    else:
        tree_gradient_kernel(P, parent, moff, O, anc, K, Mt, g)


@_jit
def path_rotation(model, P, g):  # pragma: no cover - compiled
    """Base turn [rad] along the joint path ``P`` (N, n) from rest (``g`` (N, n) scratch):
    ``attitude_along(dem, 0.0, P)[-1]``, the same trapezoid and running sum."""
    _connection(model, P, g)
    acc = 0.0
    for k in range(P.shape[0] - 1):
        s = 0.0
        for j in range(P.shape[1]):
            s += (g[k + 1, j] + g[k, j]) * (P[k + 1, j] - P[k, j])
        acc += 0.5 * s
    return 0.0 + acc


@_jit
def line_rotation(model, a, b, line, P, g):  # pragma: no cover - compiled
    """Base turn [rad] along the straight joint line ``a -> b`` sampled at ``line`` (L,) in
    [0, 1] (``P``, ``g`` (L, n) scratch)."""
    for k in range(line.shape[0]):
        for j in range(a.shape[0]):
            P[k, j] = a[j] + line[k] * (b[j] - a[j])
    return path_rotation(model, P, g)


@_jit
def _circle(base, u, v, r, cphi, sphi, P):  # pragma: no cover - compiled
    """Circle points ``base + r ((cos phi - 1) u + sin phi v)`` into ``P`` (len(phi), n)."""
    for k in range(cphi.shape[0]):
        for j in range(base.shape[0]):
            P[k, j] = base[j] + r * ((cphi[k] - 1.0) * u[j] + sphi[k] * v[j])


@_jit
def circle_rotation(model, base, u, v, r, cphi, sphi, P, g):  # pragma: no cover - compiled
    """Base turn [rad] of one turn of the circle through ``base`` (``P``, ``g`` scratch of
    len(phi) rows)."""
    _circle(base, u, v, r, cphi, sphi, P)
    return path_rotation(model, P, g)


@_jit
def _miss(model, r, theta_s, a_s, th_goal, a_goal, entry, centre, u, v, turns, anchored,
          cphi, sphi, line, base, PC, GC, PL, GL):  # pragma: no cover - compiled
    """Predicted attitude minus ``th_goal`` [rad] for radius ``r``, and the one-turn
    rotation; the circle's entry into ``base``."""
    for j in range(entry.shape[0]):
        base[j] = entry[j] if anchored else centre[j] + r * u[j]
    rot = circle_rotation(model, base, u, v, r, cphi, sphi, PC, GC)
    pred = (theta_s + line_rotation(model, a_s, base, line, PL, GL) + turns * rot
            + line_rotation(model, base, a_goal, line, PL, GL))
    return pred - th_goal, rot


@_jit
def size_loop(model, theta_s, a_s, th_goal, a_goal, entry, u, v, r0, turns, anchored,
              lo, hi, cphi, sphi, line):  # pragma: no cover - compiled
    """The secant of :meth:`.reorient.ReorientSteer._size` in one call: the radius in
    (0.05, 1.1 r0] [rad] whose ``turns`` turns of the circle (direction ``v``, sign
    included) make the predicted attitude ``th_goal`` [rad].  Returns (outcome, radius,
    one-turn rotation [rad], entry (n,)); outcome :data:`SIZE_OK` or why not."""
    n = entry.shape[0]
    centre = np.empty(n)
    for j in range(n):
        centre[j] = entry[j] - r0 * u[j]
    base = np.empty(n)
    PC = np.empty((cphi.shape[0], n))
    GC = np.empty((cphi.shape[0], n))
    PL = np.empty((line.shape[0], n))
    GL = np.empty((line.shape[0], n))
    args = (theta_s, a_s, th_goal, a_goal, entry, centre, u, v, turns, anchored,
            cphi, sphi, line, base, PC, GC, PL, GL)
    r_a, r_b = 0.5 * r0, r0
    f_a = _miss(model, r_a, *args)[0]
    f_b = _miss(model, r_b, *args)[0]
    for _ in range(8):
        if abs(f_b) < 1e-4:
            break
        if f_b == f_a:
            return SIZE_FLAT, r_b, 0.0, base
        r_new = r_b - f_b * (r_b - r_a) / (f_b - f_a)
        r_new = min(max(r_new, 0.05), 1.1 * r0)
        r_a, r_b, f_a = r_b, r_new, f_b
        f_b = _miss(model, r_b, *args)[0]
    if abs(f_b) > 2e-3:
        return SIZE_MISS, r_b, 0.0, base
    rot = _miss(model, r_b, *args)[1]
    for k in range(cphi.shape[0]):
        for j in range(n):
            if PC[k, j] < lo[j] + 0.01 or PC[k, j] > hi[j] - 0.01:
                return SIZE_LIMITS, r_b, rot, base
    return SIZE_OK, r_b, rot, base.copy()


def screen_loops(dem, self_world, lo: np.ndarray, hi: np.ndarray, loops: np.ndarray,
                 need: np.ndarray, max_turns: int) -> tuple[np.ndarray, np.ndarray]:
    """The candidate circles ``loops`` (C, S, n) [rad] of the reorientation's loop choice:
    their one-turn base rotation [rad] (0 where not computed) and whether they can be used:
    inside the joint limits ``[lo, hi]`` by 0.02 rad and free of self-collision in
    ``self_world`` (the arm alone).  The costly parts run only where they matter: the path
    integral for circles inside the limits, the self-collision screen for those that turn
    the base and need at most ``max_turns`` turns one way round or the other (``need``
    (2C,) [rad]: the short ways, then the long ways); the others are never ranked, so the
    choice is that of screening them all."""
    C = len(loops)
    inside = np.all((loops >= lo + 0.02) & (loops <= hi - 0.02), axis=(1, 2))
    rho = np.zeros(C)
    if inside.any():
        rho[inside] = attitude_along(dem, 0.0, loops[inside])[:, -1]
    a_rho = np.maximum(np.abs(rho), 1e-12)
    few = np.maximum(np.ceil(np.minimum(np.abs(need[:C]), np.abs(need[C:])) / a_rho), 1)
    viable = inside & (np.abs(rho) > 1e-4) & (few <= max_turns)
    free = np.zeros(C, bool)
    if viable.any():
        sel = loops[viable]
        free[viable] = self_world.valid_paths(
            np.concatenate([np.zeros(sel.shape[:2] + (1,)), sel], axis=-1))
    return rho, inside & free
