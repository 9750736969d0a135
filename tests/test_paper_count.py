"""The paper's own count (planners/rrt/paper_count.py): the state jump at the joint, and
``connect_ends_search`` ending the search at the first pair with rho < delta."""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.core.dynamics import mass_matrix
from ffplanner.core.kinematics import end_effector
from ffplanner.planners.rrt import plan
from ffplanner.planners.rrt.paper_count import joint_jump
from ffplanner.planners.rrt.presets import preset_options
from ffplanner.problem.scenario import load_scenario


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


def test_joint_jump_is_zero_for_the_same_state_and_wraps_angles(paper):
    x = np.concatenate([paper.start_q, [0.1, -0.2, 0.3]])
    assert all(v == 0.0 for v in joint_jump(paper.dem, x, x).values())
    y = x.copy()
    y[0] += 2 * np.pi - 0.01  # the same base attitude, 0.01 rad the other way
    y[4] += 0.5  # a rate jump of joint 2
    j = joint_jump(paper.dem, x, y)
    assert j["angle_jump_rad"] == pytest.approx(0.01, abs=1e-9)
    assert j["rate_jump_rad_s"] == pytest.approx(0.5)
    M = mass_matrix(paper.dem, x[:3])
    assert j["impulse_Nms"] == pytest.approx(np.abs(M[:, 1] * 0.5).max())
    assert j["base_impulse_Nms"] == pytest.approx(abs(M[0, 1] * 0.5))
    gap = end_effector(paper.dem, y[:3]) - end_effector(paper.dem, x[:3])
    assert 0 < j["ee_gap_m"] == pytest.approx(float(np.hypot(*gap)))  # the base turned 0.01


def test_connect_ends_search_stops_at_the_first_pair(paper):
    """A loose delta makes a pair early: the search ends there, with the event recorded,
    and never calls a plan solved unless it verifies."""
    opts = {**preset_options("paper"), "connect_delta": 0.3, "max_nodes": 1500,
            "connect_ends_search": True}
    r = plan(paper, seed=0, options=opts)
    pc = r.stats["paper_connection"]
    assert pc["rho"] < 0.3 and pc["nodes"] == r.stats["nodes"] < 1500
    assert r.stats["connection_attempts"] == 1
    if r.status == "solved":  # the joined plan verified (rare at rest)
        assert r.checks["reached_goal"]
    else:
        assert "paper's first connection" in r.message
        assert pc["rate_jump_rad_s"] > 0
    # without the option the event is recorded the same and the search goes on
    r2 = plan(paper, seed=0, options={**opts, "connect_ends_search": False, "max_nodes":
                                      pc["nodes"] + 200})
    assert r2.stats["paper_connection"] == pc
    assert r2.status == "solved" or r2.stats["nodes"] > pc["nodes"]
