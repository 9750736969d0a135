"""Benchmark campaigns: statistics, SQLite storage, resume after a kill, worker pools."""

from __future__ import annotations

import json
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ffplanner import cli
from ffplanner.bench.campaign import PLANNERS, campaign_stats, format_table, run_campaign
from ffplanner.errors import InputError

BUDGET = 3000
TRIALS = 3
PLANNER_NAMES = ["birrt", "rrt"]


def _rows(db: Path) -> list[dict]:
    conn = sqlite3.connect(str(db))
    try:
        conn.row_factory = sqlite3.Row
        return [dict(r) for r in conn.execute(
            "SELECT * FROM trials ORDER BY planner, seed").fetchall()]
    finally:
        conn.close()


def _middle(values: list[float]) -> float:
    """The median, by sorting (independent of the statistics module the code uses)."""
    v = sorted(values)
    return (v[(len(v) - 1) // 2] + v[len(v) // 2]) / 2


def _count(db: Path) -> int:
    """Finished trials in ``db`` (0 while the file or the table does not exist yet)."""
    if not db.exists():
        return 0
    try:
        conn = sqlite3.connect(str(db), timeout=1.0)
        try:
            return int(conn.execute("SELECT COUNT(*) FROM trials").fetchone()[0])
        finally:
            conn.close()
    except sqlite3.OperationalError:
        return 0


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """A small serial campaign on the paper task: (db path, returned trials)."""
    db = tmp_path_factory.mktemp("bench") / "serial.sqlite"
    trials = run_campaign("paper_task", PLANNER_NAMES, TRIALS, db_path=db, max_nodes=BUDGET,
                          progress=False)
    return db, trials


def test_registry():
    assert PLANNERS["birrt"] == {}
    assert PLANNERS["rrt-eq45"] == {"algorithm": "rrt", "metric": "paper"}
    assert PLANNERS["rrt-paper"]["algorithm"] == "rrt"
    assert PLANNERS["birrt-paper"]["integrator"] == "euler"  # the paper's algorithm


def test_campaign_statistics(serial):
    db, trials = serial
    rows = _rows(db)
    assert len(rows) == TRIALS * len(PLANNER_NAMES)
    assert {(r["planner"], r["seed"]) for r in rows} == {
        (p, s) for p in PLANNER_NAMES for s in range(TRIALS)}
    stats = campaign_stats(trials)
    assert list(stats) == PLANNER_NAMES
    for name in PLANNER_NAMES:
        st = stats[name]
        mine = [r for r in rows if r["planner"] == name]
        solved = [r for r in mine if r["status"] == "solved"]
        assert st["trials"] == TRIALS
        assert st["solved"] == len(solved)
        assert st["success_rate"] == pytest.approx(len(solved) / TRIALS)
        for r in mine:
            assert r["status"] in ("solved", "failed")
            assert 0 < r["nodes"] <= BUDGET
            assert json.loads(r["options"])["max_nodes"] == BUDGET
            # every node but the roots (start + 4 goal roots per attempt) came from an
            # expansion of >= 1 input set of 80 steps; OMPL's callback share is not ours
            roots = 5 * (r["restarts"] + 1)
            assert r["steps_propagated"] >= 80 * (r["nodes"] - roots)
            assert r["callback_share"] is None
            if r["status"] == "failed":
                assert r["controls"] == 0 and r["goal_error_m"] is None
            else:
                assert r["controls"] >= 1 and r["motion_s"] > 0
                assert r["goal_error_m"] < 0.011
        if solved:
            nodes = [r["nodes"] for r in solved]
            assert st["nodes_median"] == _middle(nodes)
            assert st["nodes_mean"] == pytest.approx(sum(nodes) / len(nodes))
            assert st["nodes_min"] == min(nodes) <= st["nodes_median"] <= max(nodes)
            assert st["nodes_max"] == max(nodes)
            assert st["path_nodes_median"] == _middle([r["controls"] for r in solved])
            assert st["motion_s_median"] == pytest.approx(
                _middle([r["motion_s"] for r in solved]))
        times = [r["time_s"] for r in mine]
        assert min(times) <= st["time_s_median"] <= st["time_s_p90"] <= max(times)
    table = format_table(stats)
    outcome, effort = (block.splitlines() for block in table.split("\n\n")[:2])
    assert len(outcome) == len(effort) == 2 + 1 + len(PLANNER_NAMES)
    assert re.search(r"\|\s+89 \|", outcome[2])
    assert "3827" in effort[2] and "1604–16445" in effort[2] and "89–111" in effort[2]
    for lines in (outcome, effort):
        assert all(line.count("|") == lines[0].count("|") for line in lines)
    assert max(len(line) for line in table.splitlines()) <= 100
    no_paper = format_table(stats, include_paper=False).split("\n\n")[0]
    assert len(no_paper.splitlines()) == 2 + len(PLANNER_NAMES)


def test_rerun_adds_nothing(serial, monkeypatch):
    from ffplanner.planners.registry import PlannerEntry

    db, trials = serial
    before = _rows(db)

    def no_search(*_a, **_k):
        raise AssertionError("a stored trial was searched again")

    monkeypatch.setattr(PlannerEntry, "run", no_search)
    again = run_campaign("paper_task", PLANNER_NAMES, TRIALS, db_path=db, max_nodes=BUDGET,
                         progress=False)
    assert _rows(db) == before
    assert [(t["planner"], t["seed"], t["status"], t["nodes"]) for t in again] == [
        (t["planner"], t["seed"], t["status"], t["nodes"]) for t in trials]


def test_stored_trials_with_other_options_are_an_error(serial):
    """A planner name that changed meaning, or another budget, is never mixed in."""
    db, _ = serial
    before = _rows(db)
    with pytest.raises(InputError, match="--planner: planner birrt seed 0 of paper_task is "
                                         "stored with other options"):
        run_campaign("paper_task", ["birrt"], 1, db_path=db, max_nodes=BUDGET + 1,
                     progress=False)
    assert _rows(db) == before


def test_workers_match_serial(serial, tmp_path):
    db, _ = serial
    par_db = tmp_path / "parallel.sqlite"
    run_campaign("paper_task", PLANNER_NAMES, TRIALS, db_path=par_db, workers=2,
                 max_nodes=BUDGET, progress=False)
    key = ("planner", "seed", "status", "nodes", "iterations", "restarts", "controls",
           "motion_s", "goal_error_m", "options")
    assert [tuple(r[k] for k in key) for r in _rows(par_db)] == [
        tuple(r[k] for k in key) for r in _rows(db)]


def test_kill_and_resume(serial, tmp_path):
    db = tmp_path / "killed.sqlite"
    args = ["bench", "--trials", "6", "--planner", "birrt", "--max-nodes", str(BUDGET),
            "--db", str(db)]
    proc = subprocess.Popen([sys.executable, "-m", "ffplanner.cli", *args],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while _count(db) < 1 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    before = _rows(db)
    assert 1 <= len(before) < 6, "the campaign was not interrupted"

    assert cli.main([*args, "--quiet"]) == 0
    after = _rows(db)
    assert [r["seed"] for r in after] == list(range(6))  # all seeds, no duplicates
    by_seed = {r["seed"]: r for r in after}
    for r in before:  # trials finished before the kill are kept as they were
        assert by_seed[r["seed"]] == r
    serial_rows = {r["seed"]: r for r in _rows(serial[0]) if r["planner"] == "birrt"}
    for seed, r in serial_rows.items():  # same seeds, other process: same results
        assert (by_seed[seed]["status"], by_seed[seed]["nodes"]) == (r["status"], r["nodes"])


def test_json_output(serial, capsys):
    db, _ = serial
    assert cli.main(["bench", "--trials", str(TRIALS), "--planner", *PLANNER_NAMES,
                     "--max-nodes", str(BUDGET), "--db", str(db), "--json", "-q"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["format"] == "ffplanner.bench.campaign/1" and doc["scenario"] == "paper_task"
    assert set(doc["stats"]) == set(PLANNER_NAMES)
    assert len(doc["trials"]) == TRIALS * len(PLANNER_NAMES)
    assert doc["paper"]["nodes_mean"] == 3827


@pytest.mark.parametrize("extra", [
    ["--trials", "0"],
    ["--trials", "2", "--workers", "0"],
    ["--trials", "2", "--planner", "nope"],
    ["--trials", "2", "--max-nodes", "0"],
    ["--trials", "2", "--db", "{tmp}/missing/x.sqlite"],
    ["--trials", "2", "--db", "{tmp}"],
    ["--trials", "2", "no_such_scenario.yaml"],
    ["--trials", "two"],
])
def test_bad_input(extra, tmp_path, capsys):
    argv = ["bench", *[a.replace("{tmp}", str(tmp_path)) for a in extra]]
    if "--db" not in argv:
        argv += ["--db", str(tmp_path / "x.sqlite")]
    try:
        rc = cli.main(argv)
    except SystemExit as exc:  # argparse errors
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_bad_input_subprocess(tmp_path):
    db = tmp_path / "x.sqlite"
    proc = subprocess.run([sys.executable, "-m", "ffplanner.cli", "bench", "--trials", "1",
                           "--planner", "birrt", "bogus", "--db", str(db)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "ffplanner: error: --planner: unknown planner 'bogus' "
        f"(known: {', '.join(PLANNERS)})"]
    assert not db.exists()


def test_api_validation(tmp_path):
    with pytest.raises(InputError, match="--trials"):
        run_campaign(None, ["birrt"], 0, db_path=tmp_path / "a.sqlite")
    with pytest.raises(InputError, match="--planner"):
        run_campaign(None, ["birrt", "x"], 1, db_path=tmp_path / "a.sqlite")
    not_db = tmp_path / "not.sqlite"
    not_db.write_text("hello, not a database\n" * 100)
    with pytest.raises(InputError, match="--db"):
        run_campaign(None, ["birrt"], 1, db_path=not_db, max_nodes=100)
    assert not (tmp_path / "a.sqlite").exists()


def test_progress_counter(caplog):
    import io
    import logging

    from ffplanner.bench.campaign import _Progress

    class _Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = _Tty()
    bar = _Progress(3, stream=tty)
    for status in ("solved", "failed", "solved"):
        bar.update({"status": status})
    bar.close()
    text = tty.getvalue()
    assert text.count("\r") == 3 and text.endswith("3/3 trials, 2 solved, 0 s\n")

    pipe = io.StringIO()
    with caplog.at_level(logging.INFO, logger="ffplanner.bench.campaign"):
        bar = _Progress(20, stream=pipe)
        for _ in range(20):
            bar.update({"status": "solved"})
        bar.close()
    assert pipe.getvalue() == ""  # not a TTY: log lines every total // 10 trials instead
    assert sum("trials" in r.getMessage() for r in caplog.records) == 10
