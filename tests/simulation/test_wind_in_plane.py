"""A constant wind from due east or west is in the dumbbell's plane, round-off and all.

``wind_from = "270 deg"`` gives ``w2 = -w cos(3 pi / 2)``, about 1e-15 w rather than 0; the
planar dumbbell takes that as 0, and still refuses a wind with a real component along n2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chutedyn import ChutedynError, ModelOptions, load_scenario, preset, scenario_to_toml, simulate
from chutedyn.base.units import ureg


def windy(tmp_path, wind_from: str, speed: str = "5 m/s"):
    path = tmp_path / "wind.toml"
    path.write_text(scenario_to_toml(preset("a")) + "\n[environment]\n"
                    f'wind_speed = "{speed}"\nwind_from = "{wind_from}"\n')
    return load_scenario(path)


@pytest.mark.parametrize(("wind_from", "sign"), [("90 deg", 1.0), ("270 deg", -1.0)])
def test_wind_from_east_or_west_flies_the_dumbbell(tmp_path, wind_from, sign):
    scenario = windy(tmp_path, wind_from)
    w1, w2, _ = scenario.environment.wind
    assert w2 != 0.0 and abs(w2) < 1e-14 * 5  # the round-off this is about
    calm = simulate(preset("a"), until=5.0).series
    run = simulate(scenario, until=5.0).series
    # a wind along n1 only translates the motion relative to the air
    np.testing.assert_allclose(run["theta"], calm["theta"], atol=1e-9)
    np.testing.assert_allclose(run["r_PL_n1"] - sign * 5.0 * run.t, calm["r_PL_n1"],
                               atol=1e-6)


def test_round_off_is_relative_to_the_wind_speed():
    calm = simulate(preset("a"), until=2.0).series
    for wind in ((1e6, 1e-7, 0.0), (-5.0, 1.3e-15, 0.0), (0.0, 0.0, 0.0)):
        run = simulate(preset("a"), until=2.0,
                       options=ModelOptions(wind=ureg.Quantity(wind, "m/s"))).series
        np.testing.assert_allclose(run["theta"], calm["theta"], atol=1e-9)


@pytest.mark.parametrize("wind", [(5.0, 1e-6, 0.0), (1e-12, 1e-12, 0.0), (0.0, 2.0, 0.0)])
def test_a_real_wind_across_the_plane_is_still_refused(wind):
    with pytest.raises(ChutedynError, match=r"not allowed with model 'dumbbell': must be a "
                                            r"constant wind in the pendulum plane"):
        simulate(preset("a"), until=1.0, options=ModelOptions(wind=ureg.Quantity(wind, "m/s")))


def test_a_wind_from_the_southwest_is_still_refused(tmp_path):
    scenario = windy(tmp_path, "225 deg")
    with pytest.raises(ChutedynError, match=r"wind = .* is not allowed with model 'dumbbell'"):
        simulate(scenario, until=1.0)
    assert math.isfinite(scenario.environment.wind[1])
