"""How the numeric kernels are compiled: numba's ``njit`` with the package's options, once.

Every compiled function of the package is decorated with :func:`kernel`, so the options
live in one place:

- ``cache=True``: compiled code is cached on disk next to the sources, so only the first
  run on a machine compiles (docs/multibody.md, start-up);
- ``error_model="numpy"``: a floating-point division by zero gives ``inf`` or ``nan`` as
  in NumPy instead of raising ``ZeroDivisionError`` from compiled code. A degenerate
  state (a canopy at its riser's attachment point, two canopies at one point) then makes
  the state's derivative non-finite, which the integrator reports with the time
  (:data:`chutedyn.simulation.multibody.integrator.STATUS`), and the right-hand side runs without a
  zero test before each division (about 20 % of its time). Results are otherwise
  bit-identical to the default error model.
"""

from __future__ import annotations

from numba import njit


def kernel(**options):
    """``numba.njit`` with the package's options (module docstring) and ``options`` added.

    Parameters
    ----------
    **options
        Further ``njit`` options, e.g. ``inline="always"``.

    Returns
    -------
    callable
        The decorator.
    """
    return njit(cache=True, error_model="numpy", **options)
