"""Capsule aerodynamics: the particle's drag and the rigid capsule's table (docs/multibody.md).

The paper neglects the capsule's aerodynamics (Sec. III.A: the capsule particle P_L
carries no aerodynamic force); these relations are chutedyn's additions, used by every
model with a capsule when ``[capsule] drag_area`` is above zero, and by none of the
paper's presets.

- **Particle capsule** (the nonlinear dumbbell's P_L, the multibody model's particle):
  a drag ``F = -(1/2) rho |u| (C_D S) u`` along the capsule's velocity relative to the
  air ``u`` [m/s] (:func:`particle_drag`), at its mass centre. In the dumbbell (Eqs. 1-16)
  a force at P_L changes both B*'s translation and theta's equation
  (:func:`dumbbell_capsule_accelerations`).
- **Rigid capsule** (the multibody model's 6-DOF capsule): axial force, normal force and
  pitching moment from a table against the capsule's angle of attack
  (:func:`table_coefficients`, :func:`body_loads`), acting at a moment reference point.

Body axes (as :class:`chutedyn.model.params.CapsuleParameters`): z along the capsule's axis of
symmetry, towards the heat shield (down when the capsule hangs level under its risers).
The angle of attack ``alpha`` is the angle between the body z axis and the velocity of the
moment reference point relative to the air, ``u_b``: 0 with the heat shield leading (the
capsule descending level), 180 deg apex first. The table's coefficients are those of a
blunt, axisymmetric capsule on its own reference area (the maximum cross-section, ``pi D^2
/ 4``) and length (the diameter ``D``):

- axial force ``-q S C_A(alpha)`` along z (``C_A > 0`` pushes the capsule back towards
  its apex);
- normal force ``-q S C_N(alpha)`` along the unit vector ``n_b`` of ``u_b``'s part across
  z (``C_N > 0`` opposes the cross flow);
- pitching moment ``q S D C_m(alpha)`` about ``n_b x z_b``: ``C_m > 0`` turns the capsule
  so that ``alpha`` grows, so ``dC_m/dalpha < 0`` at a trim (``C_m = 0``) is static
  stability.

``q = rho |u_b|^2 / 2``. The scale of the table is set by the scenario's drag area: ``S =
(C_D S) / C_A(0)``, so that the rigid capsule flying heat shield first has the same drag
as the particle (``C_D S``), and ``D = sqrt(4 S / pi)``.

Every function here is pure; :func:`table_coefficients` and :func:`body_loads` are
compiled (numba), :func:`particle_drag` broadcasts over arrays (the dumbbell) and
:mod:`chutedyn.simulation.multibody.physics` compiles it; the table is an array, read from a file
above the core (:func:`chutedyn.model.aero_tables.capsule_table`).
"""

from __future__ import annotations

import math

import numpy as np

from chutedyn.base.compiled import kernel
from chutedyn.base.errors import ChutedynError
from chutedyn.core.aero_models import bracket as _bracket

#: Header of a capsule table's CSV text (:func:`parse_capsule_table`).
CAPSULE_TABLE_HEADER = ["alpha [deg]", "C_A", "C_N", "C_m"]


def particle_drag(rho, ux, uy, uz, drag_area):
    """Drag of a particle capsule, ``-(1/2) rho |u| (C_D S) u`` [N], components of ``u``'s
    basis (chutedyn's addition: the paper's capsule has none, Sec. III.A).

    Parameters
    ----------
    rho : float or array
        Air density at the capsule [kg/m^3].
    ux, uy, uz : float or array
        Capsule velocity relative to the air [m/s], in any orthonormal basis.
    drag_area : float
        Drag area ``C_D S`` [m^2] (``[capsule] drag_area``).

    Returns
    -------
    (fx, fy, fz)
        The drag force in the same basis [N].
    """
    k = -0.5 * rho * (ux * ux + uy * uy + uz * uz) ** 0.5 * drag_area
    return k * ux, k * uy, k * uz


def dumbbell_capsule_accelerations(theta, D_n1, D_n3, m_C, m_L, L, m_axial=0.0,
                                   m_normal=0.0):
    """What a force ``D`` at the capsule P_L adds to the dumbbell's accelerations.

    The dumbbell's equations (paper Eqs. 12 and 15, with the apparent mass of
    :func:`chutedyn.core.dynamics.accelerations_with_apparent_mass` when given) are linear
    in the forces, so the force's effect adds to theirs. ``D`` at ``r = R_L b1`` from B*
    adds ``D`` to the resultant of Eq. 12 and its moment ``(R_L b1 x D) . b2 = -R_L D_b3``
    to Eq. 15 (``b1 x b3 = -b2``). With ``I = m_C R_C L`` (Eq. 15, ``m_C R_C = m_L R_L``),
    without apparent mass ``theta_ddot`` gains ``-D_b3 / (m_L L)`` and B* ``D / m``; with
    it, along b1 ``(m + m_axial) a_b1 = D_b1`` and along b3 the two equations of
    :func:`~chutedyn.core.dynamics.accelerations_with_apparent_mass` with ``F3 = D_b3`` and
    ``G = -(m_C / m_L) D_b3`` (the moment divided by ``R_C``).

    Parameters
    ----------
    theta : array_like
        Swing angle [rad].
    D_n1, D_n3 : array_like
        The force at P_L along n1 and n3 [N].
    m_C, m_L : array_like
        Parachute mass (dry plus entrapped air) and capsule mass [kg].
    L : array_like
        Distance P_C to P_L [m].
    m_axial, m_normal : array_like
        Apparent mass of the parachutes along b1 and b3 [kg] (0: none, the paper's model).

    Returns
    -------
    da_n1, da_n3, dtheta_ddot : ndarray
        Additions to B*'s acceleration along n1 and n3 [m/s^2] and to theta_ddot [rad/s^2].
    """
    s, c = np.sin(theta), np.cos(theta)
    D_b1, D_b3 = D_n1 * s + D_n3 * c, -D_n1 * c + D_n3 * s  # Table 1
    m = m_C + m_L
    R_C = m_L / m * L  # Eq. 4
    a1 = D_b1 / (m + m_axial)
    F3 = D_b3
    G = -(m_C / m_L) * D_b3
    det = L * m * (m_C + m_normal)
    th_ddot = ((m + m_normal) * G - m_normal * F3) / det
    a3 = ((m_C * L + m_normal * R_C) * F3 - m_normal * R_C * G) / det
    return a1 * s - a3 * c, a1 * c + a3 * s, th_ddot


@kernel()
def table_coefficients(alpha, table):
    """``(C_A, C_N, C_m)`` of a capsule table at angle of attack ``alpha`` [rad].

    Linear interpolation between rows; ``alpha`` is clipped to the table's range
    ``[0, pi]`` (:func:`check_capsule_table`).

    Parameters
    ----------
    alpha : float
        Angle of attack [rad] (module docstring).
    table : ndarray, shape (K, 4)
        Rows ``(alpha [rad], C_A, C_N, C_m)``, alpha increasing from 0 to pi.
    """
    k = table.shape[0]
    if alpha <= table[0, 0]:
        return table[0, 1], table[0, 2], table[0, 3]
    if alpha >= table[k - 1, 0]:
        return table[k - 1, 1], table[k - 1, 2], table[k - 1, 3]
    lo, w = _bracket(table, alpha)
    hi = lo + 1
    return (table[lo, 1] + w * (table[hi, 1] - table[lo, 1]),
            table[lo, 2] + w * (table[hi, 2] - table[lo, 2]),
            table[lo, 3] + w * (table[hi, 3] - table[lo, 3]))


def reference_geometry(drag_area, table):
    """``(S, D)``: the table's reference area [m^2] and length [m] for ``drag_area``
    (a rigid capsule's aerodynamics, beyond the paper's particle P_L of Sec. III.A).

    ``S = (C_D S) / C_A(0)``, so that heat shield first the capsule's drag is ``q (C_D S)``;
    ``D = sqrt(4 S / pi)``, the diameter of that cross-section (module docstring).
    """
    S = drag_area / table[0, 1]
    return S, math.sqrt(4.0 * S / math.pi)


@kernel()
def body_loads(rho, ux, uy, uz, S, D, table):
    """Aerodynamic force and moment on the rigid capsule, body axes (module docstring).

    Parameters
    ----------
    rho : float
        Air density [kg/m^3].
    ux, uy, uz : float
        Velocity of the moment reference point relative to the air, body axes [m/s].
    S, D : float
        The table's reference area [m^2] and length [m] (:func:`reference_geometry`);
        ``S = 0`` gives no load.
    table : ndarray, shape (K, 4)
        The capsule table (:func:`table_coefficients`).

    Returns
    -------
    fx, fy, fz, mx, my, mz : float
        Force [N] and moment about the moment reference point [N m], body axes.
    """
    if S <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    speed2 = ux * ux + uy * uy + uz * uz
    perp = math.sqrt(ux * ux + uy * uy)
    alpha = math.atan2(perp, uz)
    c_a, c_n, c_m = table_coefficients(alpha, table)
    qs = 0.5 * rho * speed2 * S
    fz = -qs * c_a
    if perp <= 1e-12 * math.sqrt(speed2) or perp == 0.0:
        return 0.0, 0.0, fz, 0.0, 0.0, 0.0
    nx, ny = ux / perp, uy / perp
    fn = -qs * c_n
    m = qs * D * c_m
    return fn * nx, fn * ny, fz, m * ny, -m * nx, 0.0  # n_b x z_b = (ny, -nx, 0)


def check_capsule_table(rows, source: str = "table") -> np.ndarray:
    """The capsule table ``rows`` (alpha [rad], C_A, C_N, C_m) checked, read-only (the
    rigid capsule's aerodynamics, beyond the paper's Sec. III.A).

    An axisymmetric capsule's table spans ``alpha`` from 0 to pi (180 deg), strictly
    increasing, with no cross force or moment where the flow is along the axis (``C_N =
    C_m = 0`` at 0 and 180 deg) and ``C_A(0) > 0`` (drag heat shield first: the scale of
    :func:`reference_geometry`); every value finite.

    Raises
    ------
    ChutedynError
        Naming ``source`` and what is wrong.
    """
    rows = np.array(rows, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 4 or rows.shape[0] < 2:
        raise ChutedynError(f"{source}: a capsule table needs at least two rows of four "
                            "numbers (alpha [deg], C_A, C_N, C_m)")
    if not np.all(np.isfinite(rows)):
        raise ChutedynError(f"{source}: every value must be a finite number")
    a = rows[:, 0]
    if not (abs(a[0]) < 1e-12 and abs(a[-1] - math.pi) < 1e-9 and np.all(np.diff(a) > 0)):
        raise ChutedynError(f"{source}: alpha must increase strictly from 0 to 180 deg")
    for i, label in ((0, "0"), (-1, "180")):
        if rows[i, 2] != 0.0 or rows[i, 3] != 0.0:
            raise ChutedynError(f"{source}: C_N and C_m must be 0 at alpha = {label} deg "
                                "(flow along the axis of an axisymmetric capsule)")
    if not rows[0, 1] > 0:
        raise ChutedynError(f"{source}: C_A at alpha = 0 must be > 0 (the capsule's drag "
                            f"heat shield first), not {rows[0, 1]!r}")
    rows.setflags(write=False)
    return rows


def parse_capsule_table(text: str, source: str = "table") -> np.ndarray:
    """The capsule table of CSV ``text``: header ``alpha [deg],C_A,C_N,C_m`` (the rigid
    capsule's aerodynamics, beyond the paper's Sec. III.A; shaped like the canopy tables of
    Fig. 1, another body).

    Lines starting with ``#`` are comments; the first other line is the header. Returns
    the rows with alpha in radians (:func:`check_capsule_table`). Reading a file is
    :func:`chutedyn.model.aero_tables.capsule_table`'s.

    Raises
    ------
    ChutedynError
        If the text is not a valid capsule table.
    """
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    header = [h.strip() for h in lines[0].split(",")] if lines else []
    if header != CAPSULE_TABLE_HEADER:
        raise ChutedynError(f"{source}: the header must be {','.join(CAPSULE_TABLE_HEADER)!r}, "
                            f"not {','.join(header)!r}")
    try:
        rows = [[float(v) for v in ln.split(",")] for ln in lines[1:]]
    except ValueError as exc:
        raise ChutedynError(f"{source}: {exc}") from None
    if any(len(r) != 4 for r in rows):
        raise ChutedynError(f"{source}: every row needs four numbers")
    arr = np.array(rows, dtype=float).reshape(-1, 4)
    arr[:, 0] = np.deg2rad(arr[:, 0])
    return check_capsule_table(arr, source)


def static_stability(table):
    """``dC_m/dalpha`` [1/rad] of a capsule table at alpha = 0 (the level descent's trim)
    from its first interval: negative is statically stable (beyond the paper's Sec. III.A,
    where the capsule is a particle)."""
    return (table[1, 3] - table[0, 3]) / (table[1, 0] - table[0, 0])
