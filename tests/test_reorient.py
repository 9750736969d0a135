"""Reorientation: loops turn the base by the predicted angle and bring the joints back;
goals that need the base turned are planned and verified."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from reorient_cases import BOX

from ffplanner.planners.rrt import PlannerOptions, default_parts, plan
from ffplanner.planners.rrt.arrive import ArrivalSteer
from ffplanner.planners.rrt.loop_chain import chain_options
from ffplanner.planners.rrt.reorient import LoopSpec, ReorientSteer, direct_swing
from ffplanner.problem.scenario import load_scenario, scenario_from_dict
from ffplanner.viz.workspace import attitude_range, workspace_maps

#: a free-space rest goal from a rest start that no direct swing reaches within the
#: joint limits (task 2 of benchmarks/bench_reorient.py --targets free)
FREE = {"model": "uarm-e", "obstacles": [],
        "start": {"q": [-0.7488227396623852, -0.7140533116452652, 1.2380615853409553]},
        "goal": {"end_effector": [0.1549236102706263, -0.4441770580742442],
                 "tolerance": 0.01, "max_rate": 0.01}}


def _steer(sc):
    opts = PlannerOptions()
    parts = default_parts(sc, opts)
    arrival = ArrivalSteer(sc, parts.validity, opts, opts.max_speed,
                           propagator=copy.copy(parts.propagator))
    return ReorientSteer(arrival), parts


@pytest.mark.parametrize("turns, radius, direction", [(1, 0.6, 1.0), (2, 0.9, -1.0)])
def test_loops_return_the_joints_and_turn_the_base_as_predicted(turns, radius, direction):
    """Loops executed through the dynamics (computed-torque tracking, zero-order hold):
    the joints end where they started, at rest, the base turned by turns x the loop's
    path integral of the connection."""
    sc = scenario_from_dict(FREE)
    reo, _ = _steer(sc)
    x0 = sc.start_state
    a0 = x0[1:3]
    u, v = np.array([1.0, 0.0]), np.array([0.0, direction])
    from ffplanner.core.curvature import circle_loop, loop_rotation

    rho = loop_rotation(sc.dem, circle_loop(a0, u, v, radius, np.linspace(0, 2 * np.pi, 2001)))
    spec = LoopSpec(base=a0, u=u, v=v, radius=radius, turns=turns, rotation=rho)
    segs = reo.segments(x0, spec)
    assert all(reo._time(s) for s in segs)
    _, traj, x = reo.execute(x0, segs)
    np.testing.assert_allclose(x[1:3], a0, atol=5e-3)
    assert np.abs(x[3:]).max() < 0.02
    assert abs(rho) > 0.005
    assert abs((x[0] - x0[0]) - turns * rho) < 1e-3 + 0.01 * turns * abs(rho)


def test_free_space_goal_beyond_a_direct_swing_is_planned_by_reorienting():
    """No valid direct swing from the start reaches the goal (every path shape that
    meets it collides with the arm itself); the planner reorients and the plan passes
    the verification (re-simulation, DOP853, certificate)."""
    sc = scenario_from_dict(FREE)
    reo, _ = _steer(sc)
    assert direct_swing(reo.arrival, sc.start_state) == "collides"
    r = plan(sc, seed=0, options={"cpu_limit": 30, "reorient_start": "now"})
    assert r.solved, r.message
    assert r.stats["reorient_successes"] == 1 and r.stats["reorient_turns"] >= 1
    assert r.checks["continuous"]["ok"] and r.checks["certified_clearance_m"] > 0


def test_reorient_off_keeps_the_search_alone():
    """With reorient false no reorientation is tried."""
    sc = scenario_from_dict(FREE)
    r = plan(sc, seed=0, options={"reorient": False, "max_nodes": 200})
    assert r.stats["reorient_attempts"] == 0


def test_workspace_maps_of_uarm_e():
    """UARM-E's joint limits leave a gap behind the base at every radius: no
    path-independent workspace; the paper goal is reached from a band of attitudes that
    holds the attitude its direct swing gives (1.55 rad)."""
    sc = load_scenario("paper_task")
    maps = workspace_maps(sc, grid=101)
    assert maps.reachable.any() and not maps.path_independent.any()
    th = attitude_range(maps, sc.goal.end_effector)
    assert 0 < th.size < maps.angles.size
    assert np.min(np.abs(th - 1.55)) < 0.1
    assert np.min(np.abs(th - (-2.5))) > 0.5
    # the curvature changes sign over the joint plane (loops turn either way)
    assert maps.F.max() > 0.1 and maps.F.min() < -0.1


def test_loops_both_ways_round_predict_the_goal_attitude():
    """choose_loop offers loops both ways round: each one's predicted final attitude
    (stop-free start, line to the loop, turns x rotation, line to the goal joints) equals
    the root's attitude up to whole turns, and both senses of net rotation occur (the
    long way sweeps the arm past the other side)."""
    sc = scenario_from_dict(FREE)
    reo, _ = _steer(sc)
    x0 = sc.start_state
    a_s, theta_s = x0[1:3], float(x0[0])
    root = np.array([theta_s + 2.0, 0.8, -1.1])
    specs = reo.choose_loop(theta_s, a_s, root)
    assert specs
    totals = []
    for s in specs:
        pred = (theta_s + reo._line_rotation(a_s, s.base) + s.turns * s.rotation
                + reo._line_rotation(s.base, root[1:]))
        k = (pred - root[0]) / (2 * np.pi)
        assert abs(k - round(k)) < 1e-3
        totals.append(pred - theta_s)
    assert min(totals) < 0 < max(totals)


def test_hot_loops_include_compact_ones():
    """Besides the fastest loops, hot_loops keeps loops whose arm stays closer to the CoM
    (what sweeps past obstacles near the base as it turns)."""
    from ffplanner.core.curvature import circle_loop
    from ffplanner.core.kinematics import dem_joint_positions

    sc = scenario_from_dict(FREE)
    reo, _ = _steer(sc)
    phi = np.linspace(0, 2 * np.pi, 65)

    def reach(c, u, v, r):
        L = circle_loop(c + r * u, u, v, r, phi)
        P = dem_joint_positions(sc.dem, np.column_stack([np.zeros(len(L)), L]))
        return float(np.linalg.norm(P, axis=-1).max())

    hot = reo.hot_loops()
    by_radius = {}
    for h in hot:  # per radius: the fastest first, then the compact ones
        by_radius.setdefault(h[3], []).append(reach(*h))
    assert len(by_radius) >= 5
    gains = [rs[0] - min(rs[1:]) for rs in by_radius.values() if len(rs) >= 2]
    assert gains and max(gains) > 0.02  # m: a compact loop keeps the arm nearer the CoM


def test_reorient_figure_script_small(tmp_path):
    """benchmarks/reorient_figure.py (which made docs/reorient.png) on a coarse map: the
    paper task asking for -1.0 rad is planned by reorienting, and the figure is written;
    the committed figure exists and docs/workspace.md shows it."""
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    spec = importlib.util.spec_from_file_location("reorient_figure",
                                                  root / "benchmarks" / "reorient_figure.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "r.png"
    assert mod.main(["--grid", "31", "--out", str(out)]) == 0
    assert out.stat().st_size > 10000
    assert (root / "docs" / "reorient.png").stat().st_size > 10000
    assert "](reorient.png)" in (root / "docs" / "workspace.md").read_text()




def _planner(sc):
    from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT

    # clearance 0: the chain this test knows was found without the default 1 cm margin
    # (with it, no chain from the start is valid next to this box)
    return KinodynamicRRT(sc, PlannerOptions(clearance=0.0), np.random.default_rng(0))


def test_chain_of_loops_clears_the_box_and_predicts_the_goal_attitude():
    """No single loop from the start is valid next to the box; a chain of several loops
    is: every pose of its motion (and the line on to the goal joints) is valid with the
    base attitude it has there, and its predicted attitude at the goal joints is the
    root's, up to whole turns."""
    from ffplanner.core.momentum import attitude_along

    sc = scenario_from_dict(BOX)
    pl = _planner(sc)
    reo, roots, x0 = pl.reorient, pl.goal_states(), sc.start_state
    single = [s for r in roots for s in reo.choose_loop(
        float(x0[0]), x0[1:3], r[:3],
        lambda s, g: reo.poses_valid(float(x0[0]), reo.segments(x0, s), g))]
    assert single == []
    chains = chain_options(reo, x0, float(x0[0]), x0[1:3], roots)
    assert chains
    for links, a_goal in chains:
        assert len(links) >= 2 and all(s.turns >= 1 for s in links)
        segs = reo.segments(x0, links, a_goal)
        assert reo.poses_valid(float(x0[0]), segs)
        A = np.concatenate([seg.eval(np.linspace(0, 1, 4 * seg.samples()))[0] for seg in segs])
        np.testing.assert_allclose(A[-1], a_goal, atol=1e-12)
        th = attitude_along(sc.dem, float(x0[0]), A)[-1]
        root = next(r for r in roots if np.allclose(r[1:3], a_goal))
        k = (th - root[0]) / (2 * np.pi)
        assert abs(k - round(k)) * 2 * np.pi < 5e-3  # rad: the sizing and quadrature


@pytest.mark.slow
def test_goal_behind_a_box_is_planned_with_a_chain():
    """The whole search on BOX: solved and verified, by a reorientation of several links."""
    r = plan(scenario_from_dict(BOX), seed=0, options={"cpu_limit": 60, "clearance": 0.0,
                                                           "reorient_start": "now"})
    assert r.solved, r.message
    assert r.stats["reorient_successes"] == 1 and r.stats["reorient_links"] >= 2
    assert r.checks["continuous"]["ok"] and r.checks["certified_clearance_m"] > 0
