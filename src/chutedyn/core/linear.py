"""The small-angle equation of motion and its solution (paper Eqs. 29-36, 44-45).

Eq. 29 has the form ``theta_ddot + 2 b theta_dot + omega_n^2 theta = 0`` (Eq. 30) with
``b`` from Eq. 31 and ``omega_n^2`` from Eq. 32. The paper's solution, Eqs. 33-36, holds
for the underdamped case ``omega_n^2 > b^2``; :func:`closed_form` extends it to every
regime with one formula (no NaN anywhere):

``theta = exp(-b t) [theta_0 c(t) + (theta_dot_0 + b theta_0) s(t)]`` where, with
``D = omega_n^2 - b^2``,

- ``D > 0`` (oscillatory): ``c = cos(w t)``, ``s = sin(w t) / w``, ``w = omega_d = sqrt(D)``
  -- this *is* Eq. 33 with C_1, C_2 of Eqs. 35-36;
- ``D = 0`` (critical): ``c = 1``, ``s = t``;
- ``D < 0`` (overdamped, or statically divergent when ``omega_n^2 <= 0``):
  ``c = cosh(m t)``, ``s = sinh(m t) / m``, ``m = sqrt(-D)``.

Since ``c' = -D s`` and ``s' = c``, ``theta_dot = exp(-b t) [(theta_dot_0 + b theta_0) c
- D theta_0 s] - b theta`` (Eq. 44; Eq. 45 when b = 0), and theta_ddot follows from Eq. 29.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from chutedyn.core import aerodynamics, dynamics

#: Regime names, indexed by the codes :func:`regime_code` returns.
REGIMES = (
    "undamped",               # b = 0, omega_n^2 > 0
    "damped",                 # 0 < b < omega_n
    "growing",                # -omega_n < b < 0: oscillation of growing amplitude
    "critically damped",      # b = omega_n
    "overdamped",             # b > omega_n
    "dynamically divergent",  # b <= -omega_n: growth without oscillation
    "statically divergent",   # omega_n^2 <= 0
)

#: Relative tolerance on ``b^2 = omega_n^2`` for the critically damped regime.
CRITICAL_RTOL = 1e-12


def damping_rate(W_tot, m_C, L, C_A, damping_total):
    """Damping rate ``b = W_tot (C_N_alpha_dot)_tot / (2 m_C L C_A)`` (Eq. 31) [1/s]."""
    return W_tot * damping_total / (2.0 * m_C * L * C_A)


def natural_frequency_squared(m_C, g, W_C, L, W_tot, C_A, C_N_alpha):
    """Square of the natural frequency (Eq. 32) [rad^2/s^2].

    ``omega_n^2 = [(m_C g - W_C) + W_tot C_N_alpha / C_A] / (m_C L)``.
    """
    return ((m_C * g - W_C) + W_tot * C_N_alpha / C_A) / (m_C * L)


def damped_frequency(omega_n2, b):
    """Damped natural frequency ``sqrt(omega_n^2 - b^2)`` (Eq. 34) [rad/s]; 0 if not oscillatory."""
    D = np.asarray(omega_n2 - b * b, dtype=float)
    return np.sqrt(np.where(D > 0, D, 0.0))


def regime_code(omega_n2, b):
    """Integer code into :data:`REGIMES` of each parameter set (broadcasts).

    From the signs of ``omega_n^2`` (Eq. 32) and ``b`` (Eq. 31) and the discriminant of
    Eq. 30; Eq. 34 is real only where ``omega_n^2 > b^2``.
    """
    omega_n2 = np.asarray(omega_n2, dtype=float)
    b = np.asarray(b, dtype=float)
    b2 = b * b
    critical = np.abs(omega_n2 - b2) <= CRITICAL_RTOL * np.maximum(omega_n2, b2)
    positive = b > 0
    # conditions in priority order; the first that holds gives the code
    return np.select(
        [omega_n2 <= 0, b == 0, critical, omega_n2 > b2, positive],
        [6, 0, np.where(positive, 3, 5), np.where(positive, 1, 2), 4],
        default=5,
    )


def _basis(t, D):
    """The functions ``c(t)`` and ``s(t)`` of the module docstring, for any sign of D."""
    t = np.asarray(t, dtype=float)
    D = np.asarray(D, dtype=float)
    w = np.sqrt(np.abs(D))
    with np.errstate(over="ignore", invalid="ignore"):
        c_osc, s_osc = np.cos(w * t), t * np.sinc(w * t / np.pi)
        c_hyp = np.cosh(w * t)
        s_hyp = np.where(w > 0, np.sinh(w * t) / np.where(w > 0, w, 1.0), t)
    c = np.where(D > 0, c_osc, np.where(D < 0, c_hyp, 1.0))
    s = np.where(D > 0, s_osc, np.where(D < 0, s_hyp, t))
    return c, s


def _times(a, x):
    """``a * x`` with ``0 * inf = 0`` (a zero initial condition contributes nothing)."""
    with np.errstate(invalid="ignore"):
        return np.where(a == 0, 0.0, a * x)


def closed_form(t, theta_0, theta_dot_0, omega_n2, b):
    """Closed-form response of Eq. 29 in every regime (Eqs. 33-36, 44-45, 29).

    Parameters
    ----------
    t : array_like
        Time [s].
    theta_0, theta_dot_0 : array_like
        Initial swing angle [rad] and rate [rad/s].
    omega_n2 : array_like
        ``omega_n^2`` of Eq. 32 [rad^2/s^2] (any sign).
    b : array_like
        Damping rate of Eq. 31 [1/s] (any sign).

    Returns
    -------
    theta, theta_dot, theta_ddot : ndarray
        [rad], [rad/s], [rad/s^2], broadcast over all inputs.
    """
    t = np.asarray(t, dtype=float)
    D = omega_n2 - b * b
    c, s = _basis(t, D)
    with np.errstate(over="ignore", invalid="ignore"):
        decay = np.exp(-b * t)
        k = theta_dot_0 + b * theta_0
        theta = decay * (_times(theta_0, c) + _times(k, s))
        theta_dot = decay * (_times(k, c) - _times(D * theta_0, s)) - _times(b, theta)
        theta_ddot = -2.0 * _times(b, theta_dot) - _times(omega_n2, theta)
    return theta, theta_dot, theta_ddot


def small_angle_rhs(t, y, b, omega_n2):
    """Right-hand side of Eq. 29 as a first-order system, ``y = (theta, theta_dot)``."""
    theta, theta_dot = y
    return np.array([theta_dot, -2.0 * b * theta_dot - omega_n2 * theta])


class SwingModel(NamedTuple):
    """Parameters of the linear time-domain model of the dumbbell, SI.

    ``omega_n2`` (Eq. 32) [rad^2/s^2], ``b`` (Eq. 31) [1/s], ``W_tot`` [N], ``m_tot``
    [kg], ``q_inf`` (equilibrium, Sec. III.E) [Pa], ``S_ref`` [m^2], ``C_N_alpha``
    [1/rad], ``damping_total`` (Eq. 25) [s/rad] and ``n_p``.
    """

    omega_n2: float
    b: float
    W_tot: float
    m_tot: float
    q_inf: float
    S_ref: float
    C_N_alpha: float
    damping_total: float
    n_p: float


def swing_forces(theta, theta_dot, m: SwingModel):
    """Aerodynamic resultants of the linear model at swing angle and rate [N].

    ``A_x = W_tot`` (Eq. 17 at the equilibrium dynamic pressure, Sec. III.E) and
    ``A_z`` of Eq. 26, broadcast to the shape of ``theta``.
    """
    A_z = aerodynamics.normal_force_linear(theta, theta_dot, m.q_inf, m.S_ref, m.C_N_alpha,
                                           m.damping_total, m.n_p)
    return np.full(np.shape(A_z), m.W_tot), A_z


def swing_response(t, theta_0, theta_dot_0, m: SwingModel):
    """The linear time-domain model: swing, forces and the acceleration of B*.

    theta from the closed form of Eq. 29 (:func:`closed_form`), the forces of
    :func:`swing_forces`, and B*'s acceleration from Eq. 12 -- what the closed-form
    response of Sec. IV.A and the linear Monte Carlo runner are made of; the reduced
    dumbbell integrates the same model (:func:`small_angle_rhs` with :func:`swing_forces`).

    Returns
    -------
    theta, theta_dot, theta_ddot, A_x, A_z, a_B1, a_B3 : ndarray
        [rad], [rad/s], [rad/s^2], [N], [N] and B*'s acceleration along b1, b3 [m/s^2].
    """
    theta, theta_dot, theta_ddot = closed_form(t, theta_0, theta_dot_0, m.omega_n2, m.b)
    A_x, A_z = swing_forces(theta, theta_dot, m)
    a_B1, a_B3 = dynamics.acceleration_mass_centre_b(theta, A_x, A_z, m.W_tot, m.m_tot)
    return theta, theta_dot, theta_ddot, A_x, A_z, a_B1, a_B3
