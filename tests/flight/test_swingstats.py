"""Swing statistics over whole periods against a rigid pendulum's closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import jv

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import TimeSeries
from chutedyn.flight.comparison import (
    descent_rate_between,
    harmonic_amplitudes,
    swing_statistics,
    window_mean,
)

THETA0 = math.radians(24.5)


def pendulum(l=53.0, omega=0.43, theta0=THETA0, V=10.3, dt=0.05, span=200.0,
             phase=0.7, offset=0.0):
    """A rigid pendulum of length l [m] under a pivot descending at V [m/s]:
    theta = offset + theta0 sin(omega t + phase), capsule v_z = V - l theta_dot sin(theta),
    h = h0 - V t - l cos(theta)."""
    t = np.arange(0.0, span, dt)
    x = omega * t + phase
    theta = offset + theta0 * np.sin(x)
    theta_dot = theta0 * omega * np.cos(x)
    vz = V - l * theta_dot * np.sin(theta)
    h = 2000.0 - V * t - l * np.cos(theta)
    return TimeSeries(t, {"theta": ("angle", theta, ""), "v_PL_n3": ("velocity", vz, ""),
                          "h_PL": ("length", h, "")})


@pytest.mark.parametrize("theta0_deg", [5.0, 24.5, 40.0])
def test_a_pendulum_oscillates_in_v_z_at_twice_its_frequency_with_the_bessel_amplitude(
        theta0_deg):
    l, omega, V, theta0 = 53.0, 0.43, 10.3, math.radians(theta0_deg)
    s = swing_statistics(pendulum(l, omega, theta0, V))
    # v_z = V - l omega theta0 cos(x) sin(theta0 sin x): its sin(2x) coefficient is
    # J1 + J3 = 4 J2(theta0) / theta0, and nothing at x
    assert s.vz_amplitude_2f == pytest.approx(4 * l * omega * jv(2, theta0), rel=1e-6)
    assert s.vz_amplitude_1f == pytest.approx(0.0, abs=1e-6 * s.vz_amplitude_2f)
    assert s.vz_frequency_ratio == pytest.approx(2.0, abs=0.01)
    assert s.mean_descent_rate == pytest.approx(V, rel=1e-6)
    assert s.period == pytest.approx(2 * math.pi / omega, rel=1e-6)
    assert s.frequency == pytest.approx(omega, rel=1e-6)
    assert s.amplitude == pytest.approx(theta0, rel=1e-3)
    # upward crossings where omega t + 0.7 is a multiple of 2 pi inside the record
    x_end = omega * (200.0 - 0.05) + 0.7
    assert s.periods == math.floor(x_end / (2 * math.pi)) - math.ceil(0.7 / (2 * math.pi))
    assert s.t_end - s.t_start == pytest.approx(s.periods * 2 * math.pi / omega, rel=1e-6)


def test_the_small_angle_amplitude_is_l_omega_theta0_squared_over_two():
    l, omega, theta0 = 40.0, 0.5, math.radians(3.0)
    s = swing_statistics(pendulum(l, omega, theta0))
    assert s.vz_amplitude_2f == pytest.approx(l * omega * theta0**2 / 2, rel=1e-3)


def test_an_offset_swing_is_measured_about_its_mean():
    offset = math.radians(4.0)
    s = swing_statistics(pendulum(offset=offset))
    assert s.offset == pytest.approx(offset, abs=1e-4)
    assert s.amplitude == pytest.approx(math.radians(24.5), rel=1e-3)


def test_the_mean_descent_rate_over_whole_periods_is_the_altitude_drop_over_the_time():
    series = pendulum()
    s = swing_statistics(series)
    drop = (s.h_start - s.h_end) / (s.t_end - s.t_start)
    assert s.mean_descent_rate == pytest.approx(drop, rel=1e-5)
    # a record that does not swing, through the same altitudes
    t = np.arange(0.0, 300.0, 0.05)
    still = TimeSeries(t, {"h_PL": ("length", 2000.0 - 8.0 * t, "")})
    assert descent_rate_between(still, s.h_start, s.h_end) == pytest.approx(8.0, rel=1e-9)


def test_the_window_and_the_start_are_honoured():
    series = pendulum(span=300.0)
    s = swing_statistics(series, start=100.0, end=250.0)
    assert 100.0 <= s.t_start < s.t_end <= 250.0


def test_helpers_against_closed_forms():
    t = np.linspace(0.0, 10.0, 10001)
    assert window_mean(t, t**2, 1.0, 4.0) == pytest.approx((64 - 1) / 9, rel=1e-6)
    c, a1, a2 = harmonic_amplitudes(t, 1.5 + 0.2 * np.cos(2.0 * t + 0.4)
                                    + 0.7 * np.sin(4.0 * t - 1.0), 2.0)
    assert (c, a1, a2) == pytest.approx((1.5, 0.2, 0.7), rel=1e-3)


def test_less_than_a_period_is_refused():
    series = pendulum(span=10.0)
    with pytest.raises(ChutedynError, match="less than one whole swing period"):
        swing_statistics(series)
    with pytest.raises(ChutedynError, match="no column 'phi'"):
        swing_statistics(pendulum(), angle="phi")
    with pytest.raises(ChutedynError, match="does not descend through"):
        descent_rate_between(pendulum(), 5000.0, 10.0)
