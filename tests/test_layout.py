"""The layout is the architecture: packages by layer, no import cycle, docs that match.

The import graph is read from the source (every ``import`` statement, function-level ones
included; only ``if TYPE_CHECKING:`` blocks, which never run, are left out).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "ffplanner"

#: The layers, lowest first.  A package may import its own layer and the layers below it.
LAYERS = [
    {"errors", "_version", "output"},
    {"model"},
    {"core"},
    {"collision"},
    {"problem"},
    {"plans"},
    {"planners"},
    {"trajopt", "tracking"},
    {"tasks", "viz"},
    {"bench"},
    {"cli"},
    {"__init__", "__main__"},
]


def module_names() -> dict[str, Path]:
    out = {}
    for p in PKG.rglob("*.py"):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _type_checking_lines(tree: ast.AST) -> set[int]:
    lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                for n in ast.walk(sub):
                    if hasattr(n, "lineno"):
                        lines.add(n.lineno)
    return lines


def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports (relative imports resolved)."""
    mods = module_names()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        tree = ast.parse(path.read_text())
        skip = _type_checking_lines(tree)
        pkg = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
        for node in ast.walk(tree):
            if getattr(node, "lineno", None) in skip:
                continue
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                for a in node.names:
                    sub = f"{base}.{a.name}"
                    targets.append(sub if sub in mods else base)
            for t in targets:
                while t and t not in mods:  # import a.b.c of a module a.b -> a.b
                    t = t.rpartition(".")[0]
                if t and t.startswith("ffplanner") and t != mod:
                    graph[mod].add(t)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def layer_of(mod: str) -> int:
    parts = mod.split(".")
    top = parts[1] if len(parts) > 1 else "__init__"
    for i, layer in enumerate(LAYERS):
        if top in layer:
            return i
    raise AssertionError(f"{mod}: package {top!r} is in no layer of tests/test_layout.py")


def test_the_graph_sees_function_level_and_relative_imports():
    g = import_graph()
    # cli/__init__.py imports its subcommands inside functions
    assert any(t.startswith("ffplanner.cli.") for t in g["ffplanner.cli"])
    assert "ffplanner.model.arm" in g["ffplanner.model.loading"]
    # a cycle planted in a copy of the graph is found
    g2 = {k: set(v) for k, v in g.items()}
    g2["ffplanner.model.arm"].add("ffplanner.cli")
    assert cycles(g2)


def test_no_import_cycle_not_even_inside_functions():
    assert cycles(import_graph()) == []


def test_every_package_imports_only_its_layer_and_the_layers_below():
    bad = [f"{m} -> {t}" for m, ts in import_graph().items() for t in ts
           if layer_of(t) > layer_of(m)]
    assert bad == []


def test_no_module_is_left_loose_at_the_top():
    allowed = {"__init__.py", "__main__.py", "errors.py", "_version.py"}
    loose = sorted(p.name for p in PKG.glob("*.py") if p.name not in allowed)
    assert loose == []


def test_architecture_md_lists_every_package_and_only_existing_modules():
    text = (ROOT / "docs" / "architecture.md").read_text()
    packages = sorted(p.parent.relative_to(PKG).as_posix()
                      for p in PKG.rglob("__init__.py") if p.parent != PKG)
    # a subpackage may be named by its last part inside its parent's row (`rrt/`)
    missing = [p for p in packages
               if f"`{p}/`" not in text and f"`{p.rpartition('/')[2]}/`" not in text]
    assert missing == [], f"docs/architecture.md does not show {missing}"
    mods = module_names()
    named = set(re.findall(r"`(ffplanner(?:\.[a-z_0-9]+)+)`", text))
    unknown = sorted(n for n in named if n not in mods and n.rpartition(".")[0] not in mods)
    assert unknown == [], f"docs/architecture.md names modules that do not exist: {unknown}"


@pytest.mark.parametrize("mod", sorted(module_names()))
def test_module_files_stay_small(mod):
    """Hand-written modules stay small; generated code (first line says GENERATED, and a
    test keeps it equal to its generator's output) is exempt."""
    text = module_names()[mod].read_text()
    if text.startswith('"""GENERATED by'):
        return
    lines = text.count("\n")
    assert lines <= 600, f"{mod} has {lines} lines"
