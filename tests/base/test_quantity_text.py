"""The text of a quantity: one number and at most one unit expression, or refused.

pint on its own reads ``"0.5.5 1/rad"`` as 0.5 * .5 and ``"m"`` as 1 m; chutedyn's one
quantity parser (:func:`chutedyn.base.units.quantity`) refuses both, and text that is a unit
alone goes through :func:`chutedyn.base.units.unit` instead.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.base.units import QuantityError, parse_quantity, parse_unit, quantity, unit

SETTINGS = settings(max_examples=200, derandomize=True, deadline=None)

#: Text that must still read, with its value in SI and its kind.
GOOD = [
    ("235 ft", "length", 235 * 0.3048),
    ("71.63 m", "length", 71.63),
    ("0.85 1/rad", "per_angle", 0.85),
    ("1e-3 m", "length", 1e-3),
    ("-5 deg", "angle", math.radians(-5)),
    ("+5 deg", "angle", math.radians(5)),
    ("10563 ft^2", "area", 10563 * 0.3048**2),
    ("9.81 m/s**2", "acceleration", 9.81),
    ("0.85", "dimensionless", 0.85),
    ("10deg", "angle", math.radians(10)),
    ("10ft/s", "velocity", 3.048),
    ("1.5e3ft", "length", 1500 * 0.3048),
    (".5 m", "length", 0.5),
    ("5. m", "length", 5.0),
    ("1 kg/m^3", "density", 1.0),
    ("0.002036 slug/ft^3", "density", 0.002036 * 14.593902937206364 / 0.3048**3),
    ("400 lbf*s/ft", "damping", 400 * 4.4482216152605 / 0.3048),
    ("2/s", "rate", 2.0),
    ("1/rad", "per_angle", 1.0),
    ("15 kn", "velocity", 15 * 1852 / 3600),
    ("5 ft\u00b2", "area", 5 * 0.3048**2),
]


@pytest.mark.parametrize(("text", "kind", "si"), GOOD)
def test_one_number_and_one_unit_reads(text, kind, si):
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(("text", "words"), [
    ("0.5.5 1/rad", "more than one number"),
    ("1.2.3", "more than one number"),
    ("2*3 m", "more than one number"),
    ("2 * 328 lbf", "more than one number"),
    ("1/2 ft", "more than one number"),
    ("3 ft 2 in", "more than one number"),
    ("2 3 m", "more than one number"),
    ("5 m 3", "more than one number"),
    ("1 m / 0", "more than one number"),
    ("m", "no number"),
    ("ft/s", "no number"),
    ("kg/m^3", "no number"),
    ("", "does not start with a number"),
    ("   ", "does not start with a number"),
    ("(1 m", "does not start with a number"),
    ("1,5 m", "comma"),
    ("10,563 ft^2", "comma"),
    ("9**9**9 ft", "too large"),
    ("1 ft**9**9**9", "too large"),
])
def test_misreadable_text_is_refused(text, words):
    with pytest.raises(QuantityError, match=words):
        quantity(text)


def test_refusal_says_what_is_allowed():
    with pytest.raises(QuantityError) as info:
        parse_quantity("0.5.5 1/rad", "per_angle")
    assert "one number, then at most one unit" in str(info.value)
    assert "'0.85 1/rad'" in str(info.value)


@pytest.mark.parametrize("text", ["ft", "m", "1/rad", "ft/s", "kg/m^3", "m/s**2", "(1/s)",
                                  "1/(s*rad)", "deg", "kn", "slug*ft^2"])
def test_a_unit_alone_reads_on_the_unit_path(text):
    assert unit(text).magnitude == pytest.approx(1.0)


@pytest.mark.parametrize(("text", "words"), [
    ("2 ft", "no number other than an exponent"),
    ("0.3048 m", "no number other than an exponent"),
    ("m 3", "no number other than an exponent"),
    ("", "no unit"),
    ("m**9**9**9", "too large"),
    ("furlongs_per_fortnight", "cannot read"),
    ("m,s", "comma"),
])
def test_the_unit_path_refuses_numbers_and_bad_units(text, words):
    with pytest.raises(QuantityError, match=words):
        unit(text)


def test_parse_unit_is_the_si_factor():
    assert parse_unit("ft", "length") == parse_quantity("1 ft", "length")
    assert parse_unit("kn", "velocity") == pytest.approx(1852 / 3600)
    with pytest.raises(QuantityError, match="not a unit of length"):
        parse_unit("s", "length")
    with pytest.raises(QuantityError, match="angle unit"):
        parse_unit("1/s", "frequency")


def test_non_finite_numbers_still_read_and_are_refused_later():
    assert math.isnan(parse_quantity("nan ft", "length"))
    assert math.isnan(parse_quantity("nan ft^2", "area"))  # not "too large"
    assert parse_quantity("1e999 ft", "length") == math.inf
    assert parse_quantity("-inf ft", "length") == -math.inf


# ---- properties ---------------------------------------------------------------------------

finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300)
units = st.sampled_from(["ft", "m", "m^2", "ft/s", "kg/m^3", "1/rad", "deg", "lbf*s/ft", "s"])


@SETTINGS
@given(x=finite, u=units, space=st.sampled_from(["", " ", "  "]))
def test_any_float_with_one_unit_is_read_as_written(x, u, space):
    if u[0].isdigit():
        space = space or " "  # "2.01/rad" would be the number 2.01, then "/rad"
    q = quantity(f"{x!r}{space}{u}")
    assert q.magnitude == x
    assert q.units == unit(u).units


@SETTINGS
@given(a=finite, b=finite.map(abs), u=units,
       sep=st.sampled_from([" ", "*", " * ", "/", " / ", "  "]))
def test_two_numbers_are_never_read(a, b, u, sep):
    with pytest.raises(QuantityError):
        quantity(f"{a!r}{sep}{b!r} {u}")


@SETTINGS
@given(a=st.integers(0, 10**6), b=st.integers(0, 10**6), c=st.integers(0, 10**6), u=units)
def test_a_number_with_two_points_is_never_read(a, b, c, u):
    with pytest.raises(QuantityError, match="more than one number"):
        quantity(f"{a}.{b}.{c} {u}")


@SETTINGS
@given(u=units.filter(lambda u: not u[0].isdigit()))
def test_a_unit_alone_is_never_a_value(u):
    with pytest.raises(QuantityError, match="no number"):
        quantity(u)
