"""Ctrl-C and SIGTERM: every command stops within a second, prints one line, exits 130
(143 for SIGTERM) and leaves no partial file; ``bench`` stops its worker processes, keeps
every finished trial and resumes.  The tests send the signals to real processes."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from ffplanner.output.interrupts import native_section

FREE = """\
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.33, 0.25], tolerance: 0.01, max_rate: 0.01}
obstacles: []
"""


class Running:
    """A ``python -m ffplanner.cli`` process in its own process group, stderr read live."""

    def __init__(self, *args, cwd: Path):
        self.proc = subprocess.Popen([sys.executable, "-m", "ffplanner.cli", *map(str, args)],
                                     cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True)
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.lines.append(line)

    def wait_for(self, marker: str, timeout: float = 180.0) -> None:
        """Until a stderr line contains ``marker`` (bounded)."""
        t0 = time.monotonic()
        while not any(marker in line for line in self.lines):
            assert self.proc.poll() is None, f"exited early: {''.join(self.lines)}"
            assert time.monotonic() - t0 < timeout, f"no {marker!r}: {''.join(self.lines)}"
            time.sleep(0.05)

    def signal(self, sig: int, group: bool = True, timeout: float = 10.0) -> float:
        """Send ``sig`` (to the group, as a terminal's Ctrl-C does); seconds until exit."""
        t0 = time.monotonic()
        if group:
            os.killpg(self.proc.pid, sig)
        else:
            os.kill(self.proc.pid, sig)
        self.proc.wait(timeout)
        took = time.monotonic() - t0
        self._reader.join(5)
        return took

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)


def assert_interrupted(run: Running, status: int, took: float, *not_written: Path) -> None:
    err = "".join(run.lines)
    assert run.proc.returncode == status, err
    assert "Traceback" not in err and "terminate called" not in err, err
    stops = [line for line in run.lines if "interrupted" in line]
    assert len(stops) == 1 and stops[0].startswith("ffplanner: interrupted"), err
    assert took < 1.0 + 1.0, f"took {took:.2f} s to stop"  # 1 s, plus a loaded machine
    for path in not_written:
        assert not path.exists(), f"{path} was written"
        assert not list(path.parent.glob(f".{path.name}.*")), "a temporary file is left"


@pytest.fixture
def running():
    started: list[Running] = []

    def start(*args, cwd: Path) -> Running:
        started.append(Running(*args, cwd=cwd))
        return started[-1]

    yield start
    for r in started:
        r.stop()


@pytest.mark.parametrize("sig,status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_plan_stops_on_a_signal_and_writes_nothing(running, tmp_path, sig, status):
    out = tmp_path / "plan.json"
    run = running("plan", "narrow_passage", "--max-nodes", "10000000", "--out", out,
                  cwd=tmp_path)
    run.wait_for("nodes")  # a progress line: the search is running
    took = run.signal(sig, group=sig == signal.SIGINT)
    assert_interrupted(run, status, took, out)


#: runs a program's entry module and sends itself SIGINT (or SIGTERM) the moment a heavy
#: module starts to import: a Ctrl-C during the program's start-up, exactly there
_DURING_IMPORT = """
import importlib.abc, os, runpy, signal, sys

module, sig = sys.argv[1], getattr(signal, sys.argv[2])

class Interrupt(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == module:
            sys.meta_path.remove(self)
            os.kill(os.getpid(), sig)
        return None

sys.meta_path.insert(0, Interrupt())
entry = sys.argv[3]
sys.argv = [entry] + sys.argv[4:]
runpy.run_module(entry, run_name="__main__", alter_sys=True)
"""


@pytest.mark.parametrize("entry,module,sig,status", [
    ("ffplanner", "numpy", "SIGINT", 130), ("ffplanner", "ffplanner.cli", "SIGINT", 130),
    ("ffplanner", "numpy", "SIGTERM", 143), ("ffplanner.cli", "numpy", "SIGINT", 130)])
def test_a_signal_during_start_up_is_one_line(tmp_path, entry, module, sig, status):
    """Ctrl-C while the program is still importing (before its command's handler runs):
    one line, exit 130 (143), no traceback, nothing written.  (``python -m ffplanner.cli``
    imports the light ``ffplanner.cli`` package before its ``__main__`` can guard.)"""
    out = tmp_path / "plan.json"
    proc = subprocess.run([sys.executable, "-c", _DURING_IMPORT, module, sig, entry,
                           "plan", "--out", str(out)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == status, proc.stderr
    assert proc.stderr.splitlines() == [
        f"ffplanner: interrupted ({'Ctrl-C' if sig == 'SIGINT' else sig}); stopped, no "
        "partial file written"], proc.stderr
    assert not list(tmp_path.iterdir())


def test_the_installed_program_guards_its_start_up():
    """The ``ffplanner`` script runs ``ffplanner.__main__:run``, whose module installs the
    start-up handler before importing the command line; ``import ffplanner`` itself
    imports nothing heavy (numpy comes with the first command)."""
    from importlib.metadata import entry_points

    (ep,) = [e for e in entry_points(group="console_scripts") if e.name == "ffplanner"]
    assert ep.value == "ffplanner.__main__:run"
    code = ("import sys, ffplanner; assert 'numpy' not in sys.modules, 'numpy'; "
            "ffplanner.load_model; assert 'numpy' in sys.modules")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True,
                          text=True).returncode == 0


@pytest.fixture(scope="module")
def free_plan(tmp_path_factory) -> Path:
    from ffplanner.cli import main

    d = tmp_path_factory.mktemp("free")
    (d / "free.yaml").write_text(FREE)
    assert main(["plan", str(d / "free.yaml"), "--out", str(d / "plan.json"), "-q"]) == 0
    return d / "plan.json"


def test_refine_stops_between_solver_chunks(running, tmp_path, free_plan):
    """Ctrl-C while Crocoddyl runs our Python action models: raised after the chunk of
    iterations, never through the C++ frames (which would abort the process)."""
    out = tmp_path / "refined.json"
    run = running("-v", "refine", free_plan, "--out", out, "--objective", "time",
                  cwd=tmp_path)
    run.wait_for("solve:")
    took = run.signal(signal.SIGINT)
    assert_interrupted(run, 130, took, out)


def test_track_with_ddp_stops_and_keeps_whole_trial_files(running, tmp_path, free_plan):
    out = tmp_path / "trials"
    run = running("track", free_plan, "--model-error", "0.05", "--trials", "200",
                  "--controller", "ddp", "--out-dir", out, cwd=tmp_path)
    run.wait_for("10/200 trials")
    took = run.signal(signal.SIGINT)
    assert_interrupted(run, 130, took)
    files = sorted(out.glob("trial_*.json"))
    assert 10 <= len(files) < 200
    for f in files:  # every file there is whole
        json.loads(f.read_text())
    assert not list(out.glob(".*"))


def test_a_signal_inside_a_native_section_is_raised_after_it():
    from ffplanner.cli.signals import interrupts

    with interrupts() as stop:
        with pytest.raises(KeyboardInterrupt):
            with native_section():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)  # the handler runs here: deferred, not raised
                inside = True
        assert inside and stop.signum == signal.SIGINT


# ----------------------------------------------------------------------------- bench


def _rows(db: Path) -> list[tuple]:
    if not db.exists():
        return []
    conn = sqlite3.connect(str(db))
    try:
        return conn.execute("SELECT planner, seed, status FROM trials").fetchall()
    except sqlite3.OperationalError:
        return []
    finally:
        conn.close()


def _wait_rows(run: Running, db: Path, n: int, timeout: float = 240.0) -> None:
    t0 = time.monotonic()
    while len(_rows(db)) < n:
        assert run.proc.poll() is None, "".join(run.lines)
        assert time.monotonic() - t0 < timeout, "".join(run.lines)
        time.sleep(0.2)


def _workers(run: Running) -> list[psutil.Process]:
    return psutil.Process(run.proc.pid).children(recursive=True)


def _gone(procs: list[psutil.Process], timeout: float = 5.0) -> list[int]:
    """The pids of ``procs`` still running after ``timeout`` s."""
    _, alive = psutil.wait_procs(procs, timeout=timeout)
    return [p.pid for p in alive if p.status() != psutil.STATUS_ZOMBIE]


#: a campaign of quick trials (free space: a few hundred nodes each)
BENCH = ("bench", "free.yaml", "--trials", "16", "--workers", "2", "--max-nodes", "3000")


@pytest.mark.parametrize("sig,group,status", [
    (signal.SIGINT, True, 130),
    pytest.param(signal.SIGTERM, False, 143, marks=pytest.mark.slow)])
def test_bench_stops_its_workers_keeps_trials_and_resumes(running, tmp_path, sig, group,
                                                          status):
    db = tmp_path / "runs.sqlite"
    (tmp_path / "free.yaml").write_text(FREE)
    run = running(*BENCH, "--db", db, cwd=tmp_path)
    _wait_rows(run, db, 1)
    workers = _workers(run)
    assert len(workers) >= 2
    took = run.signal(sig, group=group)
    assert_interrupted(run, status, took)
    assert _gone(workers) == []  # no orphan computing
    kept = _rows(db)
    assert 1 <= len(kept) < 16
    # resume: only the missing trials run, none twice
    p = subprocess.run([sys.executable, "-m", "ffplanner.cli", *BENCH, "--db", str(db)],
                       cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert f"{len(kept)} of 16 trials already in" in p.stderr
    rows = _rows(db)
    assert sorted(rows) == sorted(set(rows)) and len(rows) == 16
    assert set(kept) <= set(rows)


def test_bench_workers_die_with_a_killed_parent(running, tmp_path):
    db = tmp_path / "runs.sqlite"
    (tmp_path / "free.yaml").write_text(FREE)
    run = running(*BENCH, "--db", db, cwd=tmp_path)
    _wait_rows(run, db, 1)
    workers = _workers(run)
    assert len(workers) >= 2
    run.signal(signal.SIGKILL, group=False)  # no handler runs: the kernel stops them
    assert _gone(workers) == []
