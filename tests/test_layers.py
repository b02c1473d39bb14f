"""The layers import one way, ``fti -> agents -> baselines -> fti_env`` (docs/architecture.md).

Two independent checks: each layer's modules are imported in a fresh interpreter in
which the layers above it cannot be imported at all; and every import statement
(inside functions too) and every entry-point string ``"pkg.module:Name"`` in the
source is read from the syntax tree and must not name a layer above its own.
"""

from __future__ import annotations

import ast
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ["fti_env", "baselines", "agents", "fti"]  # bottom to top

_BLOCKER = """
import importlib.abc, sys
BLOCKED = {blocked!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"layer violation: {{name}} imported from below it")
sys.meta_path.insert(0, Block())
import importlib, pkgutil
pkg = importlib.import_module({layer!r})
for m in pkgutil.walk_packages(pkg.__path__, {layer!r} + "."):
    importlib.import_module(m.name)
print("ok")
"""


def _modules(layer: str) -> list[Path]:
    return sorted(p for p in (ROOT / layer).rglob("*.py") if "__pycache__" not in p.parts)


@pytest.mark.parametrize("i", range(len(LAYERS) - 1), ids=LAYERS[:-1])
def test_layer_imports_with_the_layers_above_unimportable(i):
    code = _BLOCKER.format(blocked=set(LAYERS[i + 1:]), layer=LAYERS[i])
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stderr[-2000:]


def _imported_names(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            m = re.fullmatch(r"([A-Za-z_][\w.]*):[A-Za-z_]\w*", node.value)
            if m:  # an entry-point string such as "agents.gain_tuning_v0:GainTuningEnv"
                names.append(m.group(1))
    return names


def test_no_import_or_entry_point_names_a_layer_above():
    bad = []
    for i, layer in enumerate(LAYERS):
        above = set(LAYERS[i + 1:])
        for path in _modules(layer):
            bad += [f"{path.relative_to(ROOT)} -> {n}" for n in _imported_names(path) if n.split(".")[0] in above]
    assert not bad, "imports up a layer:\n" + "\n".join(bad)


def test_the_static_check_sees_an_upward_import(tmp_path):
    # the checker itself must be able to fail: a planted upward import is found
    p = tmp_path / "m.py"
    p.write_text("def f():\n    from fti.cli import main\n\nEP = 'agents.gain_tuning_v0:GainTuningEnv'\n")
    assert {"fti.cli", "agents.gain_tuning_v0"} <= set(_imported_names(p))


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _import_graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports (function-level and type-only imports included)."""
    paths = {_module_name(p): p for layer in LAYERS for p in _modules(layer)}
    graph: dict[str, set[str]] = {}
    for name, path in paths.items():
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in paths else node.module
                           for a in node.names]
            else:
                continue
            edges |= {t for t in targets if t in paths and t != name}
        graph[name] = edges
    return graph


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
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


def test_no_circle_of_modules():
    assert _circles(_import_graph()) == []


def test_the_circle_search_finds_a_planted_circle():
    assert _circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_every_module_is_in_a_layer():
    top = {p.parent.name for p in ROOT.glob("*/__init__.py")}
    assert top <= set(LAYERS) | {"tests"}, top
    for layer in LAYERS:
        assert list(pkgutil.iter_modules([str(ROOT / layer)]))
