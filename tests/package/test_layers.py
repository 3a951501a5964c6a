"""The package's layers import downwards only, and no module imports itself in a circle.

The import graph is read from the source (every ``import`` statement, those inside
functions included), so a lazy import cannot hide a cycle or a dependency.

The layers are the folders of ``src/chutedyn``, in the order of the table of
``docs/architecture.md`` (read from the page, so the page and the package cannot part): a
module imports only its own folder and the folders of lower layers.

The numeric core (``chutedyn.core``) imports only the core, the numerics of
:data:`CORE_THIRD_PARTY`, the side-effect-free standard modules of :data:`CORE_STDLIB`,
and the two leaf utilities of :data:`CORE_LEAVES` -- a deliberate rule, stated in
``chutedyn.core``'s docstring: they hold no physics, read and write nothing, and import no
other chutedyn module (checked here too). File reading (``chutedyn.base.files``), request
limits (``chutedyn.base.limits``) and units stay out of the core.
"""

from __future__ import annotations

import ast
import functools
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "src" / "chutedyn"
ARCHITECTURE = ROOT / "docs" / "architecture.md"

#: The plot style: imported only by modules that draw (their names begin with these).
PLOT_STYLE = "chutedyn.base.plotting"
DRAWING = ("plots", "figures")

#: The package modules the core may import: the exception classes and numba's options.
CORE_LEAVES = {"chutedyn.base.errors", "chutedyn.base.compiled"}

#: Third-party packages the core may import: numerics.
CORE_THIRD_PARTY = {"numpy", "scipy", "numba", "ambiance"}

#: Standard-library modules the core may import: none of them reads or writes files.
CORE_STDLIB = {"__future__", "abc", "cmath", "collections", "contextlib", "contextvars",
               "dataclasses", "enum", "functools", "itertools", "math", "numbers", "operator",
               "threading", "types", "typing", "warnings"}



@functools.cache
def layers() -> dict[str, int]:
    """``folder -> layer number`` from the table of ``docs/architecture.md``."""
    rows = re.findall(r"^\| (\d+) \| `(\w+)` \|", ARCHITECTURE.read_text(encoding="utf-8"),
                      re.M)
    return {folder: int(n) for n, folder in rows}


def layer_of(module: str) -> str | None:
    """The folder (layer) of a module, ``None`` for the package and ``__main__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] != "__main__" else None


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
    above = sorted(m for m in out
             if not _core(m) and m not in CORE_LEAVES | {"chutedyn", "chutedyn.base"})
    assert not above, f"importing the core loads {above}"


def test_every_module_lives_in_a_layer():
    """No module at the top of the package but ``__init__`` and ``__main__``; every folder
    is a row of the architecture page's table."""
    loose = sorted(p.name for p in PACKAGE.glob("*.py")
                   if p.name not in ("__init__.py", "__main__.py"))
    assert not loose, f"modules outside the layers: {loose}"
    folders = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert folders == set(layers()), (
        f"folders {sorted(folders)} vs docs/architecture.md {sorted(layers())}")


def test_every_layer_package_says_what_it_holds():
    for folder in layers():
        doc = ast.get_docstring(ast.parse((PACKAGE / folder / "__init__.py").read_text()))
        assert doc and "import" in doc.lower(), f"chutedyn.{folder}'s docstring names no imports"


def test_every_module_imports_only_its_layer_and_those_below():
    graph, rank = import_graph(), layers()
    up = []
    for module, deps in graph.items():
        here = layer_of(module)
        if here is None:
            continue
        for dep in deps:
            there = layer_of(dep)
            if there is None or there == here:
                continue
            if rank[there] >= rank[here]:
                up.append(f"{module} -> {dep}")
    assert not up, "imports that go up or sideways:\n" + "\n".join(sorted(up))


def test_the_architecture_figure_is_drawn_from_these_imports():
    """The figure's arrows (``docs/figures/architecture.py``) are the layer pairs that the
    source imports, so a new import between layers shows on the page."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "architecture_figure", ROOT / "docs" / "figures" / "architecture.py")
    figure = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(figure)
    graph = import_graph()
    expected = {(layer_of(m), layer_of(d)) for m, deps in graph.items() for d in deps
                if layer_of(m) and layer_of(d) and layer_of(m) != layer_of(d)}
    assert figure.layer_imports(graph) == expected
    assert figure.ARROWS == expected, "rerun python docs/figures/architecture.py"


def test_only_drawing_modules_import_the_plot_style():
    graph = import_graph()
    users = sorted(m for m, deps in graph.items() if PLOT_STYLE in deps)
    assert users, "nothing imports the plot style: the test looks at the wrong name"
    others = [m for m in users if not m.rsplit(".", 1)[-1].startswith(DRAWING)]
    assert not others, f"modules that are not plots import {PLOT_STYLE}: {others}"


def test_nothing_below_the_applications_imports_them():
    graph = import_graph()
    for module, deps in graph.items():
        if layer_of(module) in (None, "app"):
            continue
        up = sorted(d for d in deps if layer_of(d) == "app")
        assert not up, f"{module} imports {up}"
