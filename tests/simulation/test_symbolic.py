"""Kane's method (sympy.physics.mechanics) against the paper's and the core's equations.

Symbolic: the Kane-derived accelerations equal Eqs. 13, 15, 16, 28 and, linearised, Eq. 29
with b and omega_n^2 of Eqs. 31-32. Numeric: the hand-coded core functions equal
``sympy.lambdify`` of the Kane-derived expressions at random parameter points. Every
comparison is also shown to reject a wrong sign.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from chutedyn.app.cli import main
from chutedyn.core import aerodynamics, dynamics, linear
from chutedyn.simulation import symbolic as S


def equal(derived, paper) -> bool:
    """Whether two expressions are identical: ``simplify(derived - paper) == 0``."""
    return sp.simplify(derived - paper) == 0


def test_frames_follow_table_1_and_eq_1():
    d = S.derive()
    N, B = d.N, d.B
    th = S.theta
    cosines = [[N.x.dot(B.x), N.x.dot(B.y), N.x.dot(B.z)],
               [N.y.dot(B.x), N.y.dot(B.y), N.y.dot(B.z)],
               [N.z.dot(B.x), N.z.dot(B.y), N.z.dot(B.z)]]
    table_1 = [[sp.sin(th), 0, -sp.cos(th)], [0, 1, 0], [sp.cos(th), 0, sp.sin(th)]]
    assert sp.simplify(sp.Matrix(cosines) - sp.Matrix(table_1)) == sp.zeros(3, 3)
    assert B.ang_vel_in(N).express(B) == S.theta_dot * B.y


def test_riser_tension_is_a_load_and_drops_out():
    d = S.derive()
    assert S.T in d.loads["P_L"].dot(d.N.x).free_symbols
    assert S.T in d.loads["P_C"].dot(d.N.x).free_symbols
    for expr in (d.a_n1, d.a_n3, d.theta_ddot):
        assert S.T not in expr.free_symbols
    # Kane's generalized active forces hold T only in terms that cancel
    assert any(S.T in f_r.free_symbols for f_r in d.kane.forcing)
    assert all(S.T not in sp.expand(f_r).free_symbols for f_r in d.kane.forcing)


def test_mass_matrix_is_diagonal_with_central_inertia_of_eq_15():
    M = S.derive().kane.mass_matrix
    m = S.m_C + S.m_L
    expected = sp.diag(m, m, S.paper_central_inertia())
    assert sp.simplify(M - expected) == sp.zeros(3, 3)


def _pairs():
    """(name, Kane-derived, paper, paper with one sign flipped) for each checked equation."""
    d = S.derive()
    eq13_n1, eq13_n3 = S.paper_eq13()
    b_kane, omega_n2_kane = S.damping_and_frequency(S.small_angle_theta_ddot())
    flip = {
        "A_z": {S.A_z: -S.A_z},
        "A_x": {S.A_x: -S.A_x},
        "W_C": {S.W_C: -S.W_C},
        "C_tot": {S.C_tot: -S.C_tot},
        "C_N_alpha": {S.C_N_alpha: -S.C_N_alpha},
    }
    return [
        ("Eq. 13 n1", d.a_n1, eq13_n1, flip["A_z"]),
        ("Eq. 13 n1 (A_x)", d.a_n1, eq13_n1, flip["A_x"]),
        ("Eq. 13 n3", d.a_n3, eq13_n3, flip["A_z"]),
        ("Eq. 13 n3 (W_C)", d.a_n3, eq13_n3, flip["W_C"]),
        ("Eq. 15", d.theta_ddot, S.paper_eq15(), flip["A_z"]),
        ("Eq. 16", d.theta_ddot, S.paper_eq16(), flip["W_C"]),
        ("Eq. 28", S.aerodynamic_theta_ddot(), S.paper_eq28(), flip["C_N_alpha"]),
        ("Eq. 29", S.small_angle_theta_ddot(), S.paper_eq29(), flip["C_tot"]),
        ("Eq. 29 (C_N_alpha)", S.small_angle_theta_ddot(), S.paper_eq29(), flip["C_N_alpha"]),
        ("Eq. 31", b_kane, S.paper_eq31(), flip["C_tot"]),
        ("Eq. 32", omega_n2_kane, S.paper_eq32(), flip["W_C"]),
    ]


PAIRS = _pairs()


@pytest.mark.parametrize(("name", "derived", "paper", "flip"), PAIRS, ids=[p[0] for p in PAIRS])
def test_kane_equals_paper_and_rejects_a_wrong_sign(name, derived, paper, flip):
    assert equal(derived, paper)
    wrong = paper.subs(flip)
    assert wrong != paper, f"{name}: the flipped symbol does not occur"
    assert not equal(derived, wrong)


def test_eq_29_is_first_order_and_about_an_equilibrium():
    lin = S.small_angle_theta_ddot()
    assert lin.subs({S.theta_dot: 0}).subs({S.theta: 0}) == 0
    assert sp.diff(lin, S.theta, 2) == 0
    assert sp.diff(lin, S.theta_dot, 2) == 0
    assert sp.diff(lin, S.theta, S.theta_dot) == 0
    # linearising keeps what is first order and drops the rest: sin(theta) -> theta
    assert equal(S.linearise(sp.sin(S.theta) + S.theta * S.theta_dot + 3), S.theta + 3)


# --- numeric: the hand-coded core against lambdify of the Kane result ------------------

RNG_SEED = 20261213
NPTS = 400


@pytest.fixture(scope="module")
def point():
    """Random parameter points (SI), one array of NPTS values per symbol."""
    rng = np.random.default_rng(RNG_SEED)

    def u(lo, hi):
        return rng.uniform(lo, hi, NPTS)

    p = {
        S.theta: u(-np.pi, np.pi), S.theta_dot: u(-1.0, 1.0),
        S.m_C: u(10.0, 1e4), S.m_L: u(100.0, 2e4), S.L: u(10.0, 100.0), S.g: u(9.0, 10.0),
        S.W_C: u(0.0, 5e3), S.A_x: u(1e3, 2e5), S.A_z: u(-1e4, 1e4),
        S.C_A: u(0.3, 1.2), S.C_N_alpha: u(-1.0, 1.5), S.C_tot: u(-1.0, 1.0),
    }
    p[S.W_tot] = p[S.m_L] * p[S.g] + p[S.W_C]
    return p


def kane_numeric(expr, p):
    """Evaluate ``expr`` at the points ``p`` through ``sympy.lambdify``."""
    args = sorted(expr.free_symbols - {S.t}, key=str) + [
        s for s in (S.theta, S.theta_dot) if expr.has(s)]
    return np.broadcast_to(sp.lambdify(args, expr, "numpy")(*(p[a] for a in args)), (NPTS,))


def close(actual, desired) -> bool:
    return np.allclose(actual, desired, rtol=1e-12, atol=0.0)


def _core_cases():
    """(name, Kane expression, core function of the point dict, wrong-sign variant)."""
    d = S.derive()
    b_kane, omega_n2_kane = S.damping_and_frequency(S.small_angle_theta_ddot())

    def a_n(p, A_z):
        return dynamics.acceleration_mass_centre_n(p[S.theta], p[S.A_x], A_z, p[S.W_tot],
                                                   p[S.m_C] + p[S.m_L])

    def th_ddot(p, A_z):
        return dynamics.theta_ddot(p[S.theta], A_z, p[S.m_C], p[S.g], p[S.W_C], p[S.L])

    def th_ddot_28(p, C_tot):
        return aerodynamics.theta_ddot_nonlinear(
            p[S.theta], p[S.theta_dot], p[S.m_C], p[S.g], p[S.W_C], p[S.L], p[S.W_tot],
            p[S.C_A], p[S.C_N_alpha], C_tot)

    def b_rate(p, C_tot):
        return linear.damping_rate(p[S.W_tot], p[S.m_C], p[S.L], p[S.C_A], C_tot)

    def omega_n2(p, C_N_alpha):
        return linear.natural_frequency_squared(p[S.m_C], p[S.g], p[S.W_C], p[S.L],
                                                p[S.W_tot], p[S.C_A], C_N_alpha)

    return [
        ("Eq. 13 n1", d.a_n1, lambda p, s: a_n(p, s * p[S.A_z])[0]),
        ("Eq. 13 n3", d.a_n3, lambda p, s: a_n(p, s * p[S.A_z])[1]),
        ("Eq. 16", d.theta_ddot, lambda p, s: th_ddot(p, s * p[S.A_z])),
        ("Eq. 28", S.aerodynamic_theta_ddot(), lambda p, s: th_ddot_28(p, s * p[S.C_tot])),
        ("Eq. 31", b_kane, lambda p, s: b_rate(p, s * p[S.C_tot])),
        ("Eq. 32", omega_n2_kane, lambda p, s: omega_n2(p, s * p[S.C_N_alpha])),
    ]


CORE = _core_cases()


@pytest.mark.parametrize(("name", "expr", "core"), CORE, ids=[c[0] for c in CORE])
def test_core_equals_kane_numerically(point, name, expr, core):
    kane = kane_numeric(expr, point)
    assert close(core(point, 1.0), kane), name
    # the same comparison catches a wrong sign of one input
    assert not close(core(point, -1.0), kane), name


# --- CLI -------------------------------------------------------------------------------

def test_cli_derive_latex_prints_every_equation(capsys):
    assert main(["derive", "--format", "latex"]) == 0
    out = capsys.readouterr().out
    assert out.count(r"\tag{") == 6
    for tag in (r"\tag{13, $\hat{n}_1$}", r"\tag{13, $\hat{n}_3$}", r"\tag{16}", r"\tag{29}",
                r"\tag{31}", r"\tag{32}"):
        assert tag in out
    assert r"\begin{align}" in out and r"\end{align}" in out
    assert r"\ddot{\theta} &= \frac{A_{z} + W_{C} \sin{\left(\theta \right)}" in out
    assert r"(C_{N_{\dot{\alpha}}})_{\mathrm{tot}}" in out


def test_cli_derive_text_has_one_labelled_line_per_equation(capsys):
    assert main(["derive"]) == 0
    lines = capsys.readouterr().out.splitlines()
    labels = [line.split(":")[0] for line in lines[1:]]
    assert labels == ["Eq. 13 (n1)", "Eq. 13 (n3)", "Eq. 16", "Eq. 29", "Eq. 31", "Eq. 32"]
    assert lines[3] == "Eq. 16: theta'' = (A_z + W_C*sin(theta) - g*m_C*sin(theta))/(L*m_C)"


def test_render_equations_rejects_an_unknown_format():
    with pytest.raises(ValueError, match="'html'"):
        S.render_equations("html")
