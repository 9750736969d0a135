"""URDF import of planar serial arms (ffplanner.model.urdf_read).

The reference robot is example-robot-data's ``double_pendulum_simple.urdf``: a fixed
``base_link``, two revolute joints about x (``joint1``, ``joint2``) and a massless tip link
``link3`` fixed 0.2 m beyond ``joint2``.  Its numbers, read by hand from the file:

* ``joint1``: origin xyz 0.025 0 0 in ``base_link``; axis 1 0 0; limit lower=upper=effort=0.
* ``link1``: mass 0.2, CoM xyz 0 0 0.05, ixx 0.000177083 (iyy 0.000177083, izz 0.000020833).
* ``joint2``: origin xyz 0.0125 0 0.1 in ``link1`` (0.0125 along the axis); axis 1 0 0.
* ``link2``: mass 0.3, CoM xyz 0 0 0.1, ixx 0.001015625 (iyy 0.001015625, izz 0.002).
* ``joint3``: fixed, origin xyz 0 0 0.2 in ``link2``, child ``link3`` (mass 0).
"""

from __future__ import annotations

import importlib.metadata
import logging
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from ffplanner.core.kinematics import build_sm, end_effector
from ffplanner.errors import InputError
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import Body, load_model
from ffplanner.model.urdf_read import import_urdf, model_from_urdf

ROBOTS = "cmeel.prefix/share/example-robot-data/robots"


def _erd_urdf(fname: str) -> Path:
    """Path of an example-robot-data URDF (6.0.0 ships data only, no Python module)."""
    rel = f"double_pendulum_description/urdf/{fname}"
    try:
        import example_robot_data as erd  # loaders, if installed

        return Path(erd.getModelPath(f"{rel}")) / rel
    except (ImportError, AttributeError, OSError, ValueError):
        pass
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.fail("example-robot-data is not installed (a dependency of ffplanner)")
    path = Path(str(dist.locate_file(f"{ROBOTS}/{rel}")))
    assert path.is_file(), path
    return path


@pytest.fixture(scope="module")
def pendulum_path() -> Path:
    return _erd_urdf("double_pendulum_simple.urdf")


@pytest.fixture(scope="module")
def pendulum(pendulum_path):
    return import_urdf(pendulum_path, default_torque_limit=0.1, default_joint_limits=(-2.5, 2.5))


# ----------------------------------------------------------------------------- helpers


def _rot2(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s], [s, c]])


def _pinocchio_planar_points(path, joint_names, tip, q, e1, e2):
    """Pinocchio FK of the original URDF (fixed base): the chain's joints and tip, relative
    to the first joint, in the in-plane frame (e1, e2) of the URDF root."""
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    qp = np.zeros(model.nq)
    for name, qi in zip(joint_names, q, strict=True):
        qp[model.joints[model.getJointId(name)].idx_q] = qi
    pin.forwardKinematics(model, data, qp)
    pin.updateFramePlacements(model, data)
    pts = [data.oMi[model.getJointId(n)].translation for n in joint_names]
    pts.append(data.oMf[model.getFrameId(tip)].translation)
    rel = np.array(pts) - pts[0]
    return np.stack([rel @ e1, rel @ e2], axis=-1)


def _model_planar_points(arm, q_urdf, theta1):
    """The imported model's joints 2..n+1 and end-effector (Build SM from the DEM end-effector),
    relative to joint 2, in the base frame; also checks that the system CoM is the origin."""
    model = arm.model
    dem = compute_dem(model)
    theta = np.concatenate(([theta1], arm.to_model_angles(q_urdf)))
    pose = build_sm(model, dem, theta)
    np.testing.assert_allclose(pose.end_effector, end_effector(dem, theta), atol=1e-14)
    np.testing.assert_allclose(model.masses @ pose.coms, 0.0, atol=1e-12)
    rel = pose.joint_positions - pose.joint_positions[0]
    return rel @ _rot2(theta1)  # row vectors: rel @ R(theta1) = R(-theta1) rel


def _same_body(a: Body, b: Body) -> bool:
    return (a.name, a.mass, a.inertia, a.L, a.R, a.joint_limits, a.torque_limit) == (
        b.name,
        b.mass,
        b.inertia,
        b.L,
        b.R,
        b.joint_limits,
        b.torque_limit,
    ) and np.array_equal(a.shape, b.shape)


# ----------------------------------------------------------------------------- the pendulum


def test_double_pendulum_parameters_are_the_files_numbers(pendulum, pendulum_path):
    model = pendulum.model
    uarm = load_model("uarm-e")
    assert [b.name for b in model.bodies] == ["base", "link1", "link2"]
    assert _same_body(model.bodies[0], uarm.bodies[0])  # the UARM-E base, unchanged
    # link1: L = CoM z 0.05; R = joint2 z 0.1 - 0.05 (its x 0.0125 is along the axis)
    # link2: L = CoM z 0.1; R = tip (joint3) z 0.2 - 0.1
    np.testing.assert_allclose(model.masses[1:], [0.2, 0.3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(model.L[1:], [0.05, 0.1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(model.R[1:], [0.05, 0.1], rtol=0, atol=1e-15)
    # the axis is x: the inertia about it is ixx
    np.testing.assert_allclose(model.inertias[1:], [0.000177083, 0.001015625], rtol=1e-15)
    np.testing.assert_allclose(model.joint_lower, [-2.5, -2.5])
    np.testing.assert_allclose(model.joint_upper, [2.5, 2.5])
    np.testing.assert_allclose(model.torque_limits, [0.1, 0.1])
    assert model.name == "2dof_planar"
    assert model.source == str(pendulum_path)
    # shapes: rectangles of width 0.04 from joint to next joint
    np.testing.assert_allclose(
        model.bodies[1].shape, [[0, -0.02], [0.1, -0.02], [0.1, 0.02], [0, 0.02]], atol=1e-15
    )
    # the mapping: both axes +x, no bend at zero, the first link along root +z
    assert pendulum.joint_names == ("joint1", "joint2")
    np.testing.assert_array_equal(pendulum.signs, [1.0, 1.0])
    np.testing.assert_allclose(pendulum.offsets, [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(pendulum.axis, [1, 0, 0])
    np.testing.assert_allclose(pendulum.plane_x, [0, 0, 1])
    np.testing.assert_allclose(pendulum.plane_y, [0, -1, 0])
    assert pendulum.tip == "link3"
    assert pendulum.dropped_links == ("base_link",)


def test_double_pendulum_dem(pendulum):
    dem = compute_dem(pendulum.model)
    Mt = 4.78 + 0.2 + 0.3
    W = [0.15 * 4.78 / Mt, 0.05 * 4.78 / Mt + 0.05 * 4.98 / Mt, 0.1 * 4.98 / Mt + 0.1]
    np.testing.assert_allclose(dem.W, W, rtol=1e-14)
    np.testing.assert_allclose(dem.lc, [0.0, 0.05 * 4.78 / Mt, 0.1 * 4.98 / Mt], rtol=1e-14)
    assert np.all(dem.mass > 0) and dem.total_mass == pytest.approx(Mt)


def test_double_pendulum_fk_matches_pinocchio(pendulum, pendulum_path):
    e1, e2 = np.array([0.0, 0.0, 1.0]), np.array([0.0, -1.0, 0.0])  # x-axis arm, link1 up z
    rng = np.random.default_rng(3)
    qs = [np.zeros(2), np.array([0.3, -1.1]), np.array([-2.4, 2.4])]
    qs += list(rng.uniform(-2.5, 2.5, size=(5, 2)))
    for q in qs:
        theta1 = float(rng.uniform(-np.pi, np.pi))
        ref = _pinocchio_planar_points(pendulum_path, pendulum.joint_names, "link3", q, e1, e2)
        got = _model_planar_points(pendulum, q, theta1)
        np.testing.assert_allclose(got, ref, atol=1e-12)


def test_double_pendulum_without_defaults_is_refused(pendulum_path):
    with pytest.raises(InputError) as exc:
        model_from_urdf(pendulum_path)
    msg = str(exc.value)
    assert str(pendulum_path) in msg and "joint 'joint1'" in msg and "\n" not in msg
    assert "default_joint_limits" in msg
    with pytest.raises(InputError, match=r"joint 'joint1'.*default_torque_limit"):
        model_from_urdf(pendulum_path, default_joint_limits=(-1.0, 1.0))
    with pytest.raises(InputError, match="joint 'joint1'"):
        load_model(pendulum_path)  # load_model dispatches .urdf files here


def test_continuous_joints_get_pi_limits_and_a_warning(pendulum_path, tmp_path, caplog):
    path = tmp_path / "continuous.urdf"
    path.write_text(pendulum_path.read_text().replace('type="revolute"', 'type="continuous"'))
    with caplog.at_level(logging.WARNING, logger="ffplanner.model.urdf_read"):
        model = model_from_urdf(path, default_torque_limit=0.5)
    np.testing.assert_allclose(model.joint_lower, [-math.pi, -math.pi])
    np.testing.assert_allclose(model.joint_upper, [math.pi, math.pi])
    np.testing.assert_allclose(model.torque_limits, [0.5, 0.5])
    text = caplog.text
    assert "joint 'joint1'" in text and "joint 'joint2'" in text and "continuous" in text


def test_mesh_pendulum_loads_as_shipped_and_a_strict_tolerance_refuses_it():
    # the CAD-exported pendulum: CoMs 2.2e-6 m off the 0.1 m joint line (2.2e-5 of it:
    # within URDF_TOL = 1e-4, projected), the end-effector at its STL mesh's extent
    path = _erd_urdf("double_pendulum_continuous.urdf")
    model = model_from_urdf(path, default_torque_limit=1.0)
    assert model.R[2] > 0.1  # link2's mesh reaches beyond its CoM (0.10088 m)
    with pytest.raises(InputError, match=r"link 'link1': CoM is off the line"):
        model_from_urdf(path, default_torque_limit=1.0, tol=1e-9)


def test_base_argument_forms(pendulum_path):
    kw = dict(default_torque_limit=0.1, default_joint_limits=(-2.5, 2.5))
    uarm = load_model("uarm-e")
    ref = model_from_urdf(pendulum_path, **kw)
    for base in (uarm, uarm.bodies[0], str(Path(uarm.source))):
        got = model_from_urdf(pendulum_path, base=base, **kw)
        assert all(map(_same_body, got.bodies, ref.bodies))
    other = Body(
        name="hub",
        mass=10.0,
        inertia=0.5,
        L=0.0,
        R=0.2,
        shape=np.array([[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]),
    )
    m = model_from_urdf(pendulum_path, base=other, name="pend", link_width=0.01, **kw)
    assert m.name == "pend" and _same_body(m.bodies[0], other)
    np.testing.assert_array_equal(m.masses[1:], ref.masses[1:])
    np.testing.assert_array_equal(m.L[1:], ref.L[1:])
    np.testing.assert_allclose(np.ptp(m.bodies[1].shape[:, 1]), 0.01)


# ----------------------------------------------------------------------------- small URDFs


def _v(xs) -> str:
    return " ".join(repr(float(x)) for x in xs)


def _link(name, mass=None, com=(0, 0, 0), I=(0.01, 0.01, 0.01), rpy=(0, 0, 0), geom=""):
    inertial = ""
    if mass is not None:
        inertial = (
            f'<inertial><origin xyz="{_v(com)}" rpy="{_v(rpy)}"/><mass value="{mass}"/>'
            f'<inertia ixx="{I[0]}" ixy="0" ixz="0" iyy="{I[1]}" iyz="0" izz="{I[2]}"/>'
            f"</inertial>"
        )
    return f'<link name="{name}">{inertial}{geom}</link>'


def _joint(
    name,
    parent,
    child,
    xyz=(0, 0, 0),
    rpy=(0, 0, 0),
    axis=(0, 0, 1),
    type="revolute",
    lower=-2.0,
    upper=2.0,
    effort=1.5,
):
    lim = f'<limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="1"/>'
    return (
        f'<joint name="{name}" type="{type}"><parent link="{parent}"/>'
        f'<child link="{child}"/><origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
        f'<axis xyz="{_v(axis)}"/>{lim if type != "fixed" else ""}</joint>'
    )


def _write(tmp_path, name, *parts) -> Path:
    path = tmp_path / f"{name}.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">' + "".join(parts) + "</robot>")
    return path


def _arm(**over):
    """A two-link arm about z: base -> j1 -> l1 (0.25 m) -> j2 -> l2 -> fixed -> tip."""
    p = dict(
        base=_link("base_link", 1.0),
        j1=_joint("j1", "base_link", "l1", xyz=(0.1, 0, 0)),
        l1=_link("l1", 1.0, com=(0.1, 0, 0), I=(0.02, 0.02, 0.01)),
        j2=_joint("j2", "l1", "l2", xyz=(0.25, 0, 0)),
        l2=_link("l2", 0.5, com=(0.08, 0, 0), I=(0.01, 0.01, 0.004)),
        jt=_joint("jt", "l2", "tip", xyz=(0.2, 0, 0), type="fixed"),
        tip=_link("tip"),
    )
    p.update(over)
    return [v for v in p.values() if v]


def test_small_arm_and_load_model_dispatch(tmp_path):
    path = _write(tmp_path, "arm", *_arm())
    model = load_model(path)
    assert [b.name for b in model.bodies] == ["base", "l1", "l2"]
    np.testing.assert_allclose(model.L[1:], [0.1, 0.08], atol=1e-15)
    np.testing.assert_allclose(model.R[1:], [0.15, 0.12], atol=1e-15)
    np.testing.assert_allclose(model.inertias[1:], [0.01, 0.004])
    np.testing.assert_allclose(model.joint_lower, [-2, -2])
    np.testing.assert_allclose(model.torque_limits, [1.5, 1.5])


def _check_fk(arm, path, tip, n=6, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = rng.uniform(-2.0, 2.0, size=len(arm.joint_names))
        ref = _pinocchio_planar_points(path, arm.joint_names, tip, q, arm.plane_x, arm.plane_y)
        got = _model_planar_points(arm, q, float(rng.uniform(-3, 3)))
        np.testing.assert_allclose(got, ref, atol=1e-12)


def test_minus_z_axes_flip_angles(tmp_path):
    parts = _arm(
        j1=_joint("j1", "base_link", "l1", xyz=(0.1, 0, 0), axis=(0, 0, -1), lower=-1.0, upper=2.0),
        j2=_joint("j2", "l1", "l2", xyz=(0.25, 0, 0), axis=(0, 0, -1), lower=-0.5, upper=1.5),
    )
    path = _write(tmp_path, "flip", *parts)
    arm = import_urdf(path)
    np.testing.assert_allclose(arm.axis, [0, 0, 1])
    np.testing.assert_array_equal(arm.signs, [-1, -1])
    np.testing.assert_allclose(arm.model.joint_lower, [-2.0, -1.5])
    np.testing.assert_allclose(arm.model.joint_upper, [1.0, 0.5])
    np.testing.assert_allclose(arm.from_model_angles(arm.to_model_angles([0.3, -0.2])), [0.3, -0.2])
    _check_fk(arm, path, "tip")


def test_bent_chain_offsets_and_mixed_signs(tmp_path):
    # j2 turns l2 by 0.4 rad about z at zero, sits 0.03 m up the axis, and turns about -z;
    # the tip is along l2's x
    parts = _arm(
        j2=_joint(
            "j2",
            "l1",
            "l2",
            xyz=(0.25, 0, 0.03),
            rpy=(0, 0, 0.4),
            axis=(0, 0, -1),
            lower=-1.0,
            upper=0.5,
        )
    )
    path = _write(tmp_path, "bent", *parts)
    arm = import_urdf(path)
    np.testing.assert_array_equal(arm.signs, [1, -1])
    np.testing.assert_allclose(arm.offsets, [0.0, 0.4], atol=1e-15)
    np.testing.assert_allclose(arm.model.joint_lower, [-2.0, -0.5 + 0.4])
    np.testing.assert_allclose(arm.model.joint_upper, [2.0, 1.0 + 0.4])
    _check_fk(arm, path, "tip")
    with pytest.raises(InputError, match="offsets along the joint axis"):
        import_urdf(path, allow_axial_offsets=False)


def test_y_axis_arm_with_rotated_joint_frames(tmp_path):
    # the whole chain turns about root y, reached by composing rpy (pi/2 about x) on j1
    parts = _arm(j1=_joint("j1", "base_link", "l1", xyz=(0.1, 0.2, 0), rpy=(-math.pi / 2, 0, 0)))
    path = _write(tmp_path, "yarm", *parts)
    arm = import_urdf(path)
    np.testing.assert_allclose(arm.axis, [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(arm.model.L[1:], [0.1, 0.08], atol=1e-15)
    _check_fk(arm, path, "tip")


def test_fixed_links_are_lumped(tmp_path):
    # l1 carries a fixed 0.5 kg block at x = 0.2 (izz 0.002): lumped mass 1.5, CoM at 0.4/3
    parts = _arm(
        extra_j=_joint("jb", "l1", "block", xyz=(0.2, 0, 0.05), type="fixed"),
        extra_l=_link("block", 0.5, I=(1.0, 1.0, 0.002)),
    )
    model = model_from_urdf(_write(tmp_path, "lump", *parts))
    c = (1.0 * 0.1 + 0.5 * 0.2) / 1.5
    assert model.masses[1] == pytest.approx(1.5)
    assert model.L[1] == pytest.approx(c, abs=1e-15)
    assert model.R[1] == pytest.approx(0.25 - c, abs=1e-15)
    inertia = 0.01 + 1.0 * (0.1 - c) ** 2 + 0.002 + 0.5 * (0.2 - c) ** 2
    assert model.inertias[1] == pytest.approx(inertia, rel=1e-14)


def test_rotated_inertial_frame(tmp_path):
    # inertial rpy (0, pi/2, 0): the inertial frame's x is along -z, so I_axis = ixx
    parts = _arm(
        l1=_link("l1", 1.0, com=(0.1, 0, 0), I=(0.03, 0.02, 0.01), rpy=(0, math.pi / 2, 0))
    )
    model = model_from_urdf(_write(tmp_path, "rot", *parts))
    assert model.inertias[1] == pytest.approx(0.03, rel=1e-14)


def test_end_effector_from_geometry(tmp_path):
    box = (
        '<collision><origin xyz="0.15 0 0" rpy="0 0 0"/><geometry>'
        '<box size="0.3 0.04 0.04"/></geometry></collision>'
    )
    parts = _arm(
        jt="", tip="", l2=_link("l2", 0.5, com=(0.1, 0, 0), I=(0.01, 0.01, 0.004), geom=box)
    )
    arm = import_urdf(_write(tmp_path, "geom", *parts))
    assert arm.tip is None
    assert arm.model.R[2] == pytest.approx(0.2, abs=1e-15)
    parts = _arm(jt="", tip="", l2=_link("l2", 0.5, com=(0.1, 0, 0)))
    path = _write(tmp_path, "nogeom", *parts)
    with pytest.raises(InputError, match=r"link 'l2': cannot place the end-effector"):
        import_urdf(path)


def test_ambiguous_tip_and_tip_argument(tmp_path):
    parts = _arm(j3=_joint("jt2", "l2", "tip2", xyz=(0.3, 0, 0), type="fixed"), t2=_link("tip2"))
    path = _write(tmp_path, "twotips", *parts)
    with pytest.raises(InputError, match=r"link 'l2': ambiguous end-effector"):
        import_urdf(path)
    assert import_urdf(path, tip="tip2").model.R[2] == pytest.approx(0.22)
    with pytest.raises(InputError, match=r"link 'l1': tip link"):
        import_urdf(path, tip="l1")


# ----------------------------------------------------------------------------- refusals


def _refused(path: Path, *names: str) -> str:
    with pytest.raises(InputError) as exc:
        import_urdf(path)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(str(path) + ": "), msg
    for n in names:
        assert n in msg, msg
    return msg


def test_prismatic_joint(tmp_path):
    path = _write(
        tmp_path, "prism", *_arm(j2=_joint("j2", "l1", "l2", xyz=(0.25, 0, 0), type="prismatic"))
    )
    assert "prismatic" in _refused(path, "joint 'j2'")


def test_non_parallel_axes(tmp_path):
    path = _write(
        tmp_path, "axes", *_arm(j2=_joint("j2", "l1", "l2", xyz=(0.25, 0, 0), axis=(0, 1, 0)))
    )
    assert "not parallel" in _refused(path, "joint 'j2'")
    # parallel in its own frame but tilted by the joint origin's rotation
    path = _write(
        tmp_path, "tilt", *_arm(j2=_joint("j2", "l1", "l2", xyz=(0.25, 0, 0), rpy=(0.3, 0, 0)))
    )
    assert "not parallel" in _refused(path, "joint 'j2'")


def test_com_off_the_joint_line(tmp_path):
    path = _write(tmp_path, "com", *_arm(l1=_link("l1", 1.0, com=(0.1, 0.01, 0))))
    assert "off the line" in _refused(path, "link 'l1'", "joint 'j1'", "joint 'j2'")
    # on the line but beyond the next joint
    path = _write(tmp_path, "com2", *_arm(l1=_link("l1", 1.0, com=(0.3, 0, 0))))
    assert "not between" in _refused(path, "link 'l1'")


def test_branching_tree(tmp_path):
    parts = _arm(j3=_joint("j3", "l1", "l3", xyz=(0.1, 0, 0)), l3=_link("l3", 0.2))
    msg = _refused(_write(tmp_path, "tree", *parts), "link 'l1'", "'j2'", "'j3'")
    assert "branching" in msg


def test_massless_moving_link(tmp_path):
    path = _write(tmp_path, "massless", *_arm(l1=_link("l1")))
    assert "no mass" in _refused(path, "link 'l1'")


def test_missing_file(tmp_path):
    assert "cannot read" in _refused(tmp_path / "nope.urdf")


def test_malformed_xml(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text('<robot name="bad"><link name="a"></robot>')
    assert "malformed XML" in _refused(path)


def test_bad_number_names_the_joint(tmp_path):
    path = (
        _write(tmp_path, "num", *_arm())
        .read_text()
        .replace('xyz="0.25 0.0 0.0"', 'xyz="0.25 zero 0"')
    )
    (tmp_path / "num.urdf").write_text(path)
    _refused(tmp_path / "num.urdf", "joint 'j2'", "xyz")


# ----------------------------------------------------------------------------- round trip


def test_round_trip_of_the_generated_sm_urdf(tmp_path):
    from ffplanner.model import urdf_write as urdf

    uarm = load_model("uarm-e")
    path = tmp_path / "uarm_sm.urdf"
    path.write_text(urdf.sm_urdf(uarm))
    arm = import_urdf(path, base=uarm)
    got, ref = arm.model, uarm
    assert [b.name for b in got.bodies] == [b.name for b in ref.bodies]
    for key in ("masses", "inertias", "L", "R", "joint_lower", "joint_upper", "torque_limits"):
        np.testing.assert_allclose(getattr(got, key), getattr(ref, key), rtol=1e-14, atol=1e-15)
