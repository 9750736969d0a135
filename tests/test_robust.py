"""Robust by default (issue 23): the clearance margin, its certificate, its failures, and
the ``--robust`` check.

* the margin of the SAT world between the arm's own bodies (``SATWorld.self_margin``) is
  the true self-pair distance, checked against exact distances on random configurations;
* default plans of a seeded set certify ``certified_clearance_m >= clearance margin``;
* a margin the start (or every goal configuration) cannot keep fails with the pair, the
  shortfall and the ``--set clearance=...`` to use; a certificate below the margin fails
  verification and says by how much;
* ``check_robustness`` flies the plan as often as it records (a spy controller counts its
  executions) and reports what those executions did.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from ffplanner.collision.distance import pair_distances
from ffplanner.collision.world import SATWorld
from ffplanner.core.kinematics import end_effector
from ffplanner.errors import InputError
from ffplanner.planners.margin import closest_pair, largest_margin
from ffplanner.planners.rrt import plan
from ffplanner.plans.checks import continuous_check
from ffplanner.plans.verify import verify_plan
from ffplanner.problem.options import DEFAULTS
from ffplanner.problem.scenario import Goal, load_scenario
from ffplanner.tracking.controllers import OpenLoop
from ffplanner.tracking.funnel import body_deviation, clearance_loss
from ffplanner.tracking.reference import HarmonicPath, make_reference, rest_to_rest_plan
from ffplanner.tracking.robustness import check_robustness, with_robustness
from ffplanner.tracking.simulate import simulate_trial
from ffplanner.tracking.trials import trial_perturbation


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


@pytest.fixture(scope="module")
def default_plans(paper):
    """Default plans (no options) of a seeded set: paper task seeds 0-1, two_obstacles 0."""
    two = load_scenario("two_obstacles")
    return [plan(paper, seed=0), plan(paper, seed=1), plan(two, seed=0)]


def test_the_default_margin_is_positive():
    assert DEFAULTS.clearance > 0


def test_self_margin_is_the_self_pair_distance(paper, rng):
    """Non-adjacent bodies closer than the margin are invalid; farther than sqrt(2) x it
    (the mitred corners of grown rectangles reach that far) valid."""
    free = SATWorld(paper.model, paper.dem)
    margin = 0.02
    grown = SATWorld(paper.model, paper.dem, self_margin=margin)
    lo, hi = paper.model.joint_lower, paper.model.joint_upper
    Q = np.column_stack([rng.uniform(-np.pi, np.pi, 4000),
                         rng.uniform(lo, hi, (4000, len(lo)))])
    Q = Q[free.valid(Q)]
    d = pair_distances(free, np.cumsum(Q, axis=1)).min(axis=1)  # self pairs only
    ok = grown.valid(Q)
    assert not ok[d <= margin].any()
    assert ok[d > np.sqrt(2) * margin + 1e-12].all()
    assert (d <= margin).sum() > 10 and (d > 2 * margin).sum() > 10  # both sides sampled


def test_default_plans_certify_the_margin(default_plans, paper):
    lo, hi = paper.model.joint_lower, paper.model.joint_upper
    for r in default_plans:
        assert r.solved, r.message
        q = np.asarray(r.states)[:, 1:3]
        assert np.minimum(q - lo, hi - q).min() >= DEFAULTS.limit_margin  # control ends
        assert r.checks["clearance_margin_m"] == DEFAULTS.clearance
        assert r.checks["certified_clearance_m"] >= DEFAULTS.clearance
        assert r.checks["min_clearance_m"] >= DEFAULTS.clearance


def test_zero_margin_keeps_the_old_check(paper):
    r = plan(paper, seed=0, options={"clearance": 0.0, "limit_margin": 0.0})
    assert r.solved and r.checks["clearance_margin_m"] == 0.0
    assert r.checks["certified_clearance_m"] > 0


def test_a_certificate_below_the_margin_fails_verification(paper, default_plans):
    r = default_plans[0]
    cert = r.checks["certified_clearance_m"]
    world = SATWorld(paper.model, paper.dem, paper.obstacle_polygons)
    assert continuous_check(paper, world, r.controls, r.dt, margin=cert - 1e-4)["ok"]
    v = verify_plan(paper, r.controls, world, world, r.dt, r.integrator,
                    margin=cert + 1e-3)
    assert not v.ok and "margin" in v.kinds and "collision" not in v.kinds
    assert "short by 1.000 mm" in " ".join(v.reasons)


def test_a_start_inside_the_margin_fails_with_the_shortfall(paper):
    d, pair = closest_pair(paper, paper.start_q)
    keeps = largest_margin(paper, paper.start_q)
    assert 0 < keeps <= d < 0.1
    with pytest.raises(InputError) as exc:
        plan(paper, seed=0, options={"clearance": keeps + 0.005})
    msg = str(exc.value)
    assert exc.value.field == "start.q" and pair in msg
    assert "short by 5.0 mm" in msg and f"--set clearance={keeps:g} or less" in msg
    # the margin it suggests is kept by the start (the search starts, and stops at once)
    r = plan(paper, seed=0, options={"clearance": keeps, "max_nodes": 1})
    assert r.status == "failed" and "held" in r.message


def test_a_goal_inside_the_margin_fails_with_the_shortfall(paper):
    """A goal configuration near the obstacle, the start far from it."""
    q = np.array([0.0, 1.2, 0.6])
    sc = dataclasses.replace(paper, start_q=q + np.array([0.0, -0.6, 0.0]),
                             goal=Goal(q=q, tolerance=0.01, max_rate=0.01))
    keeps = largest_margin(sc, q)
    assert largest_margin(sc, sc.start_q) > keeps + 0.002  # the start keeps the margin
    with pytest.raises(InputError) as exc:
        plan(sc, seed=0, options={"clearance": keeps + 0.002})
    assert exc.value.field == "goal.q" and "short by 2.0 mm" in str(exc.value)


def test_a_search_that_fails_under_a_margin_says_so(paper):
    r = plan(paper, seed=0, options={"clearance": 0.01, "max_nodes": 30})
    assert r.status == "failed"
    assert "held 10 mm from the obstacles" in r.message and "--set clearance=" in r.message


def test_the_cli_names_the_margin(tmp_path):
    p = subprocess.run([sys.executable, "-m", "ffplanner.cli", "plan", "--set",
                        "clearance=0.05", "--out", str(tmp_path / "p.json"), "-q"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and not (tmp_path / "p.json").exists()
    line = p.stderr.strip().splitlines()[-1]
    assert "short by" in line and "--set clearance=" in line and "Traceback" not in p.stderr


# ------------------------------------------------------------------ the tracking funnel
def short_plan(paper):
    path = HarmonicPath(paper.start_q[1:], np.array([0.8, 1.0]), np.array([[0.1, -0.1]]))
    probe = rest_to_rest_plan(paper, path, 2.0)
    ee = end_effector(paper.dem, probe.states[-1][: paper.model.n_bodies])
    sc = dataclasses.replace(paper, goal=Goal(end_effector=ee, tolerance=0.01, max_rate=0.01))
    return rest_to_rest_plan(sc, path, 2.0)


def test_the_nominal_robot_does_not_stray(paper):
    ref = make_reference(short_plan(paper), settle=0.5)
    t = simulate_trial(OpenLoop(ref), None)
    dev = body_deviation(ref, t)
    assert dev[: ref.plan_steps + 1].max() == 0.0  # the plan's own steps, bit for bit
    assert dev.max() < 1e-5  # the settle window: the reference is held, the arm drifts
    assert all(v < 1e-5 for v in clearance_loss(ref, t, near=1.0).values())
    bent = simulate_trial(OpenLoop(ref), trial_perturbation(0, 0, 3, 0.1, 0.01))
    dev = body_deviation(ref, bent)
    assert dev[0] > 0 and dev.max() > 1e-3  # a perturbed robot does


# ------------------------------------------------------------------ --robust
class Spy(OpenLoop):
    """The open loop, counting its executions (every execution starts at tick 0)."""

    def __init__(self, reference):
        super().__init__(reference)
        self.executions = 0

    def correction(self, k, x):
        self.executions += k == 0
        return super().correction(k, x)


def test_robust_flies_as_often_as_it_records(paper):
    plan_ = short_plan(paper)
    spy = Spy(make_reference(plan_))
    rec = check_robustness(plan_, 0.05, 4, controller=spy, seed=3)
    assert spy.executions == rec["trials"] == 4
    again = [simulate_trial(OpenLoop(spy.reference), trial_perturbation(3, i, 3, 0.05, 0.01))
             for i in range(4)]
    assert rec["succeeded"] == sum(t.success for t in again)
    assert rec["collisions"] == sum(not t.collision_free for t in again)
    assert rec["min_clearance_m"] == pytest.approx(min(t.min_clearance for t in again))
    assert rec["success_share"] == rec["succeeded"] / 4
    assert rec["model_error"] == 0.05 and rec["state_error_rad"] == 0.01


def test_with_robustness_writes_checks(paper):
    plan_ = short_plan(paper)
    spy = Spy(make_reference(plan_))
    out = with_robustness(plan_, 0.1, 2, controller=spy)
    assert json.loads(out.to_json())["checks"]["robustness"]["trials"] == 2
    assert spy.executions == 2
    with pytest.raises(ValueError):
        check_robustness(plan_, 0.1, 0)


def test_plan_robust_on_the_command_line(tmp_path):
    out = tmp_path / "p.json"
    p = subprocess.run([sys.executable, "-m", "ffplanner.cli", "plan", "--seed", "0",
                        "--robust", "0.1", "--robust-trials", "2", "--out", str(out), "-q"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    rec = json.loads(out.read_text())["checks"]["robustness"]
    assert rec["trials"] == 2 and rec["controller"] == "ddp" and rec["model_error"] == 0.1
    assert "robustness: " in p.stdout
    bad = subprocess.run([sys.executable, "-m", "ffplanner.cli", "plan", "--robust", "1.5",
                          "--out", str(out) + "x"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--robust" in bad.stderr


# ------------------------------------------------------------------ refinement
def test_the_robust_objective_asks_for_more_clearance(paper):
    from ffplanner.trajopt.inputs import read_plan
    from ffplanner.trajopt.solver import RefineOptions, _base_spec

    inp = read_plan(short_plan(paper))
    effort = _base_spec(inp, RefineOptions(), 10, 20, None)
    robust_opts = RefineOptions(objective="robust")
    robust_opts.validate()
    robust = _base_spec(inp, robust_opts, 10, 20, None)
    assert robust.margin - effort.margin == pytest.approx(robust_opts.robust_margin)
    assert robust.self_margin - effort.self_margin == pytest.approx(robust_opts.robust_margin)
    assert effort.self_margin == pytest.approx(inp.clearance + RefineOptions().margin)
