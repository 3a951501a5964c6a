"""Velocity and position from a known acceleration: ``x'' = a(t)`` integrated twice.

Where the acceleration is a known function of time -- B*'s in the closed-form response of
Sec. IV.A, Eq. 13 with the swing of Eq. 33 -- the trajectory is a quadrature, not an
initial-value problem. Over a piece ``[s0, s0 + h]`` of the time axis

    v(s0 + h) = v(s0) + int a(s) ds,
    x(s0 + h) = x(s0) + h v(s0) + int (s0 + h - s) a(s) ds,

each integral by ``NODES``-point Gauss-Legendre quadrature (Abramowitz and Stegun, 1964,
25.4.29), exact for polynomials of degree ``2 NODES - 1``. Pieces are at most
:data:`PIECE` over the signal's fastest rate long, so a smooth damped oscillation is
integrated to round-off; the pieces' sums accumulate to the sample times.
"""

from __future__ import annotations

import numpy as np

#: Gauss-Legendre nodes per piece.
NODES = 8

#: Longest piece [in units of 1 / rate]: the quadrature's error is of order
#: ``PIECE^(2 NODES)`` relative, below round-off.
PIECE = 0.5


def integrate_twice(acceleration, t, x0, v0, rate: float):
    """Velocity and position at the times ``t`` of ``x'' = a(t)`` from ``(x0, v0)`` at
    ``t[0]`` (module docstring; Abramowitz and Stegun, 1964, 25.4.29).

    Parameters
    ----------
    acceleration : callable
        ``a(s)`` at a 1-D array of times [s]: an array of shape ``(d, s.size)``, each row a
        component [m/s^2].
    t : array_like, shape (n,)
        Increasing times [s].
    x0, v0 : array_like, shape (d,)
        Position [m] and velocity [m/s] at ``t[0]``.
    rate : float
        The fastest rate of ``a`` [1/s] (its largest angular frequency or growth rate),
        which sets the pieces' length; 0 for a polynomial of low degree.

    Returns
    -------
    x, v : ndarray, shape (d, n)
        Position [m] and velocity [m/s] at ``t``.
    """
    t = np.asarray(t, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    h = np.diff(t)
    pieces = np.maximum(1, np.ceil(h * rate / PIECE)).astype(int)
    width = np.repeat(h / pieces, pieces)
    first = np.repeat(np.cumsum(pieces) - pieces, pieces)  # each piece's interval's first
    starts = np.repeat(t[:-1], pieces) + (np.arange(width.size) - first) * width
    nodes, weights = np.polynomial.legendre.leggauss(NODES)
    u, w = 0.5 * (nodes + 1.0), 0.5 * weights
    a = np.asarray(acceleration((starts[:, None] + width[:, None] * u).ravel()), dtype=float)
    a = a.reshape(a.shape[0], width.size, NODES)
    dv = width * (a @ w)
    dx = width * width * (a @ (w * (1.0 - u)))
    v_end = v0[:, None] + np.cumsum(dv, axis=1)
    v_start = np.concatenate([v0[:, None], v_end[:, :-1]], axis=1)
    x_end = x0[:, None] + np.cumsum(v_start * width + dx, axis=1)
    ends = np.cumsum(pieces) - 1
    return (np.concatenate([x0[:, None], x_end[:, ends]], axis=1),
            np.concatenate([v0[:, None], v_end[:, ends]], axis=1))
