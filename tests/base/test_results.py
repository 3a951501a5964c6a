"""The result protocol's pieces (chutedyn.base.results): a time series' to_dict and to_pandas
in both unit systems, the ``{"value", "unit"}`` entry, the JSON-ready conversion and the
one-row table of a result."""

import json
import math

import numpy as np
import pytest

from chutedyn.base.results import TimeSeries, jsonable, quantity_entry, table_row
from chutedyn.base.units import DEFAULT_UNITS

FT = 0.3048


@pytest.fixture
def series():
    t = np.array([0.0, 0.5, 1.0])
    return TimeSeries(t, {"x": ("length", np.array([0.0, 3.048, np.nan]), "height of it"),
                          "theta": ("angle", np.array([0.1, -0.2, 0.3]), "its angle")},
                      {"model": "test", "rtol": 1e-6, "steps": np.int64(12)})


def test_a_series_converts_its_columns_in_both_unit_systems(series):
    us, si = series.to_dict("us"), series.to_dict("si")
    assert us["t"] == si["t"] == {"value": [0.0, 0.5, 1.0], "unit": "s"}
    assert us["columns"]["x"] == {"value": [0.0, pytest.approx(10.0), None], "unit": "ft",
                                  "kind": "length", "description": "height of it"}
    assert si["columns"]["x"]["value"] == [0.0, 3.048, None] and si["columns"]["x"]["unit"] == "m"
    for d in (us, si):  # degrees in both systems; the attribute stays in radians
        assert d["columns"]["theta"]["unit"] == "deg"
        np.testing.assert_allclose(d["columns"]["theta"]["value"], np.degrees(series["theta"]))
    assert us["meta"] == {"model": "test", "rtol": 1e-6, "steps": 12}
    text = json.dumps(us, allow_nan=False)  # strict JSON: NaN became null
    assert json.loads(text) == json.loads(json.dumps(us))


def test_the_default_unit_system_is_the_package_default(series):
    assert DEFAULT_UNITS == "us"
    assert series.unit("x") == "ft" and series.label("x") == "x [ft]"
    np.testing.assert_allclose(series.value("x")[:2], [0.0, 10.0])
    assert series.to_dict() == series.to_dict(DEFAULT_UNITS)
    assert list(series.to_pandas()) == ["t [s]", "x [ft]", "theta [deg]"]
    assert list(series.to_pandas("si")) == ["t [s]", "x [m]", "theta [deg]"]
    assert series.to_pandas("si")["x [m]"].iloc[1] == series["x"][1]


def test_a_quantity_entry_converts_and_drops_what_is_not_finite():
    assert quantity_entry(FT, "length", "us") == {"value": pytest.approx(1.0), "unit": "ft"}
    assert quantity_entry(FT, "length", "si") == {"value": FT, "unit": "m"}
    assert quantity_entry(math.pi, "angle", "si") == {"value": pytest.approx(180.0),
                                                      "unit": "deg"}
    assert quantity_entry(math.inf, "time") == {"value": None, "unit": "s"}
    entry = quantity_entry(10 * FT, "length", "us", sigma=FT)
    assert entry["value"] == pytest.approx(10.0) and entry["sigma"] == pytest.approx(1.0)
    assert quantity_entry([[FT, np.nan]], "length", "us")["value"] == [[pytest.approx(1.0), None]]
    with pytest.raises(Exception, match="unit system 'metric' is not known"):
        quantity_entry(1.0, "length", "metric")


def test_jsonable_gives_what_json_writes():
    from pathlib import Path

    data = {"a": np.float32(0.5), "b": (1, np.nan), "c": np.arange(2), "d": Path("x/y"),
            "e": np.bool_(True), 3: None}
    out = jsonable(data)
    assert out == {"a": 0.5, "b": [1, None], "c": [0, 1], "d": "x/y", "e": True, "3": None}
    assert type(out["c"][0]) is int and type(out["e"]) is bool
    json.dumps(out, allow_nan=False)


def test_a_table_row_names_each_unit():
    d = {"L": {"value": 1.5, "unit": "ft", "sigma": 0.1}, "n": 3,
         "model": {"b": {"value": None, "unit": "1/s"}, "note": "x"},
         "profile": {"value": [1.0, 2.0], "unit": "ft"}, "samples": [1, 2]}
    df = table_row(d)
    assert list(df) == ["L [ft]", "L_sigma [ft]", "n", "model.b [1/s]", "model.note"]
    assert df["L [ft]"].iloc[0] == 1.5 and df["n"].iloc[0] == 3 and len(df) == 1


@pytest.mark.parametrize("values, type_name", [
    ([0.5, math.nan, -math.inf, 1e300], "float64"), ([0, -3, 2**62], "int64"),
    ([0, 2**64 - 1], "uint64"), (["ok", "", "a sample's reason: é"], "string"), ([], "string"),
    ([], "float64")])
def test_an_arrow_array_built_over_buffers_is_pyarrows(values, type_name):
    import pyarrow as pa

    from chutedyn.base.results import arrow_array

    got = arrow_array(values, type_name)
    want = pa.array(values, type=pa.type_for_alias(type_name))
    assert got.type == want.type and got.null_count == 0 and len(got) == len(values)
    if type_name == "string":
        assert got.to_pylist() == want.to_pylist()
    else:  # NaN stays a NaN value
        np.testing.assert_array_equal(got.to_numpy(), want.to_numpy())


def test_an_arrow_array_of_another_type_is_refused():
    from chutedyn.base.results import arrow_array

    with pytest.raises(ValueError, match="'int32' is not one of float64, int64, uint64"):
        arrow_array([1], "int32")
