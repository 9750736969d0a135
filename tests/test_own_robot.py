"""One's own robot from a URDF: example-robot-data's arms as shipped, their import options on
the command line or beside the URDF, ``ffplanner model export``, and Table 1 scaled to the
robot (the double pendulum planned at rest within the default budget)."""

from __future__ import annotations

import logging
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from ffplanner.cli import main
from ffplanner.errors import InputError
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model
from ffplanner.model.urdf_read import URDF_TOL, model_from_urdf
from ffplanner.planners.rrt.inputs import REFERENCE_AGILITY, agility, input_scale


def robots() -> Path:
    import example_robot_data

    return Path(example_robot_data.getModelPath("double_pendulum_description/urdf"))


PENDULUM = robots() / "double_pendulum_description/urdf/double_pendulum.urdf"
SIMPLE = robots() / "double_pendulum_description/urdf/double_pendulum_simple.urdf"
TWODOFS = robots() / "asr_twodof_description/urdf/TwoDofs.urdf"
FLAGS = ["--default-joint-limits", "-2.5", "2.5", "--default-torque-limit", "0.05"]


def test_the_docs_name_where_example_robot_data_puts_its_files():
    text = (Path(__file__).resolve().parents[1] / "docs" / "model-format.md").read_text()
    assert "example_robot_data.getModelPath" in text and PENDULUM.is_file()


def test_shipped_urdfs_load_from_the_command_line(capsys):
    for path in (PENDULUM, SIMPLE, PENDULUM.with_name("double_pendulum_continuous.urdf")):
        assert main(["dem", str(path), *FLAGS]) == 0, path
        assert "link2" in capsys.readouterr().out
    assert main(["dem", str(TWODOFS)]) == 0  # its own limits and efforts


def test_without_limits_one_line_says_how_to_give_them(capsys):
    assert main(["dem", str(PENDULUM)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "joint 'joint1'" in err[0]
    assert "--default-joint-limits" in err[0] and "double_pendulum.urdf.yaml" in err[0]


def test_the_tolerance_accepts_rounding_and_refuses_a_real_offset(caplog):
    with caplog.at_level(logging.INFO, logger="ffplanner.model.urdf_read"):
        model_from_urdf(PENDULUM, default_joint_limits=(-2.5, 2.5), default_torque_limit=0.1)
    assert "2.17e-06 m off the joint line" in caplog.text and "projected" in caplog.text
    assert URDF_TOL == 1e-4
    with pytest.raises(InputError, match="CoM is off the line"):  # 2.2e-5 > a strict 1e-6
        model_from_urdf(PENDULUM, default_joint_limits=(-2.5, 2.5), default_torque_limit=0.1,
                        tol=1e-6)


def test_a_yaml_beside_the_urdf_gives_the_options(tmp_path, capsys):
    urdf = tmp_path / "arm.urdf"
    shutil.copy(SIMPLE, urdf)
    side = tmp_path / "arm.urdf.yaml"
    side.write_text("default_joint_limits: [-2.0, 2.0]\ndefault_torque_limit: 0.05\n")
    model = load_model(urdf)
    np.testing.assert_allclose(model.joint_lower, [-2.0, -2.0])
    np.testing.assert_allclose(model.torque_limits, [0.05, 0.05])
    # the command line's flags win over the file
    assert main(["model", "export", str(urdf), "--out", str(tmp_path / "a.yaml"),
                 "--default-torque-limit", "0.2"]) == 0
    assert yaml.safe_load((tmp_path / "a.yaml").read_text())["bodies"][1]["torque_limit"] == 0.2
    side.write_text("default_torque_limt: 0.05\n")
    assert main(["dem", str(urdf)]) == 2
    err = capsys.readouterr().err
    assert f"{side}: default_torque_limt: unknown key; did you mean 'default_torque_limit'?" \
        in err


def test_model_export_writes_a_model_file_that_loads_the_same(tmp_path, capsys):
    out = tmp_path / "pendulum.yaml"
    assert main(["model", "export", str(PENDULUM), "--out", str(out), *FLAGS]) == 0
    exported = load_model(out)
    direct = model_from_urdf(PENDULUM, default_joint_limits=(-2.5, 2.5),
                             default_torque_limit=0.05)
    assert exported.to_dict()["bodies"] == direct.to_dict()["bodies"]
    assert main(["model", "export", str(PENDULUM), "--out", str(out), *FLAGS]) == 2  # kept
    assert "exists" in capsys.readouterr().err


def test_input_scale_is_one_for_the_uarm_e_and_scales_with_the_torque_limits():
    for name in ("uarm-e", "uarm-e-3dof", "uarm-e-4dof"):  # their plans are unchanged
        m = load_model(name)
        assert input_scale(compute_dem(m), m.torque_limits) == 1.0
    m = model_from_urdf(PENDULUM, default_joint_limits=(-2.5, 2.5), default_torque_limit=0.05)
    dem = compute_dem(m)
    a = agility(dem, m.torque_limits)
    assert 2.0 < a / REFERENCE_AGILITY < 3.0  # light links: more agile than the UARM-E
    # a law: agility is linear in the limits; the scaled table is at most the reference's
    for c in (0.1, 1.0, 10.0, 1000.0):
        assert agility(dem, c * m.torque_limits) == pytest.approx(c * a, rel=1e-12)
        s = input_scale(dem, c * m.torque_limits)
        assert s * c * a == pytest.approx(min(c * a, REFERENCE_AGILITY), rel=1e-12)


def test_the_double_pendulum_plans_at_rest_within_the_default_budget(tmp_path, capsys):
    sc = tmp_path / "pendulum_task.yaml"
    sc.write_text(
        f"model: {{urdf: {PENDULUM}, default_joint_limits: [-2.5, 2.5], "
        "default_torque_limit: 0.05}\n"
        "start: {q: [0.0, 0.3, 0.6]}\n"
        "goal: {end_effector: [0.376, -0.128], tolerance: 0.01, max_rate: 0.01}\n"
        "obstacles:\n  - box: {center: [0.45, 0.05], size: [0.05, 0.05], angle: 0.0}\n")
    assert main(["check", str(sc)]) == 0
    out = tmp_path / "plan.json"
    assert main(["plan", str(sc), "--out", str(out), "-q"]) == 0  # default 25,000 nodes
    line = capsys.readouterr().out.splitlines()[-1]
    assert line.startswith("solved") and "DOP853 check passed" in line
    # a reader of the plan file needs no URDF options: the model is in the file
    assert main(["export", str(out), "--csv", str(tmp_path / "plan.csv")]) == 0
