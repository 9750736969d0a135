"""The Cholesky solve of a small symmetric positive-definite system, once, as an inline
numba helper: the joint-space mass matrices of chains (:mod:`ffplanner.core.dynamics`) and
of trees (:mod:`ffplanner.core.treecore`) are solved by it.  The arithmetic and its order
are fixed (bitwise reproducible on any CPU, no BLAS)."""

from __future__ import annotations

import math

import numba

__all__ = ["cholesky_solve"]


@numba.njit(cache=True, nogil=True, inline="always")
def cholesky_solve(work, out):  # pragma: no cover - compiled
    """Solve ``M x = b`` in place for n = ``out.shape[0]``: ``M`` in ``work[0:n, 0:n]`` (its
    lower triangle is read and overwritten by the Cholesky factor ``L``, ``M = L L^T``),
    ``b`` in ``out`` on entry, ``x`` on return."""
    n = out.shape[0]
    for j in range(n):
        d = work[j, j]
        for k in range(j):
            d -= work[j, k] * work[j, k]
        d = math.sqrt(d)
        work[j, j] = d
        for i in range(j + 1, n):
            v = work[i, j]
            for k in range(j):
                v -= work[i, k] * work[j, k]
            work[i, j] = v / d
    for i in range(n):
        v = out[i]
        for k in range(i):
            v -= work[i, k] * out[k]
        out[i] = v / work[i, i]
    for i in range(n - 1, -1, -1):
        v = out[i]
        for k in range(i + 1, n):
            v -= work[k, i] * out[k]
        out[i] = v / work[i, i]
