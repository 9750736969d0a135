"""``ffplanner export --csv``: the torque and state time series of a plan."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ffplanner.cli import main
from ffplanner.plans.rollout import rollout
from ffplanner.viz.export import csv_columns, write_csv

HEADER = ("t [s],theta_1 [rad],theta_2 [rad],theta_3 [rad],dtheta_1 [rad/s],"
          "dtheta_2 [rad/s],dtheta_3 [rad/s],tau_2 [N m],tau_3 [N m]")


@pytest.fixture(scope="module")
def table(plan_file, tmp_path_factory):
    out = write_csv(plan_file, tmp_path_factory.mktemp("csv") / "plan.csv")
    lines = out.read_text().splitlines()
    return lines[0], np.loadtxt(out, delimiter=",", skiprows=1)


def test_csv_header_names_every_column_with_its_unit(table):
    header, _ = table
    assert header == HEADER == ",".join(csv_columns(3))


def test_csv_rows_are_every_integration_step_read_back_exactly(table, view):
    _, data = table
    assert data.shape == (len(view.times), 9) == (6001, 9)
    np.testing.assert_array_equal(data[:, 0], view.times)
    np.testing.assert_array_equal(data[:, 1:7], view.states)  # 17 digits: exact
    np.testing.assert_allclose(np.diff(data[:, 0]), 0.001, rtol=1e-9)


def test_csv_torques_are_the_controls_held_over_each_step(table, plan_file):
    _, data = table
    controls = json.loads(plan_file.read_text())["controls"]
    row = 0
    for c in controls:
        np.testing.assert_array_equal(data[row:row + c["steps"], 7:], np.tile(c["tau"],
                                                                              (c["steps"], 1)))
        row += c["steps"]
    assert row == len(data) - 1
    np.testing.assert_array_equal(data[-1, 7:], [0.0, 0.0])  # the controls are over


def test_csv_replays_itself(table, view):
    """Integrating each row's torque for one step from its state gives the next row."""
    _, data = table
    X = data[:, 1:7]
    replay = rollout(view.dem, X[0], data[:-1, 7:], np.ones(len(X) - 1, dtype=int), view.dt,
                     view.integrator)
    np.testing.assert_array_equal(replay, X)


def test_cli_export_writes_the_csv(plan_file, tmp_path, capsys):
    out = tmp_path / "series.csv"
    # the hand plan says solved and misses the goal: refused unless --force
    assert main(["export", str(plan_file), "--csv", str(out)]) == 1 and not out.exists()
    assert main(["export", str(plan_file), "--csv", str(out), "--force"]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    assert out.read_text().splitlines()[0] == HEADER


@pytest.mark.parametrize("case", ["bad plan", "missing folder", "a directory"])
def test_cli_export_bad_input_writes_nothing(plan_file, tmp_path, capsys, case):
    plan, out = str(plan_file), tmp_path / "series.csv"
    if case == "bad plan":
        bad = tmp_path / "bad.json"
        bad.write_text(json.dumps({**json.loads(plan_file.read_text()), "dt": -1}))
        plan = str(bad)
    elif case == "missing folder":
        out = tmp_path / "nowhere" / "series.csv"
    else:
        out = tmp_path
    assert main(["export", plan, "--csv", str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("ffplanner: error:")
    assert ("bad.json: dt" in err[0]) if case == "bad plan" else ("--csv" in err[0])
    assert not (tmp_path / "series.csv").exists()


def test_cli_export_needs_csv(plan_file):
    with pytest.raises(SystemExit) as exc:
        main(["export", str(plan_file)])
    assert exc.value.code == 2
