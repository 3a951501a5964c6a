"""The multibody right-hand side: the one source of the model's physics (compiled).

State ``y`` (SI, N axes, n3 down, origin O on the ground):

- capsule: ``r_L`` (0:3), ``v_L`` (3:6) of its mass centre; for the rigid capsule also the
  attitude quaternion ``q = (q0, q1, q2, q3)`` (6:10, scalar first, body -> N) and the
  body-axis angular velocity ``omega`` (10:13);
- canopy ``i``: ``r_i``, ``v_i`` at ``base + 6 i`` with ``base = 6`` or ``13``.

The compiled model ``M`` is a :class:`Model`, a named tuple of arrays that numba passes
to compiled functions (built by :mod:`.model`); the scalar parameters ``M.P`` are read
through the indices ``P_*`` below.

The capsule kind is a compile-time choice: :func:`attachment` and
:func:`rigid_body_rates` test ``J is None``, a branch numba resolves from the argument's
type and prunes, so the particle model is compiled without the rigid body's code and
the rigid one without the particle's shortcut (each kind compiles on its first use; a
cold particle run compiles some 1.5 s less than with a run-time branch).

:func:`integrate` flies the model with the generic compiled integrator
(:func:`.integrator.dopri5`), passing it the model's functions: :func:`evaluate_at`, the
event :func:`ground` and the observer :func:`track_peak` (the peak riser tensions).

Forces (docs/multibody.md): on each canopy the riser tension ``T c1`` (``c1`` the unit
vector from the canopy to the attachment point, the paper's b1), the axial force
``-q S C_A c1`` (Eq. 17 per canopy), the normal force ``-q S C_N n`` with ``n`` the unit
vector of the air-relative velocity's part normal to ``c1`` (Eq. 18: ``n = b3`` in the
plane, so ``A_z = -q S C_N``; C_N with its unsteady term, added or, with a lag ``P_LAG``,
the curve at ``alpha + P_LAG alpha_dot``:
:func:`chutedyn.core.aero_models.unsteady_coefficients`), the dry weight, and the contact
repulsion of the other
canopies (pushing only, zero beyond the range ``P_RC``:
:mod:`chutedyn.core.cluster_contact`), with the axial force
times the cluster's drag efficiency ``P_ETA``; the canopy's
mass is its dry mass plus entrapped air scaled by the local density (conclusion 4). On
the capsule its weight, the risers' pull and, with ``[capsule] drag_area > 0``, its
aerodynamics (:func:`capsule_loads`, :mod:`chutedyn.core.capsule_aero`): the particle's
drag at the mass centre, or the rigid capsule's axial and normal force and pitching
moment from its table, at the moment reference point.

Deployment (optional, ``P_NSTAGE > 0``; docs/deployment.md): each canopy's drag area and
entrapped air follow a schedule in time, which ``P`` holds after its scalars
(:data:`NS`, :func:`area_fraction`, :func:`evaluate_at`); without one the model is
autonomous and :func:`evaluate` is the right-hand side of every caller but the integrator.

Apparent mass (optional, ``P_KA``, ``P_KN`` not both 0; docs/apparent-mass.md): the
kinetic energy of the air each canopy moves, ``T_f = 1/2 u . M_a u`` with
``M_a = k_a rho V_enc c1 c1 + k_n rho V_enc (I - c1 c1)`` (``c1`` its axis, the riser
direction; ``u`` its velocity relative to the air; ``rho`` the local density), is part of
the Lagrangian (:mod:`chutedyn.core.apparent_mass`): the canopy's equation is
``(m I + M_a) a = F + g`` with ``g = -(dM_a/dt) u + dT_f/dr_i``, and the attachment point
carries ``h = dT_f/dr_att`` (added to the risers' pull on the capsule, so it acts at the
attachment point, force and moment). ``T_f`` depends on the capsule's position only, so the
capsule couples to the canopies through forces alone. With a deployment schedule ``V_enc``
is the filling canopy's (:func:`chutedyn.core.dynamics.volume_fraction`), and ``dM_a/dt``
holds its growth: the rate of change of the apparent-mass momentum during filling
(docs/deployment.md).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from chutedyn.base.compiled import kernel
from chutedyn.core import apparent_mass as _am
from chutedyn.core import capsule_aero, dynamics
from chutedyn.core.aero_models import coefficients, unsteady_coefficients
from chutedyn.core.atmosphere import density_slope_at, environment_at
from chutedyn.core.cluster_contact import repulsion_shape
from chutedyn.simulation.multibody.integrator import dopri5

# indices into the scalar parameter vector P
P_N = 0          # number of canopies
P_RIGID = 1      # 1.0 for the 6-DOF capsule
P_G = 2          # gravitational acceleration [m/s^2]
P_ML = 3         # capsule mass [kg]
P_MDRY = 4       # dry mass of one canopy [kg]
P_MAIR = 5       # entrapped-air mass of one canopy at density P_RHOREF [kg]
P_RHOREF = 6     # density at which P_MAIR holds [kg/m^3]
P_S = 7          # reference area of one canopy [m^2]
P_K = 8          # riser stiffness [N/m]
P_C = 9          # riser damping [N s/m]
P_LAG = 10       # lag time of the unsteady term, C_N_alpha_dot / C_N_alpha [s]; 0: added
P_MODEL = 11     # coefficient model code (aero_models.MODELS)
P_A0 = 12        # trim angle of the analytic models [rad]
P_SLOPE = 13     # C_N_alpha of the analytic models [1/rad]
P_CNAD = 14      # unsteady derivative C_N_alpha_dot [s/rad]
P_CA = 15        # C_A of the analytic models
P_CDS = 16       # capsule drag area [m^2]
P_H0 = 17        # environment table: lowest altitude [m]
P_DH = 18        # environment table: spacing [m]
P_KA = 19        # apparent-mass coefficient along the riser (canopy axis) [-]
P_KN = 20        # apparent-mass coefficient across the riser [-]
P_FC = 21        # contact strength F_c [N] (core.cluster_contact)
P_RC = 22        # contact range R [m]
P_ETA = 23       # cluster drag efficiency, factor on each canopy's C_A [-]
P_NSTAGE = 24    # deployment: stages of each canopy's schedule (0: open canopies, no schedule)
P_EVENT_H = 25   # the capsule's altitude where :func:`ground` fires [m] (0: the ground)
# 26 .. 28: free
P_CAP_S = 29     # rigid capsule: reference area of its table, (C_D S) / C_A(0) [m^2]
P_CAP_D = 30     # rigid capsule: reference length of its table (diameter) [m]
NP = 37          # 31-36: free

#: The deployment schedule (:func:`area_fraction`): with ``P[P_NSTAGE] = K > 0``, ``P``
#: goes on after its ``NP`` scalars with ``NS`` values for each stage ``k`` of each
#: canopy ``i``, from ``P[NP + NS (i K + k)]``: the stage's start [s] (``inf``: never),
#: its fill time [s] (set when it starts, NaN before), the drag-area fraction at its start
#: (set then) and at its end [-], the growth exponent ``j`` [-], the fill distance
#: ``n D_0`` [m] that sets the fill time from the airspeed at the start, and that airspeed
#: [m/s] and the density there [kg/m^3] (set then; read by the loads, not the model).
S_START, S_FILL, S_FROM, S_TO, S_EXP, S_DIST, S_SPEED, S_RHO = 0, 1, 2, 3, 4, 5, 6, 7
NS = 8

#: Per-canopy diagnostics written by :func:`evaluate`: columns of ``diag``.
D_ALPHA, D_TENSION, D_Q, D_LENGTH = 0, 1, 2, 3
ND = 4
#: The column after them in :func:`integrate`'s work array: the peak riser tension.
D_PEAK = ND


class Model(NamedTuple):
    """The compiled model: what :func:`evaluate` reads (SI).

    Attributes
    ----------
    P : ndarray, shape (NP,)
        Scalar parameters, at the indices ``P_*`` of this module.
    l0 : ndarray, shape (N,)
        Unstretched riser lengths [m].
    J, J_inv : ndarray, shape (3, 3), or None
        Capsule inertia tensor and its inverse in body axes [kg m^2]; ``None`` for the
        particle capsule (a compile-time choice, module docstring).
    r_att : ndarray, shape (3,)
        Riser attachment point in body axes [m].
    env : ndarray
        Environment table (:class:`chutedyn.core.atmosphere.EnvironmentTable` values).
    table : ndarray
        Coefficient table (:class:`chutedyn.core.aero_models.AeroModel` ``table_array``).
    capsule_table : ndarray, shape (K, 4)
        The rigid capsule's aerodynamic table, rows ``(alpha [rad], C_A, C_N, C_m)``
        (:func:`chutedyn.model.aero_tables.capsule_table`; unused by the particle).
    r_mrp : ndarray, shape (3,)
        The rigid capsule's moment reference point from its mass centre, body axes [m].
    """

    P: np.ndarray
    l0: np.ndarray
    J: np.ndarray | None
    J_inv: np.ndarray | None
    r_att: np.ndarray
    env: np.ndarray
    table: np.ndarray
    capsule_table: np.ndarray
    r_mrp: np.ndarray


@kernel()
def rotation(y, R):
    """Fill ``R`` (3 x 3, body -> N) from the normalised quaternion ``y[6:10]``."""
    q0, q1, q2, q3 = y[6], y[7], y[8], y[9]
    s = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    q0, q1, q2, q3 = q0 * s, q1 * s, q2 * s, q3 * s
    R[0, 0] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    R[0, 1] = 2.0 * (q1 * q2 - q0 * q3)
    R[0, 2] = 2.0 * (q1 * q3 + q0 * q2)
    R[1, 0] = 2.0 * (q1 * q2 + q0 * q3)
    R[1, 1] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    R[1, 2] = 2.0 * (q2 * q3 - q0 * q1)
    R[2, 0] = 2.0 * (q1 * q3 - q0 * q2)
    R[2, 1] = 2.0 * (q2 * q3 + q0 * q1)
    R[2, 2] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)


@kernel()
def attachment(y, J, r_att):
    """Position and velocity in N of the riser attachment point (two 3-tuples).

    The capsule's mass centre for the particle (``J`` is ``None``); ``r + R r_att`` for
    the rigid capsule.
    """
    if J is None:
        return (y[0], y[1], y[2]), (y[3], y[4], y[5])
    R = np.empty((3, 3))
    rotation(y, R)
    wx, wy, wz = y[10], y[11], y[12]
    rx, ry, rz = r_att[0], r_att[1], r_att[2]
    ux, uy, uz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
    att = (y[0] + R[0, 0] * rx + R[0, 1] * ry + R[0, 2] * rz,
           y[1] + R[1, 0] * rx + R[1, 1] * ry + R[1, 2] * rz,
           y[2] + R[2, 0] * rx + R[2, 1] * ry + R[2, 2] * rz)
    vatt = (y[3] + R[0, 0] * ux + R[0, 1] * uy + R[0, 2] * uz,
            y[4] + R[1, 0] * ux + R[1, 1] * uy + R[1, 2] * uz,
            y[5] + R[2, 0] * ux + R[2, 1] * uy + R[2, 2] * uz)
    return att, vatt


_mass_at_density = kernel()(dynamics.mass_at_density)
_repulsion_shape = kernel()(repulsion_shape)
_enclosed_volume = kernel()(dynamics.enclosed_volume)
_volume_fraction = kernel()(dynamics.volume_fraction)
_apparent_mass = kernel()(dynamics.apparent_mass)
_particle_drag = kernel()(capsule_aero.particle_drag)
_body_loads = capsule_aero.body_loads
_axis_rate = kernel()(_am.axis_rate)
_fluid_forces = kernel()(_am.fluid_forces)
_axisymmetric_solve = kernel()(_am.axisymmetric_solve)


@kernel()
def canopy_mass(rho, P):
    """Mass of one canopy at density ``rho``: dry mass plus entrapped air ``~ rho`` [kg]
    (:func:`chutedyn.core.dynamics.mass_at_density`)."""
    return _mass_at_density(P[P_MDRY], P[P_MAIR], rho, P[P_RHOREF])


@kernel()
def area_fraction(t, P, i, stages):
    """Drag area of canopy ``i`` at time ``t`` [s] as a fraction of the full, and its rate
    [1/s], from the first ``stages`` stages of the deployment schedule (:data:`NS`).

    In stage ``k``, from its start ``t_k`` over its fill time ``t_f``, the fraction grows
    from its value at the start ``f_a`` to the stage's ``f_b`` as
    ``f_a + (f_b - f_a) tau^j``, ``tau = (t - t_k) / t_f``
    (:class:`chutedyn.model.params.DeploymentStage`), and holds ``f_b`` after it (also
    for a fill time of 0 or not yet set); 0 before the first stage starts.
    """
    f, rate = 0.0, 0.0
    K = int(P[P_NSTAGE])
    for k in range(stages):
        row = NP + NS * (i * K + k)
        start = P[row + S_START]
        if not t >= start or start == math.inf:
            break
        fill = P[row + S_FILL]
        f_a, f_b = P[row + S_FROM], P[row + S_TO]
        if not (fill > 0.0 and t < start + fill):
            f, rate = f_b, 0.0
        else:
            tau = (t - start) / fill
            j = P[row + S_EXP]
            f = f_a + (f_b - f_a) * tau ** j
            rate = (f_b - f_a) * j * tau ** (j - 1.0) / fill
    return f, rate


@kernel()
def evaluate(y, M, dy, diag):
    """:func:`evaluate_at` with every deployment stage that starts completed
    (``t = inf``): the model without time (the trim, the linearisation, the open
    canopies)."""
    evaluate_at(math.inf, y, M, dy, diag)


@kernel(inline="always")
def riser(p, v, a, va, l0_i, P):
    """One riser, a tension-only spring-damper from a canopy at ``p`` moving at ``v`` to
    the attachment point at ``a`` moving at ``va`` (N frame, SI).

    Returns
    -------
    c1, length, rate, ldot, tension
        The unit vector from the canopy to the attachment point, the riser's length [m],
        the attachment point's velocity relative to the canopy [m/s], the rate of stretch
        ``c1 . rate`` [m/s], and the tension ``k (length - l0) + c ldot`` [N], or 0 where
        that is negative (a slack riser pushes nothing).
    """
    cx, cy, cz = a[0] - p[0], a[1] - p[1], a[2] - p[2]
    length = math.sqrt(cx * cx + cy * cy + cz * cz)
    cx, cy, cz = cx / length, cy / length, cz / length
    rx, ry, rz = va[0] - v[0], va[1] - v[1], va[2] - v[2]
    ldot = cx * rx + cy * ry + cz * rz
    tension = P[P_K] * (length - l0_i) + P[P_C] * ldot
    if tension < 0.0:
        tension = 0.0
    return (cx, cy, cz), length, (rx, ry, rz), ldot, tension


@kernel()
def peak_tension(Y, M):
    """The largest riser tension [N] at the states ``Y`` (rows) of the compiled model
    ``M``: :func:`riser` at each row, without the rest of :func:`evaluate_at`."""
    P, l0, J, r_att = M.P, M.l0, M.J, M.r_att
    n = int(P[P_N])
    base = 13 if P[P_RIGID] > 0.5 else 6
    peak = 0.0
    for r in range(Y.shape[0]):
        y = Y[r]
        a, va = attachment(y, J, r_att)
        for i in range(n):
            b = base + 6 * i
            tension = riser((y[b], y[b + 1], y[b + 2]), (y[b + 3], y[b + 4], y[b + 5]), a, va,
                            l0[i], P)[4]
            if tension > peak:
                peak = tension
    return peak


@kernel()
def evaluate_at(t, y, M, dy, diag):
    """Time derivative ``dy`` of state ``y`` at time ``t`` and per-canopy diagnostics
    ``diag``.

    Without a deployment schedule (``P[P_NSTAGE] = 0``) the model is autonomous and ``t``
    is not read. With one, each canopy's drag area (its axial and normal force) is
    ``S`` times :func:`area_fraction`, its entrapped air and, with the apparent mass, its
    ``mu = rho V_enc`` the open canopy's times the enclosed volume's fraction
    (:func:`chutedyn.core.dynamics.volume_fraction`), with the momentum of the air it takes
    in from rest, ``-(dm/dt) u`` (``u`` its velocity through the air), and in ``mu_dot``
    the volume's growth (the apparent mass's ``-(dM_a/dt) u``), and the contact of two
    canopies scaled by the mean of their fractions.

    Parameters
    ----------
    t : float
        Time from line stretch [s].
    y : ndarray
        State (module docstring).
    M : Model
        The compiled model.
    dy : ndarray
        Output: ``dy/dt``, same length as ``y``.
    diag : ndarray, shape (N, ND)
        Output: angle of attack [rad], riser tension [N], dynamic pressure [Pa] and
        riser length [m] of each canopy.
    """
    P, l0, J, J_inv = M.P, M.l0, M.J, M.J_inv
    r_att, env, table = M.r_att, M.env, M.table
    n = int(P[P_N])
    rigid = P[P_RIGID] > 0.5
    base = 13 if rigid else 6
    S = P[P_S]
    stages = int(P[P_NSTAGE])
    (ax, ay, az), (bx, by, bz) = attachment(y, J, r_att)
    fx, fy, fz = 0.0, 0.0, 0.0  # riser forces on the capsule
    for i in range(n):
        b = base + 6 * i
        px, py, pz = y[b], y[b + 1], y[b + 2]
        vx, vy, vz = y[b + 3], y[b + 4], y[b + 5]
        rho, w1, w2, w3 = environment_at(-pz, P[P_H0], P[P_DH], env)
        (cx, cy, cz), length, (rx, ry, rz), ldot, tension = riser(
            (px, py, pz), (vx, vy, vz), (ax, ay, az), (bx, by, bz), l0[i], P)
        # air-relative velocity u, total angle of attack, normal part of u
        ux, uy, uz = vx - w1, vy - w2, vz - w3
        speed2 = ux * ux + uy * uy + uz * uz
        ua = ux * cx + uy * cy + uz * cz
        nx, ny, nz = ux - ua * cx, uy - ua * cy, uz - ua * cz
        perp = math.sqrt(nx * nx + ny * ny + nz * nz)
        alpha = math.atan2(perp, ua)
        qdyn = 0.5 * rho * speed2
        S_i, f_i, f_rate, phi, phi_rate = S, 1.0, 0.0, 1.0, 0.0
        if stages > 0:
            f_i, f_rate = area_fraction(t, P, i, stages)
            S_i = S * f_i
            phi, phi_rate = _volume_fraction(f_i, f_rate)  # the enclosed volume's fraction
        fn = 0.0
        if perp > 1e-12 * math.sqrt(speed2):
            # rate at which the riser line turns away from the relative wind (alpha_dot_Q):
            # -(dc1/dt) . n, with dc1/dt = (v_rel - ldot c1) / length
            adot = -((rx - ldot * cx) * nx + (ry - ldot * cy) * ny
                     + (rz - ldot * cz) * nz) / (length * perp)
            cn, ca = unsteady_coefficients(alpha, adot, int(P[P_MODEL]), P[P_A0],
                                           P[P_SLOPE], P[P_CA], table, P[P_CNAD], P[P_LAG])
            fn = -qdyn * S_i * cn / perp
        else:
            cn, ca = coefficients(alpha, int(P[P_MODEL]), P[P_A0], P[P_SLOPE], P[P_CA], table)
        fa = tension - qdyn * S_i * ca * P[P_ETA]
        gx = fa * cx + fn * nx
        gy = fa * cy + fn * ny
        gz = fa * cz + fn * nz + P[P_MDRY] * P[P_G]
        for j in range(n):
            if j != i:
                bj = base + 6 * j
                sx, sy, sz = px - y[bj], py - y[bj + 1], pz - y[bj + 2]
                d = math.sqrt(sx * sx + sy * sy + sz * sz)
                if d < P[P_RC]:  # the contact: pushes apart, never pulls
                    fc = P[P_FC] * _repulsion_shape(d, P[P_RC]) / d
                    if stages > 0:
                        fc *= 0.5 * (f_i + area_fraction(t, P, j, stages)[0])
                    gx += fc * sx
                    gy += fc * sy
                    gz += fc * sz
        if stages > 0:  # entrapped air ~ the enclosed volume, taken in from rest in the air
            m_i = _mass_at_density(P[P_MDRY], P[P_MAIR] * phi, rho, P[P_RHOREF])
            intake = _mass_at_density(0.0, P[P_MAIR] * phi_rate, rho, P[P_RHOREF])
            gx -= intake * ux
            gy -= intake * uy
            gz -= intake * uz
        else:
            m_i = canopy_mass(rho, P)
        dy[b], dy[b + 1], dy[b + 2] = vx, vy, vz
        if P[P_KA] == 0.0 and P[P_KN] == 0.0:
            inv_m = 1.0 / m_i
            dy[b + 3], dy[b + 4], dy[b + 5] = gx * inv_m, gy * inv_m, gz * inv_m
        else:  # the apparent mass in Lagrange's form (core.apparent_mass)
            volume = _enclosed_volume(P[P_MAIR], P[P_RHOREF])
            filling = rho * volume * phi_rate  # mu's growth with the filling volume (0 open)
            volume *= phi  # the filling canopy's volume (phi = 1 open)
            mu = rho * volume
            dmu_dz = -volume * density_slope_at(-pz, P[P_H0], P[P_DH], env)  # n3 is down
            mu_dot = dmu_dz * vz + filling
            c1 = (cx, cy, cz)
            u = (ux, uy, uz)
            c1_dot = _axis_rate(c1, (bx, by, bz), (vx, vy, vz), length)
            g_am, h_am = _fluid_forces(u, c1, c1_dot, length, mu, (0.0, 0.0, dmu_dz),
                                       mu_dot, P[P_KA], P[P_KN])
            dy[b + 3], dy[b + 4], dy[b + 5] = _axisymmetric_solve(
                (gx + g_am[0], gy + g_am[1], gz + g_am[2]), c1, m_i,
                _apparent_mass(P[P_KA], rho, volume), _apparent_mass(P[P_KN], rho, volume))
            fx += h_am[0]  # dT_f/dr_att: acts at the attachment point, like the riser
            fy += h_am[1]
            fz += h_am[2]
        fx -= tension * cx
        fy -= tension * cy
        fz -= tension * cz
        diag[i, D_ALPHA] = alpha
        diag[i, D_TENSION] = tension
        diag[i, D_Q] = qdyn
        diag[i, D_LENGTH] = length
    # capsule translation: weight, risers, its aerodynamics
    m_l = P[P_ML]
    (ex, ey, ez), m_aero = capsule_loads(y, J, M)
    hx, hy, hz = fx + ex, fy + ey, fz + ez + m_l * P[P_G]
    dy[0], dy[1], dy[2] = y[3], y[4], y[5]
    dy[3], dy[4], dy[5] = hx / m_l, hy / m_l, hz / m_l
    rigid_body_rates(y, J, J_inv, r_att, (fx, fy, fz), m_aero, dy)


@kernel()
def capsule_loads(y, J, M):
    """The capsule's aerodynamic force (N axes) [N] and moment about its mass centre (body
    axes) [N m], two 3-tuples (:mod:`chutedyn.core.capsule_aero`).

    Density and wind are those at the mass centre's altitude. Particle (``J`` is ``None``):
    the drag ``-(1/2) rho |u| (C_D S) u`` of ``P_CDS``, no moment. Rigid: the table's loads
    (:func:`chutedyn.core.capsule_aero.body_loads`) at the moment reference point
    ``M.r_mrp``, from its velocity relative to the air in body axes, ``R^T (v + R (omega x
    r_mrp) - w)``; the moment about the mass centre adds ``r_mrp x f_b``. Nothing when
    ``P_CDS`` is 0.
    """
    P = M.P
    if P[P_CDS] <= 0.0:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    rho, w1, w2, w3 = environment_at(-y[2], P[P_H0], P[P_DH], M.env)
    if J is None:
        return _particle_drag(rho, y[3] - w1, y[4] - w2, y[5] - w3, P[P_CDS]), (0.0, 0.0, 0.0)
    R = np.empty((3, 3))
    rotation(y, R)
    r = M.r_mrp
    wx, wy, wz = y[10], y[11], y[12]
    ox, oy, oz = wy * r[2] - wz * r[1], wz * r[0] - wx * r[2], wx * r[1] - wy * r[0]
    un = (y[3] - w1 + R[0, 0] * ox + R[0, 1] * oy + R[0, 2] * oz,
          y[4] - w2 + R[1, 0] * ox + R[1, 1] * oy + R[1, 2] * oz,
          y[5] - w3 + R[2, 0] * ox + R[2, 1] * oy + R[2, 2] * oz)
    ub0 = R[0, 0] * un[0] + R[1, 0] * un[1] + R[2, 0] * un[2]
    ub1 = R[0, 1] * un[0] + R[1, 1] * un[1] + R[2, 1] * un[2]
    ub2 = R[0, 2] * un[0] + R[1, 2] * un[1] + R[2, 2] * un[2]
    fbx, fby, fbz, mbx, mby, mbz = _body_loads(rho, ub0, ub1, ub2, P[P_CAP_S], P[P_CAP_D],
                                               M.capsule_table)
    force = (R[0, 0] * fbx + R[0, 1] * fby + R[0, 2] * fbz,
             R[1, 0] * fbx + R[1, 1] * fby + R[1, 2] * fbz,
             R[2, 0] * fbx + R[2, 1] * fby + R[2, 2] * fbz)
    moment = (mbx + r[1] * fbz - r[2] * fby, mby + r[2] * fbx - r[0] * fbz,
              mbz + r[0] * fby - r[1] * fbx)
    return force, moment


@kernel()
def rigid_body_rates(y, J, J_inv, r_att, f_att, m_aero, dy):
    """Quaternion rate and Euler's equations of the capsule (``dy[6:13]``).

    The riser pull ``f_att`` (N axes) acts at ``r_att`` (body axes); ``m_aero`` is the
    aerodynamic moment about the mass centre, body axes [N m] (:func:`capsule_loads`).
    ``J domega/dt = r_att x f_b + m_aero - omega x J omega``,
    ``dq/dt = q (x) (0, omega) / 2``. Nothing for the particle capsule (``J`` is
    ``None``).
    """
    if J is None:
        return
    R = np.empty((3, 3))
    rotation(y, R)
    f_b = np.empty(3)
    for k in range(3):
        f_b[k] = R[0, k] * f_att[0] + R[1, k] * f_att[1] + R[2, k] * f_att[2]
    w = y[10:13]
    h = np.empty(3)
    for k in range(3):
        h[k] = J[k, 0] * w[0] + J[k, 1] * w[1] + J[k, 2] * w[2]
    m = np.empty(3)
    m[0] = r_att[1] * f_b[2] - r_att[2] * f_b[1] + m_aero[0] - (w[1] * h[2] - w[2] * h[1])
    m[1] = r_att[2] * f_b[0] - r_att[0] * f_b[2] + m_aero[1] - (w[2] * h[0] - w[0] * h[2])
    m[2] = r_att[0] * f_b[1] - r_att[1] * f_b[0] + m_aero[2] - (w[0] * h[1] - w[1] * h[0])
    for k in range(3):
        dy[10 + k] = J_inv[k, 0] * m[0] + J_inv[k, 1] * m[1] + J_inv[k, 2] * m[2]
    q0, q1, q2, q3 = y[6], y[7], y[8], y[9]
    dy[6] = 0.5 * (-q1 * w[0] - q2 * w[1] - q3 * w[2])
    dy[7] = 0.5 * (q0 * w[0] + q2 * w[2] - q3 * w[1])
    dy[8] = 0.5 * (q0 * w[1] + q3 * w[0] - q1 * w[2])
    dy[9] = 0.5 * (q0 * w[2] + q1 * w[1] - q2 * w[0])




@kernel(inline="always")
def ground(y, M, work):
    """The ground event: the capsule's depth below the altitude ``P[P_EVENT_H]``,
    ``r_L . n3 + P[P_EVENT_H]`` [m] (>= 0 on or under it); ``P[P_EVENT_H] = 0`` is the
    ground, another altitude a deployment stage's trigger (:mod:`.deployment`)."""
    return y[2] + M.P[P_EVENT_H]


@kernel(inline="always")
def track_peak(y, M, work):
    """Raise the peak riser tensions ``work[:, D_PEAK]`` to those of the last evaluation
    (``work[:, D_TENSION]``, at ``y``)."""
    for i in range(work.shape[0]):
        work[i, D_PEAK] = max(work[i, D_PEAK], work[i, D_TENSION])


@kernel()
def integrate(y0, M, t0, t_end, dt_out, rtol, atol, stop_at_ground, h0, max_steps):
    """Fly the model from ``y0`` at ``t0`` (:func:`.integrator.dopri5`).

    Parameters
    ----------
    y0 : ndarray
        Initial state (module docstring).
    t0 : float
        Start time [s] (0 for a whole run; a segment's start between deployment events).
    M : Model
        The compiled model.
    stop_at_ground : bool
        Stop when the capsule reaches the ground, or the altitude ``P[P_EVENT_H]``
        (:func:`ground`; status 1).
    t_end, dt_out, rtol, atol, h0, max_steps
        As :func:`.integrator.dopri5`.

    Returns
    -------
    t, Y, status, t_stop
        As :func:`.integrator.dopri5`.
    peak : ndarray
        Largest tension of each riser at the start and the accepted steps [N].
    counts : ndarray of int
        Accepted steps, rejected steps, right-hand side evaluations.
    """
    work = np.zeros((int(M.P[P_N]), ND + 1))  # the diagnostics and D_PEAK
    t, Y, status, t_stop, counts = dopri5(evaluate_at, ground, track_peak, M, work, y0, t0,
                                          t_end, dt_out, rtol, atol, stop_at_ground, h0,
                                          max_steps)
    return t, Y, status, t_stop, work[:, D_PEAK].copy(), counts
