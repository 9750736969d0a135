"""No stale numbers: the figures README.md and BENCHMARKS.md quote about one plan are the
planner's (``benchmarks/quoted_figures.py``, ``docs/quoted.json``).

* every marked snippet is the rendering of its JSON entry, and every quote is placed;
* the planner still makes the quoted figures: one quoted plan re-planned here (the
  cheapest), its snippet rendered from fresh figures equal to the file's;
  (``benchmarks/bench_tracking.py`` writes its plan line as quote ``tracking-plan`` when
  :data:`QUOTES` has one for its seed).
"""

from __future__ import annotations

import json

import pytest
from conftest import benchmark_module

quoted = benchmark_module("quoted_figures")


@pytest.fixture(scope="module")
def data():
    return json.loads(quoted.JSON.read_text())


def test_every_snippet_is_its_rendering(data):
    assert quoted.stale(data) == []
    placed = set()
    for path in quoted.FILES:
        placed |= set(quoted.snippets(path.read_text(encoding="utf-8")))
    assert placed == set(quoted.QUOTES) == set(data)


def test_a_stale_snippet_is_caught(data):
    name = next(iter(data))
    changed = json.loads(json.dumps(data))
    changed[name]["figures"]["duration_s"] += 1.0
    text = "".join(path.read_text(encoding="utf-8") for path in quoted.FILES)
    assert quoted.apply(text, changed) != text  # the figures reach the text
    assert any(name in line for line in quoted.stale(changed))


def test_the_planner_still_makes_the_quoted_figures(data):
    name = "readme-seed0"
    fresh = quoted.make(name)
    assert quoted.render(name, fresh) == quoted.render(name, data[name])
    assert fresh["figures"]["nodes"] == data[name]["figures"]["nodes"]
