"""The search path's source holds no CPU-dependent numpy call (docs/determinism.md).

tests/test_determinism.py perturbs numpy's dispatched functions by one ulp at run time,
but only those a plan record reaches, and only through the module attributes: the ``@``
operator (BLAS) and ``**`` (numpy's dispatched power loop for exponents other than 2,
0.5, -1, 0 and 1) go through ndarray's C slots, which no monkeypatch reaches.  This test
reads the search path's modules instead: no ``@``, no such ``**``, and no call of a
dispatched numpy function (``np.cos``, ``np.linalg.solve``, ...) outside the functions
listed below with the reason they are off the search path.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from test_determinism import DISPATCHED_UFUNCS

PACKAGE = Path(__file__).resolve().parent.parent / "ffplanner"

#: the modules the search runs (the planner, its goal, kinematics, momentum and the
#: re-simulation of a plan)
SEARCH_PATH = sorted(str(p.relative_to(PACKAGE)) for p in (PACKAGE / "planners" / "rrt").glob(
    "*.py")) + ["problem/goal.py", "problem/conditions.py", "core/kinematics.py",
                "core/momentum.py", "core/curvature.py", "core/angles.py", "plans/checks.py",
                "plans/rollout.py"]

#: numpy's calls whose results depend on the CPU (ufunc loops, BLAS, LAPACK)
DISPATCHED = set(DISPATCHED_UFUNCS) | {"dot", "inner", "vdot", "matmul", "tensordot",
                                       "solve", "inv", "lstsq", "svd", "eig", "eigh",
                                       "eigvals", "eigvalsh", "norm", "leggauss"}

#: (module, function) -> why it may: not called by the search
ALLOWED = {
    ("core/kinematics.py", "sm_base_velocity"): "the Pinocchio cross-check's base velocity",
    ("core/curvature.py", "area_integral"): "the Stokes check of tests and figures",
    ("planners/rrt/inputs.py", "sample_input_sets"): "m**n of Python ints",
    ("planners/rrt/kinodynamic.py", "__init__"): "k**n and 2**63 of Python ints",
}

_TRIVIAL_EXPONENTS = (0, 1, 2, 0.5, -1)


def _offences(tree: ast.AST):
    """(line, enclosing function, what) of every ``@``, non-trivial ``**`` and
    ``np.<dispatched>(...)`` in ``tree``."""
    owner: dict[int, str] = {}
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                owner[id(node)] = fn.name  # (inner functions overwrite: walked later)
    for node in ast.walk(tree):
        what = None
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
            what = "@"
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            r = node.right
            if not (isinstance(r, ast.Constant) and r.value in _TRIVIAL_EXPONENTS):
                what = f"** {ast.unparse(r)}"
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr in DISPATCHED
              and ast.unparse(node.func.value).split(".")[0] in ("np", "numpy", "scipy")):
            what = ast.unparse(node.func)
        if what:
            yield node.lineno, owner.get(id(node), "<module>"), what


def test_the_scanner_finds_what_it_looks_for():
    src = ("import numpy as np\ndef f(a, b):\n    return a @ b + a ** 3 + a ** 2\n"
           "def g(x):\n    return np.cos(x) + np.linalg.solve(x, x) + np.hypot(x, x)\n")
    assert sorted(_offences(ast.parse(src))) == [(3, "f", "** 3"), (3, "f", "@"),
                                                 (5, "g", "np.cos"), (5, "g", "np.linalg.solve")]


@pytest.mark.parametrize("module", SEARCH_PATH)
def test_search_path_has_no_cpu_dependent_numpy_call(module):
    tree = ast.parse((PACKAGE / module).read_text())
    bad = [f"{module}:{line} {fn}: {what}" for line, fn, what in _offences(tree)
           if (module, fn) not in ALLOWED]
    assert not bad, "CPU-dependent numpy on the search path (use ffplanner.core.detmath):\n" \
        + "\n".join(bad)
