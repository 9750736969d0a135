"""Side by side: the rules of option ``reorient_start`` on the same tasks.

    python benchmarks/bench_reorient.py --targets paper_task,two_obstacles,narrow_passage,boxes \\
        --tasks 20 --procs 1 --swing collides --set reorient_start=RULE --rows runs/dec-RULE.jsonl
    python benchmarks/reorient_rule_table.py runs/dec-now.jsonl runs/dec-defer.jsonl ...

Reads the rows (JSON lines, ``bench_reorient.py --rows``) of one run per rule and prints a
Markdown table: per target and rule, the tasks every run has finished (so the columns
compare the same tasks), solved, median CPU time of the search [s], median motion duration
of the solved plans [s], and how many of the solved plans reoriented.

    python benchmarks/reorient_rule_table.py --combine OTHER.jsonl COLLIDES.jsonl

prints bench_reorient's summary of one rule from two runs: the rows of ``COLLIDES`` (a run
with ``--swing collides`` under that rule) and those of ``OTHER`` (any rule) whose start's
direct swing does not collide, which the rule does not touch; only the tasks both runs
have got to (``OTHER``'s tasks up to the last one ``COLLIDES`` has finished).
"""

from __future__ import annotations

import json
import statistics
import sys
from pathlib import Path


def load(path: Path) -> dict[tuple[str, int], dict]:
    """Rows by (target, task) of one run."""
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return {(r["target"], r["task"]): r for r in rows}


def table(runs: dict[str, dict[tuple[str, int], dict]]) -> list[str]:
    """The Markdown table of the runs (name -> rows) on their common tasks."""
    common = set.intersection(*(set(rows) for rows in runs.values()))
    lines = ["| target | rule | tasks | solved | median CPU [s] | median motion [s] | "
             "reoriented |", "|---|---|---|---|---|---|---|"]
    for target in sorted({t for t, _ in common}):
        keys = sorted(k for k in common if k[0] == target)
        for name, rows in runs.items():
            rs = [rows[k] for k in keys]
            ok = [r for r in rs if r["status"] == "solved"]

            def med(xs):
                return f"{statistics.median(xs):.1f}" if xs else "-"
            lines.append(f"| {target} | {name} | {len(rs)} | {len(ok)} | "
                         f"{med([r['cpu'] for r in rs])} | {med([r['duration'] for r in ok])} | "
                         f"{sum(bool(r['reoriented']) for r in ok)} |")
    return lines


def combine(other: dict, collides: dict) -> list[dict]:
    """One rule's rows: ``collides``' and ``other``'s not-colliding ones, on the tasks of
    ``other`` up to the last finished task of ``collides`` per target."""
    last = {}
    for t, i in collides:
        last[t] = max(last.get(t, -1), i)
    rows = [r for (t, i), r in other.items() if i <= last.get(t, -1)
            and (r.get("swing") != "collides" or (t, i) in collides)]
    return [collides.get((r["target"], r["task"]), r) for r in rows]


def main(argv: list[str]) -> int:
    if argv[:1] == ["--combine"]:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from bench_reorient import summary

        print("\n".join(summary(combine(load(Path(argv[1])), load(Path(argv[2]))))))
        return 0
    runs = {}
    for arg in argv:
        path = Path(arg)
        runs[path.stem.split("-", 1)[-1]] = load(path)
    print("\n".join(table(runs)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
