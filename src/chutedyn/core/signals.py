"""Crossings of a level by a sampled signal: the one rule of the package for where a swing
or a coefficient curve passes upwards through a value.

A sample pair ``(y[i], y[i+1])`` crosses ``level`` upwards when
``y[i] <= level < y[i+1]``; the crossing's abscissa is interpolated linearly in the pair.
The swing's period between crossings is the period of the paper's Eq. 34; the crossings of
``C_N(alpha)`` through zero are the trims of Eq. 17.
"""

from __future__ import annotations

import numpy as np


def upward_crossing_indices(y, level: float = 0.0) -> np.ndarray:
    """Indices ``i`` with ``y[i] <= level < y[i+1]`` (the upward crossings of Eq. 34's
    period, or the stable trims of Eq. 17 when ``y`` is C_N).

    Parameters
    ----------
    y : array_like, shape (n,)
        Samples (any unit).
    level : float
        The level crossed, in the unit of ``y``.

    Returns
    -------
    ndarray of int
        Increasing indices into ``y[:-1]``.
    """
    d = np.asarray(y, dtype=float) - level
    return np.flatnonzero((d[:-1] <= 0) & (d[1:] > 0))


def upward_crossings(x, y, level: float = 0.0) -> np.ndarray:
    """Abscissae where ``y(x)`` crosses ``level`` upwards, interpolated linearly (the
    crossing times whose spacing is the period of Eq. 34).

    Parameters
    ----------
    x : array_like, shape (n,)
        Increasing abscissae (sample times [s], or angles of attack [rad]).
    y : array_like, shape (n,)
        Samples (any unit).
    level : float
        The level crossed, in the unit of ``y``.

    Returns
    -------
    ndarray
        The crossings, increasing, in the unit of ``x``.
    """
    x = np.asarray(x, dtype=float)
    d = np.asarray(y, dtype=float) - level
    i = upward_crossing_indices(d)
    return x[i] - d[i] * (x[i + 1] - x[i]) / (d[i + 1] - d[i])
