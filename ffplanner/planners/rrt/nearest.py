"""Closest Neighbor, compiled: one pass over the tree's feature rows, the CVF rejections
drawn lazily.

The paper's Closest Neighbor takes the node nearest to the target after rejecting every node
with probability CVF (Section 3.1).  Drawing one uniform per node costs O(N) random numbers
per query; here the rejection of a node is drawn only when it is the nearest not yet
rejected (in the order (distance, index)): the same law, a handful of draws.  The pass keeps
the :data:`KEEP` nearest alive nodes; only when all of them are rejected does a second pass
(over the rest) follow.

Distances are those of the default metric, ``rho = sqrt(sum_f (a_f - b_f)^2)`` summed over
the features in order (:func:`ffplanner.planners.rrt.metric.euclidean`, the same arithmetic):
without rejections (``use_cvf`` False) the node is the numpy path's ``argmin``, ties to the
lowest index.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ffplanner.core import jit as _jit  # noqa: F401  (numba's cache keyed by every kernel source)

__all__ = ["KEEP", "nearest_euclidean"]

#: nearest alive nodes kept by the pass (the candidates of the lazy rejections)
KEEP = 16


@numba.njit(cache=True, nogil=True, inline="always")
def _row_distance(feats, i, target):  # pragma: no cover - compiled
    """rho of feature row i to ``target``: the squares summed in feature order, then sqrt."""
    v = feats[i, 0] - target[0]
    s = v * v
    for f in range(1, target.shape[0]):
        v = feats[i, f] - target[f]
        s += v * v
    return math.sqrt(s)


@numba.njit(cache=True, nogil=True)
def _keep_nearest(feats, target, alive, N, after_d, after_i, keep_d, keep_i):  # pragma: no cover
    """The up to ``len(keep_i)`` nearest alive rows ordered after ``(after_d, after_i)`` in
    the order (rho, index), sorted, into ``keep_d``, ``keep_i``; returns how many."""
    K = keep_i.shape[0]
    cnt = 0
    worst = math.inf
    for i in range(N):
        if not alive[i]:
            continue
        d = _row_distance(feats, i, target)
        if d < after_d or (d == after_d and i <= after_i):
            continue  # rejected in an earlier round
        if cnt == K and not d < worst:
            continue
        j = cnt if cnt < K else K - 1  # insertion point, ties keep the lower index first
        while j > 0 and d < keep_d[j - 1]:
            if j < K:
                keep_d[j] = keep_d[j - 1]
                keep_i[j] = keep_i[j - 1]
            j -= 1
        keep_d[j] = d
        keep_i[j] = i
        if cnt < K:
            cnt += 1
        if cnt == K:
            worst = keep_d[K - 1]
    return cnt


@numba.njit(cache=True, nogil=True)
def nearest_euclidean(feats, target, alive, cvf, N, use_cvf, rng):  # pragma: no cover
    """Index of the nearest alive row of ``feats[:N]`` to ``target`` not rejected (each
    with probability ``cvf[i]``, drawn from ``rng`` in the order (rho, index), none for
    ``cvf == 0``), or -1; ``use_cvf`` False: no rejections."""
    keep_d = np.empty(KEEP)
    keep_i = np.empty(KEEP, dtype=np.int64)
    after_d = -math.inf
    after_i = -1
    while True:
        cnt = _keep_nearest(feats, target, alive, N, after_d, after_i, keep_d, keep_i)
        if cnt == 0:
            return -1
        for r in range(cnt):
            i = keep_i[r]
            if not use_cvf or cvf[i] <= 0.0 or not rng.random() < cvf[i]:
                return i
        after_d = keep_d[cnt - 1]
        after_i = keep_i[cnt - 1]
