"""The Lomb-Scargle periodogram (Lomb, 1976; Scargle, 1982) against SciPy's."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import lombscargle

from chutedyn.core.periodogram import lomb_scargle


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 400), m=st.integers(1, 60))
def test_it_is_scipys_periodogram(seed, n, m):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 200.0, n))
    y = rng.normal(size=n) + np.sin(rng.uniform(0.1, 2.0) * t)
    y -= y.mean()
    w = rng.uniform(0.01, 20.0, m)
    ours, scipys = lomb_scargle(t, y, w), lombscargle(t, y, w)
    np.testing.assert_allclose(ours, scipys, rtol=1e-8, atol=1e-10 * np.max(scipys))


def test_a_sinusoid_peaks_at_its_frequency_with_its_power():
    """Whole cycles of ``A sin(w t)`` on even samples: the peak is at ``w`` and its power
    ``N A^2 / 4`` (Scargle, 1982: the least-squares sinusoid's)."""
    t = np.arange(0.0, 120.0, 0.1)
    w0, A = 2 * np.pi / 12.0, 0.3
    y = A * np.sin(w0 * t)
    w = np.linspace(0.2, 1.0, 801)
    p = lomb_scargle(t, y - y.mean(), w)
    assert w[np.argmax(p)] == pytest.approx(w0, abs=1e-3)
    assert lomb_scargle(t, y, [w0])[0] == pytest.approx(t.size * A * A / 4, rel=1e-9)


def test_the_nyquist_frequency_of_even_samples_is_finite():
    t = np.arange(0.0, 10.0, 0.1)
    y = np.cos(np.pi / 0.1 * t)  # alternating: all its power in the cosines
    p = lomb_scargle(t, y - y.mean(), [np.pi / 0.1])
    assert np.isfinite(p).all()
    np.testing.assert_allclose(p, lombscargle(t, y - y.mean(), [np.pi / 0.1]), rtol=1e-9)


def test_long_records_are_computed_in_blocks():
    t = np.linspace(0.0, 50.0, 30_000)
    y = np.sin(0.9 * t)
    w = np.linspace(0.5, 1.5, 101)  # 3e6 products: three blocks
    np.testing.assert_allclose(lomb_scargle(t, y, w), lombscargle(t, y, w), rtol=1e-8,
                               atol=1e-10 * t.size)
