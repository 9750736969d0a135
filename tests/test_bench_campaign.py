"""The benchmark campaign of issue 5, small: every planner on the paper task, sane statistics.

``ffplanner bench`` with all registered planners (ours, ours with the paper's metric, OMPL's
control planners in both setups and the fixed-base baseline), run the way BENCHMARKS.md's
campaign is run, only with fewer trials and a shorter time budget; the paper's algorithm
(``birrt-paper``, ``rrt-paper``: 400 Euler steps per edge, and it spends its whole budget
when it fails) with a small node budget.  The full campaign is the ``slow`` test below
(``pytest -m slow``) and BENCHMARKS.md (bench:campaign).
"""

from __future__ import annotations

import json

import pytest

from ffplanner import cli
from ffplanner.bench.campaign import PLANNERS

ALL = list(PLANNERS)
PAPER = ["birrt-paper", "rrt-paper"]
#: the small campaign: all but the paper's algorithm (below) and OMPL's first setup (the
#: ``-v1`` planners; test_ompl_baselines runs it through the campaign)
SMALL = [p for p in ALL if p not in PAPER and not p.endswith("-v1")]
OMPL = [p for p in ALL if p.startswith("ompl-")]
OURS = ["birrt", "rrt", "birrt-eq45", "rrt-eq45", *PAPER]
STEPS = 80  # the scenario's edge: the steps of one OMPL propagation


def run_bench(capsys, tmp_path, trials: int, budget: float, scenarios=(), planners=ALL,
              max_nodes: int = 25000) -> list[dict]:
    db = tmp_path / "campaign.sqlite"
    argv = ["bench", *scenarios, "--trials", str(trials), "--planner", *planners, "--workers",
            "2", "--time-budget", str(budget), "--within", "1", "--db", str(db), "--json", "-q",
            "--max-nodes", str(max_nodes)]
    assert cli.main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    return doc if isinstance(doc, list) else [doc]


def check_sane(doc: dict, trials: int, budget: float, planners=ALL,
               max_nodes: int = 25000) -> dict[str, dict]:
    """Statistics that must hold for any campaign, whatever the machine."""
    stats = doc["stats"]
    assert list(stats) == planners
    by = {name: [t for t in doc["trials"] if t["planner"] == name] for name in planners}
    tol = 0.01
    for name, rows in by.items():
        st = stats[name]
        assert st["trials"] == trials == len(rows)
        assert sorted(t["seed"] for t in rows) == list(range(trials))
        solved = [t for t in rows if t["status"] == "solved"]
        assert st["solved"] == len(solved) and st["success_rate"] == len(solved) / trials
        within = st["solved_within"]
        assert list(within) == ["1", f"{budget:g}"]
        assert within["1"] <= within[f"{budget:g}"] <= st["solved"]
        assert within["1"] == sum(t["time_s"] <= 1 for t in solved)
        for t in solved:
            assert t["goal_error_m"] < tol  # the paper task's goal region (1 cm)
            if name != "fixed-base":
                assert t["controls"] >= 1 and t["motion_s"] > 0
        if solved and name != "fixed-base":
            nodes = [t["nodes"] for t in solved]
            assert st["nodes_min"] <= st["nodes_median"] <= st["nodes_max"]
            v = sorted(nodes)  # the median, by sorting (not the code's statistics call)
            assert st["nodes_median"] == (v[(len(v) - 1) // 2] + v[len(v) // 2]) / 2
        assert st["time_s_median"] <= st["time_s_p90"]
        if name in OURS:  # every node but the roots came from an edge of >= 80 steps
            assert all(0 < t["nodes"] <= max_nodes for t in rows)
            assert all(t["callback_share"] is None for t in rows)
            edge = 400 if name in PAPER else STEPS
            assert all(t["steps_propagated"] >= edge * (t["nodes"] - 5 * (t["restarts"] + 1))
                       for t in rows)
        elif name in OMPL:  # one whole edge per OMPL propagation, timed callbacks
            assert all(t["steps_propagated"] == STEPS * t["iterations"] > 0 for t in rows)
            assert all(0 < t["callback_share"] <= 1 for t in rows)
    return stats


def test_small_campaign_all_planners(capsys, tmp_path):
    trials, budget = 3, 1.5  # OMPL's planners spend their whole budget when they fail
    (doc,) = run_bench(capsys, tmp_path, trials, budget, planners=SMALL)
    assert doc["scenario"] == "paper_task"
    stats = check_sane(doc, trials, budget, planners=SMALL)
    # ours: 40/40 seeds solved in the tuning runs (BENCHMARKS.md); allow one miss here
    # (node budgets: the same seeds solve on any machine, loaded or not)
    assert stats["birrt"]["solved"] >= trials - 1
    assert stats["rrt"]["solved"] >= trials - 1
    # the fixed-base plan never survives the base's reaction on this task
    fb = stats["fixed-base"]
    assert fb["solved"] == 0 and fb["collided"] + fb["missed"] == trials
    # OMPL's planners run in the fair setup
    options = {t["planner"]: t["options"] for t in doc["trials"]}
    assert [options[n]["setup"] for n in SMALL if n in OMPL] == ["fair"] * 3


def test_small_campaign_the_papers_algorithm(capsys, tmp_path):
    trials, budget, nodes = 2, 2.0, 300
    (doc,) = run_bench(capsys, tmp_path, trials, budget, scenarios=("paper_task",),
                       planners=PAPER, max_nodes=nodes)
    check_sane(doc, trials, budget, planners=PAPER, max_nodes=nodes + 1)
    for t in doc["trials"]:  # stored with the preset's options: Euler at 1 ms, no extras
        o = t["options"]
        assert (o["integrator"], o["dt"], o["steps"], o["bridge"]) == ("euler", 0.001, 400,
                                                                        False)
        # whole 400-step edges for the nodes; a candidate stops at its first invalid step
        assert t["steps_propagated"] >= 400 * (t["nodes"] - 2)


@pytest.mark.slow
def test_campaign_on_three_maps(capsys, tmp_path):
    """The full-size check (``pytest -m slow``): 20 trials per planner on three maps."""
    trials, budget = 20, 5.0
    docs = run_bench(capsys, tmp_path, trials, budget,
                     scenarios=("paper_task", "two_obstacles", "narrow_passage"))
    assert [d["scenario"] for d in docs] == ["paper_task", "two_obstacles", "narrow_passage"]
    for doc in docs:
        stats = check_sane(doc, trials, budget)
        assert stats["birrt"]["solved"] >= trials - 1
        key = f"{budget:g}"
        best_ompl = max(stats[name]["solved_within"][key] for name in OMPL)
        assert stats["birrt"]["solved_within"][key] >= best_ompl
