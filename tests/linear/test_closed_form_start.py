"""The start of the closed-form response (Sec. IV.A) is an :class:`InitialCondition`."""

from __future__ import annotations

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.base.errors import ChutedynError
from chutedyn.linear.response import closed_form_response
from chutedyn.model.options import InitialCondition

T = np.linspace(0.0, 20.0, 201)


def test_the_default_start_is_sec4a_given_as_quantities():
    default = closed_form_response(preset("a"), T)
    written = closed_form_response(
        preset("a"), T, InitialCondition(altitude="4270 ft", theta="0 deg",
                                         theta_dot="0.0873 rad/s",
                                         velocity=("-20 ft/s", "20 ft/s")), r0_n1="-10 ft")
    for column in ("theta", "r_Bstar_n1", "r_Bstar_n3", "v_PL_n1", "a_PL_b1"):
        np.testing.assert_allclose(written[column], default[column], rtol=1e-12, atol=1e-9)
    assert default.value("r_Bstar_n1", "us")[0] == pytest.approx(-10.0, rel=1e-12)
    assert default.value("r_Bstar_n3", "us")[0] == pytest.approx(-4270.0, rel=1e-12)


def test_the_start_sets_the_swing_and_the_trajectory():
    start = InitialCondition.sec4a().replace(theta="2 deg", theta_dot="0 deg/s",
                                             altitude="1000 m")
    r = closed_form_response(preset("b"), T, start, r0_n1="0 m")
    assert r["theta"][0] == pytest.approx(np.radians(2.0), rel=1e-12)
    assert r["theta_dot"][0] == pytest.approx(0.0, abs=1e-12)
    assert (r["r_Bstar_n1"][0], r["r_Bstar_n3"][0]) == pytest.approx((0.0, -1000.0))
    assert (r["v_Bstar_n1"][0], r["v_Bstar_n3"][0]) == pytest.approx(start.velocity)


def test_without_a_velocity_b_star_descends_at_the_airspeed():
    s = preset("c")
    r = closed_form_response(s, T, InitialCondition(theta_dot="0 rad/s"))
    np.testing.assert_allclose(r["v_Bstar_n3"], s.flight.airspeed, rtol=1e-9)
    np.testing.assert_allclose(r["v_Bstar_n1"], 0.0, atol=1e-9)
    with pytest.raises(ChutedynError, match=r"\[flight\] airspeed"):
        closed_form_response(s.replace(flight=None), T, InitialCondition())


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"initial": {"theta_dot": 0.05}}, "initial = {'theta_dot': 0.05} is not allowed: must be "
                                      "an InitialCondition"),
    ({"r0_n1": -3.048}, "r0_n1 = -3.048: a bare number has no unit"),
    ({"r0_n1": "-10 s"}, "r0_n1 = '-10 s': its unit s is not a unit of length"),
])
def test_a_start_that_is_not_one_is_refused(kwargs, words):
    with pytest.raises(ChutedynError) as info:
        closed_form_response(preset("a"), T, **kwargs)
    assert str(info.value).startswith(words), info.value
