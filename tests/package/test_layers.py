"""The package's layers import downwards only, and no module imports itself in a circle.

The import graph is read from the source (every ``import`` statement, those inside
functions included), so a lazy import cannot hide a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "chutedyn"

#: Modules every layer may use: errors, the compiled-function decorator, file and size
#: guards (no physics, no chutedyn imports of their own beyond errors).
BASE = {"chutedyn.errors", "chutedyn.compiled", "chutedyn.files", "chutedyn.limits"}

#: The I/O layers: nothing below them imports them.
TOP = ("chutedyn.cli", "chutedyn.__main__", "chutedyn.reproduce", "chutedyn.plotting",
       "chutedyn.explorer")


def _name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """``module -> chutedyn modules it imports`` (submodules named in ``from x import y``
    count as imported)."""
    modules = {_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    deps.add(sub if sub in modules else target)
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
        graph[name] = {d for d in deps if d in modules and d != name}
    return graph


def cycles(graph) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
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

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_no_import_cycles():
    assert cycles(import_graph()) == []


def test_the_core_imports_only_the_core():
    graph = import_graph()
    for module, deps in graph.items():
        if module.startswith("chutedyn.core"):
            up = sorted(d for d in deps if not d.startswith("chutedyn.core") and d not in BASE)
            assert not up, f"{module} imports {up}"


def test_nothing_below_the_io_layers_imports_them():
    graph = import_graph()
    for module, deps in graph.items():
        if module.startswith(TOP) or module == "chutedyn":
            continue
        up = sorted(d for d in deps if d.startswith(TOP))
        if module.endswith((".plots", ".plot", ".figures")):  # a plotting module uses plotting
            up = [d for d in up if d != "chutedyn.plotting"]
        assert not up, f"{module} imports {up}"
