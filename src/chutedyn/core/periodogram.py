"""The Lomb-Scargle periodogram of unevenly sampled data (Lomb, 1976; Scargle, 1982).

For samples ``y_j`` at times ``t_j`` (``y`` with its mean removed) and an angular
frequency ``w``, the periodogram is Scargle's (1982) Eq. 10,

    P(w) = 1/2 [ (sum_j y_j cos w(t_j - tau))^2 / sum_j cos^2 w(t_j - tau)
               + (sum_j y_j sin w(t_j - tau))^2 / sum_j sin^2 w(t_j - tau) ],

with the offset ``tau`` of his Eq. 11, ``tan(2 w tau) = sum_j sin 2 w t_j / sum_j cos
2 w t_j``: the power of the least-squares sinusoid of frequency ``w`` (Lomb, 1976). It
is SciPy's ``scipy.signal.lombscargle`` with its default normalisation (a test compares
the two); here the shifted sums come from the unshifted ones by the angle-addition
formulas, so each frequency costs one cosine and one sine per sample instead of four
transcendental functions, and importing it costs nothing (``scipy.signal`` costs about
0.5 s to import).
"""

from __future__ import annotations

import numpy as np

#: Samples times frequencies evaluated in one block (bounds the work arrays, 8 bytes each).
BLOCK = 1 << 20


def lomb_scargle(t, y, omega) -> np.ndarray:
    """The periodogram ``P(omega)`` of ``y(t)`` (module docstring; Scargle, 1982, Eq. 10).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s], any spacing.
    y : array_like, shape (n,)
        Samples with their mean removed (any unit).
    omega : array_like, shape (m,)
        Angular frequencies [rad/s], > 0.

    Returns
    -------
    ndarray, shape (m,)
        The power [unit of ``y`` squared].
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    omega = np.asarray(omega, dtype=float).ravel()
    out = np.empty(omega.size)
    rows = max(1, BLOCK // max(t.size, 1))
    # a frequency whose sines (or cosines) all vanish, such as the Nyquist frequency of
    # even samples, contributes nothing from them: their sums are held at round-off
    floor = np.finfo(float).epsneg * t.size
    for start in range(0, omega.size, rows):
        w = omega[start:start + rows, None]
        wt = w * t
        C, S = np.cos(wt), np.sin(wt)
        YC, YS = C @ y, S @ y
        CC = np.einsum("ij,ij->i", C, C)
        CS = np.einsum("ij,ij->i", C, S)
        SS = t.size - CC
        half = 0.5 * np.arctan2(2.0 * CS, CC - SS)  # w tau, Scargle's Eq. 11
        c, s = np.cos(half), np.sin(half)
        cos_sum, sin_sum = c * YC + s * YS, c * YS - s * YC
        cos2 = c * c * CC + 2.0 * c * s * CS + s * s * SS
        sin2 = s * s * CC - 2.0 * c * s * CS + c * c * SS
        out[start:start + rows] = 0.5 * (cos_sum * cos_sum / np.maximum(cos2, floor)
                                         + sin_sum * sin_sum / np.maximum(sin2, floor))
    return out
