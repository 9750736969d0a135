"""Shared by the benchmark scripts: replace one marked section of BENCHMARKS.md."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

HEADER = "# Benchmarks\n\nEvery section names the command that made it.\n"


def replace_section(text: str | None, begin: str, end: str, section: str) -> str:
    """``text`` with the section between ``begin`` and ``end`` replaced (or appended)."""
    section = section.strip("\n")
    if text is None or not text.strip():
        return HEADER + "\n" + section + "\n"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.DOTALL)
    if pattern.search(text):
        return pattern.sub(lambda _m: section, text, count=1)
    return text.rstrip("\n") + "\n\n" + section + "\n"


def write_section(path: Path, begin: str, end: str, section: str) -> None:
    """Re-read ``path`` now, replace only the marked section, write atomically."""
    path = Path(path)
    text = path.read_text(encoding="utf-8") if path.exists() else None
    updated = replace_section(text, begin, end, section)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(updated)
        os.chmod(tmp, path.stat().st_mode & 0o777 if path.exists() else 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def emit(text: str, path: Path | None, begin: str, end: str) -> int:
    """Print a finished section and, with ``path``, write it into that file; exit status 0."""
    print(text)
    if path:
        write_section(path, begin, end, text)
    return 0


def read_trials(db: Path) -> list[dict]:
    """Every stored trial of an ``ffplanner bench`` results database, as dicts."""
    import sqlite3

    conn = sqlite3.connect(str(db))
    conn.row_factory = sqlite3.Row
    try:
        return [dict(r) for r in conn.execute("SELECT * FROM trials ORDER BY scenario, "
                                              "planner, seed")]
    finally:
        conn.close()


def report_main(doc: str, default_db: Path, section, begin: str, end: str,
                argv: list[str] | None = None) -> int:
    """The command line of a report script: ``--db FILE`` in, ``--write FILE`` out."""
    import argparse

    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--db", type=Path, default=default_db)
    p.add_argument("--write", type=Path, help="replace the section in this file")
    args = p.parse_args(argv)
    return emit(section(read_trials(args.db)), args.write, begin, end)
