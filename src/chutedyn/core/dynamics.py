"""Forces and dynamics of the dumbbell (paper Eqs. 3-4 and 9-16).

Forces (Eqs. 9-10): on the capsule particle P_L its weight ``W_L n3`` and the internal
force ``-T b1``; on the parachute particle P_C the dry weight ``W_C n3``, ``+T b1`` and the
aerodynamic force ``-A_x b1 + A_z b3``. The weight of entrapped air is balanced by
buoyancy, but its mass is in m_C.
"""

from __future__ import annotations

import numpy as np


def mass_at_density(m_dry, m_air, rho, rho_ref):
    """Parachute mass with its entrapped air at density ``rho`` [kg].

    ``m_dry + m_air rho / rho_ref``: the entrapped air fills the same canopy volume at
    every altitude, so its mass ``m_air`` (at density ``rho_ref``) scales with the density;
    the dry mass does not change. With ``m_dry = W_C / g`` and ``m_air = m_C - W_C / g``
    this is the m_C of Eqs. 3-16 at the local density.
    """
    return m_dry + m_air * rho / rho_ref


def mass_centre_distances(m_C, m_L, L):
    """Distances ``(R_L, R_C)`` from B* to P_L and to P_C (Eqs. 3-4) [m]."""
    m = m_C + m_L
    return m_C / m * L, m_L / m * L


def acceleration_mass_centre_b(theta, A_x, A_z, W_tot, m_tot):
    """Acceleration of B* in N, components ``(b1, b3)`` (Eq. 12) [m/s^2].

    Parameters
    ----------
    theta : array_like
        Swing angle [rad].
    A_x, A_z : array_like
        Aerodynamic axial and normal force resultants (Eqs. 17-18) [N].
    W_tot : array_like
        Total weight ``W_L + W_C`` [N].
    m_tot : array_like
        Total mass ``m_C + m_L`` [kg].
    """
    return (W_tot * np.cos(theta) - A_x) / m_tot, (W_tot * np.sin(theta) + A_z) / m_tot


def acceleration_mass_centre_n(theta, A_x, A_z, W_tot, m_tot):
    """Acceleration of B* in N, components ``(n1, n3)`` (Eq. 13) [m/s^2]."""
    s, c = np.sin(theta), np.cos(theta)
    return -(A_x * s + A_z * c) / m_tot, (W_tot - A_x * c + A_z * s) / m_tot


def theta_ddot(theta, A_z, m_C, g, W_C, L):
    """Angular acceleration of the dumbbell (Eq. 16) [rad/s^2].

    ``theta_ddot = -[(m_C g - W_C) sin(theta) - A_z] / (m_C L)``, which is Eq. 15 with
    ``m_C R_C = m_L R_L`` and ``W_L = m_L g``.
    """
    return -((m_C * g - W_C) * np.sin(theta) - A_z) / (m_C * L)


def central_inertia(m_C, m_L, L):
    """Central moment of inertia of B about b2, ``m_C R_C^2 + m_L R_L^2`` (Eq. 15) [kg m^2]."""
    R_L, R_C = mass_centre_distances(m_C, m_L, L)
    return m_C * R_C**2 + m_L * R_L**2
