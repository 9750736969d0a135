"""ffplanner.plans.rollout: plan files read once, re-simulated once, by one function."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ffplanner.plans.controls as controls_mod
import ffplanner.plans.plan as plan_mod
from ffplanner.cli import main
from ffplanner.core.integrators import BatchPropagator
from ffplanner.errors import InputError
from ffplanner.plans.plan import Plan, as_rollout
from ffplanner.plans.rollout import Rollout, rollout
from ffplanner.problem.scenario import load_scenario
from ffplanner.viz.files import save_figures

SC = load_scenario("paper_task")


def chained(x0, taus, steps, dt, method):
    """The reference: one propagate call per control, start prepended."""
    prop = BatchPropagator(SC.dem, dt=dt, method=method)
    out, x = [np.asarray(x0)[None]], np.asarray(x0)
    for tau, k in zip(taus, steps):
        if k:
            seg = prop.propagate(x, np.asarray(tau)[None], int(k))[0]
            out.append(seg)
            x = seg[-1]
    return np.concatenate(out)


@pytest.mark.parametrize("method", ["rk4", "euler"])
def test_rollout_is_the_chained_propagation(method):
    taus = np.array([[0.02, -0.01], [0.0, 0.0], [-0.03, 0.02]])
    steps = np.array([40, 0, 25])
    X = rollout(SC.dem, SC.start_state, taus, steps, 0.005, method)
    assert X.shape == (66, 6)
    np.testing.assert_array_equal(X, chained(SC.start_state, taus, steps, 0.005, method))
    assert rollout(SC.dem, SC.start_state, np.zeros((0, 2)), [], 0.005, method).shape == (1, 6)


@given(st.lists(st.tuples(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05),
                          st.integers(0, 30)), min_size=1, max_size=5),
       st.integers(1, 9))
def test_rollout_does_not_depend_on_how_it_is_chunked(controls, chunk):
    """Splitting a control into pieces changes nothing (the steps are Markov, bitwise)."""
    taus = np.array([[a, b] for a, b, _ in controls])
    steps = np.array([k for _, _, k in controls])
    whole = rollout(SC.dem, SC.start_state, taus, steps, 0.005, "rk4")
    old = controls_mod.CHUNK
    controls_mod.CHUNK = chunk
    try:
        pieces = rollout(SC.dem, SC.start_state, taus, steps, 0.005, "rk4")
    finally:
        controls_mod.CHUNK = old
    np.testing.assert_array_equal(whole, pieces)


def test_read_plan_takes_a_path_a_dict_or_a_result(plan_file):
    from test_viewer import hand_plan

    result = hand_plan()
    a, b, c = Plan.coerce(plan_file), Plan.coerce(json.loads(plan_file.read_text())), \
        Plan.coerce(result)
    for pf in (a, b, c):
        assert isinstance(pf, Plan)
        np.testing.assert_array_equal(pf.steps, [2000, 2000, 1000, 1000])
        np.testing.assert_array_equal(pf.taus[0], [-0.010, -0.002])
        assert (pf.seed, pf.status, pf.integrator, pf.dt) == (0, "solved", "rk4", 0.001)
        assert pf.states.shape == (4, 6) and set(pf.trees) == {"forward", "backward"}
        assert pf.duration == pytest.approx(6.0)
    assert a.source == str(plan_file) and c.source == "<plan>"
    # numpy arrays where the JSON has lists are fine (a Plan's to_dict() in memory)
    d = result.to_dict()
    d["start_state"] = np.asarray(d["start_state"])
    d["trees"] = {k: np.asarray(v) for k, v in d["trees"].items()}
    np.testing.assert_array_equal(Plan.coerce(d).start_state, a.start_state)


def test_plan_view_forwards_the_plan_and_holds_the_torques(view):
    assert isinstance(view, Rollout) and as_rollout(view) is view
    assert Plan.coerce(view) is view.plan
    assert (view.seed, view.status, view.scenario.name) == (0, "solved", "paper_task")
    tau = view.step_torques()
    assert tau.shape == (len(view.times) - 1, 2)
    np.testing.assert_array_equal(tau[0], [-0.010, -0.002])
    np.testing.assert_array_equal(tau[1999], [-0.010, -0.002])
    np.testing.assert_array_equal(tau[2000], [0.010, 0.002])
    np.testing.assert_array_equal(tau[-1], [0.0, -0.006])
    with pytest.raises(AttributeError):
        _ = view.no_such_field


def test_planner_states_far_from_the_resimulation_are_logged(plan_file, caplog):
    d = json.loads(plan_file.read_text())
    d["states"][1][0] += 0.1
    with caplog.at_level("WARNING", logger="ffplanner.plans.plan"):
        as_rollout(d)
    assert "differ from the planner's by 0.1" in caplog.text


def test_diverging_controls_are_bad_input(plan_file):
    d = json.loads(plan_file.read_text())
    d["controls"] = [{"tau": [1e200, 0.0], "steps": 50}]
    with pytest.raises(InputError, match="controls: the controls' re-simulation diverges"):
        as_rollout(d)


def _count_rollouts(monkeypatch) -> list:
    calls = []
    real = plan_mod.rollout

    def counting(*a, **k):
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(plan_mod, "rollout", counting)
    return calls


def test_ffplanner_plot_resimulates_once(plan_file, tmp_path, monkeypatch, capsys):
    calls = _count_rollouts(monkeypatch)
    assert main(["plot", str(plan_file), "--out", str(tmp_path / "figs")]) == 1  # INVALID
    assert len(calls) == 1
    assert len(capsys.readouterr().out.splitlines()) == 3  # three figures
    calls.clear()
    save_figures(plan_file, tmp_path / "again")
    assert len(calls) == 1
