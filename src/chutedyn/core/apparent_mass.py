"""The canopy's apparent (added) mass in the consistent, energy-conserving form.

A canopy moving at ``u`` [m/s] relative to the air sets the outside air moving; in ideal
(potential) flow that air's kinetic energy is (Lamb, *Hydrodynamics*, 6th ed., 1932,
Ch. VI, Arts. 117-124, Kirchhoff's equations of a body in a liquid)

    T_f = 1/2 u . M_a u,      M_a = mu [k_n I + (k_a - k_n) c c^T],      mu = rho V_enc

with ``c`` the unit canopy axis (the riser direction, from the canopy towards the
attachment point: the paper's b1), ``k_a`` and ``k_n`` the coefficients along and across
it [-], ``rho`` the local density [kg/m^3] and ``V_enc`` the enclosed volume [m^3]
(:func:`chutedyn.core.dynamics.enclosed_volume`). For a particle canopy on a riser the
axis is set by positions, ``c = (r_att - r_i) / |r_att - r_i|``, and ``mu`` by the
canopy's altitude, so ``T_f`` depends on the canopy's velocity and on the positions of
the canopy and of the attachment point, never on the attachment point's velocity.
Taking ``T_f`` into the system's Lagrangian, Lagrange's equations give

- for the canopy: ``m a + d/dt(M_a u) - dT_f/dr_i = F``, i.e.
  ``(m I + M_a) a = F + g`` with ``g = -(dM_a/dt) u + dT_f/dr_i`` (:func:`fluid_forces`);
- for whatever carries the attachment point: the generalised force of a force
  ``h = dT_f/dr_att`` applied at that point (force and, on a rigid capsule, moment).

Here ``dM_a/dt u = (mu_dot / mu) M_a u + mu (k_a - k_n) [(c . u) c_dot + (c_dot . u) c]``,
``dT_f/dr_att = mu (k_a - k_n) (c . u) u_perp / l`` (``u_perp = u - (c . u) c``, ``l`` the
riser length), and ``dT_f/dr_i = -dT_f/dr_att + (T_f / mu) grad(mu)``. The pair
``-h`` on the canopy, ``+h`` at the attachment point is a couple of moment
``mu (k_a - k_n) (c . u) |u_perp|``: Munk's moment of a body translating at an angle to
its axis (M. M. Munk, "The aerodynamic forces on airship hulls", NACA Report 184, 1924),
here carried by the riser line. With no other forces the system's kinetic energy plus
``T_f`` is constant (tests/core/test_apparent_mass_core.py,
tests/simulation/test_apparent_mass.py).

The air's own acceleration is taken as zero: the steady horizontal winds chutedyn flies
do not accelerate the air, and the wind's gradient along the canopy's path is left out of
``u`` (an assumption: the added-mass force of a body in a non-uniform stream involves the
fluid's acceleration ``Dw/Dt``, zero here; T. R. Auton, J. C. R. Hunt and M. Prud'homme,
"The force exerted on a body in inviscid unsteady non-uniform rotational flow", J. Fluid
Mech. 197, 1988).

Every function takes and returns plain floats or 3-tuples (components in any one
orthonormal frame), so the compiled multibody model (:mod:`chutedyn.simulation.multibody.physics`)
and the broadcasting dumbbell (:mod:`chutedyn.core.dumbbell_rhs`) share them; SI units.
"""

from __future__ import annotations


def fluid_kinetic_energy(u, c, mu, k_a, k_n):
    """Kinetic energy ``T_f = 1/2 u . M_a u`` of the air the canopy moves [J] (beyond the
    entrapped air of the paper's Sec. III.C; Lamb 1932, Ch. VI).

    Parameters
    ----------
    u : 3-tuple
        Canopy velocity relative to the air [m/s].
    c : 3-tuple
        Unit canopy axis [-].
    mu : float
        ``rho V_enc`` [kg].
    k_a, k_n : float
        Coefficients along and across the axis [-].
    """
    cu = c[0] * u[0] + c[1] * u[1] + c[2] * u[2]
    uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
    return 0.5 * mu * (k_n * uu + (k_a - k_n) * cu * cu)


def fluid_momentum(u, c, mu, k_a, k_n):
    """The air's impulse ``M_a u = mu [k_n u + (k_a - k_n) (c . u) c]`` [kg m/s] (3-tuple;
    module docstring, beyond the paper's Sec. III.C)."""
    cu = c[0] * u[0] + c[1] * u[1] + c[2] * u[2]
    d = (k_a - k_n) * cu
    return (mu * (k_n * u[0] + d * c[0]), mu * (k_n * u[1] + d * c[1]),
            mu * (k_n * u[2] + d * c[2]))


def axis_rate(c, v_att, v_i, length):
    """Rate ``dc/dt = (I - c c^T)(v_att - v_i) / l`` of the unit axis ``c`` pointing from
    the canopy (velocity ``v_i``) to the attachment point (``v_att``) [1/s] (3-tuple);
    ``length`` is ``l = |r_att - r_i|`` [m]; in the dumbbell ``-theta_dot b3`` (Eq. 1)."""
    dx, dy, dz = v_att[0] - v_i[0], v_att[1] - v_i[1], v_att[2] - v_i[2]
    dc = c[0] * dx + c[1] * dy + c[2] * dz
    return ((dx - dc * c[0]) / length, (dy - dc * c[1]) / length, (dz - dc * c[2]) / length)


def fluid_forces(u, c, c_dot, length, mu, grad_mu, mu_dot, k_a, k_n):
    """The velocity-dependent apparent-mass forces of Lagrange's equations with ``T_f``
    (module docstring; added to the forces of the paper's Sec. III.C).

    Parameters
    ----------
    u : 3-tuple
        Canopy velocity relative to the air [m/s].
    c, c_dot : 3-tuple
        Unit canopy axis [-] (towards the attachment point) and its rate [1/s]
        (:func:`axis_rate`).
    length : float
        Distance from the canopy to the attachment point [m].
    mu : float
        ``rho V_enc`` at the canopy [kg].
    grad_mu : 3-tuple
        Gradient of ``mu`` with the canopy's position, ``V_enc grad(rho)`` [kg/m].
    mu_dot : float
        Its rate along the canopy's path, ``grad_mu . v_i`` [kg/s].
    k_a, k_n : float
        Coefficients along and across the axis [-].

    Returns
    -------
    g : 3-tuple
        Force on the canopy beyond ``-M_a a``: ``-(dM_a/dt) u + dT_f/dr_i`` [N]; the
        canopy's equation is ``(m I + M_a) a = F + g`` (module docstring).
    h : 3-tuple
        Force at the attachment point, ``dT_f/dr_att = mu (k_a - k_n) (c . u) u_perp / l``
        [N].
    """
    dk = k_a - k_n
    cu = c[0] * u[0] + c[1] * u[1] + c[2] * u[2]
    cdu = c_dot[0] * u[0] + c_dot[1] * u[1] + c_dot[2] * u[2]
    uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
    s = mu * dk * cu / length  # the Munk pair, per unit u_perp
    hx, hy, hz = s * (u[0] - cu * c[0]), s * (u[1] - cu * c[1]), s * (u[2] - cu * c[2])
    t_per_mu = 0.5 * (k_n * uu + dk * cu * cu)  # T_f / mu
    gx = (-mu_dot * (k_n * u[0] + dk * cu * c[0]) - mu * dk * (cu * c_dot[0] + cdu * c[0])
          - hx + t_per_mu * grad_mu[0])
    gy = (-mu_dot * (k_n * u[1] + dk * cu * c[1]) - mu * dk * (cu * c_dot[1] + cdu * c[1])
          - hy + t_per_mu * grad_mu[1])
    gz = (-mu_dot * (k_n * u[2] + dk * cu * c[2]) - mu * dk * (cu * c_dot[2] + cdu * c[2])
          - hz + t_per_mu * grad_mu[2])
    return (gx, gy, gz), (hx, hy, hz)


def axisymmetric_solve(f, c, m, m_axial, m_normal):
    """Solve ``(m I + m_axial c c^T + m_normal (I - c c^T)) a = f`` for ``a`` [m/s^2].

    ``a = (f . c) c / (m + m_axial) + (f - (f . c) c) / (m + m_normal)``: the canopy's
    mass ``m`` [kg] and its apparent masses along and across the unit axis ``c`` [kg],
    ``f`` the force [N] (3-tuple); with no apparent mass, Newton's law of Sec. III.
    """
    fc = f[0] * c[0] + f[1] * c[1] + f[2] * c[2]
    inv_a = 1.0 / (m + m_axial)
    inv_n = 1.0 / (m + m_normal)
    return (fc * c[0] * inv_a + (f[0] - fc * c[0]) * inv_n,
            fc * c[1] * inv_a + (f[1] - fc * c[1]) * inv_n,
            fc * c[2] * inv_a + (f[2] - fc * c[2]) * inv_n)
