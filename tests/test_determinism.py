"""Same scenario and seed, same plan, on any x86-64 CPU (docs/determinism.md).

The search path must not depend on what numpy, OpenBLAS and numba choose by CPU.  On this
machine we cannot run another CPU's code, so the tests emulate one three ways:

* in process, every numpy function with a CPU-dispatched float64 loop (an AVX-512 /
  SVML variant in numpy's wheels: cos, sin, arccos, arctan2, exp, power, ...) and numpy's
  BLAS / LAPACK entry points return results one ulp off; the plans must not change;
* in a subprocess, numpy's dispatched loops are switched off (``NPY_DISABLE_CPU_FEATURES``,
  every dispatch target this CPU has) and OpenBLAS runs its kernels for another core
  (``OPENBLAS_CORETYPE=Prescott``: other summation orders); the records must not change;
* (slow, a CI step in .ci/run) numba compiles for a generic x86-64 (``NUMBA_CPU_NAME``):
  no FMA contraction or vector code of the host may change a bit.

The comparison is exact (the controls' hash at 1e-12 N m and every count), not within a
tolerance.  What is not covered: the C library's transcendental functions, which glibc
selects by CPU as well (FMA/AVX2 or not): CPUs without FMA (before 2013) may plan otherwise.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from plan_records import RECORDS, plan_record
from scipy.optimize import least_squares

from ffplanner.core import detmath as dm
from ffplanner.planners.rrt.trf import trf_least_squares

HERE = Path(__file__).resolve().parent

#: numpy ufuncs with CPU-dispatched float64 loops (X86_V4 / AVX512_SKX variants in numpy
#: 2.x wheels: ``objdump -t _multiarray_umath*.so | grep DOUBLE_.*_X86_V4``)
DISPATCHED_UFUNCS = ["sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh",
                     "cosh", "tanh", "arcsinh", "arccosh", "arctanh", "exp", "exp2", "expm1",
                     "log", "log2", "log10", "log1p", "cbrt", "power"]
#: numpy's entry points to BLAS / LAPACK (OpenBLAS picks its kernels by CPU)
BLAS_FUNCTIONS = [(np, "dot"), (np, "inner"), (np, "vdot"), (np, "matmul"), (np.linalg, "solve"),
                  (np.linalg, "inv"), (np.linalg, "norm"), (np.linalg, "lstsq"),
                  (np.linalg, "svd"), (np.linalg, "eigvalsh")]
#: fast records for the default suite (about a second each); the slow test plans all
FAST = ["rrt", "narrow_passage-0", "paper_task-3"]


# ----------------------------------------------------------------------------- detmath


def test_elementwise_functions_are_the_c_librarys():
    """Bit for bit those of Python's math module (the C library), any shape."""
    rng = np.random.default_rng(0)
    x = rng.uniform(-40, 40, size=(50, 7))
    y = rng.uniform(-3, 3, size=(50, 7))
    u = rng.uniform(-1, 1, size=(50, 7))
    for got, f, arg in [(dm.cos(x), math.cos, x), (dm.sin(x), math.sin, x),
                        (dm.arccos(u), math.acos, u), (dm.exp(y), math.exp, y)]:
        assert got.shape == arg.shape
        assert [v.hex() for v in got.ravel()] == [f(v).hex() for v in arg.ravel()]
    got = dm.arctan2(y, x[:1])  # broadcast
    assert got.shape == y.shape
    assert all(got[i, j] == math.atan2(y[i, j], x[0, j]) for i in range(50) for j in range(7))
    assert math.isnan(dm.arccos(1.5)) and dm.exp(1000.0) == math.inf
    assert isinstance(dm.cos(0.5), float) and dm.cos(0.5) == math.cos(0.5)


def test_reductions_sum_in_index_order():
    rng = np.random.default_rng(1)
    A = rng.normal(size=(7, 5)) * 10.0 ** rng.integers(-8, 8, size=(7, 5))
    x, r = rng.normal(size=5), rng.normal(size=7)

    def seq(terms):
        s = 0.0
        for t in terms:
            s += t
        return s

    assert dm.dot(r, r) == seq(v * v for v in r)
    assert list(dm.matvec(A, x)) == [seq(A[i, j] * x[j] for j in range(5)) for i in range(7)]
    assert list(dm.rmatvec(A, r)) == [seq(A[i, j] * r[i] for i in range(7)) for j in range(5)]
    G = dm.gram(A)
    assert all(G[j, k] == G[k, j] == seq(A[i, j] * A[i, k] for i in range(7))
               for j in range(5) for k in range(5))
    assert dm.norm(x) == math.sqrt(seq(v * v for v in x))


def test_solve_and_svd_are_accurate():
    rng = np.random.default_rng(2)
    for _ in range(50):
        n = int(rng.integers(1, 8))
        A = rng.normal(size=(n, n)) + n * np.eye(n) * rng.uniform(0, 1)
        b = rng.normal(size=n)
        x = dm.solve(A, b)
        np.testing.assert_allclose(A @ x, b, atol=1e-9 * np.linalg.cond(A))
        m = n + int(rng.integers(0, 6))
        B = rng.normal(size=(m, n))
        B[:, 0] *= 1e-6 if n > 1 else 1.0  # a badly scaled column
        U, s, V = dm.svd(B)
        assert np.all(np.diff(s) <= 0) and s[-1] >= 0
        np.testing.assert_allclose(U * s @ V.T, B, atol=1e-13 * s[0])
        np.testing.assert_allclose(V.T @ V, np.eye(n), atol=1e-13)
        np.testing.assert_allclose(s, np.linalg.svd(B, compute_uv=False), rtol=1e-10,
                                   atol=1e-14 * s[0])
    with pytest.raises(np.linalg.LinAlgError):
        dm.solve(np.zeros((2, 2)), np.ones(2))
    U, s, V = dm.svd(np.zeros((3, 2)))  # rank zero: zero columns of U
    assert np.all(s == 0) and np.all(U == 0)


def test_trf_finds_what_scipys_trf_finds():
    """The port is scipy's algorithm: on random bounded problems that scipy solves before
    its evaluation budget, the same minimiser (to rounding)."""
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(60):
        n = int(rng.integers(2, 7))
        m = int(rng.integers(max(2, n - 2), n + 4))
        A, B, c = rng.normal(size=(m, n)), rng.normal(size=(m, n)), rng.normal(size=m)

        def fun(x, A=A, B=B, c=c):
            return A @ np.sin(x) + 0.3 * B @ (x * x) - c

        def jac(x, A=A, B=B):
            return A * np.cos(x) + 0.6 * B * x

        lim = np.full(n, rng.uniform(0.3, 2.0))
        x0 = 0.9 * rng.uniform(-lim, lim)
        ref = least_squares(fun, x0, jac=jac, bounds=(-lim, lim), method="trf",
                            x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=200)
        x, f = trf_least_squares(fun, jac, x0, -lim, lim, max_nfev=200)
        assert np.all((x >= -lim) & (x <= lim))
        np.testing.assert_array_equal(f, fun(x))
        if ref.nfev < 200:
            compared += 1
            assert 0.5 * f @ f <= 0.5 * ref.fun @ ref.fun * (1 + 1e-9) + 1e-20
            np.testing.assert_allclose(x, ref.x, atol=1e-6)
    assert compared > 40


# ----------------------------------------------------------------------------- the records


def _one_ulp_off(f):
    def wrapped(*args, **kwargs):
        out = f(*args, **kwargs)
        if isinstance(out, np.ndarray) and out.dtype == np.float64:
            return np.nextafter(out, np.inf)
        if isinstance(out, (float, np.floating)):
            return type(out)(np.nextafter(out, np.inf))
        return out
    return wrapped


@pytest.mark.parametrize("case", FAST)
def test_records_ignore_the_last_bit_of_numpys_cpu_dispatched_functions(case, monkeypatch):
    """Another CPU's numpy (SVML on AVX-512) or OpenBLAS kernels differ in the last bit:
    emulated by one ulp on every such function; the plan must stay the record."""
    expected = (RECORDS[case][4], RECORDS[case][5])
    assert plan_record(case) == expected  # (also compiles / loads every kernel first)
    for name in DISPATCHED_UFUNCS:
        monkeypatch.setattr(np, name, _one_ulp_off(getattr(np, name)))
    for mod, name in BLAS_FUNCTIONS:
        monkeypatch.setattr(mod, name, _one_ulp_off(getattr(mod, name)))
    assert np.cos(np.array([0.5]))[0] != math.cos(0.5)  # the emulation is on
    assert plan_record(case) == expected


def _records_in_subprocess(cases, **env) -> dict:
    full = {**os.environ, **env}
    out = subprocess.run([sys.executable, str(HERE / "plan_records.py"), "--json", *cases],
                         env=full, capture_output=True, text=True, timeout=900, check=True)
    return {c: (s, tuple(v)) for c, (s, v) in json.loads(out.stdout.splitlines()[-1]).items()}


def _second_cpu_env() -> dict:
    """numpy without its dispatched loops (every dispatch target this CPU has) and
    OpenBLAS with another core's kernels."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    have = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    return {"NPY_DISABLE_CPU_FEATURES": " ".join(have), "OPENBLAS_CORETYPE": "Prescott"}


def _as_recorded(cases) -> dict:
    return {c: (RECORDS[c][4], tuple(RECORDS[c][5])) for c in cases}


def test_records_hold_without_numpys_simd_loops_and_with_other_blas_kernels():
    env = _second_cpu_env()
    assert _records_in_subprocess(FAST, **env) == _as_recorded(FAST)


@pytest.mark.slow
def test_all_records_hold_on_an_emulated_generic_cpu(tmp_path_factory):
    """Every record with numba compiling for a generic x86-64 (SSE2 only: no FMA, no AVX),
    numpy's dispatched loops off and OpenBLAS's Prescott kernels (about two minutes: the
    kernels compile for that CPU into their own cache)."""
    cache = os.environ.get("FFPLANNER_GENERIC_NUMBA_CACHE") or str(
        tmp_path_factory.mktemp("numba-generic"))
    env = {**_second_cpu_env(), "NUMBA_CPU_NAME": "generic",
           "NUMBA_CACHE_DIR": cache}
    assert _records_in_subprocess(list(RECORDS), **env) == _as_recorded(RECORDS)
