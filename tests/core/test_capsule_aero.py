"""Capsule aerodynamics in the core (chutedyn.core.capsule_aero): closed forms, the
dumbbell's force at P_L against the virtual-power principle, the table and its checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.base.errors import ChutedynError
from chutedyn.core import capsule_aero as ca
from chutedyn.core import dynamics
from chutedyn.model.aero_tables import capsule_table

finite = st.floats(-50.0, 50.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(finite, finite, finite, st.floats(0.5, 1.3), st.floats(0.0, 40.0))
def test_particle_drag_is_half_rho_v2_cds_against_the_velocity(ux, uy, uz, rho, cds):
    fx, fy, fz = ca.particle_drag(rho, ux, uy, uz, cds)
    speed = math.sqrt(ux * ux + uy * uy + uz * uz)
    assert math.hypot(fx, fy, fz) == pytest.approx(0.5 * rho * speed**2 * cds, rel=1e-12,
                                                   abs=1e-12)
    assert fx * ux + fy * uy + fz * uz <= 0.0  # never feeds energy in


def _mass_matrix(theta, m_C, m_L, L, m_a, m_n):
    """The dumbbell's kinetic energy as ``q_dot^T M q_dot / 2`` for ``q = (x, z, theta)`` of
    B*, built from the points' velocities (the canopy's apparent mass on its b1, b3 parts):
    an independent statement of the inertia the accelerations invert."""
    R_L, R_C = dynamics.mass_centre_distances(m_C, m_L, L)
    s, c = math.sin(theta), math.cos(theta)
    b1, b3 = np.array([s, c]), np.array([-c, s])

    def jac(d):  # velocity of the point d b1 from B*: v_B - d theta_dot b3 (Eqs. 5-6)
        return np.column_stack([[1.0, 0.0], [0.0, 1.0], -d * b3])

    J_L, J_C = jac(R_L), jac(-R_C)
    M = m_L * J_L.T @ J_L + m_C * J_C.T @ J_C
    M += m_a * np.outer(b1 @ J_C, b1 @ J_C) + m_n * np.outer(b3 @ J_C, b3 @ J_C)
    return M, J_L


@settings(max_examples=60, deadline=None)
@given(st.floats(-1.2, 1.2), finite, finite, st.floats(50.0, 2000.0),
       st.floats(1000.0, 20000.0), st.floats(10.0, 100.0), st.sampled_from([0.0, 1.0]))
def test_force_at_capsule_obeys_virtual_power(theta, d1, d3, m_C, m_L, L, with_am):
    """M q_ddot = J_L^T D: the accelerations a force D at P_L adds are the generalised
    force it does work through (d'Alembert), with and without apparent mass."""
    m_a, m_n = with_am * 0.8 * m_C, with_am * 0.3 * m_C
    da1, da3, dth = ca.dumbbell_capsule_accelerations(theta, d1, d3, m_C, m_L, L, m_a, m_n)
    M, J_L = _mass_matrix(theta, m_C, m_L, L, m_a, m_n)
    lhs = M @ np.array([da1, da3, dth])
    rhs = J_L.T @ np.array([d1, d3])
    assert lhs == pytest.approx(rhs, rel=1e-9, abs=1e-9 * (abs(d1) + abs(d3) + 1.0))


def test_force_at_capsule_without_apparent_mass_is_the_closed_form():
    """theta_ddot gains -D_b3 / (m_L L), B* gains D / m."""
    theta, d1, d3, m_C, m_L, L = 0.3, 120.0, -40.0, 600.0, 9000.0, 70.0
    da1, da3, dth = ca.dumbbell_capsule_accelerations(theta, d1, d3, m_C, m_L, L)
    d_b3 = -d1 * math.cos(theta) + d3 * math.sin(theta)
    assert dth == pytest.approx(-d_b3 / (m_L * L), rel=1e-13)
    assert (da1, da3) == pytest.approx((d1 / (m_C + m_L), d3 / (m_C + m_L)), rel=1e-13)


def test_shipped_table_is_statically_stable_heat_shield_first():
    table = capsule_table()
    assert table[0, 0] == 0.0 and table[-1, 0] == pytest.approx(math.pi)
    assert ca.static_stability(table) < 0  # dC_m/dalpha < 0 at its trim alpha = 0
    assert ca.table_coefficients(0.0, table) == (1.3, 0.0, 0.0)


def test_table_interpolates_linearly_between_rows():
    table = capsule_table()
    a = 0.5 * (table[1, 0] + table[2, 0])
    got = ca.table_coefficients(a, table)
    assert got == pytest.approx(tuple(0.5 * (table[1, 1:] + table[2, 1:])), rel=1e-13)
    for k in range(table.shape[0]):
        assert ca.table_coefficients(table[k, 0], table) == pytest.approx(tuple(table[k, 1:]))


@pytest.mark.parametrize("alpha_deg", [0.0, 10.0, 25.0, 60.0, 135.0])
@pytest.mark.parametrize("phi", [0.0, 0.7])
def test_body_loads_are_the_closed_form(alpha_deg, phi):
    """Air along (sin a cos phi, sin a sin phi, cos a): axial -q S C_A on z, normal -q S C_N
    across it towards the cross flow's opposite, moment q S D C_m about n x z."""
    table = capsule_table()
    S, D = ca.reference_geometry(25.8, table)
    assert S * table[0, 1] == pytest.approx(25.8)
    assert D == pytest.approx(math.sqrt(4 * S / math.pi))
    a, V, rho = math.radians(alpha_deg), 8.0, 1.1
    u = V * np.array([math.sin(a) * math.cos(phi), math.sin(a) * math.sin(phi), math.cos(a)])
    f = ca.body_loads(rho, *u, S, D, table)
    c_a, c_n, c_m = ca.table_coefficients(a, table)
    q = 0.5 * rho * V * V
    n = np.array([math.cos(phi), math.sin(phi), 0.0])
    force = -q * S * c_a * np.array([0.0, 0.0, 1.0]) - (q * S * c_n * n if a else 0.0)
    moment = q * S * D * c_m * np.cross(n, [0.0, 0.0, 1.0])
    assert np.array(f[:3]) == pytest.approx(force, abs=1e-9)
    assert np.array(f[3:]) == pytest.approx(moment, abs=1e-9)
    if alpha_deg == 0.0:  # heat shield first: the particle's drag, q (C_D S)
        assert f[2] == pytest.approx(-q * 25.8, rel=1e-13)


def test_moment_restores_the_heat_shield_first_attitude():
    """With the air coming from +x (alpha > 0 in the x-z plane) a stable table's moment turns
    z towards the air velocity: about +y (y x z = x)."""
    table = capsule_table()
    S, D = ca.reference_geometry(25.8, table)
    mx, my, mz = ca.body_loads(1.2, 1.0, 0.0, 8.0, S, D, table)[3:]
    assert my > 0 and mx == 0.0 and mz == 0.0


@pytest.mark.parametrize("text, message", [
    ("alpha [deg],C_N,C_A\n0,0,1\n180,0,1\n", "header"),
    ("alpha [deg],C_A,C_N,C_m\n0,1.3,0,0\n90,0,0.7,-0.1\n", "from 0 to 180"),
    ("alpha [deg],C_A,C_N,C_m\n0,1.3,0.1,0\n180,-0.6,0,0\n", "C_N and C_m must be 0"),
    ("alpha [deg],C_A,C_N,C_m\n0,-1,0,0\n180,-0.6,0,0\n", "C_A at alpha = 0 must be > 0"),
    ("alpha [deg],C_A,C_N,C_m\n0,1.3,0\n180,-0.6,0,0\n", "four numbers"),
    ("alpha [deg],C_A,C_N,C_m\n0,1.3,0,0\n180,nan,0,0\n", "finite"),
])
def test_bad_capsule_tables_are_refused_with_the_reason(text, message):
    with pytest.raises(ChutedynError, match=message):
        ca.parse_capsule_table(text, source="my.csv")
