"""The candidates of one expansion: Input Sampler, Model Integration, Collision Detection
and the rate check, compiled in one call for the built-in parts.

:class:`Expander` returns, for node ``i`` of a tree, the fresh input sets it integrated
(eq. 3 indices), their torques, their trajectories and which of them stayed valid at every
step.  Two paths give the same result for the same random stream:

* the **compiled** one, taken when the propagator is the built-in
  :class:`~ffplanner.core.integrators.BatchPropagator` and the validity checker the built-in
  :class:`~ffplanner.collision.world.SATWorld`: one numba call samples the input sets
  (:func:`~.inputs.sample_columns`), drops the ones tried before (the node's chunks of the
  tried log), integrates the rest in lockstep and checks every step (joint rates against
  ``max_speed``, then :func:`~ffplanner.collision.world.config_valid`); a candidate stops at
  its first invalid step (its later trajectory rows are left unset);
* the **generic** one, for a user's own propagator or validity checker: the same draws,
  the part's ``propagate`` over every step, then its ``valid_paths``.

The selection of the new node (goal hits, the metric) is the caller's
(:meth:`~.kinodynamic.KinodynamicRRT.expand_node`), on the valid rows only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ffplanner.collision.world import SATWorld, config_valid
from ffplanner.core.integrators import BatchPropagator, dem_step, step_scratch
from ffplanner.core.kincore import placement_scratch
from ffplanner.planners.rrt.inputs import draw_untried, input_table, sample_columns
from ffplanner.planners.rrt.tree import Tree

__all__ = ["Candidates", "Expander"]


@dataclass
class Candidates:
    """The fresh input sets of one expansion: ``idx`` (B,) eq. 3 indices, ``taus`` (B, n)
    [N m], ``traj`` (B, S, 2(n+1)) states after every step, ``ok`` (B,) valid at every step
    (rows of invalid candidates may be unset after their first invalid step)."""

    idx: np.ndarray
    taus: np.ndarray
    traj: np.ndarray
    ok: np.ndarray


@numba.njit(cache=True, nogil=True, inline="always")
def _tried(v, vals, start, prev, head):  # pragma: no cover - compiled
    """Whether index ``v`` is in the tried-log chain ending at chunk ``head``."""
    c = head
    while c >= 0:
        for p in range(start[c], start[c + 1]):
            if vals[p] == v:
                return True
        c = prev[c]
    return False


@numba.njit(cache=True, nogil=True)
def _fresh_sets(rng, n, k, m, max_sets, given, cols, idx, vals, start, prev,
                head):  # pragma: no cover - compiled
    """Sample the input sets into ``cols`` (``given`` > 0: the first ``given`` rows are
    already there), keep the ones not tried from the node, in order; their eq. 3 indices
    into ``idx``; returns how many."""
    B0 = given if given > 0 else sample_columns(rng, n, k, m, max_sets, cols)
    B = 0
    for b in range(B0):
        v = 0
        for j in range(n):
            v = v * k + cols[b, j]
        if head >= 0 and _tried(v, vals, start, prev, head):
            continue
        for j in range(n):
            cols[B, j] = cols[b, j]
        idx[B] = v
        B += 1
    return B


@numba.njit(cache=True, nogil=True)
def _integrate_checked(x0, table, cols, B, W, lc, mass, I, dt, method, steps, max_speed,
                       vW, vlen, vlo, vhi, vshapes, vshape_n, vobst, vobst_n, vomin, vomax,
                       vpairs, vself, vgrow, traj, ok):  # pragma: no cover - compiled
    """Integrate the first B candidates (torque of joint j+1: ``table[j, cols[b, j]]``)
    from ``x0`` for ``steps`` steps of ``dt`` [s] in lockstep, checking every step (rates
    <= ``max_speed`` [rad/s], :func:`config_valid`); a candidate stops at its first invalid
    step (``ok[b]`` False).  Returns the steps integrated (candidates x steps)."""
    N = W.shape[0]
    n = N - 1
    X = np.empty((B, 2 * N))
    TAU = np.zeros((B, N))
    rows = np.empty(B, dtype=np.int64)
    for b in range(B):
        X[b] = x0
        for j in range(n):
            TAU[b, j + 1] = table[j, cols[b, j]]
        rows[b] = b
        ok[b] = True
    K, XT, ACC, work = step_scratch(B, N)
    world, bmin, bmax, ox, oy, c, s = placement_scratch(N, vshapes.shape[1])
    grown = np.empty_like(world) if vgrow else world
    gmin = np.empty_like(bmin)
    gmax = np.empty_like(bmax)
    scratch = np.empty((2 * vshapes.shape[1] + vobst.shape[1], 2))
    nr = B
    done = 0
    for st in range(steps):
        if nr == 0:
            break
        dem_step(X, TAU, rows, nr, W, lc, mass, I, dt, method, K, XT, ACC, work)
        done += nr
        keep = 0
        for r in range(nr):
            b = rows[r]
            for i in range(2 * N):
                traj[b, st, i] = X[b, i]
            good = True
            for i in range(N, 2 * N):
                if not abs(X[b, i]) <= max_speed:
                    good = False
                    break
            if good:
                good = config_valid(X[b, :N], vW, vlen, vlo, vhi, vshapes, vshape_n, vobst,
                                    vobst_n, vomin, vomax, vpairs, vself, vgrow, world, bmin,
                                    bmax, grown, gmin, gmax, ox, oy, c, s, scratch)
            if good:
                rows[keep] = b
                keep += 1
            else:
                ok[b] = False
        nr = keep
    return done


class Expander:
    """The candidates of an expansion for one search (see the module docstring).

    ``opts`` is the search's :class:`~ffplanner.problem.options.PlannerOptions`, ``n`` its
    actuated joints, ``delta`` and ``limits`` (n,) the Table 1 half range and the torque
    limits [N m]."""

    def __init__(self, opts, n: int, delta: np.ndarray, limits: np.ndarray):
        self.opts, self.n = opts, n
        self.delta, self.limits = delta, limits
        self.n_inputs = opts.k**n
        self.n1 = n + 1
        cap = opts.max_input_sets or 0
        self._rows = opts.m**n if cap <= 0 else min(opts.m**n, cap)
        self._cap = cap

    def candidates(self, tree: Tree, i: int, rng: np.random.Generator, prop, world
                   ) -> Candidates | None:
        """The fresh candidates of node ``i`` integrated by ``prop`` and checked by
        ``world`` (the search's parts; compiled in one call when both are the built-in
        ones), or None when every input set was tried."""
        opts, n = self.opts, self.n
        cols = np.empty((max(self._rows, 1), n), dtype=np.int64)
        idx = np.empty(cols.shape[0], dtype=np.int64)
        log = tree.tried_log
        B = _fresh_sets(rng, n, opts.k, opts.m, self._cap, 0, cols, idx, log.values, log.start,
                        log.prev, int(tree.tried_head[i]))
        if B == 0:
            idx = draw_untried(rng, tree.tried_indices(i), self.n_inputs, cols.shape[0])
            if idx.size == 0:
                return None
            B = idx.size
            cols = np.stack(np.unravel_index(idx, (opts.k,) * n), axis=1).astype(np.int64)
        cols, idx = cols[:B], idx[:B]
        table = input_table(tree.taus[i], self.delta, self.limits, opts.k)
        taus = table[np.arange(n)[None, :], cols]  # (B, n)
        dt = tree.direction * opts.dt
        if type(prop) is BatchPropagator and type(world) is SATWorld:
            p = prop
            traj = np.empty((B, opts.steps, 2 * self.n1))
            ok = np.empty(B, dtype=np.bool_)
            done = _integrate_checked(np.ascontiguousarray(tree.states[i]), table, cols, B,
                                      p._W, p._lc, p._m, p._I, float(dt), p._code,
                                      int(opts.steps), float(opts.max_speed),
                                      *world.kernel_args(), traj, ok)
            p.steps_propagated += int(done)
            return Candidates(idx, taus, traj, ok)
        traj = prop.propagate(tree.states[i], taus, opts.steps, dt=dt)
        ok = world.valid_paths(traj[..., : self.n1])
        ok &= np.all(np.abs(traj[..., self.n1:]) <= opts.max_speed, axis=(1, 2))
        return Candidates(idx, taus, traj, ok)

