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


# --- apparent (added) mass of the canopies (docs/apparent-mass.md) ----------------------

def enclosed_volume(m_air, rho_ref):
    """Volume of the air a canopy encloses, ``m_air / rho_ref`` [m^3].

    ``m_air`` is the entrapped-air mass [kg] at the density ``rho_ref`` [kg/m^3] at which
    the scenario states it (:func:`mass_at_density`): the part of Table 2's m_C above the
    dry mass, ``m_C - W_C / g``. The volume does not change with altitude.
    """
    return m_air / rho_ref


#: The power of the drag-area fraction that gives a filling canopy's enclosed volume
#: (:func:`volume_fraction`) [-].
VOLUME_POWER = 1.5


def volume_fraction(f, f_rate):
    """Enclosed volume of a canopy filled to the drag-area fraction ``f`` [-], as a
    fraction of the open canopy's (:func:`enclosed_volume`), and its rate [1/s].

    ``f^p`` and ``p f^(p - 1) f_rate`` with ``p`` = :data:`VOLUME_POWER`, ``f_rate`` the
    fraction's rate [1/s]: a canopy of drag area ``f S`` taken as the open canopy scaled
    in every length by ``sqrt(f)`` (an assumption of this package, docs/deployment.md:
    the area grows as a length squared, the volume as its cube). Both are 0 for the packed
    canopy, ``f = 0``. A deploying canopy's entrapped air (in m_C, the paper's Sec. III.C)
    and its apparent mass scale with it.
    """
    return f ** VOLUME_POWER, VOLUME_POWER * f ** (VOLUME_POWER - 1.0) * f_rate


def apparent_mass(k, rho, volume):
    """Apparent (added) mass ``k rho V`` of a canopy in one direction [kg].

    ``k`` is the dimensionless coefficient of that direction (axial ``k_a`` along the
    canopy axis, normal ``k_n`` across it), ``rho`` the local air density [kg/m^3] and
    ``volume`` the enclosed volume of :func:`enclosed_volume` [m^3]. It is the mass of
    outside air that the canopy drags along when it accelerates relative to the air, on top
    of the entrapped air that the m_C of Eqs. 3-16 already holds.
    """
    return k * rho * volume


def spheroid_added_mass_coefficients(aspect):
    """Potential-flow added-mass coefficients ``(k_axial, k_transverse)`` of a spheroid.

    The paper (Sec. III) has no apparent mass; these are the reference coefficients of
    docs/apparent-mass.md.

    ``aspect`` is ``c / a`` [-], the semi-axis along the axis of symmetry over the
    equatorial one (< 1 oblate, 1 a sphere, > 1 prolate). The coefficients are those of
    the ideal (potential) flow about the spheroid, on its own volume
    ``(4/3) pi a^2 c``: ``k = alpha_0 / (2 - alpha_0)`` with Lamb's integrals ``alpha_0``
    along the axis and ``beta_0 = 1 - alpha_0 / 2`` across it (H. Lamb, *Hydrodynamics*,
    6th ed., 1932, Ch. V, the translating ellipsoid; tabulated for airships by
    L. B. Tuckerman, "Inertia factors of ellipsoids for use in airship design", NACA
    Report 210, 1925). The sphere gives ``(1/2, 1/2)``.
    """
    c = np.asarray(aspect, dtype=float)
    if np.any(~(c > 0)) or np.any(~np.isfinite(c)):
        raise ValueError(f"aspect = {aspect!r}: must be finite and > 0")
    with np.errstate(invalid="ignore", divide="ignore"):
        e2 = np.where(c < 1.0, 1.0 - c * c, 1.0 - 1.0 / (c * c))  # eccentricity squared
        e = np.sqrt(e2)
        oblate = (2.0 / e2) * (1.0 - np.sqrt(1.0 - e2) * np.arcsin(e) / e)
        prolate = (2.0 * (1.0 - e2) / (e2 * e)) * (0.5 * np.log((1.0 + e) / (1.0 - e)) - e)
    alpha0 = np.where(np.abs(c - 1.0) < 1e-9, 2.0 / 3.0, np.where(c < 1.0, oblate, prolate))
    beta0 = 1.0 - alpha0 / 2.0
    k_axial, k_transverse = alpha0 / (2.0 - alpha0), beta0 / (2.0 - beta0)
    if np.ndim(aspect) == 0:
        return float(k_axial), float(k_transverse)
    return k_axial, k_transverse


def accelerations_with_apparent_mass(theta, theta_dot, A_x, A_z, W_tot, m_C, m_L, g, W_C,
                                     L, m_axial, m_normal, f_C=(0.0, 0.0), f_L=(0.0, 0.0)):
    """Accelerations of the dumbbell whose canopy particle carries an apparent mass.

    The apparent mass acts on P_C alone, ``m_axial`` along b1 (the canopy axis, along
    the riser line) and ``m_normal`` along b3, against the acceleration of P_C relative
    to the air (in a constant wind, its acceleration in N, Eqs. 7-8):
    ``F_a = -m_axial (a^PC . b1) b1 - m_normal (a^PC . b3) b3``, with
    ``a^PC . b1 = a^B* . b1 + R_C theta_dot^2`` and ``a^PC . b3 = a^B* . b3 + R_C theta_ddot``.
    Adding F_a to Eq. 12 and to the moment of Eq. 15 gives, with ``m = m_C + m_L``,
    ``F3 = W_tot sin(theta) + A_z`` and ``G = A_z - (m_C g - W_C) sin(theta)``,

    - ``(m + m_axial) a^B*.b1 = W_tot cos(theta) - A_x - m_axial R_C theta_dot^2``;
    - ``(m + m_normal) a^B*.b3 + m_normal R_C theta_ddot = F3`` and
      ``m_normal a^B*.b3 + (m_C L + m_normal R_C) theta_ddot = G``,

    whose solution (the determinant is ``L m (m_C + m_normal)``) is
    ``theta_ddot = [(m + m_normal) G - m_normal F3] / (L m (m_C + m_normal))`` and
    ``a^B*.b3 = [(m_C L + m_normal R_C) F3 - m_normal R_C G] / (L m (m_C + m_normal))``.
    With no apparent mass these are Eqs. 12 and 16.

    The velocity-dependent forces of the consistent (Lagrangian) form,
    :func:`chutedyn.core.apparent_mass.fluid_forces`, enter as ``f_C = (g . b1, g . b3)``
    on P_C and ``f_L = (h . b1, h . b3)`` on P_L [N]: the b1 equation gains
    ``g.b1 + h.b1``, ``F3`` gains ``g.b3 + h.b3`` and, from their moments about B*
    (``-R_C b1`` and ``+R_L b1`` from it, Eqs. 3-4), ``G`` gains
    ``g.b3 - (R_L / R_C) h.b3``.

    Parameters
    ----------
    theta, theta_dot : array_like
        Swing angle [rad] and rate [rad/s].
    A_x, A_z : array_like
        Aerodynamic forces of Eqs. 17-18 [N].
    W_tot : array_like
        ``W_L + W_C`` [N].
    m_C, m_L : array_like
        Parachute mass (dry plus entrapped air) and capsule mass [kg].
    g : array_like
        Gravitational acceleration [m/s^2].
    W_C : array_like
        Dry weight of the parachutes [N].
    L : array_like
        Distance P_C to P_L [m].
    m_axial, m_normal : array_like
        Apparent mass of the parachutes along b1 and b3 [kg] (:func:`apparent_mass`).
    f_C, f_L : pair of array_like
        Components along b1 and b3 of the apparent-mass forces beyond ``-M_a a`` on P_C
        and on P_L [N] (above); zero by default.

    Returns
    -------
    a_n1, a_n3, theta_ddot : ndarray
        Acceleration of B* in N along n1 and n3 [m/s^2] and the angular acceleration
        [rad/s^2].
    """
    s, c = np.sin(theta), np.cos(theta)
    m = m_C + m_L
    R_C = m_L / m * L  # Eq. 4
    a1 = (W_tot * c - A_x - m_axial * R_C * theta_dot**2 + f_C[0] + f_L[0]) / (m + m_axial)
    F3 = W_tot * s + A_z + f_C[1] + f_L[1]
    G = A_z - (m_C * g - W_C) * s + f_C[1] - (m_C / m_L) * f_L[1]  # R_L / R_C = m_C / m_L
    det = L * m * (m_C + m_normal)
    th_ddot = ((m + m_normal) * G - m_normal * F3) / det
    a3 = ((m_C * L + m_normal * R_C) * F3 - m_normal * R_C * G) / det
    return a1 * s - a3 * c, a1 * c + a3 * s, th_ddot
