"""The canopies' apparent mass in the numeric core: closed-form limits, and the hand-derived
dumbbell accelerations against Kane's method (sympy) at random points.

Every comparison is also shown to reject a wrong sign or a dropped term.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from chutedyn.core import dumbbell_rhs, dynamics
from chutedyn.simulation import symbolic as S

RNG_SEED = 20260511
NPTS = 300


def test_spheroid_coefficients_have_the_closed_form_limits():
    # a sphere: half its displaced mass in every direction (Lamb 1932, Ch. V)
    assert dynamics.spheroid_added_mass_coefficients(1.0) == pytest.approx((0.5, 0.5), abs=1e-15)
    # continuous through the sphere from either side
    for c in (1 - 1e-6, 1 + 1e-6):
        assert dynamics.spheroid_added_mass_coefficients(c) == pytest.approx((0.5, 0.5), abs=1e-6)
    # a thin oblate spheroid is a disk: (8/3) rho a^3 broadside, nothing edgewise
    c = 1e-4
    k_axial, k_edge = dynamics.spheroid_added_mass_coefficients(c)
    assert k_axial * (4 / 3) * math.pi * c == pytest.approx(8 / 3, rel=1e-3)
    assert k_edge < 1e-3
    # a long prolate spheroid is a slender body: nothing along it, its volume across it
    k_along, k_across = dynamics.spheroid_added_mass_coefficients(1e3)
    assert k_along < 1e-4 and k_across == pytest.approx(1.0, abs=1e-4)


def test_spheroid_coefficients_broadcast_and_refuse_bad_aspects():
    ka, kt = dynamics.spheroid_added_mass_coefficients(np.array([0.5, 1.0, 2.0]))
    assert ka.shape == kt.shape == (3,)
    assert ka[0] > 0.5 > ka[2] and kt[0] < 0.5 < kt[2]  # flatter: more along the axis
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="aspect"):
            dynamics.spheroid_added_mass_coefficients(bad)


def test_apparent_mass_is_a_multiple_of_the_entrapped_air():
    # k rho V_enc with V_enc = m_air / rho_ref: at rho_ref, k times the entrapped air
    m_air, rho_ref = 8663.0, 1.054
    volume = dynamics.enclosed_volume(m_air, rho_ref)
    assert dynamics.apparent_mass(0.31, rho_ref, volume) == pytest.approx(0.31 * m_air)
    assert dynamics.apparent_mass(0.31, rho_ref / 2, volume) == pytest.approx(0.155 * m_air)


@pytest.fixture(scope="module")
def point():
    """Random states and parameters (SI), one array of NPTS values each."""
    rng = np.random.default_rng(RNG_SEED)

    def u(lo, hi):
        return rng.uniform(lo, hi, NPTS)

    p = {"theta": u(-np.pi, np.pi), "theta_dot": u(-1.0, 1.0), "A_x": u(1e3, 2e5),
         "A_z": u(-1e4, 1e4), "m_C": u(10.0, 1e4), "m_L": u(100.0, 2e4), "g": u(9.0, 10.0),
         "W_C": u(0.0, 5e3), "L": u(10.0, 100.0), "m_a": u(0.0, 1e4), "m_n": u(0.0, 1e4),
         "v_x": u(-20.0, 20.0), "v_z": u(-5.0, 30.0)}
    p["W_tot"] = p["m_L"] * p["g"] + p["W_C"]
    return p


def lagrange_forces(p, m_a, m_n, flip_couple=False):
    """The velocity-dependent forces of the hand derivation (core.apparent_mass through
    dumbbell_rhs.apparent_mass_forces_b) at the points, as (f_C, f_L) in b components:
    the dumbbell's state from theta, theta_dot and the velocity of B*, no wind, constant
    density, the masses split so that m_C - W_C / g carries the apparent masses."""
    zeros = np.zeros(NPTS)
    m_air = p["m_C"] - p["W_C"] / p["g"]
    rho = 1.0
    params = dumbbell_rhs.DumbbellParams(
        m_C=p["m_C"], W_L=p["m_L"] * p["g"], W_C=p["W_C"], g=p["g"], L=p["L"], n_p=1.0,
        S_ref=1.0, C_A=1.0, C_N_alpha=0.0, C_N_alpha_dot=0.0, alpha_0=0.0, rho=rho,
        L_C=1.0, V_inf=1.0, k_a=m_a / (rho * m_air / rho), k_n=m_n / (rho * m_air / rho))
    y = np.array([zeros, zeros, p["v_x"], p["v_z"], p["theta"], p["theta_dot"]])
    f_C, f_L = dumbbell_rhs.apparent_mass_forces_b(y, params)
    if flip_couple:
        f_L = (f_L[0], -f_L[1])
    return f_C, f_L


def core(p, m_a=None, m_n=None, flip_couple=False):
    m_a = p["m_a"] if m_a is None else m_a
    m_n = p["m_n"] if m_n is None else m_n
    f_C, f_L = lagrange_forces(p, m_a, m_n, flip_couple)
    return np.array(dynamics.accelerations_with_apparent_mass(
        p["theta"], p["theta_dot"], p["A_x"], p["A_z"], p["W_tot"], p["m_C"], p["m_L"],
        p["g"], p["W_C"], p["L"], m_a, m_n, f_C, f_L))


def test_without_apparent_mass_the_accelerations_are_eqs_13_and_16(point):
    p = point
    zero = np.zeros(NPTS)
    a_n1, a_n3, th = core(p, zero, zero)
    e1, e3 = dynamics.acceleration_mass_centre_n(p["theta"], p["A_x"], p["A_z"], p["W_tot"],
                                                 p["m_C"] + p["m_L"])
    e_th = dynamics.theta_ddot(p["theta"], p["A_z"], p["m_C"], p["g"], p["W_C"], p["L"])
    for got, want in ((a_n1, e1), (a_n3, e3), (th, e_th)):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    # and the apparent mass changes them
    assert not np.allclose(core(p)[2], e_th, rtol=1e-3)


@pytest.fixture(scope="module")
def kane():
    """Kane's accelerations with apparent mass, as numeric functions of the points."""
    d = S.derive_apparent_mass()
    names = ("theta", "theta_dot", "A_x", "A_z", "m_C", "m_L", "g", "W_C", "L", "m_a", "m_n",
             "v_x", "v_z")
    speeds = {S.x.diff(S.t): sp.Symbol("v_x"), S.z.diff(S.t): sp.Symbol("v_z"),
              S.theta_dot: sp.Symbol("theta_dot")}
    exprs = [e.subs(speeds).subs(S.theta, sp.Symbol("theta"))
             for e in (d.a_n1, d.a_n3, d.theta_ddot)]
    symbols = [getattr(S, n) if n not in ("v_x", "v_z", "theta_dot", "theta") else sp.Symbol(n)
               for n in names]
    assert all(e.free_symbols <= set(symbols) for e in exprs)
    f = sp.lambdify(symbols, exprs, "numpy")
    return lambda p: np.array([np.broadcast_to(v, (NPTS,)) for v in f(*(p[n] for n in names))])


def test_hand_derivation_equals_lagranges_equations_by_sympy(point, kane):
    # the hand-derived particle forces (turning tensor, Munk pair at P_L) in the
    # dumbbell's equations against sympy's Lagrange terms of T_f added to Kane's equations
    want = kane(point)
    np.testing.assert_allclose(core(point), want, rtol=1e-10, atol=1e-10 * np.abs(want).max())


@pytest.mark.parametrize("wrong", ["m_a", "m_n", "A_z", "A_x", "theta", "theta_dot", "v_z"])
def test_the_comparison_rejects_a_wrong_sign(point, kane, wrong):
    flipped = {**point, wrong: -point[wrong]}
    want = kane(point)
    assert not np.allclose(core(flipped), want, rtol=1e-6, atol=1e-6 * np.abs(want).max())


def test_the_comparison_rejects_the_acceleration_only_form_and_a_flipped_couple(point, kane):
    want = kane(point)
    old = np.array(dynamics.accelerations_with_apparent_mass(
        point["theta"], point["theta_dot"], point["A_x"], point["A_z"], point["W_tot"],
        point["m_C"], point["m_L"], point["g"], point["W_C"], point["L"], point["m_a"],
        point["m_n"]))  # only M_a a: no (dM_a/dt) u, no dT_f/dr
    assert not np.allclose(old, want, rtol=1e-6, atol=1e-6 * np.abs(want).max())
    assert not np.allclose(core(point, flip_couple=True), want, rtol=1e-6,
                           atol=1e-6 * np.abs(want).max())


def test_kane_mass_matrix_is_symmetric_and_couples_only_through_the_canopy():
    M = S.derive_apparent_mass().mass_matrix
    assert sp.simplify(M - M.T) == sp.zeros(3, 3)
    m = S.m_C + S.m_L
    plain = M.subs({S.m_a: 0, S.m_n: 0}).applyfunc(sp.simplify)
    assert sp.simplify(plain - sp.diag(m, m, S.paper_central_inertia())) == sp.zeros(3, 3)
    # the normal apparent mass couples translation and rotation; the axial one does not
    assert sp.simplify(M[0, 2].subs(S.m_n, 0)) == 0 and sp.simplify(M[0, 2]) != 0
    # a pure axial apparent mass leaves the rotation's inertia alone
    assert sp.simplify(M[2, 2].subs(S.m_n, 0) - S.paper_central_inertia()) == 0


def test_kane_without_apparent_mass_is_eq_16():
    d = S.derive_apparent_mass()
    th = d.theta_ddot.subs({S.m_a: 0, S.m_n: 0})
    assert sp.simplify(th - S.paper_eq16()) == 0


# --- the Munk terms of the multibody model against a finite difference of T_f ----------

def kinetic_energy_at(u, r_i, r_att, mu0, grad_mu, k_a, k_n):
    """``T_f`` with the axis and ``mu`` set by the positions, as the multibody model sets
    them (``c`` from the canopy to the attachment point, ``mu`` linear in ``r_i``)."""
    from chutedyn.core.apparent_mass import fluid_kinetic_energy

    d = np.asarray(r_att) - np.asarray(r_i)
    c = d / np.linalg.norm(d)
    mu = mu0 + np.dot(grad_mu, r_i)
    return fluid_kinetic_energy(tuple(u), tuple(c), mu, k_a, k_n)


@pytest.mark.parametrize("seed", range(20))
def test_munk_forces_are_the_gradients_of_the_fluid_energy(seed):
    # with the axis and mu held still (c_dot = 0, mu_dot = 0) the canopy's force g is
    # dT_f/dr_i and the attachment point's h is dT_f/dr_att: both against central
    # differences of T_f (Lagrange's equations, core.apparent_mass module docstring)
    from chutedyn.core.apparent_mass import fluid_forces

    rng = np.random.default_rng(RNG_SEED + seed)
    r_i = rng.normal(size=3) * 5.0
    r_att = r_i + rng.normal(size=3) * 30.0
    u = rng.normal(size=3) * 10.0
    grad_mu = rng.normal(size=3) * 0.05
    mu0 = 40.0 - np.dot(grad_mu, r_i)  # mu = 40 kg at the canopy
    k_a, k_n = rng.uniform(0.0, 1.5, size=2)
    d = r_att - r_i
    length = np.linalg.norm(d)
    c = d / length
    g, h = fluid_forces(tuple(u), tuple(c), (0.0, 0.0, 0.0), length, 40.0, tuple(grad_mu),
                        0.0, k_a, k_n)
    step = 1e-5 * length
    for k in range(3):
        e = np.zeros(3)
        e[k] = step
        dT_dri = (kinetic_energy_at(u, r_i + e, r_att, mu0, grad_mu, k_a, k_n)
                  - kinetic_energy_at(u, r_i - e, r_att, mu0, grad_mu, k_a, k_n)) / (2 * step)
        dT_dratt = (kinetic_energy_at(u, r_i, r_att + e, mu0, grad_mu, k_a, k_n)
                    - kinetic_energy_at(u, r_i, r_att - e, mu0, grad_mu, k_a, k_n)) / (2 * step)
        scale = 40.0 * max(k_a, k_n, 1e-3) * np.dot(u, u) / length
        assert g[k] == pytest.approx(dT_dri, abs=1e-7 * scale)
        assert h[k] == pytest.approx(dT_dratt, abs=1e-7 * scale)
    # the pair is a couple when mu is uniform: h = -g, moment mu (k_a - k_n)(c.u)|u_perp|
    g0, h0 = fluid_forces(tuple(u), tuple(c), (0.0, 0.0, 0.0), length, 40.0, (0.0,) * 3,
                          0.0, k_a, k_n)
    np.testing.assert_allclose(np.add(g0, h0), 0.0, atol=1e-12 * np.linalg.norm(h0))
    u_perp = u - np.dot(c, u) * c
    moment = np.linalg.norm(np.cross(-d, h0))  # h0 at r_att, -h0 at r_i
    assert moment == pytest.approx(40.0 * abs(k_a - k_n) * abs(np.dot(c, u))
                                   * np.linalg.norm(u_perp), rel=1e-10)


def test_the_axis_rate_is_the_derivative_of_the_unit_axis():
    from chutedyn.core.apparent_mass import axis_rate

    rng = np.random.default_rng(RNG_SEED)
    r_i, r_att = rng.normal(size=3), rng.normal(size=3) * 20.0
    v_i, v_att = rng.normal(size=3), rng.normal(size=3)
    unit = lambda t: (r_att + t * v_att - r_i - t * v_i) / np.linalg.norm(  # noqa: E731
        r_att + t * v_att - r_i - t * v_i)
    length = np.linalg.norm(r_att - r_i)
    dt = 1e-6
    np.testing.assert_allclose(axis_rate(tuple(unit(0.0)), v_att, v_i, length),
                               (unit(dt) - unit(-dt)) / (2 * dt), rtol=1e-7, atol=1e-12)
