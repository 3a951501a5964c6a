"""Linearisation by central differences: the Jacobian of a right-hand side, the
participation factors of its eigenvectors, and the one rule that picks a swing's mode.

The one linearisation of the package: the dumbbell's coupled modes
(:mod:`chutedyn.stability.modes`), the trim's mode of the limit-cycle analysis
(:mod:`chutedyn.stability.limitcycle`) and the multibody model's small-motion modes
(:mod:`chutedyn.simulation.multibody.linear`) all use it.
"""

from __future__ import annotations

from typing import NamedTuple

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


class OscillatoryMode(NamedTuple):
    """An oscillatory mode of an equilibrium: eigenvalue ``growth + i omega`` (``omega > 0``)
    and its complex right eigenvector ``vector``."""

    omega: float
    growth: float
    vector: np.ndarray


def dominant_mode(eigenvalues, participation, states) -> int:
    """Index of the mode in which the states ``states`` take the largest part.

    Modes told apart by their participation factors, as in Pérez-Arriaga, Verghese &
    Schweppe, "Selective modal analysis" (IEEE Trans. PAS, 1982). The candidates are the
    eigenvalues with ``Im >= 0`` (the upper member of each complex pair, and every real
    eigenvalue); the mode picked is the one whose participation factors
    (:func:`participation_factors`) summed over ``states`` are largest.

    The rule picks a mode by what it moves, not by how it grows: the participation factors
    do not depend on how the states are scaled, and a swing's mode (the pendulum of
    ``states = (theta, theta_dot)``) is the one in which the swing states take part,
    whether or not another mode is oscillatory or less damped. Where the swing's mode is
    real (a statically divergent trim) the rule picks that real mode, and the swing has no
    oscillatory mode.

    Parameters
    ----------
    eigenvalues : array_like of complex, shape (n,)
    participation : ndarray, shape (n, n)
        Participation factors, state i in mode k at ``[i, k]``.
    states : sequence of int
        Indices of the states whose mode is wanted.

    Returns
    -------
    int
    """
    lam = np.asarray(eigenvalues)
    candidates = [k for k in range(lam.size) if lam[k].imag >= 0]
    rows = list(states)
    return max(candidates, key=lambda k: float(np.sum(participation[rows, k])))


def oscillatory_mode(J, states) -> OscillatoryMode | None:
    """The mode of ``J`` in which ``states`` take the largest part (:func:`dominant_mode`),
    or ``None`` when that mode is not oscillatory.

    At a Hopf bifurcation this is the pair that crosses the imaginary axis where the swing
    is born (Seydel, *Practical Bifurcation and Stability Analysis*, 2010).

    Parameters
    ----------
    J : ndarray, shape (n, n)
        Jacobian at the equilibrium (:func:`jacobian`).
    states : sequence of int
        Indices of the states whose mode is wanted (e.g. theta and theta_dot).

    Returns
    -------
    OscillatoryMode or None
    """
    lam, vec = np.linalg.eig(J)
    k = dominant_mode(lam, participation_factors(vec), states)
    if not lam[k].imag > 0:
        return None
    return OscillatoryMode(float(lam[k].imag), float(lam[k].real), vec[:, k])
