"""Kinematics of Sec. IV.A: the pivot point's acceleration and consistency of the results."""

import math

import numpy as np
import pytest

from chutedyn import analyze, preset
from chutedyn.app.reproduce.sec4a import sec4a_responses
from chutedyn.linear.response import POINTS, closed_form_response

T = np.linspace(0, 60, 3001)


@pytest.fixture(scope="module")
def responses():
    return sec4a_responses(t_end=60.0, dt=0.02)


@pytest.mark.parametrize("case", "abc")
def test_pivot_b3_acceleration_is_third_order(case, responses):
    """Undamped, small motion: a_Q.b3 = W_tot (sin θ - θ) / m_tot exactly (Eqs. 37-41), so
    |a_Q.b3| <= W_tot θ_max^3 / (6 m_tot): measured 0.013, 0.024, 0.039 ft/s^2 for a, b, c
    against 5-8 ft/s^2 of the capsule (below 0.6 %)."""
    r = responses[case]
    la = analyze(preset(case))
    m_tot = float(la.m_L) + preset(case).system.parachute_mass
    W = float(la.W_tot)
    th = r["theta"]
    np.testing.assert_allclose(r["a_Q_b3"], W * (np.sin(th) - th) / m_tot, atol=1e-12)
    bound = W * np.max(np.abs(th)) ** 3 / (6 * m_tot)
    assert np.max(np.abs(r["a_Q_b3"])) <= bound * (1 + 1e-9)
    assert np.max(np.abs(r["a_Q_b3"])) < 0.006 * np.max(np.abs(r["a_PL_b3"]))


@pytest.mark.parametrize("case", "ade")
def test_pivot_is_mass_centre_when_CA_equals_CNalpha(case, responses):
    r = responses[case]
    for comp in ("b1", "b3", "n1", "n3"):
        np.testing.assert_allclose(r[f"a_Q_{comp}"], r[f"a_Bstar_{comp}"], atol=1e-12)


@pytest.mark.parametrize("case", "abcde")
def test_positions_velocities_accelerations_are_consistent(case, responses):
    """Finite differences of the positions give the velocities, of those the accelerations
    (n basis): checks Eqs. 5-8, 12-13, 37 and Table 1 against each other."""
    r = responses[case]
    for p in POINTS:
        for comp in ("n1", "n3"):
            v = np.gradient(r[f"r_{p}_{comp}"], r.t, edge_order=2)
            a = np.gradient(r[f"v_{p}_{comp}"], r.t, edge_order=2)
            np.testing.assert_allclose(v[2:-2], r[f"v_{p}_{comp}"][2:-2], atol=2e-4)
            np.testing.assert_allclose(a[2:-2], r[f"a_{p}_{comp}"][2:-2], atol=2e-4)


def test_distance_between_particles_is_L(responses):
    r = responses["b"]
    L = preset("b").system.riser_length
    d = np.hypot(r["r_PL_n1"] - r["r_PC_n1"], r["r_PL_n3"] - r["r_PC_n3"])
    np.testing.assert_allclose(d, L, rtol=1e-12)


def test_initial_conditions_of_sec4a(responses):
    r = responses["a"]
    assert r.value("r_Bstar_n1", "us")[0] == pytest.approx(-10.0)
    assert r.value("r_Bstar_n3", "us")[0] == pytest.approx(-4270.0)
    assert r.value("v_Bstar_n1", "us")[0] == pytest.approx(-20.0)
    assert r["theta_dot"][0] == pytest.approx(0.0873)  # SI inside, deg/s shown
    assert r.value("theta_dot", "si")[0] == pytest.approx(math.degrees(0.0873))


def test_bad_time_grid_is_rejected():
    from chutedyn.base.errors import ChutedynError

    with pytest.raises(ChutedynError, match="increasing"):
        closed_form_response(preset("a"), [0.0, 2.0, 1.0])


def test_result_converts_to_tables(responses, tmp_path):
    r = responses["a"]
    df = r.to_pandas("us")
    assert "a_Q_b3 [ft/s^2]" in df.columns and "theta [deg]" in df.columns
    ds = r.to_xarray("si")
    assert ds["r_PL_n1"].attrs["units"] == "m"
    path = r.write(tmp_path / "a.parquet")
    import pandas as pd

    back = pd.read_parquet(path)
    np.testing.assert_allclose(back["r_PL_n1 [ft]"], df["r_PL_n1 [ft]"])


@pytest.mark.parametrize("case", "ae")
def test_velocity_bases_agree(case, responses):
    r = responses[case]
    for p in POINTS:
        np.testing.assert_allclose(np.hypot(r[f"v_{p}_n1"], r[f"v_{p}_n3"]), r[f"v_{p}_mag"],
                                   rtol=1e-12)
        np.testing.assert_allclose(np.hypot(r[f"a_{p}_n1"], r[f"a_{p}_n3"]), r[f"a_{p}_mag"],
                                   rtol=1e-12, atol=1e-15)


def test_table1_columns_and_central_inertia():
    """Table 1: b3 is b1 turned by +90 deg in the n1-n3 plane; Eq. 15's inertia equals
    m_C R_C L (with m_C R_C = m_L R_L), the coefficient that turns Eq. 15 into Eq. 16."""
    from chutedyn.core import dynamics, kinematics

    th = np.linspace(-1.0, 1.0, 9)
    b1, b3 = np.array(kinematics.b1_in_n(th)), np.array(kinematics.b3_in_n(th))
    np.testing.assert_allclose(np.sum(b1 * b3, axis=0), 0.0, atol=1e-15)
    np.testing.assert_allclose(b3, np.array(kinematics.b_to_n(th, 0.0, 1.0)), atol=1e-15)
    s = preset("a").system
    m_L = s.capsule_weight / s.gravity
    R_L, R_C = dynamics.mass_centre_distances(s.parachute_mass, m_L, s.riser_length)
    assert dynamics.central_inertia(s.parachute_mass, m_L, s.riser_length) == pytest.approx(
        s.parachute_mass * R_C * s.riser_length, rel=1e-14)
