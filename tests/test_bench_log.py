"""OMPL benchmark logs of a campaign (``ffplanner bench --ompl-log``), read by OMPL's parser."""

from __future__ import annotations

import json
import math
import re
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest
from ompl import _benchmark_statistics as stats_mod  # OMPL's own parser: a test dependency

from ffplanner import __version__, cli
from ffplanner.bench.campaign import run_campaign
from ffplanner.bench.ompl_log import RUN_PROPERTIES, STATUSES, format_ompl_log, write_ompl_log
from ffplanner.errors import InputError

BUDGET = 1500
TRIALS = 2
PLANNER_NAMES = ["birrt", "rrt"]


def _parse(log: Path, db: Path) -> sqlite3.Connection:
    """``log`` read by OMPL's parser into ``db`` (Planner Arena's views computed too)."""
    stats_mod.readBenchmarkLog(str(db), [str(log)], False)
    stats_mod.computeViews(str(db), False)
    conn = sqlite3.connect(str(db))
    conn.row_factory = sqlite3.Row
    return conn


def _runs(conn: sqlite3.Connection, planner: str) -> list[dict]:
    return [dict(r) for r in conn.execute(
        "SELECT runs.*, enums.description AS status_name FROM runs "
        "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid "
        "LEFT JOIN enums ON enums.name = 'status' AND enums.value = runs.status "
        "WHERE plannerConfigs.name = ? ORDER BY runs.id", (planner,)).fetchall()]


def _check_runs(conn: sqlite3.Connection, trials: list[dict]) -> None:
    """The ``runs`` table holds ``trials``, one run each, values as written."""
    assert conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(trials)
    by_planner: dict[str, list[dict]] = {}
    for t in trials:
        by_planner.setdefault(t["planner"], []).append(t)
    for name, mine in by_planner.items():
        runs = _runs(conn, f"ffplanner_{name}")
        assert len(runs) == len(mine)
        for run, t in zip(runs, mine, strict=True):
            assert run["seed"] == t["seed"]
            assert run["time"] == pytest.approx(t["time_s"], rel=1e-12)
            assert run["solved"] == (t["status"] == "solved")
            assert run["status_name"] == t["status"]
            assert run["approximate_solution"] == 0
            assert run["graph_states"] == run["nodes"] == t["nodes"]
            assert run["iterations"] == t["iterations"]
            assert run["restarts"] == t["restarts"]
            assert run["controls"] == t["controls"]
            for col in ("solution_length", "motion_duration"):
                if t["motion_s"] is None:
                    assert run[col] is None
                else:
                    assert run[col] == pytest.approx(t["motion_s"], rel=1e-12)
            if t["goal_error_m"] is None or not math.isfinite(t["goal_error_m"]):
                assert run["goal_error"] is None
            else:
                assert run["goal_error"] == pytest.approx(t["goal_error_m"], rel=1e-12)


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A tiny campaign on the paper task (some trials may fail): (db path, trials)."""
    db = tmp_path_factory.mktemp("benchlog") / "runs.sqlite"
    trials = run_campaign("paper_task", PLANNER_NAMES, TRIALS, db_path=db, max_nodes=BUDGET,
                          progress=False)
    return db, trials


def test_campaign_log_parses(campaign, tmp_path):
    _, trials = campaign
    log = write_ompl_log(tmp_path / "bench.log", "paper_task", trials,
                         setup_text="a tiny campaign\n|>>> not the end of the block")
    assert log == tmp_path / "bench.log"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench.log"]  # no temp file left
    conn = _parse(log, tmp_path / "bench.db")
    try:
        exps = [dict(r) for r in conn.execute("SELECT * FROM experiments").fetchall()]
        assert len(exps) == 1
        exp = exps[0]
        assert exp["name"] == "paper_task"
        assert exp["version"] == f"ffplanner {__version__}"
        assert exp["runcount"] == TRIALS
        assert exp["seed"] == "0"
        assert exp["memorylimit"] == 0
        times = [t["time_s"] for t in trials]
        # node-budgeted planners only: the time limit is the longest trial
        assert exp["timelimit"] == pytest.approx(max(times))
        assert exp["totaltime"] == pytest.approx(sum(times))
        assert "a tiny campaign" in exp["setup"] and "not the end" in exp["setup"]
        assert exp["cpuinfo"]

        configs = [dict(r) for r in conn.execute(
            "SELECT * FROM plannerConfigs ORDER BY id").fetchall()]
        assert [c["name"] for c in configs] == [f"ffplanner_{p}" for p in PLANNER_NAMES]
        for c, name in zip(configs, PLANNER_NAMES, strict=True):
            assert f"ffplanner.planners.rrt = {name}\n" in c["settings"]
            assert f"max_nodes = {BUDGET}\n" in c["settings"]
        assert "algorithm = rrt\n" in configs[1]["settings"]

        enums = conn.execute("SELECT value, description FROM enums WHERE name = 'status' "
                             "ORDER BY value").fetchall()
        assert [tuple(e) for e in enums] == list(enumerate(STATUSES))
        columns = {r[1] for r in conn.execute("PRAGMA table_info(runs)").fetchall()}
        assert {p.replace(" ", "_") for p, _ in RUN_PROPERTIES} <= columns
        _check_runs(conn, trials)

        # Planner Arena's views (computeViews): one best configuration per planner
        best = {r["plannerid"]: r["avg_solved"]
                for r in conn.execute("SELECT * FROM bestPlannerConfigs").fetchall()}
        names = dict(conn.execute("SELECT id, name FROM plannerConfigs").fetchall())
        assert {names[i]: v for i, v in best.items()} == pytest.approx({
            f"ffplanner_{p}": sum(t["status"] == "solved" for t in trials if t["planner"] == p)
            / TRIALS for p in PLANNER_NAMES})
        assert conn.execute("SELECT COUNT(*) FROM bestPlannerConfigsPerExperiment"
                            ).fetchone()[0] == len(PLANNER_NAMES)
    finally:
        conn.close()


def _trial(planner: str, seed: int, status: str, options: dict, **kw) -> dict:
    row = {"scenario": "paper_task", "planner": planner, "seed": seed, "status": status,
           "nodes": 10 + seed, "iterations": 20 + seed, "restarts": 0, "time_s": 0.5 + seed,
           "controls": 0, "motion_s": None, "goal_error_m": None,
           "options": json.dumps(options, sort_keys=True)}
    return {**row, **kw}


def test_baseline_statuses_and_time_limit(tmp_path):
    """Fixed-base statuses, an OMPL time budget as the time limit, NaN as NULL."""
    fb = {"fixed_base": "RRTConnect", "time_budget": 2.5}
    trials = [
        _trial("birrt", 3, "solved", {"max_nodes": 100}, controls=12, motion_s=1.25,
               goal_error_m=0.01),
        _trial("birrt", 4, "failed", {"max_nodes": 100}, time_s=7.0),
        _trial("fixed-base", 3, "collided", fb),
        _trial("fixed-base", 4, "missed", fb, goal_error_m=0.3),
        _trial("fixed-base", 5, "solved", fb, goal_error_m=float("nan")),
    ]
    log = write_ompl_log(tmp_path / "b.log", "paper_task", trials, experiment="baselines",
                         hostname="my host", date="2024-01-02 03:04:05", cpu_info="a CPU")
    text = log.read_text()
    assert "runs per planner" not in text  # 2 and 3 runs: the optional line left out
    conn = _parse(log, tmp_path / "b.db")
    try:
        exp = dict(conn.execute("SELECT * FROM experiments").fetchone())
        assert (exp["name"], exp["hostname"], exp["date"]) == (
            "baselines", "my_host", "2024-01-02 03:04:05")
        assert exp["timelimit"] == 2.5  # the time-budgeted planner's, not birrt's 7 s
        assert exp["seed"] == "3" and exp["runcount"] == -1
        assert exp["cpuinfo"] == "a CPU\n"
        settings = dict(conn.execute("SELECT name, settings FROM plannerConfigs").fetchall())
        assert "time_budget = 2.5\n" in settings["ffplanner_fixed-base"]
        assert "fixed_base = RRTConnect\n" in settings["ffplanner_fixed-base"]
        _check_runs(conn, trials)
    finally:
        conn.close()


def test_unknown_status_and_bad_input(tmp_path):
    trials = [_trial("birrt", 0, "solved", {}), _trial("birrt", 1, "weird", {})]
    text = format_ompl_log("paper_task", trials, cpu_info="")
    assert "status|failed|solved|collided|missed|weird\n" in text
    with pytest.raises(InputError, match="--ompl-log: no trials"):
        format_ompl_log("paper_task", [])
    with pytest.raises(InputError, match="other scenarios"):
        format_ompl_log("other", trials)
    with pytest.raises(InputError, match="one word"):
        format_ompl_log("paper_task", trials, experiment="two words")
    with pytest.raises(InputError, match="--ompl-log.*does not exist"):
        write_ompl_log(tmp_path / "no" / "x.log", "paper_task", trials)
    assert list(tmp_path.iterdir()) == []


def test_atomic_write(tmp_path, monkeypatch):
    """An error while writing leaves the old file as it was and no temporary file."""
    import ffplanner.bench.ompl_log as bl

    log = tmp_path / "x.log"
    log.write_text("old\n")
    trials = [_trial("birrt", 0, "solved", {})]

    def boom(*_args, **_kw):
        raise OSError("disk full")

    monkeypatch.setattr(bl.os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        write_ompl_log(log, "paper_task", trials)
    assert log.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["x.log"]
    monkeypatch.undo()
    write_ompl_log(log, "paper_task", trials)
    assert log.read_text().startswith(f"ffplanner version {__version__}\n")


def test_cli_ompl_log(campaign, tmp_path, capsys):
    """``bench --ompl-log`` (resuming the stored campaign) and OMPL's own script on it."""
    db, trials = campaign
    log = tmp_path / "cli.log"
    assert cli.main(["bench", "--trials", str(TRIALS), "--planner", *PLANNER_NAMES,
                     "--max-nodes", str(BUDGET), "--db", str(db), "--ompl-log", str(log),
                     "-q"]) == 0
    assert re.search(r"^\| birrt\s+\|", capsys.readouterr().out, re.M)
    text = log.read_text()
    assert "planners: birrt rrt\n" in text and f"max_nodes {BUDGET} (ours)" in text
    out_db = tmp_path / "cli.db"
    proc = subprocess.run([sys.executable, "-m", "ompl.ompl_benchmark_statistics", str(log),
                           "-d", str(out_db)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    conn = sqlite3.connect(str(out_db))
    conn.row_factory = sqlite3.Row
    try:
        assert conn.execute("SELECT name FROM experiments").fetchall()[0][0] == "paper_task"
        _check_runs(conn, trials)
    finally:
        conn.close()


@pytest.mark.parametrize("bad", ["{tmp}/missing/x.log", "{tmp}"])
def test_cli_bad_ompl_log(bad, tmp_path, capsys):
    rc = cli.main(["bench", "--trials", "1", "--planner", "birrt", "--max-nodes", "100",
                   "--db", str(tmp_path / "x.sqlite"), "--ompl-log",
                   bad.replace("{tmp}", str(tmp_path)), "-q"])
    assert rc == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ffplanner: error: ")
    assert "--ompl-log" in err[0] and "Traceback" not in captured.err
    assert captured.out == ""
    assert list(tmp_path.iterdir()) == []  # no campaign ran: no db, no log
