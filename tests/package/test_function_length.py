"""No function of the package is longer than :data:`MAX_LINES` lines (its signature,
docstring and body), except the compiled kernels (decorated with
:func:`chutedyn.base.compiled.kernel`), whose length buys speed."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "chutedyn"

#: The longest function allowed [lines].
MAX_LINES = 80


def _compiled(node) -> bool:
    return any("kernel" in ast.unparse(d) for d in node.decorator_list)


def long_functions(source: str) -> list[tuple[str, int]]:
    """``(name, lines)`` of each function of ``source`` over :data:`MAX_LINES` lines that is
    not a compiled kernel."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and not _compiled(node):
            lines = node.end_lineno - node.lineno + 1
            if lines > MAX_LINES:
                out.append((node.name, lines))
    return out


def test_no_function_is_longer_than_80_lines():
    found = {str(p.relative_to(PACKAGE)): long_functions(p.read_text(encoding="utf-8"))
             for p in PACKAGE.rglob("*.py")}
    found = {p: f for p, f in found.items() if f}
    assert not found, f"functions over {MAX_LINES} lines: {found}"


def test_the_rule_counts_lines_and_spares_only_kernels():
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_LINES))
    assert long_functions(f"def f():\n{body}\n") == [("f", MAX_LINES + 1)]
    assert long_functions(f"@kernel()\ndef f():\n{body}\n") == []
    assert long_functions("def f():\n    return 1\n") == []
