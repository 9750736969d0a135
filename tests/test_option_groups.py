"""Planner options in groups (planner/options.py): every option in one group, one default
each, groups accepted in scenario files, --set and Python, the generated reference."""

from __future__ import annotations

import dataclasses

import pytest

from ffplanner import cli
from ffplanner.errors import InputError
from ffplanner.planners.rrt import plan
from ffplanner.planners.rrt.metric import Metric, make_metric
from ffplanner.problem.options import (
    DEFAULTS,
    GROUPS,
    PlannerOptions,
    ResetOptions,
    group_class,
)
from ffplanner.problem.scenario import fly_through, load_scenario, scenario_from_dict


def test_every_option_is_in_exactly_one_group_in_field_order():
    fields = [f.name for f in dataclasses.fields(PlannerOptions)]
    grouped = [n for _, names in GROUPS.values() for n in names]
    assert grouped == fields  # each once, in the order of the dataclass
    assert {"search", "inputs", "reset", "connection", "metric"} <= set(GROUPS)


def _documented_defaults() -> dict[str, object]:
    """The defaults users read: docs/options.md's tables (a committed file, regenerated
    only on purpose), parsed back to values."""
    import ast
    import math
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "options.md").read_text()
    out: dict[str, object] = {}
    for name, value in re.findall(r"^\| `(\w+)` \| [^|]+ \| `([^`]*)` \|", text, flags=re.M):
        out[name] = {"inf": math.inf, "None": None, "True": True, "False": False}.get(
            value, None) if value in ("inf", "None", "True", "False") else ast.literal_eval(value)
    return out


@pytest.mark.parametrize("group", list(GROUPS))
def test_group_classes_default_to_the_documented_defaults(group):
    """Each group's defaults are the ones docs/options.md states (a default changed in
    the code but not in the docs, or a group that keeps a stale copy, fails here)."""
    documented = _documented_defaults()
    inst = group_class(group)()
    for name in GROUPS[group][1]:
        assert name in documented, name
        assert getattr(inst, name) == documented[name], name
    assert DEFAULTS.group(group) == inst
    changed = dataclasses.replace(DEFAULTS, **{GROUPS[group][1][0]: None}).group(group)
    assert changed != inst  # a group reads the options it is built from
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(inst, GROUPS[group][1][0], None)


def test_other_parts_default_to_the_options_defaults(paper_dem):
    m = Metric("default", paper_dem)
    assert (m.velocity_weight, m.attitude_weight) == (DEFAULTS.velocity_weight,
                                                        DEFAULTS.attitude_weight)
    assert make_metric("default", paper_dem) == m


@pytest.fixture(scope="module")
def paper_dem():
    return load_scenario("paper_task").dem


def test_groups_and_flat_names_give_the_same_options():
    flat = PlannerOptions.from_dict({"reset_patience": 0, "k": 7})
    nested = PlannerOptions.from_dict({"reset": {"reset_patience": 0}, "inputs": {"k": 7}})
    built = PlannerOptions.from_groups(ResetOptions(reset_patience=0), k=7)
    assert flat == nested == built
    assert nested.group("reset").reset_patience == 0


@pytest.mark.parametrize("data, field", [
    ({"reset": {"k": 7}}, "reset.k"),  # an option of another group
    ({"reset": {"reset_patience": 0}, "reset_patience": 1}, "reset_patience"),  # twice
    ({"reset": {"reset_patience": -1}}, "reset_patience"),  # validated as any option
])
def test_bad_group_blocks_name_the_field(data, field):
    with pytest.raises(InputError) as exc:
        PlannerOptions.from_dict(data, source="s.yaml: planner")
    assert exc.value.field == field


def test_a_scenario_block_may_use_groups():
    base = load_scenario("paper_task").to_dict()
    base["planner"] = {"reset": {"reset_patience": 0}, "search": {"goal_dive": 3}}
    sc = scenario_from_dict(base, source="grouped.yaml")
    assert sc.planner == {"reset_patience": 0, "goal_dive": 3}
    bad = {**base, "planner": {"reset": {"k": 3}}}
    with pytest.raises(InputError, match="unknown option of the reset group"):
        scenario_from_dict(bad, source="grouped.yaml")


def test_an_explicit_option_beats_the_scenario_block_even_at_its_default():
    """plan(options={...}) overrides the scenario's planner: block key by key, also with
    a value equal to the default (the scenario's goal_dive 3 does not come back)."""
    sc = fly_through(load_scenario("paper_task"))
    sc = dataclasses.replace(sc, planner={**sc.planner, "goal_dive": 3})
    r = plan(sc, seed=1, options={"goal_dive": DEFAULTS.goal_dive, "max_nodes": 50})
    assert r.options["goal_dive"] == DEFAULTS.goal_dive


def test_set_takes_a_group_path(tmp_path):
    out = tmp_path / "p.json"
    assert cli.main(["plan", "paper_task", "-q", "--seed", "1", "--max-nodes", "40",
                     "--set", "reset.reset_patience=7", "--out", str(out)]) in (0, 1)
    import json

    assert json.loads(out.read_text())["options"]["reset_patience"] == 7
