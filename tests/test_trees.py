"""Trees of bodies (two arms on one base): the model file's parent / mount, the tree's DEM,
and three derivations of its dynamics that must agree on random trees of 1..6 links:

* the compiled tree kernel (:mod:`ffplanner.treecore`: barycentric vectors);
* Pinocchio's ABA on the generated SM URDF under a planar floating root;
* a Lagrangian written here from scratch: the bodies placed by walking the tree from a
  base at an unknown position (solved from the fixed system CoM), their CoM Jacobians by
  complex steps, ``M = sum m J^T J + I a a^T`` and the Christoffel symbols of M by central
  differences.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplanner import cli
from ffplanner.core.dynamics import DEMDynamics, bias_forces, mass_matrix
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import end_effector
from ffplanner.core.pinocchio_tree import tree_sm
from ffplanner.core.random_trees import random_tree, random_two_arm_dict
from ffplanner.core.treekin import (
    TreeDynamics,
    tree_absolute_rates,
    tree_attitude_gradient,
    tree_coms,
    tree_end_effector_jacobians,
    tree_end_effectors,
    tree_mass_matrix,
)
from ffplanner.errors import InputError
from ffplanner.model.arm import model_from_dict
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model
from ffplanner.model.treedem import TreeDEM, compute_tree_dem

few = settings(max_examples=30, derandomize=True, deadline=None, database=None)


# ----------------------------------------------------------------------------- files


def _two_arm() -> dict:
    return load_model("uarm-e-2arm").to_dict()


def _bad(mutate, field: str, words: str) -> None:
    d = _two_arm()
    mutate(d["bodies"])
    with pytest.raises(InputError) as err:
        model_from_dict(d, source="arm.yaml")
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("arm.yaml: body '") and f": {field}:" in msg
    assert words in msg, msg


def test_bad_tree_values_are_one_line_errors_naming_file_and_field():
    _bad(lambda b: b[1].update(parent="nobody"), "parent", "unknown body 'nobody'")
    _bad(lambda b: b[1].update(parent="b2"), "parent", "listed later")
    _bad(lambda b: b[2].update(parent="a3"), "parent", "cycle")
    _bad(lambda b: b[0].update(mount={"at": [0, 0]}), "mount", "root of the tree")
    _bad(lambda b: b[0].update(parent="a2"), "parent", "root of the tree")
    _bad(lambda b: b[1].update(mount={"at": [0.1]}), "mount.at", "[x, y]")
    _bad(lambda b: b[1].update(mount={"where": 1}), "mount.where", "at: [x, y]")
    _bad(lambda b: b[1].update(mount={"angle": "up"}), "mount.angle", "number")


def test_a_bad_tree_file_exits_2_with_one_line(tmp_path, capsys):
    d = _two_arm()
    d["bodies"][3]["parent"] = "ghost"
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    assert cli.main(["dem", str(f)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1
    assert f"{f}: body 'b2': parent: unknown body 'ghost'" in err


def test_dem_prints_the_table_per_arm_and_urdf_writes_the_tree(tmp_path, capsys):
    assert cli.main(["dem", "uarm-e-2arm"]) == 0
    out = capsys.readouterr().out
    assert "arm to end-effector 'a3'" in out and "arm to end-effector 'b3'" in out
    assert out.count("(virtual base vector)") == 2
    assert cli.main(["urdf", "uarm-e-2arm", "--out-dir", str(tmp_path)]) == 0
    (path,) = [p for p in capsys.readouterr().out.split() if p]
    pm = pin.buildModelFromXML(open(path).read(), pin.JointModelPlanar())
    assert pm.nq == 4 + 4 and pm.nv == 3 + 4
    assert [pm.names[pm.parents[pm.getJointId(j)]] for j in ("joint3", "joint5")] == \
        ["joint2", "joint4"]
    assert pm.names[pm.parents[pm.getJointId("joint4")]] == "root_joint"


def test_defaults_mean_the_chain_and_the_two_arm_file_means_its_tree():
    chain = load_model("uarm-e")
    d = chain.to_dict()
    d["bodies"][1]["parent"] = "base"
    d["bodies"][2]["mount"] = {"angle": 0.0}
    explicit = model_from_dict(d)
    assert not chain.is_tree and not explicit.is_tree  # same meaning: the chain paths
    assert all(not load_model(n).is_tree for n in ("uarm-e", "uarm-e-3dof", "uarm-e-4dof"))
    two = load_model("uarm-e-2arm")
    assert two.is_tree and two.leaf_names == ("a3", "b3")
    assert two.parents.tolist() == [-1, 0, 1, 0, 3]
    np.testing.assert_allclose(two.mounts[[1, 2, 3, 4]],
                               [[0.15, 0], [0.255, 0], [-0.15, 0], [0.255, 0]])
    assert two.mount_angles[3] == math.pi
    again = model_from_dict(two.to_dict())  # to_dict round trip keeps the tree
    assert again.parents.tolist() == two.parents.tolist()
    np.testing.assert_array_equal(again.mounts, two.mounts)


# ----------------------------------------------------------------------------- DEM


def test_the_tree_dem_of_a_chain_is_eq1():
    for name in ("uarm-e", "uarm-e-4dof"):
        model = load_model(name)
        dem, tree = compute_dem(model), compute_tree_dem(model)
        (arm,) = tree.arms
        np.testing.assert_allclose(arm.W[:, 0], dem.W[1:], atol=1e-15)
        np.testing.assert_allclose(arm.W[:, 1], 0.0, atol=1e-15)
        np.testing.assert_allclose(arm.lc, dem.lc[1:], atol=1e-15)
        np.testing.assert_allclose(arm.mass, dem.mass[1:], rtol=1e-13)
        assert arm.base_vector[0] == pytest.approx(dem.W[0], abs=1e-15)
        assert tree.base_inertia == pytest.approx(model.inertias[0], abs=1e-12)
        rng = np.random.default_rng(3)
        q = rng.uniform(-2, 2, (20, model.n_bodies))
        dq = rng.uniform(-2, 2, model.n_bodies)
        tau = rng.uniform(-0.1, 0.1, model.n_actuated)
        np.testing.assert_allclose(tree_mass_matrix(tree, q), mass_matrix(dem, q), atol=1e-14)
        np.testing.assert_allclose(tree_end_effectors(tree, q)[:, 0], end_effector(dem, q),
                                   atol=1e-15)
        np.testing.assert_allclose(TreeDynamics(tree).forward_dynamics(q[0], dq, tau),
                                   DEMDynamics(dem).forward_dynamics(q[0], dq, tau), atol=1e-11)


def _chain_dem_mass_abs(base_vector, arm, inertias) -> np.ndarray:
    """H (absolute rates) of the arm's DEM chain at zero absolute angles but with its
    vectors as given: point masses m' at l_c, joints at W (2-D), fixed base at the CoM."""
    n = len(arm.bodies) + 1
    vec = [np.asarray(base_vector)] + [arm.W[i] for i in range(n - 1)]
    H = np.zeros((n, n))
    for k in range(1, n):  # the DEM point of link k depends on the vectors 0..k-1 and l_c
        pts = [vec[j] for j in range(k)] + [np.array([arm.lc[k - 1], 0.0])]
        for i in range(k + 1):
            for j in range(k + 1):
                H[i, j] += arm.mass[k - 1] * pts[i] @ pts[j]
    for k in range(1, n):
        H[k, k] += inertias[k - 1]
    return H


@pytest.mark.parametrize("seed", range(6))
def test_each_arm_is_a_dem_chain_and_the_arms_are_coupled_by_c(seed):
    """Base-branched trees: every coupling of the base and one arm's links is that arm's
    DEM chain's (the table of ``ffplanner dem``); two arms couple by -M c_i . c_j; the base
    diagonal is I'_0 plus the chains'."""
    rng = np.random.default_rng(seed)
    model = model_from_dict(random_two_arm_dict(int(rng.integers(1, 4)),
                                                int(rng.integers(1, 4)), rng))
    tree = compute_tree_dem(model)
    phi0 = np.zeros(model.n_bodies)  # absolute angles 0 -> relative = -mount offsets
    q = np.zeros(model.n_bodies)
    for k in range(1, model.n_bodies):
        q[k] = -model.mount_angles[k]
    A = tree.anc
    Hq = tree_mass_matrix(tree, q)
    Ainv = np.linalg.inv(A)
    H = Ainv.T @ Hq @ Ainv  # back to the absolute rates
    assert np.allclose(phi0, 0)
    diag0 = tree.base_inertia
    for arm in tree.arms:
        Hc = _chain_dem_mass_abs(arm.base_vector, arm, model.inertias[list(arm.bodies)])
        idx = [0, *arm.bodies]
        sub = H[np.ix_(idx, idx)]
        off = ~np.eye(len(idx), dtype=bool)
        np.testing.assert_allclose(sub[off], Hc[off], atol=1e-12)
        np.testing.assert_allclose(np.diag(sub)[1:], np.diag(Hc)[1:], atol=1e-12)
        diag0 += Hc[0, 0]
    assert H[0, 0] == pytest.approx(diag0, abs=1e-12)
    a, b = tree.arms
    for i in a.bodies:
        for j in b.bodies:
            assert H[i, j] == pytest.approx(-tree.total_mass * tree.c[i] @ tree.c[j], abs=1e-12)


# ----------------------------------------------------------------------------- the three


def _geometric_coms(model, q):
    """CoMs (n+1, 2) by walking the tree from a base at the origin, then shifting so that
    the system CoM is at the origin (complex q allowed: complex-step Jacobians)."""
    nb = model.n_bodies
    phi = [None] * nb
    org = [None] * nb
    for k, _b in enumerate(model.bodies):
        p = int(model.parents[k])
        if p < 0:
            phi[k], org[k] = q[0], np.zeros(2, dtype=complex)
        else:
            phi[k] = phi[p] + model.mount_angles[k] + q[k]
            u = model.mounts[k]
            org[k] = org[p] + np.array([np.cos(phi[p]) * u[0] - np.sin(phi[p]) * u[1],
                                        np.sin(phi[p]) * u[0] + np.cos(phi[p]) * u[1]])
    com = np.array([org[k] + b.L * np.array([np.cos(phi[k]), np.sin(phi[k])])
                    for k, b in enumerate(model.bodies)])
    return com - (model.masses[:, None] * com).sum(axis=0) / model.total_mass


def _lagrangian_mass(model, q):
    nb = model.n_bodies
    h = 1e-20
    J = np.empty((nb, 2, nb))
    for ll in range(nb):
        dq = np.zeros(nb, dtype=complex)
        dq[ll] = 1j * h
        J[:, :, ll] = _geometric_coms(model, q + dq).imag / h
    a = compute_tree_dem(model).anc  # body k turns with joint l on its path
    M = np.einsum("k,kdi,kdj->ij", model.masses, J, J)
    return M + np.einsum("k,ki,kj->ij", model.inertias, a, a)


def _lagrangian_ddq(model, q, dq, tau):
    nb = model.n_bodies
    M = _lagrangian_mass(model, q)
    e = 1e-6
    dM = np.empty((nb, nb, nb))  # dM[i, j, k] = d M_ij / d q_k
    for k in range(nb):
        step = np.zeros(nb)
        step[k] = e
        dM[:, :, k] = (_lagrangian_mass(model, q + step)
                       - _lagrangian_mass(model, q - step)) / (2 * e)
    h = np.einsum("ijk,j,k->i", dM, dq, dq) - 0.5 * np.einsum("jki,j,k->i", dM, dq, dq)
    return np.linalg.solve(M, np.concatenate([[0.0], tau]) - h)


trees = st.builds(lambda n, s: random_tree(n, np.random.default_rng(s)),
                  st.integers(1, 6), st.integers(0, 10**6))


@few
@given(model=trees, s=st.integers(0, 10**6))
def test_pinocchio_aba_equals_the_tree_kernel_equals_a_lagrangian(model, s):
    rng = np.random.default_rng(s)
    dem = compute_tree_dem(model)
    q = np.concatenate([[rng.uniform(-4, 4)], rng.uniform(model.joint_lower, model.joint_upper)])
    dq = rng.uniform(-2, 2, model.n_bodies)
    tau = rng.uniform(-0.1, 0.1, model.n_actuated)
    ours = TreeDynamics(dem).forward_dynamics(q, dq, tau)
    sm = tree_sm(model, dem)
    ours_mass = tree_mass_matrix(dem, q)
    np.testing.assert_allclose(ours_mass, _lagrangian_mass(model, q), atol=1e-12)
    np.testing.assert_allclose(sm.aba(*sm.state(q, dq), tau), ours, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(_lagrangian_ddq(model, q, dq, tau), ours, rtol=1e-5, atol=1e-5)


@few
@given(model=trees, s=st.integers(0, 10**6))
def test_pinocchio_places_the_bodies_and_tips_where_the_tree_core_does(model, s):
    rng = np.random.default_rng(s)
    dem = compute_tree_dem(model)
    q = np.concatenate([[rng.uniform(-4, 4)], rng.uniform(model.joint_lower, model.joint_upper)])
    dq = rng.uniform(-2, 2, model.n_bodies)
    sm = tree_sm(model, dem)
    pm, data = sm.pin_model, sm.pin_model.createData()
    qp, vp = sm.state(q, dq)
    pin.framesForwardKinematics(pm, data, qp)
    for e, k in enumerate(model.leaves):
        fid = pm.getFrameId(f"end_effector_{model.bodies[k].name}")
        np.testing.assert_allclose(data.oMf[fid].translation[:2],
                                   tree_end_effectors(dem, q)[e], atol=1e-12)
    np.testing.assert_allclose(pin.centerOfMass(pm, data, qp)[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(tree_coms(dem, q), _geometric_coms(model, q).real, atol=1e-12)
    hz = pin.computeCentroidalMomentum(pm, data, qp, vp).angular[2]
    assert hz == pytest.approx((tree_mass_matrix(dem, q) @ dq)[0], abs=1e-10)


@few
@given(model=trees, s=st.integers(0, 10**6))
def test_end_effector_jacobians_and_the_attitude_gradient(model, s):
    rng = np.random.default_rng(s)
    dem = compute_tree_dem(model)
    q = rng.uniform(-2, 2, model.n_bodies)
    J = tree_end_effector_jacobians(dem, q)
    e = 1e-6
    for ll in range(model.n_bodies):
        d = np.zeros(model.n_bodies)
        d[ll] = e
        fd = (tree_end_effectors(dem, q + d) - tree_end_effectors(dem, q - d)) / (2 * e)
        np.testing.assert_allclose(J[..., ll], fd, atol=1e-8)
    g = tree_attitude_gradient(dem, q[1:])
    M = tree_mass_matrix(dem, q)
    dqa = rng.uniform(-1, 1, model.n_actuated)
    # the base rate g . dqa leaves the angular momentum at zero
    assert (M @ np.concatenate([[g @ dqa], dqa]))[0] == pytest.approx(0.0, abs=1e-12)


def test_propagation_keeps_momentum_zero_and_matches_rk4_by_hand():
    model = load_model("uarm-e-2arm")
    dem: TreeDEM = compute_dem(model)
    prop = BatchPropagator(dem, dt=0.001, method="rk4")
    x0 = np.concatenate([[0.1, 0.5, -0.3, 0.2, 0.7], np.zeros(5)])
    taus = np.array([[0.1, -0.05, 0.0, 0.0], [0.0, 0.0, 0.1, 0.1]])
    out = prop.propagate(x0, taus, 400)
    assert prop.steps_propagated == 800
    dyn = TreeDynamics(dem)
    x = x0.copy()
    for _ in range(400):  # RK4 by hand, one state
        def f(s):
            return np.concatenate([s[5:], dyn.forward_dynamics(s[:5], s[5:], taus[0])])
        k1 = f(x)
        k2 = f(x + 0.0005 * k1)
        k3 = f(x + 0.0005 * k2)
        k4 = f(x + 0.001 * k3)
        x = x + (0.001 / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(out[0, -1], x, atol=1e-12)
    for row in out.reshape(-1, 10):
        assert (tree_mass_matrix(dem, row[:5]) @ row[5:])[0] == pytest.approx(0.0, abs=1e-12)
    w = tree_absolute_rates(dem, out[1, -1, 5:])
    np.testing.assert_allclose(w[[1, 2, 3, 4]], out[1, -1, 5] + np.concatenate(
        [np.cumsum(out[1, -1, 6:8]), np.cumsum(out[1, -1, 8:10])]), atol=1e-15)
    # the chain-shaped API takes the tree's: bias = tau - M ddq, the propagator's Euler
    h = bias_forces(dem, x0[:5] + 0.1, x0[:5])
    M = mass_matrix(dem, x0[:5] + 0.1)
    ddq = DEMDynamics(dem).forward_dynamics(x0[:5] + 0.1, x0[:5], taus[0])
    np.testing.assert_allclose(M @ ddq + h, np.concatenate([[0.0], taus[0]]), atol=1e-12)
    eul = BatchPropagator(dem, dt=0.001, method="euler").propagate(x0, taus[:1], 1)[0, 0]
    np.testing.assert_allclose(eul[5:], 0.001 * dyn.forward_dynamics(x0[:5], x0[5:], taus[0]),
                               atol=1e-15)
    # moving arm b alone (arm a's torques zero) turns arm a's joints too: the arms couple
    assert np.abs(out[1, -1, 1:3] - x0[1:3]).max() > 1e-4


@pytest.mark.parametrize("which", ["two-arm", "random"])
def test_the_sm_urdf_of_a_tree_reads_back_as_the_same_robot(tmp_path, which):
    from ffplanner.model.urdf_write import write_urdfs

    rng = np.random.default_rng(8)
    model = (load_model("uarm-e-2arm") if which == "two-arm"
             else model_from_dict(random_two_arm_dict(2, 3, rng)))
    (path,) = write_urdfs(model, tmp_path)
    back = load_model(path)  # load_model reads a tree's URDF as a tree
    assert back.is_tree and back.parents.tolist() == model.parents.tolist()
    assert back.leaf_names == model.leaf_names
    np.testing.assert_allclose(back.mounts, model.mounts, atol=1e-12)
    np.testing.assert_allclose(np.cos(back.mount_angles - model.mount_angles), 1.0, atol=1e-12)
    for a, b in zip(back.bodies, model.bodies):
        assert (a.mass, a.inertia, a.joint_limits, a.torque_limit) == \
            (b.mass, b.inertia, b.joint_limits, b.torque_limit)
        np.testing.assert_allclose(a.shape, b.shape, atol=1e-12)
        if a is not back.bodies[0]:
            assert (a.L, a.R) == pytest.approx((b.L, b.R), abs=1e-12)
    d0, d1 = compute_tree_dem(model), compute_tree_dem(back)
    q = rng.uniform(-2, 2, (10, model.n_bodies))
    np.testing.assert_allclose(tree_mass_matrix(d1, q), tree_mass_matrix(d0, q), atol=1e-12)
    np.testing.assert_allclose(tree_end_effectors(d1, q), tree_end_effectors(d0, q), atol=1e-12)
