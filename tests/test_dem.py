"""Eq. (1): the DEM table reproduces the paper's Table 3."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import model_from_dict

TABLE3_W = [0.100, 0.191, 0.201]
TABLE3_LC = [0.0, 0.096, 0.089]
TABLE3_M = [2.410, 1.177]


def test_table3(uarm_dem):
    np.testing.assert_allclose(uarm_dem.W, TABLE3_W, atol=6e-4)
    np.testing.assert_allclose(uarm_dem.lc, TABLE3_LC, atol=6e-4)
    np.testing.assert_allclose(uarm_dem.mass[1:], TABLE3_M, atol=6e-4)
    np.testing.assert_array_equal(uarm_dem.inertia, [0.0404, 0.0182, 0.0115])
    # exact values: the paper rounds W_3 and l_c3 up
    assert abs(uarm_dem.W[2] - 0.20048) < 1e-5
    assert abs(uarm_dem.lc[2] - 0.08848) < 1e-5


def test_cli_prints_table3():
    r = subprocess.run([sys.executable, "-m", "ffplanner.cli", "dem"], capture_output=True,
                       text=True, check=True)
    rows = {line.split()[0]: line.split()[1:] for line in r.stdout.splitlines()[2:]
            if line and line[0].isalpha() and not line.startswith("body")}
    assert rows["link2"] == ["2.4101", "0.0182", "0.1913", "0.0960"]
    assert rows["link3"] == ["1.1769", "0.0115", "0.2005", "0.0885"]
    assert rows["base"][2:] == ["0.1000", "0.0000"]


def _chain(masses, Ls, Rs):
    bodies = [{"name": "base", "mass": masses[0], "inertia": 0.1, "L": 0.0, "R": Rs[0],
               "shape": {"box": [0.2, 0.2]}}]
    for i, (m, L, R) in enumerate(zip(masses[1:], Ls, Rs[1:])):
        bodies.append({"name": f"l{i}", "mass": m, "inertia": 0.01, "L": L, "R": R,
                       "shape": {"width": 0.02}, "joint_limits": [-2, 2],
                       "torque_limit": 1.0})
    return model_from_dict({"name": "chain", "bodies": bodies})


pos = st.floats(0.1, 10.0)
lengths = st.floats(0.01, 1.0)


@given(st.integers(1, 6).flatmap(lambda n: st.tuples(
    st.lists(pos, min_size=n + 1, max_size=n + 1),
    st.lists(lengths, min_size=n, max_size=n),
    st.lists(lengths, min_size=n + 1, max_size=n + 1))))
def test_dem_laws_any_number_of_links(args):
    masses, Ls, Rs = args
    model = _chain(masses, Ls, Rs)
    dem = compute_dem(model)
    Mt = sum(masses)
    # W_i = l_ci + (sum_{k<=i} m_k / M_t) R_i, and l_ci < L_i (the CoM splits the link)
    upto = np.cumsum(masses) / Mt
    np.testing.assert_allclose(dem.W, dem.lc + upto * np.array(Rs), rtol=1e-12)
    assert np.all(dem.lc[1:] <= np.array(Ls) + 1e-15)
    # total reach of the DEM = reach of the SM end-effector about the CoM when stretched:
    # stretched SM length minus the CoM offset of the stretched chain
    sm_len = Rs[0] + sum(L + R for L, R in zip(Ls, Rs[1:]))
    offsets = [0.0] + [Rs[0] + sum(Ls[j] + Rs[j + 1] for j in range(i)) + Ls[i]
                       for i in range(len(Ls))]
    com = float(np.dot(masses, offsets)) / Mt
    assert abs(dem.reach - (sm_len - com)) < 1e-12
    assert np.all(dem.mass > 0)
