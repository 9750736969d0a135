"""Benchmark campaigns on a Dask cluster (``ffplanner bench --dask ADDRESS``)."""

from __future__ import annotations

import sqlite3
import subprocess
import sys
from pathlib import Path

import distributed  # noqa: E402  (a test dependency: fail, never skip, when missing)
import pytest

from ffplanner.bench.campaign import run_campaign
from ffplanner.errors import InputError

BUDGET = 3000
TRIALS = 3
KEYS = ("seed", "status", "nodes", "iterations")


@pytest.fixture(scope="module")
def cluster():
    """A local two-process Dask cluster: its scheduler address."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c.scheduler_address


def _key_rows(trials):
    return [tuple(t[k] for k in KEYS) for t in trials]


def _count(db: Path) -> int:
    conn = sqlite3.connect(str(db))
    try:
        return int(conn.execute("SELECT COUNT(*) FROM trials").fetchone()[0])
    finally:
        conn.close()


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ffplanner.cli", "bench", *args],
                          capture_output=True, text=True, timeout=120)


def test_dask_matches_serial_and_stores(cluster, tmp_path):
    db = tmp_path / "dask.sqlite"
    remote = run_campaign("paper_task", ["birrt"], TRIALS, db_path=db, max_nodes=BUDGET,
                          progress=False, dask=cluster)
    local = run_campaign("paper_task", ["birrt"], TRIALS, max_nodes=BUDGET, progress=False)
    assert _key_rows(remote) == _key_rows(local)
    assert [t["seed"] for t in remote] == list(range(TRIALS))
    assert _count(db) == TRIALS
    # resume: everything is stored, nothing re-run, nothing duplicated
    again = run_campaign("paper_task", ["birrt"], TRIALS, db_path=db, max_nodes=BUDGET,
                         progress=False, dask=cluster)
    assert _key_rows(again) == _key_rows(local)
    assert _count(db) == TRIALS


def test_dask_and_workers_exclusive(tmp_path):
    with pytest.raises(InputError, match="--dask"):
        run_campaign("paper_task", ["birrt"], 2, db_path=tmp_path / "x.sqlite",
                     max_nodes=BUDGET, progress=False, workers=2, dask="tcp://127.0.0.1:1")
    assert not (tmp_path / "x.sqlite").exists()


def test_cli_dask(cluster, tmp_path):
    db = tmp_path / "cli.sqlite"
    r = _cli("--trials", "2", "--planner", "birrt", "--max-nodes", str(BUDGET), "-q",
             "--dask", cluster, "--db", str(db))
    assert r.returncode == 0, r.stderr
    assert "birrt" in r.stdout
    assert _count(db) == 2


def test_cli_dask_unreachable(tmp_path):
    db = tmp_path / "bad.sqlite"
    r = _cli("--trials", "2", "--planner", "birrt", "--max-nodes", str(BUDGET),
             "--dask", "tcp://127.0.0.1:1", "--db", str(db))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--dask" in lines[0], r.stderr
    assert not db.exists()


def test_cli_dask_with_workers(tmp_path):
    db = tmp_path / "both.sqlite"
    r = _cli("--trials", "2", "--dask", "tcp://127.0.0.1:1", "--workers", "2",
             "--db", str(db))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--dask" in lines[0] and "--workers" in lines[0], r.stderr
    assert not db.exists()


def test_ctrl_c_cancels_the_dask_trials_and_keeps_the_finished(cluster, tmp_path):
    """Ctrl-C on ``bench --dask``: one line, exit 130 within a second, every finished trial
    in the database, no task of the campaign left on the scheduler."""
    import os
    import signal
    import time

    from test_interrupts import FREE

    (tmp_path / "free.yaml").write_text(FREE)
    db = tmp_path / "dask.sqlite"
    p = subprocess.Popen([sys.executable, "-m", "ffplanner.cli", "bench", "free.yaml",
                          "--trials", "40", "--max-nodes", "3000", "--dask", cluster,
                          "--db", str(db)], cwd=tmp_path, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    t0 = time.monotonic()
    while not (db.exists() and _count(db) >= 1):
        assert p.poll() is None and time.monotonic() - t0 < 240
        time.sleep(0.2)
    t1 = time.monotonic()
    os.killpg(p.pid, signal.SIGINT)
    p.wait(10)
    assert p.returncode == 130 and time.monotonic() - t1 < 2.0
    err = p.stderr.read()
    assert "Traceback" not in err and err.count("interrupted") == 1
    assert 1 <= _count(db) < 40
    with distributed.Client(cluster) as client:
        for _ in range(40):
            left = client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))
            if left == 0:
                break
            time.sleep(0.25)
    assert left == 0
