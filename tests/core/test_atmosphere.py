"""US Standard Atmosphere 1976 density, its table for the compiled core, and wind."""

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.core.atmosphere import make_environment, us1976_density

#: U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geometric altitude [m] ->
#: density [kg/m^3] as printed.
PUBLISHED = {0.0: 1.2250, 1000.0: 1.1117, 2000.0: 1.0066, 5000.0: 0.73643, 11000.0: 0.36480,
             20000.0: 8.8910e-2}


@pytest.mark.parametrize("h, rho", sorted(PUBLISHED.items()))
def test_density_matches_published_1976_table(h, rho):
    assert us1976_density(h) == pytest.approx(rho, rel=5e-5)


def test_table_interpolates_the_model_closely():
    env = make_environment("us1976", h_max=3000.0)
    h = np.linspace(-150.0, 2990.0, 997)
    exact = us1976_density(h)
    assert np.max(np.abs(env.density(h) / exact - 1)) < 3e-7
    assert env.at(1371.6)[0] == pytest.approx(us1976_density(1371.6), rel=1e-7)


def test_constant_density_and_constant_wind():
    env = make_environment("constant", rho=1.05, wind=(3.0, -1.0, 0.0), h_max=2000.0)
    for h in (-500.0, 0.0, 777.7, 5000.0):
        assert env.at(h) == pytest.approx([1.05, 3.0, -1.0, 0.0])
    assert env.steady_wind
    assert make_environment("constant", rho=1.05, h_max=2000.0).steady_wind  # calm


def test_wind_table_is_interpolated_and_held_beyond_its_ends():
    wind = (np.array([0.0, 1000.0]), np.array([[0.0, 0.0, 0.0], [10.0, 4.0, 0.0]]))
    env = make_environment("constant", rho=1.0, wind=wind, h_max=2000.0)
    assert env.at(250.0)[1:] == pytest.approx([2.5, 1.0, 0.0])
    assert env.at(1500.0)[1:] == pytest.approx([10.0, 4.0, 0.0])
    assert not env.steady_wind


@pytest.mark.parametrize("kwargs, words", [
    ({"density": "mars"}, "not known"),
    ({"density": "constant", "rho": -1.0}, "density > 0"),
    ({"density": "constant", "rho": 1.0, "wind": (1.0, 2.0)}, "three finite components"),
    ({"density": "constant", "rho": 1.0,
      "wind": (np.array([0.0, 0.0]), np.zeros((2, 3)))}, "increasing altitudes"),
])
def test_bad_environment_is_rejected(kwargs, words):
    with pytest.raises(ChutedynError, match=words):
        make_environment(**kwargs)


def test_altitude_outside_the_model_is_rejected():
    with pytest.raises(ChutedynError, match="range"):
        us1976_density(90000.0)


def test_the_altitude_of_a_density_inverts_the_standard_atmosphere():
    from chutedyn.base.errors import ChutedynError
    from chutedyn.core.atmosphere import us1976_altitude, us1976_density

    for rho in (1.0, 1.225, 0.4):
        assert float(us1976_density(us1976_altitude(rho))) == pytest.approx(rho, rel=1e-9)
    assert us1976_altitude(1.225) == pytest.approx(0.0, abs=0.5)
    with pytest.raises(ChutedynError, match="outside the US Standard Atmosphere"):
        us1976_altitude(5.0)
