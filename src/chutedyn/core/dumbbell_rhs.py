"""Right-hand sides of the planar dumbbell (paper Eqs. 5, 13, 16, 19, 22-26, 29).

State ``y = (x, z, v_x, v_z, theta, theta_dot)``: position and velocity of the mass
centre B* along n1 (horizontal) and n3 (down), in m and m/s, then the swing angle
[rad] and its rate [rad/s] (Table 1 conventions, see :mod:`.kinematics`). Every
function here is pure and broadcasts: ``y`` may be a ``(6,)`` state or a ``(6, n)``
stack of states.

Two models share the state:

- :func:`rhs`, the *nonlinear* dumbbell: Eq. 13 for B* and Eq. 16 for theta, with
  ``A_x = n_p q S_ref C_A`` (Eq. 17) and ``A_z = -n_p q S_ref C_N`` (Eq. 18) evaluated at
  the instantaneous state. C_N is linear about trim with the unsteady term (Eq. 19),
  ``C_N = C_N_alpha (alpha - alpha_0) + C_N_alpha_dot theta_dot`` -- or, when the
  parameters carry a coefficient model (:class:`chutedyn.core.aero_models.AeroModel`:
  cubic or a table shaped like Fig. 1), ``C_N(alpha) + C_N_alpha_dot theta_dot`` and
  ``C_A(alpha)``, or with ``p.lag`` the curve at the lagged angle,
  ``C_N(alpha + tau theta_dot)`` with ``tau = C_N_alpha_dot / C_N_alpha``
  (:func:`chutedyn.core.aero_models.unsteady_coefficients`: Eq. 19 on the linear curve
  and about trim) -- and alpha is the angle
  of attack of the canopy particle P_C from its velocity relative to the air (Eq. 5
  for the velocity, Eq. 22's first equality without the small-angle step of Eq. 23):
  ``alpha = atan2(v_rel . b3, v_rel . b1)``. In steady trim (theta = 0, velocity V_inf
  along the flight path gamma = -alpha_0, Fig. 2c) this gives alpha = alpha_0, C_N = 0.
  The dynamic pressure is ``q = rho |v_rel|^2 / 2``; rho is a constant of the parameters
  or, when a ``density`` function is passed, that function of the canopy's altitude; then
  the entrapped-air part of m_C scales with ``rho / p.rho`` (the paper's conclusion 4;
  :func:`local_parameters`).
- :func:`rhs_reduced`, the paper's reduced dumbbell of Sec. IV.B (black curves of
  Figs. 11-12): theta from the linear Eq. 29 (b of Eq. 31, omega_n^2 of Eq. 32), B* from
  Eq. 13 with ``A_x = W_tot`` (equilibrium, Sec. III.E) and A_z of Eq. 26 at q_inf.

The capsule particle P_L carries no aerodynamic force in the paper (Sec. III.A); with a
drag area ``p.capsule_drag_area > 0`` (``[capsule] drag_area``), :func:`rhs` adds its drag
at P_L, ``-(1/2) rho |u_L| (C_D S) u_L`` with u_L the velocity of P_L relative to the air
(Eq. 5 at ``d = R_L``) and rho at P_L's altitude, to the translation and to theta's
equation (:func:`chutedyn.core.capsule_aero.dumbbell_capsule_accelerations`). The reduced
dumbbell and the linear analysis (Eqs. 29-36) stay the paper's, without it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from chutedyn.core import (
    aero_models,
    aerodynamics,
    apparent_mass,
    capsule_aero,
    dynamics,
    kinematics,
    linear,
)


class DumbbellParams(NamedTuple):
    """Parameters of the dumbbell right-hand sides: a plain tuple of floats (and an
    optional coefficient model), SI.

    Attributes
    ----------
    m_C : float
        Mass of all parachutes, dry plus entrapped air [kg].
    W_L : float
        Capsule weight [N] (capsule mass ``W_L / g``).
    W_C : float
        Dry weight of all parachutes [N].
    g : float
        Gravitational acceleration [m/s^2].
    L : float
        Distance from P_C to P_L [m].
    n_p : float
        Number of parachutes (the paper's factor 2 in Eqs. 17-18).
    S_ref : float
        Reference area of one parachute [m^2].
    C_A : float
        Axial force coefficient of one parachute.
    C_N_alpha : float
        Normal force slope at trim [1/rad].
    C_N_alpha_dot : float
        Unsteady derivative of Eq. 19 [s/rad] (not the total damping of Eq. 25).
    alpha_0 : float
        Trim angle of attack [rad].
    rho : float
        Air density of constant-density runs, and the density at which m_C holds its
        entrapped air [kg/m^3].
    L_C : float
        Distance from the pivot point Q to P_C, ``L - L_L`` (Eq. 41) [m]; used by the
        reduced model's total damping (Eq. 25).
    V_inf : float
        Speed of Q in steady descent (Eq. 20) [m/s]; used by the reduced model.
    wind_x, wind_z : float
        Constant wind velocity along n1 and n3 [m/s].
    aero : AeroModel or None
        Coefficient model C_N(alpha), C_A(alpha) of the nonlinear dumbbell; ``None``: the
        linear Eq. 19 with C_A, C_N_alpha, alpha_0 above.
    k_a, k_n : float
        Apparent-mass coefficients of the parachutes along b1 (the canopy axis, along the
        riser line) and b3 [-], on the enclosed-air volume (:func:`apparent_masses`);
        ``0.0``, the default: no apparent mass (the paper's model).
    capsule_drag_area : float
        Drag area ``C_D S`` of the capsule P_L [m^2] (:func:`capsule_drag`); ``0.0``, the
        default: none (the paper's model, Sec. III.A).
    """

    m_C: float
    W_L: float
    W_C: float
    g: float
    L: float
    n_p: float
    S_ref: float
    C_A: float
    C_N_alpha: float
    C_N_alpha_dot: float
    alpha_0: float
    rho: float
    L_C: float
    V_inf: float
    wind_x: float = 0.0
    wind_z: float = 0.0
    aero: object = None
    k_a: float = 0.0
    k_n: float = 0.0
    capsule_drag_area: float = 0.0
    lag: bool = False


def masses(p: DumbbellParams):
    """``(W_tot, m_tot, R_L, R_C)``: total weight [N], total mass [kg], Eqs. 3-4 [m]."""
    m_L = p.W_L / p.g
    R_L, R_C = dynamics.mass_centre_distances(p.m_C, m_L, p.L)
    return p.W_L + p.W_C, m_L + p.m_C, R_L, R_C


def apparent_masses(p: DumbbellParams):
    """``(m_axial, m_normal)``: apparent mass of the parachutes along b1 and b3 [kg],
    which Eqs. 12 and 15 gain at P_C
    (:func:`chutedyn.core.dynamics.accelerations_with_apparent_mass`).

    ``k rho V_enc`` with the enclosed volume ``V_enc = (m_C - W_C/g) / rho``
    (:func:`chutedyn.core.dynamics.enclosed_volume`; the same at every altitude, since
    :func:`local_parameters` scales the entrapped air with the density).
    """
    volume = dynamics.enclosed_volume(p.m_C - p.W_C / p.g, p.rho)
    return (dynamics.apparent_mass(p.k_a, p.rho, volume),
            dynamics.apparent_mass(p.k_n, p.rho, volume))


#: Altitude step of the central difference that gives the slope of a density function
#: (``rhs(..., density=...)``) for the apparent mass's density term [m].
DENSITY_STEP = 0.5


def enclosed_density_slope(y, p: DumbbellParams, density=None):
    """``d rho / d h`` at the canopy's altitude [kg/m^4]: 0 at constant density, else the
    central difference of ``density`` over :data:`DENSITY_STEP` (``p`` the reference
    parameters, before :func:`local_parameters`; the density of Sec. II)."""
    if density is None:
        return 0.0
    h = canopy_altitude(y, p)  # the altitude local_parameters reads the density at
    return (density(h + DENSITY_STEP) - density(h - DENSITY_STEP)) / (2.0 * DENSITY_STEP)


def apparent_mass_forces_b(y, p: DumbbellParams, drho_dh=0.0):
    """The apparent-mass forces of Lagrange's form on P_C and P_L, ``(b1, b3)`` pairs [N].

    :func:`chutedyn.core.apparent_mass.fluid_forces` with the canopy axis ``c = b1`` (from
    P_C towards P_L, Table 1), its rate ``-theta_dot b3`` (Eq. 1), the length ``L``, the
    canopy's air-relative velocity of :func:`canopy_air_velocity_b` and
    ``mu = rho V_enc`` at the local density ``p.rho`` (``p`` from :func:`local_parameters`),
    whose gradient is ``-V_enc drho_dh n3`` (n3 down; ``drho_dh`` [kg/m^4]). Components in
    the b basis (b1, b2, b3), n3 = cos(theta) b1 + sin(theta) b3.
    """
    u1, u3 = canopy_air_velocity_b(y, p)
    theta, theta_dot = y[4], y[5]
    volume = dynamics.enclosed_volume(p.m_C - p.W_C / p.g, p.rho)
    n3 = (np.cos(theta), 0.0, np.sin(theta))
    dmu_dz = -volume * drho_dh
    v_n3 = u1 * n3[0] + u3 * n3[2] + p.wind_z  # the canopy's velocity along n3
    zero = 0.0 * u1
    g, h = apparent_mass.fluid_forces(
        (u1, zero, u3), (1.0, 0.0, 0.0), (zero, zero, -theta_dot), p.L, p.rho * volume,
        (dmu_dz * n3[0], 0.0, dmu_dz * n3[2]), dmu_dz * v_n3, p.k_a, p.k_n)
    return (g[0], g[2]), (h[0], h[2])


def canopy_air_velocity_b(y, p: DumbbellParams):
    """Velocity of P_C relative to the air, components ``(b1, b3)`` (Eq. 5) [m/s].

    ``v^{P_C} - w = v^{B*} - w + R_C theta_dot b3`` with the constant wind ``w``.
    """
    _, _, vx, vz, theta, theta_dot = y
    _, _, _, R_C = masses(p)
    vB_b1, vB_b3 = kinematics.n_to_b(theta, vx - p.wind_x, vz - p.wind_z)
    return kinematics.point_velocity_b(vB_b1, vB_b3, -R_C, theta_dot)


def canopy_altitude(y, p: DumbbellParams):
    """Altitude of P_C above the origin, ``-(z - R_C cos(theta))`` [m] (Table 1; n3 down)."""
    _, _, _, R_C = masses(p)
    return -(y[1] - R_C * kinematics.b1_in_n(y[4])[1])


def capsule_altitude(y, p: DumbbellParams):
    """Altitude of P_L above the origin, ``-(z + R_L cos(theta))`` [m] (Table 1; n3 down)."""
    _, _, R_L, _ = masses(p)
    return -(y[1] + R_L * kinematics.b1_in_n(y[4])[1])


def capsule_air_velocity_n(y, p: DumbbellParams):
    """Velocity of P_L relative to the air, components ``(n1, n3)`` [m/s] (Eq. 5 at
    ``d = R_L``, minus the constant wind)."""
    _, _, vx, vz, theta, theta_dot = y
    _, _, R_L, _ = masses(p)
    vB_b1, vB_b3 = kinematics.n_to_b(theta, vx - p.wind_x, vz - p.wind_z)
    return kinematics.b_to_n(theta, *kinematics.point_velocity_b(vB_b1, vB_b3, R_L, theta_dot))


def capsule_drag(y, p: DumbbellParams, density=None):
    """Drag of the capsule P_L, components ``(n1, n3)`` [N]
    (:func:`chutedyn.core.capsule_aero.particle_drag`; none in the paper, Sec. III.A).

    ``density`` (altitude [m] -> [kg/m^3]) is taken at :func:`capsule_altitude`; ``None``:
    the constant ``p.rho``. Zero when ``p.capsule_drag_area`` is 0.
    """
    u1, u3 = capsule_air_velocity_n(y, p)
    rho = p.rho if density is None else density(capsule_altitude(y, p))
    d1, _, d3 = capsule_aero.particle_drag(rho, u1, 0.0 * u1, u3, p.capsule_drag_area)
    return d1, d3


def local_parameters(y, p: DumbbellParams, density=None) -> DumbbellParams:
    """Parameters at the canopy's altitude: density and entrapped-air mass (Sec. II).

    With ``density`` (a function of altitude [m] -> [kg/m^3]) the density is
    ``density(h)`` at :func:`canopy_altitude` and the entrapped air in m_C scales with it,
    ``m_C = W_C/g + (m_C,ref - W_C/g) rho / rho_ref`` with ``rho_ref = p.rho`` -- the air in
    the canopies is a volume of ambient air (the paper's conclusion 4). Without it, ``p``.
    """
    if density is None:
        return p
    rho = density(canopy_altitude(y, p))
    m_dry = p.W_C / p.g
    return p._replace(rho=rho, m_C=dynamics.mass_at_density(m_dry, p.m_C - m_dry, rho, p.rho))


def aerodynamics_state(y, p: DumbbellParams, density=None):
    """Angle of attack, dynamic pressure and forces of the nonlinear dumbbell.

    Parameters
    ----------
    y : array_like, shape (6,) or (6, n)
        State (module docstring), SI.
    p : DumbbellParams
        Parameters, SI.
    density : callable, optional
        ``density(h)`` -> air density [kg/m^3] at altitude ``h`` [m] (:func:`canopy_altitude`);
        ``None`` uses the constant ``p.rho`` (see :func:`local_parameters`).

    Returns
    -------
    alpha, q, A_x, A_z : ndarray
        Angle of attack at P_C [rad] (Eq. 22), dynamic pressure ``rho |v_rel|^2 / 2`` [Pa],
        axial force (Eq. 17) and normal force along b3 (Eqs. 18-19) [N].
    """
    p = local_parameters(y, p, density)
    v_b1, v_b3 = canopy_air_velocity_b(y, p)
    alpha = aerodynamics.angle_of_attack(v_b1, v_b3)
    q = 0.5 * p.rho * (v_b1 * v_b1 + v_b3 * v_b3)
    if p.aero is None:
        C_A = p.C_A
        C_N = aerodynamics.normal_force_coefficient(alpha, y[5], p.C_N_alpha,
                                                    p.C_N_alpha_dot, p.alpha_0)
    else:
        # the unsteady term of Eq. 19: added to the curve, or the curve at the lagged angle
        # of attack (p.lag; a slope of 0 passed means no lag)
        C_N, C_A = aero_models.lagged_coefficients(p.aero, alpha, y[5], p.C_N_alpha_dot,
                                                   p.C_N_alpha if p.lag else 0.0)
    A_x = aerodynamics.axial_force(q, p.S_ref, C_A, p.n_p)
    A_z = aerodynamics.normal_force(q, p.S_ref, C_N, p.n_p)
    return alpha, q, A_x, A_z


def _translation_rhs(y, p: DumbbellParams, A_x, A_z):
    """``(v_x, v_z, a_x, a_z)`` of B* from Eq. 13 [m/s, m/s^2]."""
    W_tot, m_tot, _, _ = masses(p)
    a_x, a_z = dynamics.acceleration_mass_centre_n(y[4], A_x, A_z, W_tot, m_tot)
    return y[2], y[3], a_x, a_z


def rhs(t, y, p: DumbbellParams, density=None):
    """Time derivative of the nonlinear dumbbell's state (Eqs. 13, 16-19, 22).

    With apparent-mass coefficients (``p.k_a``, ``p.k_n`` not both 0) the accelerations
    are :func:`chutedyn.core.dynamics.accelerations_with_apparent_mass` (Eqs. 12 and 15
    with the canopy's added mass); without, Eqs. 13 and 16 as the paper writes them.

    Parameters
    ----------
    t : float
        Time [s] (the system is autonomous; kept for ``solve_ivp``).
    y : array_like, shape (6,) or (6, n)
        ``(x, z, v_x, v_z, theta, theta_dot)`` [m, m, m/s, m/s, rad, rad/s].
    p : DumbbellParams
        Parameters, SI.
    density : callable, optional
        Density of altitude (see :func:`aerodynamics_state`); ``None``: constant ``p.rho``.

    Returns
    -------
    ndarray
        ``(v_x, v_z, a_x, a_z, theta_dot, theta_ddot)``, the shape of ``y``.
    """
    drag = capsule_drag(y, p, density) if p.capsule_drag_area > 0 else None
    p_ref = p
    p = local_parameters(y, p, density)
    _, _, A_x, A_z = aerodynamics_state(y, p)
    m_axial, m_normal = apparent_masses(p) if p.k_a or p.k_n else (0.0, 0.0)
    if p.k_a or p.k_n:  # the canopy's apparent mass couples translation and rotation
        f_C, f_L = apparent_mass_forces_b(y, p, enclosed_density_slope(y, p_ref, density))
        a_x, a_z, theta_ddot = dynamics.accelerations_with_apparent_mass(
            y[4], y[5], A_x, A_z, p.W_L + p.W_C, p.m_C, p.W_L / p.g, p.g, p.W_C, p.L,
            m_axial, m_normal, f_C, f_L)
    else:
        theta_ddot = dynamics.theta_ddot(y[4], A_z, p.m_C, p.g, p.W_C, p.L)
        _, _, a_x, a_z = _translation_rhs(y, p, A_x, A_z)
    if drag is not None:  # the capsule's drag at P_L: it adds (the equations are linear)
        da_x, da_z, dth = capsule_aero.dumbbell_capsule_accelerations(
            y[4], drag[0], drag[1], p.m_C, p.W_L / p.g, p.L, m_axial, m_normal)
        a_x, a_z, theta_ddot = a_x + da_x, a_z + da_z, theta_ddot + dth
    return np.array([y[2], y[3], a_x, a_z, y[5], theta_ddot])


def reduced_model(p: DumbbellParams) -> linear.SwingModel:
    """The linear time-domain model of the reduced dumbbell (:class:`linear.SwingModel`).

    q_inf from equilibrium ``W_tot = n_p q_inf S_ref C_A`` (Sec. III.E), the total damping
    ``C_N_alpha_dot + C_N_alpha L_C / V_inf`` (Eq. 25), b (Eq. 31) and omega_n^2 (Eq. 32).
    """
    W_tot, m_tot, _, _ = masses(p)
    q_inf = aerodynamics.equilibrium_dynamic_pressure(W_tot, p.S_ref, p.C_A, p.n_p)
    total = aerodynamics.total_damping(p.C_N_alpha_dot, p.C_N_alpha, p.L_C, p.V_inf)
    b = linear.damping_rate(W_tot, p.m_C, p.L, p.C_A, total)
    omega_n2 = linear.natural_frequency_squared(p.m_C, p.g, p.W_C, p.L, W_tot, p.C_A,
                                                p.C_N_alpha)
    return linear.SwingModel(omega_n2, b, W_tot, m_tot, q_inf, p.S_ref, p.C_N_alpha, total,
                             p.n_p)


def reduced_aerodynamics_state(y, p: DumbbellParams):
    """Angle of attack, dynamic pressure and forces of the reduced dumbbell.

    Returns
    -------
    alpha, q, A_x, A_z : ndarray
        ``alpha = alpha_0 + theta + L_C theta_dot / V_inf`` (Eqs. 23-24) [rad], ``q = q_inf``
        [Pa], and the forces of the linear model (:func:`linear.swing_forces`): ``A_x =
        W_tot`` (Eq. 17 in equilibrium) and A_z of Eq. 26 [N].
    """
    theta, theta_dot = y[4], y[5]
    model = reduced_model(p)
    alpha = aerodynamics.angle_of_attack_small(p.alpha_0 + theta, theta_dot, p.L_C, p.V_inf)
    q = np.full_like(np.asarray(theta, dtype=float), model.q_inf)
    A_x, A_z = linear.swing_forces(theta, theta_dot, model)
    return alpha, q, A_x, A_z


def rhs_reduced(t, y, p: DumbbellParams):
    """Time derivative of the reduced dumbbell's state (Eqs. 13, 17, 26, 29).

    Same state, parameters and return value as :func:`rhs`; theta obeys the linear
    Eq. 29, ``theta_ddot = -2 b theta_dot - omega_n^2 theta``, independent of translation
    (the model of :func:`linear.swing_response`, integrated).
    """
    model = reduced_model(p)
    A_x, A_z = linear.swing_forces(y[4], y[5], model)
    rotation = linear.small_angle_rhs(t, (y[4], y[5]), model.b, model.omega_n2)
    return np.array([*_translation_rhs(y, p, A_x, A_z), *rotation])


def trim_velocity(p: DumbbellParams):
    """Ground velocity ``(v_x, v_z)`` of B* in steady trim [m/s] (Eq. 20 at theta = 0).

    Speed V_inf relative to the air along the flight path gamma = -alpha_0, i.e.
    ``V_inf (cos(alpha_0) b1 + sin(alpha_0) b3)`` with b1 = n3, b3 = -n1, plus the wind.
    """
    v_x, v_z = kinematics.b_to_n(0.0, p.V_inf * np.cos(p.alpha_0), p.V_inf * np.sin(p.alpha_0))
    return v_x + p.wind_x, v_z + p.wind_z


def trim_state(p: DumbbellParams, x=0.0, z=0.0):
    """Steady gliding trim ``(x, z, v_x, v_z, theta, 0)`` of both models (Sec. IV.B, Eq. 20).

    Without apparent mass (or with ``k_a == k_n``) and without capsule drag, theta = 0 and
    the velocity is
    :func:`trim_velocity`: an equilibrium of :func:`rhs` (zero acceleration) when ``rho``
    and ``V_inf`` satisfy ``W_tot = n_p (rho V_inf^2 / 2) S_ref C_A``, and always of
    :func:`rhs_reduced`. With ``k_a != k_n`` the apparent mass's steady couple (Munk's,
    :mod:`chutedyn.core.apparent_mass`) turns the line towards the relative wind, and the
    capsule's drag (``p.capsule_drag_area > 0``) slows the descent and tilts the line; the
    trim is then the zero of :func:`rhs`'s accelerations in ``(v_x, v_z, theta)`` at
    ``theta_dot = 0``, solved from the paper's trim (``scipy.optimize.root``; refused
    with a ValueError unless the residual is below 1e-12 of g and of ``g / L``).
    """
    y = np.array([x, z, *trim_velocity(p), 0.0, 0.0])
    if p.k_a == p.k_n and p.capsule_drag_area == 0.0:
        return y
    from scipy.optimize import root

    scale = np.array([p.V_inf, p.V_inf, 1.0])
    res_scale = np.array([p.g, p.g, p.g / p.L])

    def residual(s):
        state = np.array([x, z, *(s[:2] * scale[:2]), s[2], 0.0])
        return rhs(0.0, state, p)[[2, 3, 5]] / res_scale

    sol = root(residual, y[[2, 3, 4]] / scale, method="hybr", tol=1e-13)
    if np.max(np.abs(residual(sol.x))) > 1e-12:
        raise ValueError(f"no dumbbell trim with apparent mass k_a = {p.k_a!r}, "
                         f"k_n = {p.k_n!r} and capsule drag area "
                         f"{p.capsule_drag_area!r} m^2: {sol.message}")
    return np.array([x, z, *(sol.x[:2] * scale[:2]), sol.x[2], 0.0])
