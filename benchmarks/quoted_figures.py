"""Figures the docs quote about one specific plan, made by the planner, never typed.

Every quote is a marked snippet ``<!-- quoted:NAME -->...<!-- /quoted:NAME -->`` in
README.md or BENCHMARKS.md (any file of ``FILES``), rendered from a template and the
figures of one plan (:data:`QUOTES`: scenario, seed, options).  This script plans each
quoted plan, writes its figures to ``docs/quoted.json`` and re-renders every marked
snippet; ``tests/test_quoted.py`` fails when a snippet is not the rendering of the JSON, or
when the planner no longer makes the quoted figures for that seed.

To quote another plan: add an entry to :data:`QUOTES` (its template may use every key of
:func:`figures`), put the empty markers where it goes, and run::

    python benchmarks/quoted_figures.py            # plan, write docs/quoted.json, render
    python benchmarks/quoted_figures.py --check    # exit 1 when a snippet is stale
    python benchmarks/quoted_figures.py --render   # re-render from the JSON (a new template)
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
JSON = ROOT / "docs" / "quoted.json"
FILES = (ROOT / "README.md", ROOT / "BENCHMARKS.md")

_WORDS = {0: "no restart", 1: "one restart"}

#: name -> the plan (scenario, seed, planner options) and the template of its snippet
QUOTES: dict[str, dict] = {
    "readme-seed0": {
        "scenario": "paper_task", "seed": 0, "options": {},
        "template": ("task, seed 0, at rest: {nodes:,} nodes, {restarts_words}, a motion "
                     "of {duration_s:.1f} s ending {goal_error_mm:.1f} mm from the goal "
                     "with every rate under {final_rate_ceil:.4f} rad/s and a certified "
                     "clearance of {certified_mm:.1f} mm (margin {margin_mm:g} mm)"),
    },
}


def figures(result, torque_limits) -> dict:
    """The quotable figures of a solved :class:`~ffplanner.plans.plan.Plan`
    (``torque_limits`` [N m]: its model's)."""
    import numpy as np

    c, st = result.checks, result.stats
    taus = np.array([ctl.tau for ctl in result.controls], dtype=float)
    limits = np.asarray(torque_limits, dtype=float)
    rate = float(c["final_max_rate"])
    return {
        "nodes": int(st["nodes"]), "restarts": int(st["restarts"]),
        "restarts_words": _WORDS.get(int(st["restarts"]), f"{int(st['restarts'])} restarts"),
        "duration_s": float(result.duration),
        "goal_error_mm": 1000 * float(c["goal_error_m"]),
        "final_rate": rate, "final_rate_ceil": float(np.ceil(rate * 1e4) / 1e4),
        "certified_mm": 1000 * float(c["certified_clearance_m"]),
        "min_clearance_mm": 1000 * float(c["min_clearance_m"]),
        "margin_mm": 1000 * float(c.get("clearance_margin_m", 0.0)),
        "torque_share_pct": 100 * float(np.max(np.abs(taus) / limits)),
    }


def make(name: str) -> dict:
    """Plan quote ``name`` and return its JSON entry (the plan's recipe and figures)."""
    from ffplanner.planners.rrt import plan
    from ffplanner.problem.scenario import load_scenario

    q = QUOTES[name]
    sc = load_scenario(q["scenario"])
    res = plan(sc, seed=q["seed"], options=dict(q["options"]))
    if not res.solved:
        raise SystemExit(f"{name}: {q['scenario']} seed {q['seed']} not solved: "
                         f"{res.message}")
    return {"scenario": q["scenario"], "seed": q["seed"], "options": q["options"],
            "figures": figures(res, sc.model.torque_limits)}


def render(name: str, entry: dict) -> str:
    """The snippet of quote ``name`` from its JSON entry."""
    return QUOTES[name]["template"].format(**entry["figures"])


def _pattern(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- quoted:{re.escape(name)} -->)(.*?)(<!-- /quoted:"
                      rf"{re.escape(name)} -->)", re.DOTALL)


def snippets(text: str) -> dict[str, str]:
    """Every marked snippet of ``text``: name -> its text (whitespace collapsed)."""
    found = re.finditer(r"<!-- quoted:([\w-]+) -->(.*?)<!-- /quoted:\1 -->", text, re.DOTALL)
    return {m.group(1): " ".join(m.group(2).split()) for m in found}


def apply(text: str, data: dict) -> str:
    """``text`` with every marked snippet re-rendered from ``data`` (the JSON)."""
    for name, entry in data.items():
        text = _pattern(name).sub(lambda m, e=entry, n=name: m.group(1) + render(n, e)
                                  + m.group(3), text)
    return text


def stale(data: dict) -> list[str]:
    """Snippets of ``FILES`` that are not the rendering of ``data``: one line each."""
    out = []
    for path in FILES:
        for name, text in snippets(path.read_text(encoding="utf-8")).items():
            if name not in data:
                out.append(f"{path.name}: quote {name!r} has no entry in {JSON.name}")
            elif text != " ".join(render(name, data[name]).split()):
                out.append(f"{path.name}: quote {name!r} is stale")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check the snippets")
    ap.add_argument("--render", action="store_true",
                    help="re-render the snippets from docs/quoted.json without planning")
    ap.add_argument("names", nargs="*", help="quotes to re-plan (default: all)")
    args = ap.parse_args(argv)
    data = json.loads(JSON.read_text()) if JSON.exists() else {}
    if not args.check:
        for name in [] if args.render else args.names or list(QUOTES):
            data[name] = make(name)
            print(f"{name}: {render(name, data[name])}")
        JSON.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        for path in FILES:
            path.write_text(apply(path.read_text(encoding="utf-8"), data), encoding="utf-8")
    problems = stale(data)
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
