"""Whether worker processes may be started from here by multiprocessing's ``spawn``.

A process started by ``spawn`` (Dask's local cluster, :class:`.background.Background`)
imports the main module of this one first: a script's top-level code runs again in every
such process. A script that starts them from its top level, outside an
``if __name__ == "__main__":`` block, therefore starts them again in each, and Python stops
each with a long traceback about the "bootstrapping phase". :func:`unguarded_script` finds
that case before any process starts, from the call stack and the script's source, so that
the caller can refuse it with one clear line or stay in this process.

The check looks at the outermost frame of the main module's top-level code: if it runs a
file (``python script.py``, ``python -m module``) and its current line is not inside an
``if __name__ == "__main__":`` block of that file, the script is unguarded. Without such a
frame (the interactive prompt, a notebook, ``python -c``, a call from a thread of its own),
and for a package's ``__main__`` (``python -m chutedyn``), which ``spawn`` does not run
again, the check passes.
"""

from __future__ import annotations

import ast
import inspect
import sys


def _is_main_test(test: ast.expr) -> bool:
    """``__name__ == "__main__"``, either way round."""
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1
            and isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, test.comparators[0]]
    return (any(isinstance(s, ast.Name) and s.id == "__name__" for s in sides)
            and any(isinstance(s, ast.Constant) and s.value == "__main__" for s in sides))


def _guarded_lines(source: str) -> list[tuple[int, int]]:
    """Line ranges of the top-level ``if __name__ == "__main__":`` blocks of ``source``."""
    tree = ast.parse(source)
    return [(node.lineno, node.end_lineno) for node in tree.body
            if isinstance(node, ast.If) and _is_main_test(node.test)]


def unguarded_script() -> str | None:
    """The path of the main script if this call comes from its top-level code outside an
    ``if __name__ == "__main__":`` block (module docstring), else ``None``."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    name = getattr(getattr(main, "__spec__", None), "name", None) or ""
    if main is None or path is None or name.endswith("__main__"):
        return None  # nothing to run again; a package's __main__ (python -m PKG) is not
    frame, line = inspect.currentframe(), None  # None where Python keeps no frames
    while frame is not None:  # the outermost frame of the main module's top level
        if frame.f_code.co_name == "<module>" and frame.f_globals is vars(main):
            line = frame.f_lineno
        frame = frame.f_back
    if line is None:
        return None
    try:
        with open(path, encoding="utf-8") as f:
            ranges = _guarded_lines(f.read())
    except (OSError, SyntaxError, UnicodeDecodeError, ValueError):
        return None  # not a readable Python file: nothing to tell
    return None if any(a <= line <= b for a, b in ranges) else str(path)


def refusal(action: str, path: str, call: str, serial: str = "") -> str:
    """The message refusing ``action`` from the unguarded script ``path``: ``call`` is the
    function to call under the guard; ``serial``, if given, says how to run it in this
    process instead."""
    return (f"{action} starts processes that run {path} again from its start, and would "
            f"start them again in each: call {call} under 'if __name__ == \"__main__\":' in "
            f"{path}" + (f", or {serial}" if serial else ""))
