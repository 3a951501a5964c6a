"""Symbolic derivation of the dumbbell's equations of motion (paper Sec. III, Eqs. 1-32).

The equations are derived from the model's definition with Kane's method
(:class:`sympy.physics.mechanics.KanesMethod`, as the paper does in Eq. 14), independently
of the hand-coded numeric core, so that the two can be checked against each other:

- Newtonian frame N: ``n1`` horizontal, ``n3`` down, ``n2`` into the page;
- body frame B turned by theta about ``n2`` so that Table 1 holds
  (``n1.b1 = sin(theta)``, ``n1.b3 = -cos(theta)``, ``n3.b1 = cos(theta)``,
  ``n3.b3 = sin(theta)``); hence ``omega^B = theta_dot b2`` (Eq. 1);
- generalized coordinates ``x``, ``z`` (position of the mass centre B* along ``n1`` and
  ``n3``) and ``theta``; generalized speeds ``u_x = x'``, ``u_z = z'``, ``omega = theta'``;
- particles P_C (mass ``m_C``, at ``-R_C b1`` from B*) and P_L (mass ``m_L``, at
  ``+R_L b1``), with R_L, R_C of Eqs. 3-4;
- forces (Eqs. 9-10): ``W_L n3 - T b1`` on P_L with ``W_L = m_L g``, and
  ``W_C n3 + (T - A_x) b1 + A_z b3`` on P_C. The riser tension T is internal to the rigid
  body and drops out of Kane's equations.

Functions named ``paper_eq*`` transcribe the paper's hand-written results, to be compared
with the Kane-derived ones. All quantities are SI: masses in kg, lengths in m, forces in N,
``g`` in m/s^2, angles in rad, ``C_N_alpha`` in 1/rad and ``(C_N_alpha_dot)_tot`` in s/rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from chutedyn.base.extras import require
from chutedyn.model.choices import DEFAULT_EQUATION_FORMAT

require("symbolic", "chutedyn.simulation.symbolic (the derivation by Kane's method)")

import sympy as sp  # noqa: E402
from sympy.physics.mechanics import (  # noqa: E402
    KanesMethod,
    Particle,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)
from sympy.physics.vector import vlatex, vsprint  # noqa: E402

#: Time [s].
t = dynamicsymbols._t
#: Generalized coordinates: B* along n1 and n3 [m], swing angle [rad].
x, z, theta = dynamicsymbols("x z theta")
#: Generalized speeds: B* velocity along n1 and n3 [m/s], angular speed [rad/s].
u_x, u_z, omega = dynamicsymbols("u_x u_z omega")
#: Swing rate and angular acceleration [rad/s], [rad/s^2].
theta_dot, theta_ddot = theta.diff(t), theta.diff(t, 2)

#: Masses of P_C and P_L [kg], riser length [m], gravity [m/s^2].
m_C, m_L, L, g = sp.symbols("m_C m_L L g", positive=True)
#: Parachute dry weight and total weight ``W_L + W_C`` [N]; axial force coefficient [-].
W_C, W_tot, C_A = sp.symbols("W_C W_tot C_A", positive=True)
#: Aerodynamic axial and normal force resultants and riser tension [N].
A_x, A_z, T = sp.symbols("A_x A_z T", real=True)
#: Normal force slope [1/rad] and total aerodynamic damping (C_N_alpha_dot)_tot [s/rad].
C_N_alpha, C_tot = sp.symbols("C_N_alpha C_tot", real=True)
#: Damping rate [1/s] and square of the natural frequency [rad^2/s^2] (Eqs. 31-32).
b, omega_n = sp.symbols("b omega_n", real=True)
#: Apparent masses of the parachute particle P_C along b1 and b3 [kg] (docs/apparent-mass.md).
m_a, m_n = sp.symbols("m_a m_n", nonnegative=True)

#: Capsule weight [N] (``W_L = m_L g``, Sec. III.C).
W_L = m_L * g
#: Distance from B* to P_L [m] (Eq. 3).
R_L = m_C / (m_C + m_L) * L
#: Distance from B* to P_C [m] (Eq. 4).
R_C = m_L / (m_C + m_L) * L

#: LaTeX names of the symbols whose default rendering differs from the paper's.
LATEX_NAMES = {
    W_tot: r"W_{\mathrm{tot}}",
    C_N_alpha: r"C_{N_{\alpha}}",
    C_tot: r"(C_{N_{\dot{\alpha}}})_{\mathrm{tot}}",
}

#: First line of :func:`render_equations`: what the equations are and their units.
HEADER = ("dumbbell equations of motion by Kane's method (sympy.physics.mechanics); "
          "x, z: B* along n1, n3 [m]; theta [rad]; SI units")


@dataclass(frozen=True)
class KaneDerivation:
    """The dumbbell's model and its equations of motion by Kane's method.

    Attributes
    ----------
    N, B : ReferenceFrame
        Newtonian and body frames (Table 1).
    loads : dict
        Resultant force [N] on each particle, keyed by ``"P_C"`` and ``"P_L"`` (Eqs. 9-10).
    kane : KanesMethod
        The solved Kane object (mass matrix, forcing, generalized forces).
    a_n1, a_n3 : Expr
        Acceleration of B* in N along n1 and n3 [m/s^2] (``x''``, ``z''``; Eq. 13).
    theta_ddot : Expr
        Angular acceleration of B [rad/s^2] (Eqs. 15-16).
    """

    N: ReferenceFrame
    B: ReferenceFrame
    loads: dict
    kane: KanesMethod
    a_n1: sp.Expr
    a_n3: sp.Expr
    theta_ddot: sp.Expr


def _model():
    """Frames, P_C, loads, the Kane object and Kane's ``Fr``, ``Fr*`` of the dumbbell
    (module docstring)."""
    N = ReferenceFrame("N")
    B = ReferenceFrame("B")
    # a turn about n2 by theta - pi/2 gives b1 = sin(theta) n1 + cos(theta) n3 (Table 1)
    B.orient_axis(N, N.y, theta - sp.pi / 2)

    origin = Point("O")  # fixed in N
    B_star = origin.locatenew("B*", x * N.x + z * N.z)
    B_star.set_vel(N, u_x * N.x + u_z * N.z)
    P_C = B_star.locatenew("P_C", -R_C * B.x)
    P_L = B_star.locatenew("P_L", R_L * B.x)
    P_C.v2pt_theory(B_star, N, B)  # Eq. 5
    P_L.v2pt_theory(B_star, N, B)  # Eq. 6

    loads = {
        "P_L": W_L * N.z - T * B.x,                    # Eq. 9
        "P_C": W_C * N.z + (T - A_x) * B.x + A_z * B.z,  # Eq. 10
    }
    kane = KanesMethod(N, q_ind=[x, z, theta], u_ind=[u_x, u_z, omega],
                       kd_eqs=[x.diff(t) - u_x, z.diff(t) - u_z, theta_dot - omega])
    fr, frstar = kane.kanes_equations([Particle("P_C", P_C, m_C), Particle("P_L", P_L, m_L)],
                                      [(P_L, loads["P_L"]), (P_C, loads["P_C"])])
    return N, B, P_C, loads, kane, fr, frstar


#: The generalized speeds written as the coordinates' derivatives.
_SPEEDS = {u_x: x.diff(t), u_z: z.diff(t), omega: theta_dot}


@lru_cache(maxsize=1)
def derive() -> KaneDerivation:
    """Derive the dumbbell's equations of motion with Kane's method (Eqs. 1-16).

    The accelerations are solved from Kane's dynamical equations ``Fr + Fr* = 0`` and
    written with ``x'``, ``z'``, ``theta'`` in place of the generalized speeds.

    Returns
    -------
    KaneDerivation
        Frames, loads, the Kane object and the accelerations ``x''``, ``z''`` [m/s^2] and
        ``theta''`` [rad/s^2], each simplified; they contain no riser tension T.
    """
    N, B, _, loads, kane, _, _ = _model()
    a_n1, a_n3, th_ddot = (sp.simplify(e.subs(_SPEEDS))
                           for e in kane.mass_matrix.LUsolve(kane.forcing))
    return KaneDerivation(N, B, loads, kane, a_n1, a_n3, th_ddot)


@dataclass(frozen=True)
class ApparentMassDerivation:
    """The dumbbell with the canopy's apparent mass: Kane's equations plus the generalized
    forces of the fluid's kinetic energy (Lagrange).

    Attributes
    ----------
    energy : Expr
        The kinetic energy of the air the canopy moves [J],
        ``T_f = (m_a (v^PC . b1)^2 + m_n (v^PC . b3)^2) / 2`` (the air at rest).
    forces : tuple of Expr
        Its generalized forces ``-(d/dt dT_f/dq_r' - dT_f/dq_r)`` for ``q = (x, z, theta)``
        [N, N, N m].
    mass_matrix : Matrix
        Coefficients of ``(u_x', u_z', omega')`` in ``-(Fr + Fr* + F_a,r)`` [kg, kg m, kg m^2].
    a_n1, a_n3 : Expr
        Acceleration of B* in N along n1 and n3 [m/s^2] (not simplified).
    theta_ddot : Expr
        Angular acceleration [rad/s^2] (not simplified).
    """

    energy: sp.Expr
    forces: tuple
    mass_matrix: sp.Matrix
    a_n1: sp.Expr
    a_n3: sp.Expr
    theta_ddot: sp.Expr


@lru_cache(maxsize=1)
def derive_apparent_mass() -> ApparentMassDerivation:
    """The dumbbell whose canopy particle carries an apparent mass, derived symbolically.

    The air's kinetic energy ``T_f`` (:class:`ApparentMassDerivation`) depends on the
    generalized coordinates and speeds; Lagrange's equations with ``T_f`` in the
    Lagrangian add its generalized forces ``F_a,r = -(d/dt dT_f/dq_r' - dT_f/dq_r)`` to
    Kane's ``Fr + Fr* = 0`` (the speeds are ``q'``, so the two methods' generalized forces
    coincide), and the sum is solved for the generalized accelerations. This is an
    independent derivation of :func:`chutedyn.core.dynamics.accelerations_with_apparent_mass`
    with :func:`chutedyn.core.dumbbell_rhs.apparent_mass_forces_b` (constant density, no
    wind). With ``m_a = m_n = 0`` it is :func:`derive`.

    Returns
    -------
    ApparentMassDerivation
    """
    N, B, P_C, _, _, fr_all, frstar_all = _model()
    omega_dot = omega.diff(t)
    to_speeds = {theta.diff(t, 2): omega_dot, x.diff(t, 2): u_x.diff(t),
                 z.diff(t, 2): u_z.diff(t), x.diff(t): u_x, z.diff(t): u_z, theta_dot: omega}
    velocity = P_C.vel(N).subs(_SPEEDS)  # in q' only
    energy = (m_a * velocity.dot(B.x) ** 2 + m_n * velocity.dot(B.z) ** 2) / 2
    forces = tuple(-(energy.diff(q.diff(t)).diff(t) - energy.diff(q)) for q in (x, z, theta))
    equations = [sp.expand((fr + frs).subs(to_speeds) + f.subs(to_speeds))
                 for fr, frs, f in zip(fr_all, frstar_all, forces, strict=True)]
    accelerations = [u_x.diff(t), u_z.diff(t), omega_dot]
    M, rhs = sp.linear_eq_to_matrix(equations, accelerations)
    M = M.applyfunc(sp.trigsimp)
    # left unsimplified: sympy's simplify of the 3 x 3 solution takes minutes
    a_n1, a_n3, th_ddot = (e.subs(_SPEEDS) for e in M.LUsolve(rhs))
    return ApparentMassDerivation(energy, forces, -M, a_n1, a_n3, th_ddot)


def paper_eq13():
    """The paper's acceleration of B* in N, components along n1 and n3 (Eq. 13) [m/s^2].

    Returns
    -------
    tuple of Expr
        ``-(A_x sin(theta) + A_z cos(theta)) / (m_C + m_L)`` and
        ``(W_C + W_L - A_x cos(theta) + A_z sin(theta)) / (m_C + m_L)``.
    """
    s, c = sp.sin(theta), sp.cos(theta)
    m = m_C + m_L
    return -(A_x * s + A_z * c) / m, (W_C + W_L - A_x * c + A_z * s) / m


def paper_eq15():
    """The paper's angular acceleration from Eq. 15 [rad/s^2].

    Returns
    -------
    Expr
        ``[R_C (W_C sin(theta) + A_z) - R_L W_L sin(theta)] / (m_C R_C^2 + m_L R_L^2)``
        with R_L, R_C of Eqs. 3-4.
    """
    return ((R_C * (W_C * sp.sin(theta) + A_z) - R_L * W_L * sp.sin(theta))
            / paper_central_inertia())


def paper_central_inertia():
    """Central moment of inertia of B about b2, ``m_C R_C^2 + m_L R_L^2`` (Eq. 15) [kg m^2]."""
    return m_C * R_C**2 + m_L * R_L**2


def paper_eq16():
    """The paper's angular acceleration from Eq. 16 [rad/s^2].

    Returns
    -------
    Expr
        ``-[(m_C g - W_C) sin(theta) - A_z] / (m_C L)``.
    """
    return -((m_C * g - W_C) * sp.sin(theta) - A_z) / (m_C * L)


def equilibrium_aerodynamics():
    """Aerodynamic forces of equilibrium descent and the linear normal force (Eqs. 17, 26).

    ``A_x = W_tot`` (Eq. 17 with ``W_tot = 2 q S_ref C_A``) and
    ``A_z = -(W_tot / C_A) [(C_N_alpha_dot)_tot theta_dot + C_N_alpha theta]`` (Eq. 26 with
    ``2 q S_ref = W_tot / C_A``).

    Returns
    -------
    dict
        Substitution ``{A_x: ..., A_z: ...}`` [N].
    """
    return {A_x: W_tot, A_z: -(W_tot / C_A) * (C_tot * theta_dot + C_N_alpha * theta)}


def linearise(expr):
    """First-order Taylor expansion of ``expr`` in theta and theta_dot about zero.

    theta is scaled by a small parameter ``epsilon`` (which scales theta_dot with it) and
    the expansion is cut after the term linear in ``epsilon``.

    Parameters
    ----------
    expr : Expr
        Expression in ``theta(t)`` and its derivative.

    Returns
    -------
    Expr
        ``f(0, 0) + f_theta(0, 0) theta + f_theta_dot(0, 0) theta_dot``.
    """
    eps = sp.Dummy("epsilon")
    scaled = expr.subs(theta, eps * theta).doit()
    return sp.expand(scaled.subs(eps, 0) + sp.diff(scaled, eps).subs(eps, 0))


def aerodynamic_theta_ddot():
    """Kane's angular acceleration with the aerodynamics of Eqs. 17 and 26 (cf. Eq. 28).

    Returns
    -------
    Expr
        theta'' [rad/s^2] with sin(theta) kept and ``A_z`` linear in theta, theta_dot.
    """
    return derive().theta_ddot.subs(equilibrium_aerodynamics())


def small_angle_theta_ddot():
    """Kane's angular acceleration linearised for small angles (cf. Eq. 29).

    Returns
    -------
    Expr
        theta'' [rad/s^2], linear in theta and theta_dot.
    """
    return linearise(aerodynamic_theta_ddot())


def paper_eq28():
    """The paper's angular acceleration from Eq. 28 [rad/s^2].

    Returns
    -------
    Expr
        ``-(W_tot / (m_C L C_A)) (C_N_alpha_dot)_tot theta_dot
        - [(m_C g - W_C) sin(theta) + (W_tot / C_A) C_N_alpha theta] / (m_C L)``.
    """
    return (-(W_tot / (m_C * L * C_A)) * C_tot * theta_dot
            - ((m_C * g - W_C) * sp.sin(theta) + W_tot / C_A * C_N_alpha * theta) / (m_C * L))


def paper_eq29():
    """The paper's small-angle angular acceleration from Eq. 29 [rad/s^2].

    Returns
    -------
    Expr
        ``-(W_tot / (m_C L C_A)) (C_N_alpha_dot)_tot theta_dot
        - [(m_C g - W_C) + (W_tot / C_A) C_N_alpha] theta / (m_C L)``.
    """
    return (-(W_tot / (m_C * L * C_A)) * C_tot * theta_dot
            - ((m_C * g - W_C) + W_tot / C_A * C_N_alpha) * theta / (m_C * L))


def damping_and_frequency(theta_ddot_linear):
    """Read ``b`` and ``omega_n^2`` off ``theta'' = -2 b theta' - omega_n^2 theta`` (Eq. 30).

    Parameters
    ----------
    theta_ddot_linear : Expr
        An angular acceleration [rad/s^2] linear and homogeneous in theta and theta_dot.

    Returns
    -------
    tuple of Expr
        Damping rate ``b`` [1/s] and ``omega_n^2`` [rad^2/s^2], simplified.
    """
    return (sp.simplify(-sp.diff(theta_ddot_linear, theta_dot) / 2),
            sp.simplify(-sp.diff(theta_ddot_linear, theta)))


def paper_eq31():
    """The paper's damping rate ``W_tot (C_N_alpha_dot)_tot / (2 m_C L C_A)`` (Eq. 31) [1/s]."""
    return W_tot / (2 * m_C * L * C_A) * C_tot


def paper_eq32():
    """The paper's ``[(m_C g - W_C) + W_tot C_N_alpha / C_A] / (m_C L)`` (Eq. 32) [rad^2/s^2]."""
    return ((m_C * g - W_C) + W_tot / C_A * C_N_alpha) / (m_C * L)


def equations():
    """The Kane-derived equations that ``chutedyn derive`` prints, with equation numbers.

    Returns
    -------
    list of tuple
        ``(label, latex_tag, lhs, rhs)``: Eq. 13 along n1 and n3 [m/s^2], Eq. 16
        [rad/s^2], Eq. 29 [rad/s^2], Eq. 31 ``b`` [1/s] and Eq. 32 ``omega_n^2``
        [rad^2/s^2].
    """
    d = derive()
    linear = small_angle_theta_ddot()
    b_rate, omega_n2 = damping_and_frequency(linear)
    return [
        ("Eq. 13 (n1)", r"13, $\hat{n}_1$", x.diff(t, 2), d.a_n1),
        ("Eq. 13 (n3)", r"13, $\hat{n}_3$", z.diff(t, 2), d.a_n3),
        ("Eq. 16", "16", theta_ddot, d.theta_ddot),
        ("Eq. 29", "29", theta_ddot, sp.collect(linear, [theta_dot, theta], sp.factor)),
        ("Eq. 31", "31", b, b_rate),
        ("Eq. 32", "32", omega_n**2, omega_n2),
    ]


def render_equations(fmt: str = DEFAULT_EQUATION_FORMAT) -> str:
    """The equations of :func:`equations` as text, one labelled line each, or LaTeX.

    Parameters
    ----------
    fmt : {"text", "latex"}
        ``"text"``: ``Eq. 16: theta'' = ...`` lines (primes are time derivatives);
        ``"latex"``: an amsmath ``align`` environment, each line tagged with its number.

    Returns
    -------
    str
        The rendered equations (SI units, angles in rad).
    """
    rows = equations()
    if fmt == "text":
        lines = [f"{label}: {vsprint(lhs)} = {vsprint(rhs)}" for label, _, lhs, rhs in rows]
        return "\n".join([f"# {HEADER}; ' is d/dt, C_tot is (C_N_alpha_dot)_tot", *lines])
    if fmt == "latex":
        lines = [rf"{vlatex(lhs, symbol_names=LATEX_NAMES)} &= "
                 rf"{vlatex(rhs, symbol_names=LATEX_NAMES)} \tag{{{tag}}}"
                 for _, tag, lhs, rhs in rows]
        return "\n".join([f"% {HEADER}", r"\begin{align}", " \\\\\n".join(lines),
                          r"\end{align}"])
    raise ValueError(f"unknown format {fmt!r}: must be 'text' or 'latex'")
