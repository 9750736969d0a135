"""Math of the search path that gives the same bits on any x86-64 CPU (docs/determinism.md).

numpy picks its loops for the transcendental functions by the CPU it runs on: on a CPU
with AVX-512 (e.g. an Intel Xeon) ``np.sin``, ``np.cos``, ``np.arccos``, ``np.arctan2``,
``np.exp`` and ``np.power`` use Intel's SVML, elsewhere the C library; the two differ in
the last bit of some results.  OpenBLAS likewise picks its kernels (``@``, ``np.dot``,
``np.linalg``) by CPU, with other summation orders.  A random tree search amplifies one
bit into another plan, so the planner's search path uses these functions instead:

* elementwise ``cos``, ``sin``, ``arccos``, ``arctan2``, ``exp`` of float64 arrays:
  compiled loops over the C library's scalar functions (numba's ``math.*``; glibc takes
  the same code path on every CPU with FMA and AVX2: Intel Core / Xeon since 2013, AMD
  since 2015);
* small dense linear algebra with a fixed order of operations: ``dot``, ``matvec``,
  ``rmatvec`` (``A^T x``), ``gram`` (``A^T A``), ``solve`` (Gaussian elimination with
  partial pivoting) and ``svd`` (one-sided Jacobi).

The kernels are compiled without ``fastmath`` (no reassociation; LLVM fuses a*b + c into
an FMA only when allowed to, which numba does not): the host-compiled code and
``NUMBA_CPU_NAME=generic`` give the same bits (tests/test_determinism.py).  Meant for the
small arrays of the planner (a few to a few thousand elements); not a general replacement.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["cos", "sin", "arccos", "arctan2", "exp", "dot", "norm", "matvec", "rmatvec",
           "gram", "solve", "svd"]

_jit = numba.njit(cache=True, nogil=True)

_COS, _SIN, _ACOS, _EXP = 0, 1, 2, 3


@_jit
def _map1(op, x, out):  # pragma: no cover - compiled
    for i in range(x.shape[0]):
        v = x[i]
        if op == 0:
            out[i] = math.cos(v)
        elif op == 1:
            out[i] = math.sin(v)
        elif op == 2:
            out[i] = math.acos(v) if -1.0 <= v <= 1.0 else math.nan
        else:
            out[i] = math.exp(v)


@_jit
def _atan2(y, x, out):  # pragma: no cover - compiled
    for i in range(y.shape[0]):
        out[i] = math.atan2(y[i], x[i])


def _unary(op: int, x):
    a = np.asarray(x, dtype=np.float64)
    flat = np.ascontiguousarray(a).reshape(-1)
    out = np.empty_like(flat)
    _map1(op, flat, out)
    return out.reshape(a.shape) if a.ndim else float(out[0])


def cos(x):
    """cos of float64 ``x`` [rad], elementwise (array in, array of its shape out)."""
    return _unary(_COS, x)


def sin(x):
    """sin of float64 ``x`` [rad], elementwise."""
    return _unary(_SIN, x)


def arccos(x):
    """arccos of float64 ``x`` [rad]; NaN outside [-1, 1] (as numpy)."""
    return _unary(_ACOS, x)


def exp(x):
    """exp of float64 ``x``, elementwise (inf on overflow, no warning)."""
    return _unary(_EXP, x)


def arctan2(y, x):
    """arctan2(y, x) [rad] elementwise, with numpy's broadcasting."""
    yb, xb = np.broadcast_arrays(np.asarray(y, dtype=np.float64), np.asarray(x, dtype=np.float64))
    shape = yb.shape
    yf, xf = (np.ascontiguousarray(v).reshape(-1) for v in (yb, xb))
    out = np.empty_like(yf)
    _atan2(yf, xf, out)
    return out.reshape(shape) if shape else float(out[0])


# ----------------------------------------------------------------------------- linear algebra


@_jit
def _dot(a, b):  # pragma: no cover - compiled
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@_jit
def _matvec(A, x, out):  # pragma: no cover - compiled
    for i in range(A.shape[0]):
        s = 0.0
        for j in range(A.shape[1]):
            s += A[i, j] * x[j]
        out[i] = s


@_jit
def _rmatvec(A, x, out):  # pragma: no cover - compiled
    for j in range(A.shape[1]):
        s = 0.0
        for i in range(A.shape[0]):
            s += A[i, j] * x[i]
        out[j] = s


@_jit
def _gram(A, out):  # pragma: no cover - compiled
    n = A.shape[1]
    for j in range(n):
        for k in range(j, n):
            s = 0.0
            for i in range(A.shape[0]):
                s += A[i, j] * A[i, k]
            out[j, k] = s
            out[k, j] = s


@_jit
def _solve(A, b):  # pragma: no cover - compiled
    """x of A x = b; A (n, n) and b (n,) are overwritten.  Returns False if singular."""
    n = A.shape[0]
    for c in range(n):
        p = c
        big = abs(A[c, c])
        for r in range(c + 1, n):
            if abs(A[r, c]) > big:
                big = abs(A[r, c])
                p = r
        if big == 0.0:
            return False
        if p != c:
            for k in range(n):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            if f != 0.0:
                for k in range(c, n):
                    A[r, k] -= f * A[c, k]
                b[r] -= f * b[c]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for k in range(r + 1, n):
            s -= A[r, k] * b[k]
        b[r] = s / A[r, r]
    return True


@_jit
def _svd(U, V, s):  # pragma: no cover - compiled
    """One-sided Jacobi: U (m, n) holds A on entry, U on exit (orthonormal columns, zero
    for zero singular values); V (n, n) the right singular vectors as columns; s (n,)
    the singular values.  Not sorted."""
    m, n = U.shape
    for i in range(n):
        for j in range(n):
            V[i, j] = 1.0 if i == j else 0.0
    eps = 2.220446049250313e-16
    for _sweep in range(80):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for i in range(m):
                    alpha += U[i, p] * U[i, p]
                    beta += U[i, q] * U[i, q]
                    gamma += U[i, p] * U[i, q]
                if gamma == 0.0 or abs(gamma) <= eps * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = 1.0 / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                if zeta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(1.0 + t * t)
                sn = c * t
                for i in range(m):
                    up = U[i, p]
                    uq = U[i, q]
                    U[i, p] = c * up - sn * uq
                    U[i, q] = sn * up + c * uq
                for i in range(n):
                    vp = V[i, p]
                    vq = V[i, q]
                    V[i, p] = c * vp - sn * vq
                    V[i, q] = sn * vp + c * vq
        if not rotated:
            break
    for j in range(n):
        nrm = 0.0
        for i in range(m):
            nrm += U[i, j] * U[i, j]
        nrm = math.sqrt(nrm)
        s[j] = nrm
        for i in range(m):
            U[i, j] = U[i, j] / nrm if nrm > 0.0 else 0.0


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def dot(a, b) -> float:
    """a . b of two vectors, summed in index order."""
    return float(_dot(_f64(a), _f64(b)))


def norm(a) -> float:
    """Euclidean norm of a vector, sqrt(a . a)."""
    a = _f64(a)
    return math.sqrt(_dot(a, a))


def matvec(A, x) -> np.ndarray:
    """A x for A (m, n), x (n,)."""
    A = _f64(A)
    out = np.empty(A.shape[0])
    _matvec(A, _f64(x), out)
    return out


def rmatvec(A, x) -> np.ndarray:
    """A^T x for A (m, n), x (m,)."""
    A = _f64(A)
    out = np.empty(A.shape[1])
    _rmatvec(A, _f64(x), out)
    return out


def gram(A) -> np.ndarray:
    """A^T A (n, n) for A (m, n)."""
    A = _f64(A)
    out = np.empty((A.shape[1], A.shape[1]))
    _gram(A, out)
    return out


def solve(A, b) -> np.ndarray:
    """x of A x = b (A (n, n), b (n,)) by Gaussian elimination with partial pivoting.

    Raises ``numpy.linalg.LinAlgError`` when a pivot is exactly zero (as numpy)."""
    A2 = np.array(A, dtype=np.float64, order="C")
    x = np.array(b, dtype=np.float64)
    if not _solve(A2, x):
        raise np.linalg.LinAlgError("Singular matrix")
    return x


def svd(A) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Thin SVD ``A = U diag(s) V^T`` of A (m, n), m >= n: ``(U (m, n), s (n,), V (n, n))``
    with s descending.  Note: V, not V^T (columns are the right singular vectors)."""
    U = np.array(A, dtype=np.float64, order="C")
    if U.shape[0] < U.shape[1]:
        raise ValueError("svd needs at least as many rows as columns")
    V = np.empty((U.shape[1], U.shape[1]))
    s = np.empty(U.shape[1])
    _svd(U, V, s)
    order = np.argsort(-s, kind="stable")
    return U[:, order], s[order], V[:, order]
