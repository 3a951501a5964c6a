"""Optional parts of the package and the extras that install them.

The linear analysis, the dumbbell and the multibody model need only the core
dependencies. Three parts need more, installed with an extra:

- ``chutedyn[montecarlo]``: Dask (``dask``, ``distributed``) for Monte Carlo studies on a
  cluster of processes or machines (:mod:`chutedyn.montecarlo`; ``--scheduler serial``
  runs without it);
- ``chutedyn[symbolic]``: sympy for the symbolic derivation by Kane's method
  (:mod:`chutedyn.simulation.symbolic`, ``chutedyn derive``);
- ``chutedyn[explore]``: Panel and Bokeh for the page in the browser
  (:mod:`chutedyn.app.explorer`, ``chutedyn explore``).

``pip install "chutedyn[dev]"`` (the README's commands) installs all three.
"""

from __future__ import annotations

import importlib.util

from chutedyn.base.errors import ChutedynError

#: Extra name -> the importable modules it installs.
EXTRAS = {
    "montecarlo": ("dask", "distributed"),
    "symbolic": ("sympy",),
    "explore": ("panel", "bokeh"),
}


def missing(extra: str) -> list[str]:
    """The modules of ``extra`` (:data:`EXTRAS`) that cannot be imported here."""
    out = []
    for module in EXTRAS[extra]:
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            out.append(module)
    return out


def require(extra: str, what: str) -> None:
    """Raise a :class:`~chutedyn.base.errors.ChutedynError` naming the extra if ``what`` cannot
    run because a module of ``extra`` is missing.

    Parameters
    ----------
    extra : str
        A key of :data:`EXTRAS`.
    what : str
        The feature that needs it, for the message (``"chutedyn derive"``).
    """
    absent = missing(extra)
    if absent:
        raise ChutedynError(f"{what} needs {', '.join(absent)}, which is not installed: "
                            f"pip install \"chutedyn[{extra}]\"")
