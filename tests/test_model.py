"""The model-file loader: UARM-E numbers and one-line errors for every bad field."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from ffplanner.errors import InputError
from ffplanner.model.loading import load_model, models_dir

UARM = models_dir() / "uarm_e.yaml"


def test_uarm_e_table2(uarm):
    assert uarm.name == "uarm-e"
    assert [b.name for b in uarm.bodies] == ["base", "link2", "link3"]
    np.testing.assert_array_equal(uarm.masses, [4.780, 1.380, 1.011])
    np.testing.assert_array_equal(uarm.inertias, [0.0404, 0.0182, 0.0115])
    np.testing.assert_array_equal(uarm.L, [0.0, 0.144, 0.103])
    np.testing.assert_array_equal(uarm.R, [0.150, 0.111, 0.112])
    np.testing.assert_array_equal(uarm.joint_lower, [-2.5, -2.5])
    np.testing.assert_array_equal(uarm.torque_limits, [0.1, 0.1])
    # base box 0.30 x 0.30 centred on its CoM; links 0.04 wide from joint to joint
    assert np.ptp(uarm.bodies[0].shape, axis=0) == pytest.approx([0.30, 0.30])
    link = uarm.bodies[1].shape
    assert link[:, 0].min() == 0.0 and link[:, 0].max() == pytest.approx(0.255)
    assert np.ptp(link[:, 1]) == pytest.approx(0.04)


def test_builtin_name_and_path_agree():
    a, b = load_model("uarm-e"), load_model(UARM)
    np.testing.assert_array_equal(a.masses, b.masses)


def _base_doc():
    return yaml.safe_load(UARM.read_text())


def _write(tmp_path: Path, doc) -> Path:
    p = tmp_path / "arm.yaml"
    p.write_text(doc if isinstance(doc, str) else yaml.safe_dump(doc))
    return p


BAD = [
    # (mutation, expected words in the message)
    (lambda d: d["bodies"][1].__setitem__("mass", -1.0), ["link2", "mass", "> 0"]),
    (lambda d: d["bodies"][1].__setitem__("mass", 0), ["link2", "mass"]),
    (lambda d: d["bodies"][2].__setitem__("inertia", 0.0), ["link3", "inertia"]),
    (lambda d: d["bodies"][1].__setitem__("L", -0.1), ["link2", "L", ">= 0"]),
    (lambda d: d["bodies"][1].__setitem__("R", -0.1), ["link2", "R"]),
    (lambda d: d["bodies"][1].update(L=0.0, R=0.0), ["link2", "L + R"]),
    (lambda d: d["bodies"][1].__setitem__("mass", float("nan")), ["link2", "mass", "finite"]),
    (lambda d: d["bodies"][1].__setitem__("mass", "heavy"), ["link2", "mass", "number"]),
    (lambda d: d["bodies"][1].__setitem__("colour", "red"), ["link2", "colour", "unknown"]),
    (lambda d: d["bodies"][0].__setitem__("joint_limits", [-1, 1]), ["base", "joint_limits"]),
    (lambda d: d["bodies"][1].pop("torque_limit"), ["link2", "torque_limit", "missing"]),
    (lambda d: d["bodies"][2].pop("mass"), ["link3", "mass", "missing"]),
    (lambda d: d["bodies"][1].__setitem__("joint_limits", [1, -1]), ["link2", "joint_limits"]),
    (lambda d: d["bodies"][1].__setitem__("torque_limit", -0.1), ["link2", "torque_limit"]),
    (lambda d: d["bodies"][0].__setitem__("L", 0.1), ["base", "L"]),
    (lambda d: d["bodies"][0].__setitem__("shape", {"box": [0.3, 0.0]}), ["base", "shape.box"]),
    (lambda d: d["bodies"][0].__setitem__("shape", {"sphere": 1}), ["base", "shape"]),
    (
        lambda d: d["bodies"][0].__setitem__(
            "shape", {"polygon": [[0, 0], [1, 0], [0.2, 0.2], [0, 1]]}
        ),
        ["base", "not convex"],
    ),
    (
        lambda d: d["bodies"][0].__setitem__("shape", {"polygon": [[0, 0], [0, 1], [1, 0]]}),
        ["base", "clockwise"],
    ),
    (
        lambda d: d["bodies"][0].__setitem__("shape", {"polygon": [[0, 0], [1, 1], [2, 2]]}),
        ["base", "zero area"],
    ),
    (
        lambda d: d["bodies"][0].__setitem__(
            "shape", {"polygon": [[0, 0], [1, 0], [float("nan"), 1]]}
        ),
        ["base", "shape.polygon"],
    ),
    (lambda d: d.__setitem__("bodies", d["bodies"][:1]), ["bodies"]),
    (lambda d: d.__setitem__("gravity", 9.81), ["gravity", "unknown"]),
    (lambda d: d["bodies"][2].__setitem__("name", "link2"), ["link2", "twice"]),
]


@pytest.mark.parametrize("mutate, words", BAD)
def test_bad_fields_one_line(tmp_path, mutate, words):
    doc = _base_doc()
    mutate(doc)
    path = _write(tmp_path, doc)
    with pytest.raises(InputError) as err:
        load_model(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert str(path) in msg
    for w in words:
        assert w in msg, msg


def test_star_polygon_refused(tmp_path):
    # a self-intersecting pentagram has all-left turns but winds twice
    ang = np.deg2rad(90 + 144 * np.arange(5))
    star = np.c_[np.cos(ang), np.sin(ang)].tolist()
    doc = _base_doc()
    doc["bodies"][0]["shape"] = {"polygon": star}
    with pytest.raises(InputError, match="not simple"):
        load_model(_write(tmp_path, doc))


def test_malformed_yaml(tmp_path):
    path = _write(tmp_path, "bodies: [ {name: base, mass: 1\n")
    with pytest.raises(InputError) as err:
        load_model(path)
    assert "malformed YAML" in str(err.value) and str(path) in str(err.value)


def test_cli_bad_model_exit_2(tmp_path):
    doc = _base_doc()
    doc["bodies"][1]["mass"] = -2.0
    path = _write(tmp_path, doc)
    r = subprocess.run([sys.executable, "-m", "ffplanner.cli", "dem", str(path)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "link2" in lines[0] and "mass" in lines[0]
    assert "Traceback" not in r.stderr
