"""Dimensional arguments of the run's objects: a quantity (text or pint) or refused.

``InitialCondition(altitude=4000)`` would be a guess (feet, as the command line and the
docs speak, or metres, the package's SI inside?): the start and the wind take text with a
unit or a pint quantity, the SI numbers of internal callers go through names that say SI
(:meth:`InitialCondition.si`, :meth:`ModelOptions.with_wind_si`), and a time is a number of
seconds in either unit system.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.base.units import ureg
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions

FT = 0.3048


def test_text_a_pint_quantity_and_si_numbers_give_the_same_start():
    text = InitialCondition(altitude="4000 ft", theta="5 deg", theta_dot="2 deg/s",
                            velocity=("-20 ft/s", "20 ft/s"))
    pint_ = InitialCondition(altitude=ureg.Quantity(4000.0, "ft"),
                             theta=ureg.Quantity(5.0, "deg"),
                             theta_dot=ureg.Quantity(2.0, "deg/s"),
                             velocity=ureg.Quantity([-20.0, 20.0], "ft/s"))
    si = InitialCondition.si(altitude=4000 * FT, theta=math.radians(5.0),
                             theta_dot=math.radians(2.0), velocity=(-20 * FT, 20 * FT))
    for start in (text, pint_):
        assert start.altitude == pytest.approx(si.altitude, rel=1e-15)
        assert start.theta == pytest.approx(si.theta, rel=1e-15)
        assert start.theta_dot == pytest.approx(si.theta_dot, rel=1e-15)
        assert start.velocity == pytest.approx(si.velocity, rel=1e-15)
    assert text == pint_


def test_the_default_start_is_sec4b_in_either_constructor():
    default = InitialCondition()
    assert default == InitialCondition.si()
    assert (default.altitude, default.theta, default.theta_dot, default.velocity) == (
        InitialCondition.sec4b("a").altitude, 0.0, 0.02, None)
    assert default.altitude == pytest.approx(4500 * FT, rel=1e-15)


def test_sec4a_is_the_papers_start():
    start = InitialCondition.sec4a()
    assert start.altitude == pytest.approx(4270 * FT, rel=1e-15)
    assert (start.theta, start.theta_dot) == (0.0, 0.0873)
    assert start.velocity == pytest.approx((-20 * FT, 20 * FT), rel=1e-15)


@pytest.mark.parametrize(("field", "value", "kind", "example"), [
    ("altitude", 4000, "length", "'4500 ft'"),
    ("altitude", 1219.2, "length", "'4500 ft'"),
    ("theta", 0.1, "angle", "'5 deg'"),
    ("theta_dot", 0.02, "angular rate", "'0.02 rad/s'"),
    ("theta", 0, "angle", "'5 deg'"),
])
def test_a_bare_number_is_refused_naming_the_field_the_value_and_the_forms(field, value,
                                                                           kind, example):
    with pytest.raises(ChutedynError) as info:
        InitialCondition(**{field: value})
    message = str(info.value)
    assert message.startswith(f"InitialCondition.{field} = {value!r}: a bare number has no "
                              f"unit; write it with a unit of {kind}"), message
    assert f"give text such as {example} or a pint quantity" in message
    assert "InitialCondition.si takes SI numbers" in message


def test_a_bare_velocity_component_is_refused():
    with pytest.raises(ChutedynError, match=r"^InitialCondition.velocity\[1\] = 6.0: a bare "
                                            r"number has no unit"):
        InitialCondition(velocity=("-20 ft/s", 6.0))


@pytest.mark.parametrize(("field", "value", "words"), [
    ("altitude", "3 s", "its unit s is not a unit of length"),
    ("altitude", ureg.Quantity(3.0, "s"), "its unit s is not a unit of length"),
    ("theta", "5 ft", "its unit ft is not a unit of angle"),
    ("theta_dot", "2 deg", "its unit deg is not a unit of angular rate"),
    ("velocity", ("3 m", "1 m/s"), "its unit m is not a unit of velocity"),
    ("altitude", "4500", "it has no unit"),
    ("altitude", "ft", "it has a unit but no number"),
])
def test_a_wrong_dimension_or_a_missing_unit_is_refused(field, value, words):
    with pytest.raises(ChutedynError, match=rf"^InitialCondition\.{field}") as info:
        InitialCondition(**{field: value})
    assert words in str(info.value)


def test_values_physics_forbids_are_refused_as_given():
    with pytest.raises(ChutedynError, match=r"^InitialCondition.altitude = '-5 ft' is not "
                                            r"allowed: must be a finite number > 0$"):
        InitialCondition(altitude="-5 ft")
    with pytest.raises(ChutedynError, match=r"^InitialCondition.theta = 'nan deg' is not "
                                            r"allowed: must be a finite number$"):
        InitialCondition(theta="nan deg")
    with pytest.raises(ChutedynError, match=r"^InitialCondition.altitude = -1.0 is not allowed"):
        InitialCondition.si(altitude=-1.0)
    with pytest.raises(ChutedynError, match=r"^InitialCondition.velocity = 3 is not allowed: "
                                            r"must be \(v1, v3\)"):
        InitialCondition(velocity=3)


def test_replace_takes_quantities_and_checks_them():
    start = InitialCondition.sec4b("a")
    tilted = start.replace(theta="2 deg")
    assert tilted.theta == pytest.approx(math.radians(2.0), rel=1e-15)
    assert (tilted.altitude, tilted.theta_dot, tilted.velocity) == (
        start.altitude, start.theta_dot, start.velocity)
    with pytest.raises(ChutedynError, match="a bare number has no unit"):
        start.replace(theta=0.1)
    with pytest.raises(ChutedynError, match="must be a finite number > 0"):
        start.replace(altitude="0 ft")
    with pytest.raises(TypeError, match="no field 'height'"):
        start.replace(height="1 m")


def test_a_start_pickles_and_hashes_as_a_value():
    start = InitialCondition(altitude="1 km", velocity=("1 m/s", "2 m/s"))
    assert pickle.loads(pickle.dumps(start)) == start
    assert hash(start) == hash(InitialCondition.si(1000.0, 0.0, 0.02, (1.0, 2.0)))


def test_the_wind_takes_quantities_and_refuses_bare_numbers():
    text = ModelOptions(wind=("10 ft/s", "-2 ft/s", "0 ft/s")).wind
    pint_ = ModelOptions(wind=ureg.Quantity([10.0, -2.0, 0.0], "ft/s")).wind
    assert text == pint_ == pytest.approx((10 * FT, -2 * FT, 0.0), rel=1e-15)
    table = ModelOptions(wind=(ureg.Quantity([0.0, 1000.0], "ft"),
                               ureg.Quantity([[10.0, 0.0, 0.0], [20.0, 0.0, 0.0]], "ft/s"))).wind
    np.testing.assert_allclose(table[0], [0.0, 1000 * FT], rtol=1e-15)
    np.testing.assert_allclose(table[1][:, 0], [10 * FT, 20 * FT], rtol=1e-15)
    with pytest.raises(ChutedynError, match=r"^ModelOptions.wind\[0\] = 5.0: a bare number has "
                                            r"no unit.*ModelOptions.with_wind_si takes SI"):
        ModelOptions(wind=(5.0, 0.0, 0.0))
    with pytest.raises(ChutedynError, match=r"^ModelOptions.wind\[0\] = '5 s': its unit s is "
                                            r"not a unit of velocity"):
        ModelOptions(wind=("5 s", "0 m/s", "0 m/s"))


def test_replacing_another_option_keeps_the_wind_in_si():
    options = ModelOptions(wind=("3 m/s", "0 m/s", "0 m/s"))
    assert options.replace(capsule="rigid").wind == (3.0, 0.0, 0.0)
    assert options.replace(wind=("1 kn", "0 kn", "0 kn")).wind[0] == pytest.approx(
        1852 / 3600, rel=1e-15)
    assert options.with_wind_si((1.0, 2.0, 0.0)).wind == (1.0, 2.0, 0.0)


def test_the_output_spacing_is_a_time_in_seconds():
    for given in (0.25, "0.25 s", "250 ms", ureg.Quantity(0.25, "s")):
        assert SolverOptions(dt_out=given).dt_out == pytest.approx(0.25, rel=1e-15)
    assert SolverOptions(dt_out="250 ms").replace(rtol=1e-8).dt_out == pytest.approx(0.25)
    with pytest.raises(ChutedynError, match=r"^SolverOptions.dt_out = '1 ft': its unit ft is "
                                            r"not a unit of time"):
        SolverOptions(dt_out="1 ft")
    with pytest.raises(ChutedynError, match=r"^SolverOptions.dt_out = 0.0 is not allowed"):
        SolverOptions(dt_out="0 s")
