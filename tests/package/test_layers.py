"""The package's layers import downwards only, and no module imports itself in a circle.

The import graph is read from the source (every ``import`` statement, those inside
functions included), so a lazy import cannot hide a cycle or a dependency.

The numeric core (``chutedyn.core``) imports only the core, the numerics of
:data:`CORE_THIRD_PARTY`, the side-effect-free standard modules of :data:`CORE_STDLIB`,
and the two leaf utilities of :data:`CORE_LEAVES` -- a deliberate rule, stated in
``chutedyn.core``'s docstring: they hold no physics, read and write nothing, and import no
other chutedyn module (checked here too). File reading (``chutedyn.files``), request
limits (``chutedyn.limits``) and units stay above the core.
"""

from __future__ import annotations

import ast
import functools
import os
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "chutedyn"

#: The package modules the core may import: the exception classes and numba's options.
CORE_LEAVES = {"chutedyn.errors", "chutedyn.compiled"}

#: Third-party packages the core may import: numerics.
CORE_THIRD_PARTY = {"numpy", "scipy", "numba", "ambiance"}

#: Standard-library modules the core may import: none of them reads or writes files.
CORE_STDLIB = {"__future__", "abc", "cmath", "collections", "contextlib", "contextvars",
               "dataclasses", "enum", "functools", "itertools", "math", "numbers", "operator",
               "typing", "warnings"}

#: The I/O layers: nothing below them imports them.
TOP = ("chutedyn.cli", "chutedyn.__main__", "chutedyn.reproduce", "chutedyn.plotting",
       "chutedyn.explorer")


def _name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@functools.cache
def import_graph(external: bool = False) -> dict[str, set[str]]:
    """``module -> chutedyn modules it imports`` (submodules named in ``from x import y``
    count as imported); with ``external``, ``module -> top-level names of the other
    packages it imports``."""
    modules = {_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {}
    for name, path in modules.items():
        if external:
            graph[name] = _external(path)
            continue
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


def _external(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and not node.level:
            out.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
    return out - {"chutedyn"}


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


def _core(module: str) -> bool:
    return module == "chutedyn.core" or module.startswith("chutedyn.core.")


def test_the_core_imports_only_the_core_and_its_leaves():
    graph = import_graph()
    assert "chutedyn.core.aero_models" in graph
    up = {m: sorted(d for d in deps if not _core(d) and d not in CORE_LEAVES)
          for m, deps in graph.items() if _core(m)}
    up = {m: d for m, d in up.items() if d}
    assert not up, f"the numeric core imports modules above it: {up}"


def test_the_core_leaves_import_no_other_chutedyn_module():
    graph = import_graph()
    for leaf in CORE_LEAVES:
        assert not graph[leaf], f"{leaf} imports {sorted(graph[leaf])}"


def test_the_core_imports_only_numerics_from_outside_the_package():
    graph = import_graph(external=True)
    allowed = CORE_THIRD_PARTY | CORE_STDLIB
    for leaf in CORE_LEAVES:
        assert graph[leaf] <= allowed, f"{leaf} imports {sorted(graph[leaf] - allowed)}"
    other = {m: sorted(deps - allowed) for m, deps in graph.items() if _core(m)}
    other = {m: d for m, d in other.items() if d}
    assert not other, f"the numeric core imports {other}"


def test_importing_the_core_loads_no_module_above_it():
    """What the source shows, at run time: a fresh interpreter that imports every core
    module has loaded no chutedyn module but the core, its leaves and the package."""
    code = ("import importlib, pkgutil, sys, chutedyn.core as c\n"
            "for m in pkgutil.iter_modules(c.__path__):\n"
            "    importlib.import_module('chutedyn.core.' + m.name)\n"
            "print(' '.join(m for m in sys.modules if m.split('.')[0] == 'chutedyn'))\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (str(PACKAGE.parent), os.environ.get("PYTHONPATH")) if p)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True).stdout.split()
    assert "chutedyn.core.aero_models" in out
    above = sorted(m for m in out if not _core(m) and m not in CORE_LEAVES | {"chutedyn"})
    assert not above, f"importing the core loads {above}"


def test_nothing_below_the_io_layers_imports_them():
    graph = import_graph()
    for module, deps in graph.items():
        if module.startswith(TOP) or module == "chutedyn":
            continue
        up = sorted(d for d in deps if d.startswith(TOP))
        if module.endswith((".plots", ".plot", ".figures")):  # a plotting module uses plotting
            up = [d for d in up if d != "chutedyn.plotting"]
        assert not up, f"{module} imports {up}"
