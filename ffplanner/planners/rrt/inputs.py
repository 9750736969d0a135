"""Discrete torque inputs (the paper's Table 1 and eq. 3) and the Input Sampler.

Per actuated joint, Table 1 holds ``k`` torques; an input set takes one column per joint,
so there are ``k**n`` sets, numbered by eq. (3) (a Python int: 5**6 = 15625 for six
joints).  The Input Sampler draws ``m`` columns per joint; their ``m**n`` combinations
are all integrated when there are at most ``max_sets`` of them (two joints, m = 3: nine),
otherwise ``max_sets`` of the combinations are drawn at random, so an expansion costs the
same for any n.
"""

from __future__ import annotations

import numba
import numpy as np

from ffplanner.core.dynamics import mass_matrix

__all__ = ["input_table", "input_index", "input_indices", "sample_input_sets", "draw_untried",
           "ENUMERATE_LIMIT", "REFERENCE_AGILITY", "agility", "input_scale", "sample_columns"]

#: The UARM-E's agility [rad/s^2] (:func:`agility` of ``models/uarm_e.yaml``: 7.768,
#: its elbow), rounded up so that its input scale is exactly 1: the paper's Table 1 is
#: tuned on it (Delta = 0.3 x the limits, edges of 0.4 s).
REFERENCE_AGILITY = 7.77

#: Up to this many input sets (k**n) the untried ones are enumerated when a node's
#: sampled sets were all tried before; above, they are drawn by rejection.
ENUMERATE_LIMIT = 1 << 20


def input_table(tau: np.ndarray, delta: np.ndarray, limits: np.ndarray, k: int) -> np.ndarray:
    """Table 1: per actuated joint, ``k`` torques from tau - delta to tau + delta [N m].

    ``tau`` (n,) is the node's torque, ``delta`` (n,) the half range and ``limits`` (n,)
    the torque limits; values are clipped to ``[-limits, limits]``.  Returns (n, k).
    """
    steps = np.linspace(-1.0, 1.0, k)
    table = np.asarray(tau)[:, None] + np.asarray(delta)[:, None] * steps[None, :]
    return np.clip(table, -np.asarray(limits)[:, None], np.asarray(limits)[:, None])


def agility(dem, limits: np.ndarray) -> float:
    """The arm's largest joint acceleration at its torque limit [rad/s^2]: ``max_i
    limit_i / H_ii`` with ``H`` the joint-space inertia [kg m^2] the actuated joints see
    in free floating (the DEM mass matrix at the straight configuration, the base's
    attitude eliminated: zero angular momentum), ``limits`` [N m]."""
    M = mass_matrix(dem, np.zeros(dem.n_joints))
    H = M[1:, 1:] - np.outer(M[1:, 0], M[0, 1:]) / M[0, 0]
    return float(np.max(np.asarray(limits, dtype=float) / np.diag(H)))


def input_scale(dem, limits: np.ndarray) -> float:
    """The factor of Table 1's torques for this robot: ``min(1, REFERENCE_AGILITY /
    agility)``.  An arm that accelerates faster than the UARM-E at its limits (light links,
    strong motors: example-robot-data's double pendulum at 0.05 N m is 2.4 times as agile)
    gets smaller torques, so an edge of the search moves it about as far as it moves the
    UARM-E and stays within the rate bound; a slower arm keeps its limits (1: nothing is
    gained by less torque), as does the UARM-E."""
    return min(1.0, REFERENCE_AGILITY / agility(dem, limits))


def input_index(columns: np.ndarray, k: int) -> int:
    """Eq. (3), 0-based: the index L - 1 of the input set with 0-based ``columns`` (n,).

    The paper's L = 1 + sum_j (i_j - 1) k^(n - j) with 1-based i_j; this returns L - 1.
    """
    return int(np.ravel_multi_index(tuple(np.asarray(columns)), (k,) * len(columns)))


def input_indices(columns: np.ndarray, k: int) -> np.ndarray:
    """Eq. (3) for many sets: ``columns`` (B, n) -> (B,) 0-based int64 indices."""
    columns = np.asarray(columns)
    return np.ravel_multi_index(tuple(columns.T), (k,) * columns.shape[1]).astype(np.int64)


@numba.njit(cache=True, nogil=True, inline="always")
def _binom(a, b):  # pragma: no cover - compiled
    """C(a, b) for small non-negative ints (0 when b > a)."""
    if b < 0 or b > a:
        return 0
    r = 1
    for t in range(b):
        r = r * (a - t) // (t + 1)
    return r


@numba.njit(cache=True, nogil=True, inline="always")
def _unrank_subset(r, k, m, out, o):  # pragma: no cover - compiled
    """The ``r``-th m-subset of range(k) in lexicographic order, sorted, into out[o:o+m]."""
    x = 0
    for pos in range(m):
        while True:
            c = _binom(k - 1 - x, m - 1 - pos)  # subsets whose next element is x
            if r < c:
                break
            r -= c
            x += 1
        out[o + pos] = x
        x += 1


@numba.njit(cache=True, nogil=True)
def sample_columns(rng, n, k, m, max_sets, cols):  # pragma: no cover - compiled
    """The Input Sampler, compiled, into ``cols`` (>= B rows, n); returns B.

    One integer draw picks the m columns of every joint (the joints' subsets as the digits
    of one number below ``C(k, m)**n``; one draw per joint when that overflows int64),
    then all ``m**n`` combinations are taken, or ``max_sets`` of them (``max_sets`` > 0)
    drawn without replacement (Floyd's algorithm, one draw each) and sorted: distinct
    sets in eq. 3 order.  Called from Python and from the compiled expansion: one stream."""
    C = _binom(k, m)
    picks = np.empty(n * m, dtype=np.int64)
    fits = True
    total_c = 1
    for _ in range(n):
        if total_c > (1 << 62) // C:
            fits = False
            break
        total_c *= C
    if fits:
        r = rng.integers(0, total_c)
        for j in range(n - 1, -1, -1):
            _unrank_subset(r % C, k, m, picks, j * m)
            r //= C
    else:
        for j in range(n):
            _unrank_subset(rng.integers(0, C), k, m, picks, j * m)
    total = 1
    for _ in range(n):
        total *= m
    B = total if max_sets <= 0 or total <= max_sets else max_sets
    cells = np.empty(B, dtype=np.int64)
    if B == total:
        for c in range(total):
            cells[c] = c
    else:
        for t in range(B):  # Floyd: a uniform B-subset of range(total)
            j = total - B + t
            v = rng.integers(0, j + 1)
            for u in range(t):
                if cells[u] == v:
                    v = j
                    break
            cells[t] = v
        cells.sort()
    for b in range(B):
        c = cells[b]
        for j in range(n - 1, -1, -1):
            cols[b, j] = picks[j * m + c % m]
            c //= m
    return B


def sample_input_sets(rng: np.random.Generator, n: int, k: int, m: int,
                      max_sets: int | None = None) -> np.ndarray:
    """The Input Sampler: ``m`` of the ``k`` columns per joint, then all ``m**n`` of
    their combinations, or ``max_sets`` of them drawn without replacement when
    ``m**n > max_sets``.  Returns distinct column sets (B, n), B = min(m**n, max_sets),
    in the order of the full grid (eq. 3 order); the draws of :func:`sample_columns`."""
    cap = 0 if max_sets is None else int(max_sets)
    rows = m**n if cap <= 0 else min(m**n, cap)
    cols = np.empty((rows, n), dtype=np.int64)
    B = sample_columns(rng, n, k, m, cap, cols)
    return cols[:B]


def draw_untried(rng: np.random.Generator, tried: np.ndarray, n_inputs: int, size: int
                 ) -> np.ndarray:
    """Up to ``size`` distinct eq.-3 indices (int64) in ``[0, n_inputs)`` not in ``tried``,
    drawn at random; empty when every set was tried.

    Index spaces up to :data:`ENUMERATE_LIMIT` are enumerated (``rng.choice`` over the
    untried indices in increasing order); larger ones are sampled by rejection, which
    stops after a few rounds with what it found (the tried share of such a space is tiny).
    """
    tried = np.asarray(tried, dtype=np.int64)
    if tried.size >= n_inputs:
        return np.zeros(0, dtype=np.int64)
    if n_inputs <= ENUMERATE_LIMIT:
        untried = np.setdiff1d(np.arange(n_inputs, dtype=np.int64), tried, assume_unique=True)
        return rng.choice(untried, size=min(size, untried.size), replace=False)
    found = np.zeros(0, dtype=np.int64)
    for _ in range(16):
        draw = rng.integers(0, n_inputs, size=2 * size, dtype=np.int64)
        draw = draw[~np.isin(draw, tried)]
        _, first = np.unique(draw, return_index=True)
        draw = draw[np.sort(first)]
        found = np.concatenate([found, draw[~np.isin(draw, found)]])
        if found.size >= size:
            break
    return found[:size]
