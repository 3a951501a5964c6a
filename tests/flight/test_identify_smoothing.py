"""Gaps, the outlier screen and spline derivatives with their noise."""

import numpy as np
import pytest

from chutedyn.flight.identify.smoothing import (
    END_MARGIN,
    reject_outliers,
    segments,
    smoothed_derivative,
    spline_lambda,
)

W = 0.45  # swing frequency [rad/s]


@pytest.fixture
def record():
    rng = np.random.default_rng(11)
    t = np.arange(0.0, 200.0, 0.1) + rng.uniform(-0.03, 0.03, 2000)
    t = t[(t < 90.0) | (t > 95.0)]  # a gap
    x = np.column_stack([3.0 * np.sin(W * t) - 6.0 * t, 5.0 * np.cos(W * t) + 0.01 * t**2])
    return t, x, rng


def test_segments_split_at_gaps(record):
    t, _, _ = record
    segs = segments(t, 5.0)
    assert len(segs) == 2
    assert t[segs[0].stop - 1] < 90.0 < 95.0 < t[segs[1].start]


def test_half_power_at_the_cutoff():
    from scipy.interpolate import make_smoothing_spline

    t = np.arange(0.0, 400.0, 0.1)
    for w, gain in ((1.0, 0.5), (0.5, 1 / (1 + 0.5**4))):
        y = np.sin(w * t)
        s = make_smoothing_spline(t, y, lam=spline_lambda(t, 1.0))(t)
        inner = slice(500, -500)
        assert np.std(s[inner]) / np.std(y[inner]) == pytest.approx(gain, rel=1e-3)


def test_outlier_screen(record):
    t, x, rng = record
    noisy = x + 0.2 * rng.standard_normal(x.shape)
    segs = segments(t, 5.0)
    assert np.all(reject_outliers(t, x, segs, 5.0))  # clean data: nothing is an outlier
    assert np.mean(reject_outliers(t, noisy, segs, 5.0)) > 0.999
    hit = rng.choice(len(t), 20, replace=False)
    noisy[hit, 1] += 15.0
    keep = reject_outliers(t, noisy, segs, 5.0)
    assert not np.any(keep[hit])
    assert np.count_nonzero(~keep) <= 22


def test_second_derivative_and_its_noise(record):
    """Accelerations match the exact ones times the spline's 97.5 % gain to ~1 % of the
    amplitude (the end-margin bias); the reported noise variance matches the scatter."""
    t, x, rng = record
    sigma = 0.3
    segs = segments(t, 5.0)
    cutoff = 2.5 * W
    acc, noise, usable = smoothed_derivative(t, x, segs, cutoff, 2, rng)
    exact = np.column_stack([-3.0 * W**2 * np.sin(W * t), -5.0 * W**2 * np.cos(W * t) + 0.02])
    gain = 1.0 / (1.0 + 2.5**-4)
    expected = gain * exact[usable] + (1 - gain) * np.array([0.0, 0.02])
    amplitude = 5.0 * W**2
    np.testing.assert_allclose(acc[usable], expected, atol=0.012 * amplitude)
    assert np.median(np.abs(acc[usable] - expected)) < 1e-3 * amplitude
    assert np.all(np.isnan(acc[~usable]))
    assert not np.any(usable[np.abs(t - 92.5) < 2.5 + END_MARGIN / cutoff])
    assert np.all(noise < 1e-6)  # clean data: the signal leaves ~1e-4 of it in the residual
    noisy = x + sigma * rng.standard_normal(x.shape)
    acc_n, noise_n, _ = smoothed_derivative(t, noisy, segs, cutoff, 2, rng)
    scatter = np.var(acc_n[usable] - acc[usable], axis=0)
    np.testing.assert_allclose(noise_n, scatter, rtol=0.25)
