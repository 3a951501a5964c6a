"""The effective curve of a cluster (chutedyn.core.cluster_aero) against closed forms."""

import math
from importlib import resources

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.core.aero_models import AeroModel, canopy_model, parse_table
from chutedyn.core.cluster_aero import (
    canopy_angles,
    cluster_coefficients,
    cluster_loads,
    cluster_trims,
    rate_factor,
    regular_azimuths,
    spin_derivatives,
)

ALPHA = np.radians(np.linspace(-35.0, 35.0, 141))
PSI = math.radians(12.0)


@pytest.fixture(scope="module")
def unstable():
    text = resources.files("chutedyn").joinpath("data", "unstable.csv").read_text("utf-8")
    return parse_table(text, "unstable.csv")


def test_one_canopy_on_the_axis_is_the_table(unstable):
    cn, ca, cy = cluster_coefficients(unstable, ALPHA, 0.0, [0.7])
    table_cn, table_ca = unstable(ALPHA)
    np.testing.assert_allclose(cn, table_cn, rtol=0, atol=1e-14)
    np.testing.assert_allclose(ca, table_ca, rtol=0, atol=1e-14)
    np.testing.assert_allclose(cy, 0.0, atol=1e-15)
    off = ALPHA != 0  # along the axis the normal direction, and D, are undefined
    np.testing.assert_allclose(rate_factor(ALPHA[off], 0.0, [0.7]), 1.0, atol=1e-12)


def test_two_canopies_in_the_plane_average_alpha_plus_minus_psi(unstable):
    cn, ca, cy = cluster_coefficients(unstable, ALPHA, PSI, [0.0, math.pi])
    up, down = unstable(ALPHA + PSI), unstable(ALPHA - PSI)
    expected = (math.cos(PSI) * (up[0] + down[0]) / 2
                + math.sin(PSI) * (down[1] - up[1]) / 2)
    np.testing.assert_allclose(cn, expected, atol=1e-13)
    np.testing.assert_allclose(cy, 0.0, atol=1e-14)
    np.testing.assert_allclose(np.degrees(canopy_angles(ALPHA, PSI, [0.0, math.pi])),
                               np.abs(np.degrees(np.column_stack([ALPHA + PSI, ALPHA - PSI]))),
                               atol=1e-9)


def test_constant_axial_force_leaves_the_plain_average():
    cubic = AeroModel("cubic", alpha_0=math.radians(20.0), slope=0.5, c_a=0.85,
                      c_n_max=0.3)
    cn = cluster_coefficients(cubic, ALPHA, PSI, [0.0, math.pi])[0]
    expected = math.cos(PSI) * (cubic(ALPHA + PSI)[0] + cubic(ALPHA - PSI)[0]) / 2
    np.testing.assert_allclose(cn, expected, atol=1e-14)


def test_two_canopies_across_the_plane_see_the_total_angle(unstable):
    cn, ca, cy = cluster_coefficients(unstable, ALPHA, PSI, [math.pi / 2, -math.pi / 2])
    alpha_t = np.arccos(np.cos(ALPHA) * math.cos(PSI))
    table_cn, _ = unstable(alpha_t)
    np.testing.assert_allclose(cn, table_cn * np.sin(ALPHA) / np.sin(alpha_t), atol=1e-13)
    d = rate_factor(ALPHA, PSI, [math.pi / 2, -math.pi / 2])
    np.testing.assert_allclose(d, math.cos(PSI) * np.sin(ALPHA) ** 2 / np.sin(alpha_t) ** 2,
                               atol=1e-12)
    # D is d C_N,cl / d alpha of a linear canopy curve through 0 with the slope 1/rad
    lin = AeroModel("linear", alpha_0=0.0, slope=1.0, c_a=0.8)
    a, h = math.radians(14.0), 1e-6
    az = [math.pi / 2, -math.pi / 2]
    slope = (cluster_coefficients(lin, a + h, PSI, az)[0]
             - cluster_coefficients(lin, a - h, PSI, az)[0]) / (2 * h)
    assert float(rate_factor(a, PSI, az)) == pytest.approx(float(slope) - _geometric(a, PSI),
                                                           rel=1e-6)


def _geometric(a, psi):
    """``C_N(alpha_t) d(sin(alpha)/sin(alpha_t))/d alpha`` for ``C_N = alpha`` [1/rad]."""
    at = math.acos(math.cos(a) * math.cos(psi))
    dat = math.sin(a) * math.cos(psi) / math.sin(at)
    return at * (math.cos(a) * math.sin(at) - math.sin(a) * math.cos(at) * dat) / \
        math.sin(at) ** 2


def test_the_calibrated_canopy_model_reproduces_the_paper_in_plane_for_two_across():
    # chutedyn.core.aero_models.canopy_model: two canopies across the plane at the paper's
    # trim alpha_0 have the [aero] slope C_N_alpha (its docstring: to first order)
    a0, slope = math.radians(10.0), 0.85
    model, kappa = canopy_model("linear", a0, slope, 0.85, PSI)
    trims = cluster_trims(model, PSI, [math.pi / 2, -math.pi / 2])
    positive = [t for t in trims if t.alpha > 0]
    assert positive[0].alpha == pytest.approx(a0, abs=1e-9)
    assert positive[0].slope == pytest.approx(slope, rel=1e-6)


def test_four_canopies_are_the_mean_of_the_pair_in_and_the_pair_across(unstable):
    four = cluster_coefficients(unstable, ALPHA, PSI, regular_azimuths(4))
    inside = cluster_coefficients(unstable, ALPHA, PSI, [0.0, math.pi])
    across = cluster_coefficients(unstable, ALPHA, PSI, [math.pi / 2, -math.pi / 2])
    for f, a, b in zip(four, inside, across, strict=True):
        np.testing.assert_allclose(f, (a + b) / 2, atol=1e-14)


def test_mirror_layouts_give_the_mirrored_curve(unstable):
    # three canopies turned by 60 deg are the mirror image (p -> -p) of the unturned ones
    c0 = cluster_coefficients(unstable, ALPHA, PSI, regular_azimuths(3, 0.0))
    c60 = cluster_coefficients(unstable, -ALPHA, PSI, regular_azimuths(3, math.pi / 3))
    np.testing.assert_allclose(c0[0], -c60[0], atol=1e-13)
    np.testing.assert_allclose(c0[1], c60[1], atol=1e-13)
    # a symmetric layout has no side force; any regular cluster none at alpha = 0
    np.testing.assert_allclose(c0[2], 0.0, atol=1e-14)
    cn0 = cluster_coefficients(unstable, 0.0, PSI, regular_azimuths(5, 0.3))
    assert abs(float(cn0[0])) < 1e-14 and abs(float(cn0[2])) < 1e-14


def test_three_canopies_are_not_an_odd_curve(unstable):
    cn = cluster_coefficients(unstable, ALPHA, PSI, regular_azimuths(3))[0]
    assert np.max(np.abs(cn + cn[::-1])) > 1e-3


def test_trims_zeros_and_slopes(unstable):
    az = [math.pi / 2, -math.pi / 2]
    trims = cluster_trims(unstable, PSI, az)
    assert [round(math.degrees(t.alpha), 6) for t in trims] == pytest.approx(
        [-math.degrees(trims[1].alpha), math.degrees(trims[1].alpha)])
    for t in trims:
        assert abs(float(cluster_coefficients(unstable, t.alpha, PSI, az)[0])) < 1e-12
        h = 1e-4
        numeric = (cluster_coefficients(unstable, t.alpha + h, PSI, az)[0]
                   - cluster_coefficients(unstable, t.alpha - h, PSI, az)[0]) / (2 * h)
        assert t.slope == pytest.approx(float(numeric), rel=1e-3)
        # across the pair each canopy sits at the table's own trim (20 deg)
        np.testing.assert_allclose(np.degrees(t.canopy_alpha), 20.0, atol=1e-6)
    assert math.cos(trims[1].alpha) == pytest.approx(math.cos(math.radians(20.0)) /
                                                     math.cos(PSI), rel=1e-9)


def test_spin_damping_needs_canopies_offset_in_the_swing_plane(unstable):
    a = math.radians(15.0)
    across = spin_derivatives(unstable, a, PSI, [math.pi / 2, -math.pi / 2])
    assert across == pytest.approx((0.0, 0.0), abs=1e-12)
    inside = spin_derivatives(unstable, a, PSI, [0.0, math.pi])
    assert inside[1] < 0  # the canopy meeting the air faster drags more: a damping couple
    # the couple of the drag alone at alpha = 0: -2 C_A cos(psi) <x_i^2>, with
    # x_i = sin(psi) cos(phi_i) and <cos^2(phi_i)> = 1/2 for three or more at any clocking
    model = AeroModel("cubic", alpha_0=math.radians(20.0), slope=1e-9, c_a=0.8,
                      c_n_max=0.3)
    for n, clock in ((3, 0.0), (3, 0.4), (4, 0.0), (4, 1.0)):
        _, cm = spin_derivatives(model, 0.0, PSI, regular_azimuths(n, clock))
        assert cm == pytest.approx(-2 * 0.8 * math.cos(PSI) * math.sin(PSI) ** 2 / 2,
                                   rel=1e-6)
    steady = cluster_loads(unstable, ALPHA, PSI, [0.0, math.pi])
    np.testing.assert_allclose(steady[3][::-1], -steady[3], atol=1e-13)


@pytest.mark.parametrize("args, match", [
    ((0.1, math.radians(95.0), [0.0]), "flyout"),
    ((0.1, 0.1, []), "azimuth"),
    ((0.1, 0.1, [np.nan]), "azimuth"),
])
def test_bad_geometry_is_refused(unstable, args, match):
    with pytest.raises(ChutedynError, match=match):
        cluster_coefficients(unstable, *args)


def test_regular_azimuths_refuse_a_bad_count():
    with pytest.raises(ChutedynError, match="canopy count"):
        regular_azimuths(0)
    np.testing.assert_allclose(regular_azimuths(4, 0.1), 0.1 + np.arange(4) * np.pi / 2)
