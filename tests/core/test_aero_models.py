"""Coefficient models: linear about trim, the cubic, and CSV tables (Fig. 1 shapes).

The core parses a table's text; the shipped tables' text is read here with
``importlib.resources`` (reading files by name is chutedyn.model.aero_tables', tested in
tests/model/test_aero_tables.py).
"""

import math
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.base.errors import ChutedynError
from chutedyn.core.aero_models import (
    AeroModel,
    canopy_model,
    lag_time,
    lagged_coefficients,
    parse_table,
    unsteady_coefficients,
)


def shipped(name):
    """The shipped table ``name`` (``chutedyn/data/NAME.csv``), parsed by the core."""
    text = resources.files("chutedyn").joinpath("data", f"{name}.csv").read_text("utf-8")
    return parse_table(text, f"{name}.csv")

A0 = np.deg2rad(10.0)


def slope(model, alpha, h=1e-6):
    return (model(alpha + h)[0] - model(alpha - h)[0]) / (2 * h)


@pytest.mark.parametrize("c_n_alpha, a0", [(0.85, A0), (0.3, np.deg2rad(20.0)), (2.0, 0.05)])
def test_cubic_zero_at_origin_stable_trims_with_the_slope(c_n_alpha, a0):
    m = AeroModel("cubic", alpha_0=a0, slope=c_n_alpha, c_a=0.85, c_n_max=0.2)
    cn, ca = m(np.array([0.0, a0, -a0]))
    assert cn == pytest.approx([0.0, 0.0, 0.0], abs=1e-15)
    assert slope(m, a0) == pytest.approx(c_n_alpha, rel=1e-8)
    assert slope(m, -a0) == pytest.approx(c_n_alpha, rel=1e-8)
    assert slope(m, 0.0) == pytest.approx(-c_n_alpha / 2, rel=1e-8)  # unstable at 0
    assert ca == pytest.approx(0.85)
    assert m.trims() == pytest.approx([a0])


def test_linear_is_eq19_without_unsteady_term():
    m = AeroModel("linear", alpha_0=A0, slope=0.3, c_a=0.425)
    alpha = np.linspace(-0.5, 0.5, 11)
    assert m(alpha)[0] == pytest.approx(0.3 * (alpha - A0))
    assert np.all(m(alpha)[1] == 0.425)


def test_shipped_unstable_table_is_shaped_like_fig1_solid_curve():
    m = shipped("unstable")
    a = np.deg2rad(np.array([5.0, 15.0, 25.0, 40.0]))
    cn, ca = m(a)
    assert cn[0] < 0 and cn[1] < 0 and cn[2] > 0 and cn[3] > 0  # zeros at 0 and 20 deg
    assert np.rad2deg(m.trims()) == pytest.approx([20.0], abs=0.05)
    assert slope(m, 0.001) < 0  # alpha = 0 is unstable
    assert m(-a)[0] == pytest.approx(-cn) and m(-a)[1] == pytest.approx(ca)  # odd / even
    assert np.all(np.diff(ca) < 0)


def test_shipped_stable_table_is_flat_near_zero_then_restoring():
    m = shipped("stable")
    cn, _ = m(np.deg2rad(np.array([0.0, 5.0, 8.0, 20.0, 40.0])))
    assert cn[:3] == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
    assert 0 < cn[3] < cn[4]


def test_table_beyond_its_end_holds_the_last_row():
    m = shipped("unstable")
    assert m(np.deg2rad(80.0))[0] == pytest.approx(m(np.deg2rad(60.0))[0])


@pytest.mark.parametrize("text, words", [
    ("a,b,c\n0,0,1\n", "header"),
    ("alpha [deg],C_N,C_A\n0,0,1\n", "at least two"),
    ("alpha [deg],C_N,C_A\n0,0.1,1\n10,0,1\n", "C_N at alpha = 0"),
    ("alpha [deg],C_N,C_A\n0,0,1\n10,0,1\n5,0,1\n", "increase strictly"),
    ("alpha [deg],C_N,C_A\n0,0,1\n10,0,-1\n", "C_A must be > 0"),
    ("alpha [deg],C_N,C_A\n0,0,1\n10,x,1\n", "could not convert"),
    ("alpha [deg],C_N,C_A\n0,0,1\n10,nan,1\n", "finite"),
])
def test_bad_tables_are_rejected(text, words):
    with pytest.raises(ChutedynError, match=words):
        parse_table(text, "bad.csv")


def test_a_table_is_named_after_its_source_and_comments_are_skipped():
    m = parse_table("# a comment\nalpha [deg],C_N,C_A\n0,0,1\n10,0.2,0.9\n", "/x/mine.csv",
                    name="mine.csv")
    assert m.kind == "table" and m.name == "mine.csv"
    assert m.table[:, 0] == pytest.approx(np.deg2rad([0.0, 10.0]))


def test_the_canopy_model_takes_a_model_as_it_is_and_refuses_a_name_it_cannot_read():
    table = shipped("unstable")
    assert canopy_model(table, 0.1, 0.5, 0.85, 0.2) == (table, 1.0)
    with pytest.raises(ChutedynError, match="aero_tables"):
        canopy_model("unstable", 0.1, 0.5, 0.85, 0.0)


@pytest.mark.parametrize("kwargs", [{"kind": "quartic"},
                                    {"kind": "cubic", "alpha_0": 0.0, "slope": 1.0, "c_a": 1.0,
                                     "c_n_max": 0.2},
                                    {"kind": "cubic", "alpha_0": 0.1, "slope": 1.0, "c_a": 1.0},
                                    {"kind": "cubic", "alpha_0": 0.1, "slope": 1.0, "c_a": 1.0,
                                     "c_n_max": -0.1},
                                    {"kind": "linear", "alpha_0": 0.1, "slope": 1.0, "c_a": 0.0}])
def test_bad_model_parameters_are_rejected(kwargs):
    with pytest.raises(ChutedynError):
        AeroModel(**kwargs)


# The bounded cubic: its properties over random trims, slopes and ceilings.
CUBICS = dict(a0=st.floats(0.002, 0.8), k=st.floats(0.02, 5.0), ceiling=st.floats(0.005, 1.0))


def _cubic(a0, k, ceiling):
    return AeroModel("cubic", alpha_0=a0, slope=k, c_a=0.8, c_n_max=ceiling)


@settings(max_examples=60, deadline=None)
@given(**CUBICS, alpha=st.floats(-math.pi, math.pi))
def test_bounded_cubic_is_odd_and_never_exceeds_its_ceiling(a0, k, ceiling, alpha):
    m = _cubic(a0, k, ceiling)
    cn, ca = m(alpha)
    if abs(alpha) >= a0:
        assert abs(cn) <= ceiling
    else:  # the cubic's hump between 0 and the trim, at most at a0 / sqrt(3)
        assert abs(cn) <= k * a0 / (3 * math.sqrt(3)) * (1 + 1e-12)
    assert m(-alpha)[0] == -cn and m(-alpha)[1] == ca == 0.8
    if abs(alpha) <= m.tail_start:  # the cubic itself up to the tail
        assert cn == pytest.approx(k * alpha * (alpha ** 2 - a0 ** 2) / (2 * a0 ** 2),
                                   rel=1e-12, abs=1e-15)


@settings(max_examples=60, deadline=None)
@given(**CUBICS)
def test_bounded_cubic_keeps_the_zeros_and_slopes_of_its_trims(a0, k, ceiling):
    m = _cubic(a0, k, ceiling)
    assert m.tail_start > a0
    cn = m(np.array([0.0, a0, -a0]))[0]
    assert cn == pytest.approx([0.0, 0.0, 0.0], abs=1e-15 * k)
    h = 1e-7 * a0
    assert slope(m, a0, h) == pytest.approx(k, rel=1e-6)
    assert slope(m, -a0, h) == pytest.approx(k, rel=1e-6)
    assert slope(m, 0.0, h) == pytest.approx(-k / 2, rel=1e-6)
    assert m.trims() == pytest.approx([a0])


@settings(max_examples=60, deadline=None)
@given(**CUBICS)
def test_bounded_cubic_has_a_continuous_slope_at_its_tail_and_rises_beyond_trim(a0, k, ceiling):
    m = _cubic(a0, k, ceiling)
    a_b = m.tail_start
    cubic_slope = k * (3 * a_b ** 2 - a0 ** 2) / (2 * a0 ** 2)
    h = 1e-7 * a_b
    left = (m(a_b)[0] - m(a_b - h)[0]) / h
    right = (m(a_b + h)[0] - m(a_b)[0]) / h
    assert m(a_b)[0] == pytest.approx(ceiling / 2, rel=1e-12)
    assert left == pytest.approx(cubic_slope, rel=1e-5)
    assert right == pytest.approx(cubic_slope, rel=1e-5)
    a = np.linspace(a0, math.pi, 2001)
    assert np.all(np.diff(m(a)[0]) >= 0)  # monotonic towards the ceiling


def test_bounded_cubic_compiled_and_python_agree_and_small_trims_stay_finite():
    m = _cubic(1e-4, 0.85, 0.01)  # the unbounded cubic: 0.85 * 0.7 / 2e-8 = 3e7 at 40 deg
    a = np.linspace(-1.5, 1.5, 301)
    cn = m(a)[0]
    assert np.all(np.isfinite(cn)) and np.max(np.abs(cn)) <= 0.01
    assert cn[-1] == pytest.approx(0.01, rel=1e-9)
    one = np.array([float(m(x)[0]) for x in a])  # the Python path of one angle
    np.testing.assert_array_equal(one, cn)


def test_bounded_cubic_of_zero_slope_is_zero_everywhere():
    m = _cubic(math.radians(10.0), 0.0, 0.1)  # the paper's case c: C_N_alpha = 0
    assert np.all(m(np.linspace(-3.0, 3.0, 61))[0] == 0.0)
    assert m.trims().size == 0 and m.tail_start == math.inf


# The unsteady term: the static curve at the lagged angle alpha + tau alpha_dot


@pytest.mark.parametrize("k, cnad", [(0.85, -2.3), (0.85, 0.4), (0.0, 1.16)])
def test_on_the_linear_curve_the_lagged_angle_is_eq19(k, cnad):
    from chutedyn.core.aerodynamics import normal_force_coefficient

    m = AeroModel("linear", alpha_0=A0, slope=k, c_a=0.8)
    alpha, rate = np.radians([-30.0, 2.0, 14.0]), np.array([0.1, -0.05, 0.3])
    cn, ca = lagged_coefficients(m, alpha, rate, cnad, k)
    np.testing.assert_allclose(cn, normal_force_coefficient(alpha, rate, k, cnad, A0),
                               rtol=1e-12, atol=1e-15)
    assert np.all(ca == 0.8)


def test_about_a_trim_the_lag_gives_the_unsteady_derivative():
    """d C_N / d alpha_dot at trim is C_N_alpha tau = C_N_alpha_dot (Eq. 19) on any curve
    whose slope at trim is C_N_alpha; beyond the trim it is the local slope times tau."""
    k, cnad = 0.85, -2.3
    m = _cubic(A0, k, 0.09)
    h = 1e-7
    def rate_slope(alpha):
        return (lagged_coefficients(m, alpha, h, cnad, k)[0]
                - lagged_coefficients(m, alpha, -h, cnad, k)[0]) / (2 * h)

    d = rate_slope(A0)
    assert float(d) == pytest.approx(cnad, rel=1e-6)
    far = 2.0 * m.tail_start
    d_far = rate_slope(far)
    assert float(d_far) == pytest.approx(slope(m, far) * cnad / k, rel=1e-5)
    assert abs(float(d_far)) < 0.01 * abs(cnad)  # the flat tail hardly feels the rate


@settings(max_examples=60, deadline=None)
@given(**CUBICS, alpha=st.floats(-math.pi, math.pi), rate=st.floats(-5.0, 5.0),
       cnad=st.floats(-10.0, 10.0))
def test_the_lagged_curve_stays_within_the_static_curves_range(a0, k, ceiling, alpha, rate,
                                                                cnad):
    """The unsteady force never leaves the static curve's range: |C_N| <= max(ceiling,
    hump) for any rate, and C_A is the static one."""
    m = _cubic(a0, k, ceiling)
    cn, ca = lagged_coefficients(m, alpha, rate, cnad, k)
    assert abs(float(cn)) <= max(ceiling, k * a0 / (3 * math.sqrt(3))) * (1 + 1e-12)
    assert float(ca) == float(m(alpha)[1])


def test_the_compiled_kernel_is_the_lagged_curve_and_a_zero_slope_adds_eq19():
    """The multibody model's kernel and the dumbbell's broadcasting function agree."""
    m = _cubic(A0, 0.85, 0.09)
    a = np.linspace(-1.0, 1.0, 101)
    r = np.linspace(0.3, -0.3, 101)
    cn, ca = lagged_coefficients(m, a, r, -2.3, 0.85)
    lag = lag_time(-2.3, 0.85)
    assert lag == pytest.approx(-2.3 / 0.85, rel=1e-15)
    args = (m.code, m.alpha_0, m.slope, m.c_a, m.table_array, -2.3, lag)
    one = np.array([unsteady_coefficients(x, y, *args) for x, y in zip(a, r, strict=True)])
    np.testing.assert_allclose(one[:, 0], cn, rtol=1e-13, atol=1e-15)
    np.testing.assert_array_equal(one[:, 1], ca)
    flat = _cubic(A0, 0.0, 0.1)  # zero slope at trim: no lag, Eq. 19's term added
    assert lag_time(1.16, 0.0) == 0.0
    np.testing.assert_allclose(lagged_coefficients(flat, a, r, 1.16, 0.0)[0], 1.16 * r,
                               rtol=1e-15)
