"""Linearisation by central differences: the Jacobian of a right-hand side and the
participation factors of its eigenvectors.

The one linearisation of the package: the dumbbell's coupled modes
(:mod:`chutedyn.stability.modes`) and the multibody model's small-motion modes
(:mod:`chutedyn.simulation.multibody.linear`) both use it.
"""

from __future__ import annotations

import numpy as np

#: Relative step of the central differences (about the cube root of machine epsilon).
FD_STEP = 6e-6


def jacobian(fun, y, scale, step=FD_STEP):
    """Central-difference Jacobian ``d fun / d y`` at ``y``.

    Central differences as in Nocedal & Wright, *Numerical Optimization* (2nd ed., 2006), Sec.
    8.1.

    Parameters
    ----------
    fun : callable
        ``fun(y)`` -> ndarray of the shape of ``y`` (a right-hand side at fixed t).
    y : array_like, shape (n,)
        Point of linearisation.
    scale : array_like, shape (n,)
        Typical magnitude of each component; the step of component j is ``step * scale[j]``.
    step : float
        Relative step; the truncation error is O(step^2), the rounding error
        O(eps / step), both relative to the derivatives' size.

    Returns
    -------
    ndarray, shape (n, n)
        ``J[i, j] = (fun(y + h_j e_j)[i] - fun(y - h_j e_j)[i]) / (2 h_j)``.
    """
    y = np.asarray(y, dtype=float)
    h = step * np.asarray(scale, dtype=float)
    cols = []
    for j in range(y.size):
        e = np.zeros_like(y)
        e[j] = h[j]
        cols.append((fun(y + e) - fun(y - e)) / (2.0 * h[j]))
    return np.stack(cols, axis=1)


def participation_factors(vectors):
    """Participation factors ``|v_ik w_ki|`` of state i in mode k, each column summing to 1.

    After Pérez-Arriaga, Verghese & Schweppe, "Selective modal analysis" (IEEE Trans. PAS,
    1982).

    ``vectors`` holds right eigenvectors as columns; the left eigenvectors ``w`` are the
    rows of its inverse, so the factors do not depend on how the states are scaled.
    """
    p = np.abs(vectors * np.linalg.inv(vectors).T)
    return p / p.sum(axis=0)
