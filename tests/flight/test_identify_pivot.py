"""The pivot search (Sec. III.G) on accelerations with a known point of least motion."""

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.flight.identify.pivot_search import pivot_search

L = 70.0


def rigid_line(f_pivot, n=4000, seed=0):
    """Accelerations of a line swinging about the point at fraction ``f_pivot``: the
    capsule and the cluster accelerate opposite ways across the line, in ratio
    f : (1 - f), so the point at f_pivot has none."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 200.0, n)
    a = 2.0 * np.sin(0.45 * t)[:, None] * np.array([1.0, 0.0, 0.0])  # north, across
    a_L = -f_pivot * a + 0.3  # a constant mean acceleration is removed by the search
    a_C = (1.0 - f_pivot) * a + 0.3
    axis = np.tile([0.0, 0.0, 1.0], (n, 1))
    return a_L, a_C, axis, rng


@pytest.mark.parametrize("f", [0.3, 0.74, 1.02])
def test_exact_accelerations_give_the_pivot(f):
    a_L, a_C, axis, rng = rigid_line(f)
    for ax in (axis, None):
        p = pivot_search(a_L, a_C, np.zeros(3), np.zeros(3), L, 100, rng, ax)
        assert p.L_L == pytest.approx(f * L, rel=1e-9)
        assert p.rms_min == pytest.approx(0.0, abs=0.02)
        assert p.L_L_sigma < 1e-6 * L
        i = np.argmin(p.rms)
        assert abs(p.s[i] - f * L) <= (p.s[1] - p.s[0])


def test_noise_correction_removes_the_bias():
    """Noise of 1 m/s^2 in the capsule only pulls the raw minimum towards the cluster by
    n_L / (<|D|^2> + n_L) of the way; the corrected estimate stays at the pivot."""
    f = 0.4
    a_L, a_C, axis, rng = rigid_line(f, n=20000)
    sigma = 1.0
    a_L = a_L + sigma * rng.standard_normal(a_L.shape)
    var = np.full(3, sigma**2)
    p = pivot_search(a_L, a_C, var, np.zeros(3), L, 50, rng)
    assert p.L_L == pytest.approx(f * L, abs=3 * p.L_L_sigma)
    raw_min = p.s[np.argmin(p.rms_raw)]
    assert raw_min - f * L > 5 * p.L_L_sigma  # the uncorrected one is clearly pulled
    assert p.noise[0] == pytest.approx(np.sqrt(3.0))
    # projected across the vertical line, only the two horizontal noise components count
    q = pivot_search(a_L, a_C, var, np.zeros(3), L, 50, rng, axis)
    assert q.noise[0] == pytest.approx(np.sqrt(2.0))
    assert q.L_L == pytest.approx(f * L, abs=3 * q.L_L_sigma)


def test_bootstrap_error_matches_the_scatter():
    f, sigma = 0.5, 0.8
    estimates, errors = [], []
    for seed in range(12):
        a_L, a_C, _, rng = rigid_line(f, n=2000, seed=seed)
        a_L = a_L + sigma * rng.standard_normal(a_L.shape)
        a_C = a_C + sigma * rng.standard_normal(a_C.shape)
        p = pivot_search(a_L, a_C, np.full(3, sigma**2), np.full(3, sigma**2), L, 70, rng)
        estimates.append(p.L_L)
        errors.append(p.L_L_sigma)
    assert 0.5 < np.std(estimates) / np.mean(errors) < 2.0


def test_no_swing_is_refused():
    rng = np.random.default_rng(1)
    a = rng.standard_normal((1000, 3))
    with pytest.raises(ChutedynError, match="does not show above the noise"):
        pivot_search(a, a + 0.01 * rng.standard_normal((1000, 3)), np.ones(3), np.ones(3), L,
                     50, rng)
