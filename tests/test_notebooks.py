"""The notebooks in notebooks/ run top to bottom (executed with nbclient, python3 kernel).

The kernel is ipykernel's ``python3`` kernelspec, which jupyter_client resolves to the
running interpreter (``sys.executable``), so nothing is installed globally.
"""

from __future__ import annotations

import re
from pathlib import Path

import ipykernel  # noqa: E402,F401  (the python3 kernel the notebooks run in)
import nbclient  # noqa: E402
import nbformat  # noqa: E402
import pytest

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def _execute(name: str) -> nbformat.NotebookNode:
    path = NOTEBOOKS / name
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:  # stripped in git
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{name}: outputs"
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(NOTEBOOKS)}})
    client.execute()
    for cell in nb.cells:
        if cell.cell_type == "code":
            errors = [o for o in cell.outputs if o.output_type == "error"]
            assert not errors, f"{name}: {errors[0].ename}: {errors[0].evalue}"
    return nb


def _stdout(nb: nbformat.NotebookNode) -> str:
    return "".join(o.get("text", "") for cell in nb.cells if cell.cell_type == "code"
                   for o in cell.outputs if o.output_type == "stream" and o.name == "stdout")


def _count_outputs(nb: nbformat.NotebookNode, mime: str) -> int:
    return sum(mime in o.get("data", {}) for cell in nb.cells if cell.cell_type == "code"
               for o in cell.outputs if o.output_type in ("display_data", "execute_result"))


def _number(pattern: str, text: str) -> float:
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in the notebook output:\n{text}"
    return float(m.group(1))


def test_notebooks_are_stripped_and_present():
    names = sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))
    assert names == ["01_dem_equivalence.ipynb", "02_plan_uarm_e.ipynb", "03_benchmark.ipynb",
                     "04_refine.ipynb", "05_tracking.ipynb", "06_two_arms.ipynb",
                     "07_reorienting_the_base.ipynb"]


def test_01_dem_equivalence():
    out = _stdout(_execute("01_dem_equivalence.ipynb"))
    assert "W_i (m)" in out  # Table 3
    assert _number(r"max \|ddq_DEM - ddq_SM\| = (\S+)", out) < 1e-9
    assert _number(r"max \|p_ee,DEM - p_ee,SM\| = (\S+)", out) < 1e-9
    assert _number(r"max \|h_SM - h_DEM\| = (\S+)", out) < 1e-9


def test_02_plan_uarm_e():
    nb = _execute("02_plan_uarm_e.ipynb")
    out = _stdout(nb)
    assert "status: solved" in out
    assert "reached_goal" in out and "collision_free" in out
    assert _count_outputs(nb, "text/html") >= 1  # the embedded MeshCat page


@pytest.mark.parametrize("seeds", [1])
def test_03_benchmark_short(monkeypatch, seeds):
    monkeypatch.setenv("FFPLANNER_NB_SEEDS", str(seeds))  # inherited by the kernel
    nb = _execute("03_benchmark.ipynb")
    out = _stdout(nb)
    assert f"{seeds} seeds" in out
    assert f"solved {seeds}/{seeds}" in out
    assert _count_outputs(nb, "text/markdown") >= 1  # the table


@pytest.mark.slow
def test_03_benchmark_full(monkeypatch):
    monkeypatch.delenv("FFPLANNER_NB_SEEDS", raising=False)
    out = _stdout(_execute("03_benchmark.ipynb"))
    assert "5 seeds" in out
    assert re.search(r"solved \d/5", out)


def test_04_refine(monkeypatch):
    monkeypatch.setenv("PYTHONPATH", str(NOTEBOOKS.parent))  # this checkout's ffplanner
    nb = _execute("04_refine.ipynb")
    out = _stdout(nb)
    assert "planned: solved" in out
    assert _number(r"effort ratio = (\S+)", out) < 0.5
    assert "certified: goal True, collision-free True, DOP853 True" in out
    assert _count_outputs(nb, "image/png") >= 1  # the before / after figure
    assert "time objective: duration" in out


def test_05_tracking(monkeypatch):
    monkeypatch.setenv("FFPLANNER_NB_TRIALS", "3")  # inherited by the kernel
    monkeypatch.setenv("PYTHONPATH", str(NOTEBOOKS.parent))  # this checkout's ffplanner
    nb = _execute("05_tracking.ipynb")
    out = _stdout(nb)
    assert "status: solved" in out and "3 trials per controller" in out
    for name in ("open-loop", "pd", "ddp"):
        assert _number(rf"{name}: zero perturbation: max \|x\(T\) - plan\| = (\S+),", out) < 1e-9
    assert _number(r"re-simulated: max \|difference\| = (\S+)", out) == 0.0
    assert re.search(r"ddp\s+\d/3", out)  # the campaign's table
    assert _count_outputs(nb, "image/png") >= 1  # the funnel


def test_06_two_arms(monkeypatch):
    monkeypatch.setenv("PYTHONPATH", str(NOTEBOOKS.parent))  # this checkout's ffplanner
    nb = _execute("06_two_arms.ipynb")
    out = _stdout(nb)
    assert "arm to end-effector 'a3'" in out and "arm to end-effector 'b3'" in out
    assert "two arms: solved" in out and "two arms, band: solved" in out
    assert "arm b locked, no band: solved" in out and "arm b locked, band: failed" in out
    lo = _number(r"base attitude in \[(\S+), ", out)
    hi = _number(r"base attitude in \[\S+, (\S+)\] rad \(proven\)", out)
    assert -0.05 <= lo <= hi <= 0.05
    assert _count_outputs(nb, "image/png") >= 2


def test_07_reorienting_the_base(monkeypatch):
    monkeypatch.setenv("FFPLANNER_NB_GRID", "41")  # inherited by the kernel: a coarse map
    monkeypatch.setenv("PYTHONPATH", str(NOTEBOOKS.parent))  # this checkout's ffplanner
    nb = _execute("07_reorienting_the_base.ipynb")
    out = _stdout(nb)
    assert _number(r"difference (\S+)", out) < 1e-3  # Stokes: path against area integral
    assert "status: solved" in out
    assert _number(r"loop turns: (\d+)", out) >= 1
    assert abs(_number(r"final base attitude (\S+) rad", out) + 1.0) <= 0.05
    assert "continuous re-simulation ok: True" in out
    assert _count_outputs(nb, "image/png") >= 1  # the plan over the curvature map
