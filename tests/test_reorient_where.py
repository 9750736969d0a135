"""Where the loops go and when the search reorients among obstacles (issue 20): forward
nodes reorient after the start's (deferred or not), the loops' goal configurations are
ranked by a clear turn of the base, turning stations are clear by construction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from reorient_cases import BOX  # the start has no direct swing onto the goal

from ffplanner.core.angles import wrap_angle
from ffplanner.core.momentum import attitude_along
from ffplanner.planners.rrt import PlannerOptions
from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
from ffplanner.planners.rrt.loop_roots import rank_roots, root_pool, sweep_clear
from ffplanner.planners.rrt.loop_stations import turning_stations
from ffplanner.problem.scenario import load_scenario, scenario_from_dict


def _search(sc, **opts) -> KinodynamicRRT:
    pl = KinodynamicRRT(sc, PlannerOptions(**opts), np.random.default_rng(0))
    pl.goal_roots = pl.goal_states()
    return pl


def _gating(sc, **opts):
    """The reorientations the search asks for: (node count, from a node?) per call of
    try_reorient while reorient_node is called every 100 nodes up to 4000."""
    pl = _search(sc, **opts)
    calls = []

    def record(fwd, k=0):
        calls.append((pl.stats["nodes"], fwd is not None))
        if fwd is not None:  # the real method's spacing
            if pl.stats["nodes"] - pl.reorient_last < pl.opts.reorient_every:
                return None
            pl.reorient_last = pl.stats["nodes"]
        return None

    pl.try_reorient = record
    pl.reorient_last = -pl.opts.reorient_every
    assert pl.reorient_from_start() is None
    for nodes in range(100, 4001, 100):
        pl.stats["nodes"] = nodes
        pl.reorient_node(object(), 0)
    return pl, calls


def test_forward_nodes_reorient_after_the_start_without_a_shape():
    """No direct swing from the start: the start's loops at once, then forward nodes
    (every call; try_reorient spaces them by reorient_every), not only the first."""
    pl, calls = _gating(scenario_from_dict(BOX))
    assert pl.stats["direct_swing"] == "no shape"
    assert calls[0] == (0, False)
    nodes = [n for n, from_node in calls if from_node]
    assert nodes == list(range(100, 4001, 100))


def test_forward_nodes_reorient_after_the_deferred_start():
    """The paper task's swing collides: nothing before reorient_after nodes, then the
    start's loops once, and forward nodes from then on (not only once)."""
    pl, calls = _gating(load_scenario("paper_task"), reorient_after=1000)
    assert pl.stats["direct_swing"] == "collides"
    assert calls[0] == (1000, False)
    assert [n for n, f in calls if f] == list(range(1000, 4001, 100))
    assert sum(1 for _, f in calls if not f) == 1


def test_sweep_clear_blocks_the_turn_through_a_box():
    """At the start joints of BOX, the base turns the short way (away from the box)
    clear, and a full turn is not clear; in free space any turn is."""
    sc = scenario_from_dict(BOX)
    pl = _search(sc)
    th, a = float(sc.start_q[0]), sc.start_q[1:]
    assert sweep_clear(pl.world, th, a, -0.5)
    assert not sweep_clear(pl.world, th, a, 2 * math.pi)
    free = _search(scenario_from_dict({**BOX, "obstacles": []}))
    assert sweep_clear(free.world, th, a, 2 * math.pi)


def test_ranked_roots_put_clear_turns_first():
    """rank_roots: every root kept is from the pool; those before the first unclear one
    have a clear turn (one way round) with the start's joints or the goal's."""
    sc = scenario_from_dict(BOX)
    pl = _search(sc)
    pool = root_pool(pl.goal, pl.goal_roots, pl.world, np.random.default_rng(1))
    assert len(pool) > len(pl.goal_roots)
    assert np.all(pl.world.valid(pool[:, :pl.n1]))
    x0 = sc.start_state
    ranked = rank_roots(pl.world, x0, pool, pl.n1, count=len(pool))
    assert sorted(map(tuple, ranked)) == sorted(map(tuple, pool))

    def clear(root):
        need = float(wrap_angle(root[0] - x0[0]))
        ways = (need, need - 2 * math.pi * math.copysign(1.0, need))
        return any(sweep_clear(pl.world, float(x0[0]), x0[1:3], w)
                   or sweep_clear(pl.world, float(root[0]), root[1:3], -w) for w in ways)
    flags = [clear(r) for r in ranked]
    assert flags[0]
    assert flags == sorted(flags, reverse=True)  # clear ones first


#: a box behind the base (bench_reorient.py boxes task 0): stations exist from the start
BEHIND = {"model": "uarm-e",
          "obstacles": [{"box": {"center": [-0.406630723703423, -0.06975192101460702],
                                 "size": [0.06545900600331239, 0.0753017933042001],
                                 "angle": 0.8452473346956342}}],
          "start": {"q": [2.8994269593281388, -0.44942782039177853, 0.1763249481686473]},
          "goal": {"end_effector": [-0.13058600074125146, 0.34967857685280856],
                   "tolerance": 0.01, "max_rate": 0.01}}


def test_turning_stations_are_reached_and_left_on_valid_lines():
    """Each station's line from the start, its turn (joints held) and its line on to the
    goal joints (ending at the goal attitude) are valid; the turn closes the attitude."""
    sc = scenario_from_dict(BEHIND)
    pl = _search(sc)
    reo, x0 = pl.reorient, sc.start_state
    a_s, th_s = x0[1:3], float(x0[0])
    found = []
    for root in pl.goal_roots:
        for a_m, turn in turning_stations(reo, th_s, a_s, root[:3]):
            found.append(1)
            line1 = a_s + np.linspace(0, 1, 33)[:, None] * (a_m - a_s)
            th1 = attitude_along(sc.dem, th_s, line1)
            assert np.all(pl.world.valid(np.column_stack([th1, line1])))
            assert sweep_clear(pl.world, float(th1[-1]), a_m, turn)
            line2 = a_m + np.linspace(0, 1, 33)[:, None] * (root[1:3] - a_m)
            th2 = attitude_along(sc.dem, float(th1[-1]) + turn, line2)
            assert np.all(pl.world.valid(np.column_stack([th2, line2])))
            k = (th2[-1] - root[0]) / (2 * np.pi)
            assert abs(k - round(k)) < 1e-9
    assert found


def test_tree_pieces_are_valid_and_end_where_a_direct_swing_is():
    """loop_tree.grow from the start of BEHIND: every piece's poses are valid with the
    attitude the path gives there, loop pieces bring the joints back, and the last pose
    has a valid direct swing onto the goal (the goal test it was grown for)."""
    from ffplanner.planners.rrt.loop_tree import grow, loop_closer
    from ffplanner.planners.rrt.swing import direct_swing

    sc = scenario_from_dict(BEHIND)
    pl = _search(sc)
    reo, x0 = pl.reorient, sc.start_state
    ok = lambda x: direct_swing(reo.arrival, x) == "valid"  # noqa: E731
    pieces = grow(reo, float(x0[0]), x0[1:3], pl.goal_roots, ok, np.random.default_rng(3),
                  max_nodes=400, closer=loop_closer(reo))
    assert pieces is not None and len(pieces) >= 1
    th, a = float(x0[0]), x0[1:3].copy()
    for pc in pieces:
        if pc.loop is None:
            P = a + np.linspace(0, 1, 65)[:, None] * (pc.end - a)
        else:
            from ffplanner.core.curvature import circle_loop
            P = np.concatenate([circle_loop(pc.loop.base, pc.loop.u, pc.loop.v,
                                            pc.loop.radius, np.linspace(0, 2 * np.pi, 257))]
                               * abs(pc.loop.turns))
            np.testing.assert_allclose(P[-1], pc.end, atol=1e-9)
        T = attitude_along(sc.dem, th, P)
        assert np.all(pl.world.valid(np.column_stack([T, P])))
        th, a = float(T[-1]), P[-1]
    assert ok(np.concatenate(([th], a, np.zeros(3))))


def test_tree_path_from_rest_is_executed_onto_the_goal():
    """The steering's tree step from the start of BEHIND (at rest: no stop segment):
    timed, tracked through the dynamics and ended on the goal (by the arrival, or on it
    already), the joints' and base's final state meeting every goal condition."""
    sc = scenario_from_dict(BEHIND)
    pl = _search(sc)
    reo, x0 = pl.reorient, sc.start_state
    found = reo._tree(x0, float(x0[0]), x0[1:3], pl.goal_roots, np.random.default_rng(3))
    assert found is not None, dict(reo.failures)
    assert pl.goal.report(found.final_state).met
    assert found.controls and all(np.all(np.abs(c.tau) <= pl.limits + 1e-12)
                                  for c in found.controls)


def _node_attempts(backoff: float) -> list[int]:
    """Node counts at which the real try_reorient steers from a forward node, up to
    4000 nodes asked every 50, when every steering finds nothing (a stub)."""
    from types import SimpleNamespace

    sc = scenario_from_dict(BOX)
    pl = _search(sc, reorient_backoff=backoff)
    steered: list[int] = []

    def steer(x0, roots, rng):
        steered.append(pl.stats["nodes"])
        return None

    pl.reorient.steer = steer
    pl.loop_roots = lambda x0: np.zeros((0, pl.n1))
    pl.reorient_last = -pl.opts.reorient_every
    assert pl.reorient_from_start() is None  # the start's loops (no shape): one miss-free try
    steered.clear()
    node = SimpleNamespace(states=[sc.start_state])
    for nodes in range(50, 4001, 50):
        pl.stats["nodes"] = nodes
        assert pl.try_reorient(node, 0) is None
    return steered


def test_failed_node_reorientations_back_off():
    """Each node reorientation that finds no plan doubles the gap to the next (default
    reorient_backoff 2): gaps of 400, 800, 1600 nodes after the first; 1 keeps the fixed
    200-node gap."""
    assert _node_attempts(2.0) == [50, 450, 1250, 2850]
    assert _node_attempts(1.0) == list(range(50, 4001, 200))


def test_reorient_backoff_below_one_is_refused():
    with pytest.raises(ValueError, match="reorient_backoff"):
        PlannerOptions.from_dict({"reorient_backoff": 0.5})
