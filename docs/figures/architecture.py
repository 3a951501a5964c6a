"""Draw docs/images/architecture/layers.png: the layers of chutedyn and the imports between
them.

The layers come from the table of ``docs/architecture.md`` and the arrows from the
package's import graph (``tests/package/test_layers.py`` reads both the same way and checks
that :data:`ARROWS` is what the source imports). Run from the repository root::

    python docs/figures/architecture.py
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "images" / "architecture" / "layers.png"

#: ``(importing layer, imported layer)`` pairs the figure draws.
ARROWS = {
    ("app", "base"), ("app", "core"), ("app", "flight"), ("app", "linear"), ("app", "model"),
    ("app", "montecarlo"), ("app", "simulation"), ("app", "stability"), ("app", "studies"),
    ("core", "base"),
    ("flight", "base"), ("flight", "core"), ("flight", "linear"), ("flight", "model"),
    ("flight", "simulation"), ("flight", "stability"),
    ("linear", "base"), ("linear", "core"), ("linear", "model"),
    ("model", "base"), ("model", "core"),
    ("montecarlo", "base"), ("montecarlo", "core"), ("montecarlo", "linear"),
    ("montecarlo", "model"), ("montecarlo", "simulation"),
    ("simulation", "base"), ("simulation", "core"), ("simulation", "linear"),
    ("simulation", "model"),
    ("stability", "base"), ("stability", "core"), ("stability", "linear"),
    ("stability", "model"), ("stability", "simulation"),
    ("studies", "base"), ("studies", "core"), ("studies", "linear"), ("studies", "model"),
    ("studies", "simulation"), ("studies", "stability"),
}


def _layers_test():
    spec = importlib.util.spec_from_file_location(
        "test_layers", ROOT / "tests" / "package" / "test_layers.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def layer_imports(graph) -> set[tuple[str, str]]:
    """The ``(importing, imported)`` layer pairs of an import graph
    (``module -> modules it imports``)."""

    def layer(module):
        parts = module.split(".")
        return parts[1] if len(parts) > 1 and parts[1] != "__main__" else None

    return {(layer(m), layer(d)) for m, deps in graph.items() for d in deps
            if layer(m) and layer(d) and layer(m) != layer(d)}


def draw(path: Path = OUT) -> Path:
    """Draw the layers as a stack of boxes, bottom up (left), and the imports between them
    as a matrix (right): a dot where the row's layer imports from the column's."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch

    layers = _layers_test().layers()
    rows: dict[int, list[str]] = {}
    for folder, n in layers.items():
        rows.setdefault(n, []).append(folder)
    fig, (stack, matrix) = plt.subplots(1, 2, figsize=(11, 5.4),
                                        gridspec_kw={"width_ratios": [1.1, 1]})
    width, height, gap = 1.5, 0.62, 0.28
    for n, folders in rows.items():
        y = (n - 1) * (height + gap)
        total = len(folders) * width + (len(folders) - 1) * 0.15
        for i, folder in enumerate(folders):
            x = -total / 2 + i * (width + 0.15)
            stack.add_patch(FancyBboxPatch((x, y), width, height, boxstyle="round,pad=0.03",
                                           fc="#d5e8d4" if folder == "core" else "#e8ecf8",
                                           ec="#3f51b5", lw=1.2))
            stack.text(x + width / 2, y + height / 2, folder, ha="center", va="center",
                       fontsize=10, family="monospace")
        stack.text(-2.75, y + height / 2, str(n), ha="center", va="center", fontsize=10,
                   color="#555555")
    stack.set_xlim(-2.9, 2.6)
    stack.set_ylim(-0.2, len(rows) * (height + gap))
    stack.set_axis_off()
    stack.set_title("layers, bottom up (a layer imports only those below it)", fontsize=10)

    order = sorted(layers, key=lambda f: (layers[f], f))
    index = {f: i for i, f in enumerate(order)}
    for upper, lower in ARROWS:
        matrix.plot(index[lower], index[upper], "o", color="#3f51b5", ms=9)
    matrix.set_xticks(range(len(order)), order, rotation=55, ha="right",
                      family="monospace", fontsize=9)
    matrix.set_yticks(range(len(order)), order, family="monospace", fontsize=9)
    matrix.set_xlim(-0.6, len(order) - 0.4)
    matrix.set_ylim(-0.6, len(order) - 0.4)
    matrix.plot([-0.6, len(order) - 0.4], [-0.6, len(order) - 0.4], color="#bbbbbb", lw=0.8)
    matrix.grid(True, color="#eeeeee")
    matrix.set_xlabel("imported layer")
    matrix.set_ylabel("importing layer")
    matrix.set_title("a dot: the row imports from the column (read from the source)",
                     fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":
    graph = _layers_test().import_graph()
    found = layer_imports(graph)
    if found != ARROWS:
        raise SystemExit(f"ARROWS is out of date: add {sorted(found - ARROWS)}, "
                         f"remove {sorted(ARROWS - found)}")
    print(draw())
