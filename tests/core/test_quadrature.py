"""A known acceleration integrated twice by Gauss-Legendre quadrature, against closed forms."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.core.quadrature import integrate_twice


def test_a_constant_acceleration_is_integrated_exactly():
    t = np.array([0.0, 0.3, 1.0, 7.5])
    x, v = integrate_twice(lambda s: np.full((1, s.size), 2.5), t, [1.0], [-4.0], 0.0)
    np.testing.assert_allclose(x[0], 1.0 - 4.0 * t + 1.25 * t * t, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(v[0], -4.0 + 2.5 * t, rtol=1e-14, atol=1e-14)


@settings(max_examples=30, deadline=None)
@given(w=st.floats(0.05, 20.0), b=st.floats(-0.2, 0.5), seed=st.integers(0, 2**32 - 1))
def test_a_damped_oscillation_is_integrated_to_round_off(w, b, seed):
    """``x = exp(-b t) cos(w t)`` from its acceleration, on uneven times with gaps of
    many periods (which the quadrature divides into pieces)."""
    rng = np.random.default_rng(seed)
    t = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 30.0, 40))])

    def x_exact(s):
        return np.exp(-b * s) * np.cos(w * s)

    def v_exact(s):
        return -np.exp(-b * s) * (b * np.cos(w * s) + w * np.sin(w * s))

    def a(s):
        e = np.exp(-b * s)
        return np.array([e * ((b * b - w * w) * np.cos(w * s) + 2 * b * w * np.sin(w * s)),
                         np.zeros_like(s)])

    rate = max(w, abs(b))
    x, v = integrate_twice(a, t, [1.0, 3.0], [-b, 0.5], rate)
    scale = np.exp(max(0.0, -b) * 30.0) * (1 + w) ** 2
    np.testing.assert_allclose(x[0], x_exact(t), atol=1e-11 * scale)
    np.testing.assert_allclose(v[0], v_exact(t), atol=1e-11 * scale)
    np.testing.assert_allclose(x[1], 3.0 + 0.5 * t, rtol=1e-13)


def test_the_pieces_are_as_long_as_the_rate_allows():
    calls = []

    def a(s):
        calls.append(s.size)
        return np.zeros((1, s.size))

    integrate_twice(a, [0.0, 10.0], [0.0], [0.0], rate=1.0)
    assert calls == [20 * 8]  # 10 s in pieces of 0.5 s, 8 nodes each
