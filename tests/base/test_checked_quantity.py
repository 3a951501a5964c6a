"""The one reader of a dimensional input value (:func:`chutedyn.base.units.checked_quantity`):
text or a pint quantity in, SI out, or one refusal that names the value and what it should be.
"""

from __future__ import annotations

import math

import numpy as np
import pint
import pytest

from chutedyn.base.errors import ChutedynError, ConfigError
from chutedyn.base.units import checked_quantity, parse_quantity, ureg


def test_text_and_a_pint_quantity_give_the_same_si_value():
    text = checked_quantity("4500 ft", "length", "x")
    assert checked_quantity(ureg.Quantity(4500.0, "ft"), "length", "x") == text
    assert text == pytest.approx(1371.6, rel=1e-15)


def test_a_quantity_of_another_registry_is_read():
    other = pint.UnitRegistry()
    assert checked_quantity(other.Quantity(5.0, "deg"), "angle", "x") == pytest.approx(
        math.radians(5.0), rel=1e-15)


def test_a_pint_array_is_converted_element_wise_and_read_only():
    out = checked_quantity(ureg.Quantity([10.0, 20.0], "ft/s"), "velocity", "x")
    np.testing.assert_allclose(out, [3.048, 6.096], rtol=1e-15)
    assert not out.flags.writeable


@pytest.mark.parametrize(("raw", "kind", "why"), [
    (4000, "length", "a bare number has no unit"),
    (np.float64(4000.0), "length", "a bare number has no unit"),
    ("3 s", "length", "its unit s is not a unit of length"),
    (ureg.Quantity(3.0, "s"), "length", "its unit s is not a unit of length"),
    (ureg.Quantity(0.1, ""), "angle", "it has no unit"),
    ("0.5.5 1/rad", "per_angle", "more than one number"),
])
def test_a_refusal_names_where_the_value_and_why(raw, kind, why):
    with pytest.raises(ChutedynError) as info:
        checked_quantity(raw, kind, "s.toml: system.riser_length", forms="text such as '1 ft'")
    message = str(info.value)
    assert message.startswith(f"s.toml: system.riser_length = {raw!r}: "), message
    assert why in message
    assert message.endswith("; give text such as '1 ft'")


def test_the_error_class_is_the_callers():
    with pytest.raises(ConfigError):
        checked_quantity("2 kg", "length", "f.toml: k", error=ConfigError)


def test_finite_refuses_nan_and_inf_only_when_asked():
    assert math.isnan(checked_quantity("nan ft", "length", "k"))
    for raw in ("nan ft", "inf ft", "-inf ft"):
        with pytest.raises(ChutedynError, match=rf"^k = '{raw}' is not allowed: must be a "
                                                r"finite number$"):
            checked_quantity(raw, "length", "k", finite=True)


def test_parse_quantity_reads_a_pint_quantity_as_its_text():
    assert parse_quantity(ureg.Quantity(235.0, "ft"), "length") == parse_quantity("235 ft",
                                                                                  "length")
