"""One-term harmonic balance of the reduced dumbbell: a first guess of limit cycles.

The reduced dumbbell (paper Eqs. 29-32) swings with ``theta_ddot + 2 b theta_dot +
omega_n^2 theta = 0``; its damping rate ``b`` (Eq. 31) is proportional to the total damping
``(C_N_alpha_dot)_tot = C_N_alpha_dot + C_N_alpha L_C / V_inf`` (Eq. 25), so a small swing
neither grows nor decays where that total is zero. With a nonlinear ``C_N(alpha)`` the one-term
harmonic balance replaces the slope ``C_N_alpha`` by the describing-function slope

``N(a) = 1 / (pi a) * integral over 0..2 pi of C_N(alpha_c + a sin(phi)) sin(phi) dphi``

of an angle of attack oscillating with amplitude ``a`` about ``alpha_c`` (the trim, or 0 for
a swing through both trims). The swing of amplitude ``A`` has ``a = A sqrt(1 + (omega L_C /
V_inf)^2)`` (Eqs. 23-24 with theta = A cos(omega t)), ``omega^2`` from Eq. 32 and ``L_C = L -
L_L`` from Eq. 41, both with the slope ``N(a)``; the cycle of amplitude ``A`` is where the
total damping with that slope vanishes,

``C_N_alpha_dot = -N(a) L_C(N) / V_inf``

for the unsteady term added to the curve. With the lagged curve (``C_N(alpha + tau
theta_dot)``, ``tau = C_N_alpha_dot / C_N_alpha`` with the slope at trim;
:func:`chutedyn.core.aero_models.unsteady_coefficients`) the lagged angle
``alpha_c + theta + (L_C / V_inf + tau) theta_dot`` oscillates and the normal force is
``N`` times it: the swing is undamped where ``N (L_C / V_inf + tau) = 0``, which for ``N != 0``
is ``tau = -L_C / V_inf`` (so that ``a = A``),

``C_N_alpha_dot = -C_N_alpha L_C(N(A)) / V_inf``:

the total damping at which the swing repeats, ``C_N_alpha (L_C(C_N_alpha) - L_C(N(A))) /
V_inf``, differs from zero only by the move of the pivot point with the slope.

This is an estimate (it keeps one harmonic, drops the translation of B* and the variation of
the dynamic pressure); :mod:`chutedyn.stability.limitcycle` reports its error against the computed
orbits and never uses it as the answer.
"""

from __future__ import annotations

import numpy as np

from chutedyn.core import linear, pivot

#: Quadrature points of the describing function (trapezoidal rule on a period).
QUADRATURE = 256


def describing_slope(curve, centre, amplitude, n: int = QUADRATURE):
    """Describing-function slope ``N(a)`` of ``C_N`` about ``centre``: the C_N_alpha of
    Eq. 19 that a swing of amplitude ``a`` sees (module docstring).

    Parameters
    ----------
    curve : callable
        ``curve(alpha) -> (C_N, C_A)`` at angles [rad] (an
        :class:`~chutedyn.core.aero_models.AeroModel`).
    centre : float
        Centre of the oscillation of the angle of attack [rad].
    amplitude : array_like
        Amplitudes ``a > 0`` of the angle of attack [rad].
    n : int
        Quadrature points per period.

    Returns
    -------
    ndarray
        ``N(a)`` [1/rad], the shape of ``amplitude``.
    """
    a = np.asarray(amplitude, dtype=float)
    phi = 2.0 * np.pi * np.arange(n) / n
    s = np.sin(phi)
    cn, _ = curve(centre + a[..., None] * s)
    return 2.0 * np.mean(cn * s, axis=-1) / a


def swing_branch(curve, centre, amplitudes, *, m_C, g, W_C, W_tot, C_A, L, V_inf,
                 C_N_alpha=None, iterations: int = 30):
    """The harmonic-balance family of cycles by swing amplitude (module docstring).

    Parameters
    ----------
    curve : callable
        ``curve(alpha) -> (C_N, C_A)`` [rad].
    centre : float
        Centre of the angle of attack's oscillation [rad].
    amplitudes : array_like
        Swing amplitudes ``A > 0`` of theta [rad].
    m_C, g, W_C, W_tot, C_A, L, V_inf : float
        Parachute mass [kg], gravity [m/s^2], parachute dry weight [N], total weight [N],
        axial force coefficient, riser length [m] and the pivot point's speed [m/s]
        (Eqs. 20, 32, 41).
    C_N_alpha : float, optional
        The slope at trim [1/rad] of a canopy whose unsteady term is the lagged curve
        (``tau = C_N_alpha_dot / C_N_alpha``); ``None``: the unsteady term added to the
        curve.
    iterations : int
        Fixed-point iterations of ``N -> N(a(A, N))`` of the added form (from the slope at
        ``a -> 0``).

    Returns
    -------
    C_N_alpha_dot : ndarray
        The unsteady derivative at which the swing of amplitude ``A`` is a cycle [s/rad].
    period : ndarray
        Its period ``2 pi / omega_n(N)`` [s] (NaN where ``omega_n^2 <= 0``).
    alpha_amplitude : ndarray
        Amplitude ``a`` of the (lagged) angle of attack [rad].
    """
    A = np.asarray(amplitudes, dtype=float)
    if C_N_alpha is not None:  # the lag: a = A, the cycle at tau = -L_C(N(A)) / V_inf
        N, L_C, omega = _slope_terms(curve, centre, A, m_C, g, W_C, W_tot, C_A, L)
        return -C_N_alpha * L_C / V_inf, 2.0 * np.pi / omega, A.copy()
    a = A.copy()
    for _ in range(iterations):
        N, L_C, omega = _slope_terms(curve, centre, a, m_C, g, W_C, W_tot, C_A, L)
        a = A * np.sqrt(1.0 + (omega * L_C / V_inf) ** 2)
    return -N * L_C / V_inf, 2.0 * np.pi / omega, a


def _slope_terms(curve, centre, a, m_C, g, W_C, W_tot, C_A, L):
    """``(N(a), L_C(N), omega_n(N))`` [1/rad, m, rad/s]: the describing slope, the canopy's
    distance from the pivot point (Eq. 41) and the frequency of Eq. 32 at that slope (NaN
    where ``omega_n^2 <= 0``)."""
    N = describing_slope(curve, centre, a)
    omega2 = linear.natural_frequency_squared(m_C, g, W_C, L, W_tot, C_A, N)
    L_C = L - pivot.pivot_distance(m_C, g, W_C, W_tot, C_A, N, L)
    return N, L_C, np.sqrt(np.where(omega2 > 0, omega2, np.nan))
