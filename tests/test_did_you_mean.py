"""Every unknown key of a scenario or model file: one line naming the file and the field,
the closest known name ("did you mean"), exit 2 on the command line."""

from __future__ import annotations

import pytest
import yaml

from ffplanner.cli import main
from ffplanner.errors import InputError, unknown_key
from ffplanner.model.arm import model_from_dict
from ffplanner.model.loading import builtin_model_path
from ffplanner.problem.scenario import scenario_from_dict

SCENARIO = {"model": "uarm-e", "start": {"q": [0.0, 1.2, 0.6]},
            "goal": {"end_effector": [0.3766, 0.1142], "tolerance": 0.01, "max_rate": 0.01},
            "obstacles": [{"box": {"center": [0.235, 0.367], "size": [0.087, 0.052]}}]}


def _scenario(change) -> dict:
    data = yaml.safe_load(yaml.safe_dump(SCENARIO))
    change(data)
    return data


def _rename(d: dict, old: str, new: str) -> None:
    d[new] = d.pop(old)


SCENARIO_TYPOS = [
    (lambda d: _rename(d, "obstacles", "obstacle"), "obstacle", "obstacles"),
    (lambda d: _rename(d["goal"], "tolerance", "tolerence"), "goal.tolerence", "tolerance"),
    (lambda d: _rename(d["goal"], "max_rate", "max_rates"), "goal.max_rates", "max_rate"),
    (lambda d: _rename(d["goal"], "end_effector", "end_efector"), "goal.end_efector",
     "end_effector"),
    (lambda d: d["start"].update(dqq=[0, 0, 0]), "start.dqq", "dq"),
    (lambda d: _rename(d["obstacles"][0]["box"], "center", "centre"), "centre", "center"),
    (lambda d: d["obstacles"].append({"boxx": {"center": [0, 0], "size": [1, 1]}}),
     "obstacles[1]", "box"),
    (lambda d: d.update(planner={"max_node": 10}), "max_node", "max_nodes"),
    (lambda d: d.update(planer={"max_nodes": 10}), "planer", "planner"),
]


@pytest.mark.parametrize("change,field,suggestion", SCENARIO_TYPOS)
def test_scenario_typos_name_the_file_field_and_the_key_meant(change, field, suggestion):
    from ffplanner.cli.support import planner_overrides

    with pytest.raises(InputError) as exc:
        sc = scenario_from_dict(_scenario(change), source="mine.yaml")
        planner_overrides(sc, None, {})  # the planner: block is checked at run time
    msg = str(exc.value)
    assert msg.startswith("mine.yaml: ") and field in msg and "\n" not in msg
    assert f"did you mean {suggestion!r}?" in msg


def _model() -> dict:
    return yaml.safe_load(builtin_model_path("uarm-e").read_text())


MODEL_TYPOS = [
    (lambda d: _rename(d, "bodies", "bodys"), "bodys", "bodies"),
    (lambda d: _rename(d["bodies"][1], "torque_limit", "torque_limits"), "torque_limits",
     "torque_limit"),
    (lambda d: _rename(d["bodies"][1], "inertia", "inertial"), "inertial", "inertia"),
    (lambda d: d["bodies"][2].update(shape={"widht": 0.04}), "shape", "width"),
]


@pytest.mark.parametrize("change,field,suggestion", MODEL_TYPOS)
def test_model_typos_name_the_file_body_field_and_the_key_meant(change, field, suggestion):
    data = _model()
    change(data)
    with pytest.raises(InputError) as exc:
        model_from_dict(data, source="arm.yaml")
    msg = str(exc.value)
    assert msg.startswith("arm.yaml") and field in msg and "\n" not in msg
    assert f"did you mean {suggestion!r}?" in msg


def test_a_joint_key_on_the_base_says_the_base_has_no_joint():
    data = _model()
    data["bodies"][0]["joint_limit"] = [0, 1]
    with pytest.raises(InputError, match=r"arm.yaml: body 'base': joint_limit: not a key of "
                       "the base: the base has no joint"):
        model_from_dict(data, source="arm.yaml")


def test_a_key_like_no_other_lists_the_known_ones():
    msg = str(unknown_key("zzz", ["box", "polygon"], source="f.yaml", field="obstacles[0]"))
    assert msg == "f.yaml: obstacles[0]: unknown key (known: box, polygon)"


def test_the_command_line_exits_2_with_the_one_line(tmp_path, capsys):
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(_scenario(lambda d: _rename(d, "obstacles", "obstacle"))))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"ffplanner: error: {path}: obstacle: unknown key; did you mean "
                   "'obstacles'?"]
    model = tmp_path / "arm.yaml"
    data = _model()
    _rename(data["bodies"][1], "torque_limit", "torque_limt")
    model.write_text(yaml.safe_dump(data))
    assert main(["dem", str(model)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "torque_limt: unknown key; did you mean 'torque_limit'?" in err[0]
