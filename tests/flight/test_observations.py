"""The shipped table of published flight-test observations, and its validating reader."""

from __future__ import annotations

import math
import tomllib
from importlib import resources

import pytest

from chutedyn.base.errors import ChutedynError
from chutedyn.base.units import parse_quantity
from chutedyn.flight.comparison import QUANTITIES, load_observations

SHIPPED = resources.files("chutedyn").joinpath("data", "flight_observations.toml")


def shipped_entries() -> list[dict]:
    return tomllib.loads(SHIPPED.read_text(encoding="utf-8"))["observation"]


def test_the_table_loads_with_every_entry():
    table = load_observations()
    assert len(table) == len(shipped_entries()) > 10
    assert len({r.id for r in table}) == len(table)


def test_every_row_has_a_source_and_says_where_it_was_read():
    for row in load_observations():
        assert row.source.strip() and row.vehicle.strip(), row.id
        if row.second_hand:
            # read only where another text quotes it: that text is named and no place in
            # the source is claimed
            assert row.seen_in.strip(), row.id
            assert row.where_in_source == "", row.id
        else:
            assert row.where_in_source.strip(), row.id


def test_the_numbers_seen_only_second_hand_are_marked():
    table = load_observations()
    for id_ in ("cpas-2main-swing-amplitude", "cpas-2main-swing-period",
                "cpas-2main-vz-at-twice-swing-frequency", "cpas-2main-rod-swing-1",
                "cpas-2main-rod-average-1", "knacke-flat-circular-oscillation"):
        assert table[id_].second_hand, id_
    for id_ in ("cpas-2main-rod-requirement", "apollo-2main-descent-rate",
                "cpas-2main-limit-cycle"):
        assert not table[id_].second_hand, id_


def test_values_are_the_files_converted_to_si():
    table = load_observations()
    for entry in shipped_entries():
        row = table[entry["id"]]
        kind = QUANTITIES[entry["quantity"]][0]
        for key in ("value", "low", "high"):
            expected = parse_quantity(entry[key], kind) if key in entry else math.nan
            got = getattr(row, key)
            assert got == pytest.approx(expected, nan_ok=True), (row.id, key)
        value, low, high, unit = row.in_units("published")
        if "value" in entry and isinstance(entry["value"], str):
            number, written_unit = entry["value"].split(" ", 1)
            assert value == pytest.approx(float(number)) and unit == written_unit
    assert table["apollo-2main-descent-rate"].in_units("us")[0] == pytest.approx(
        25 * 5280 / 3600)


def test_to_pandas_has_one_row_each_with_a_unit_column():
    df = load_observations().to_pandas("si")
    assert list(df["id"]) == [e["id"] for e in shipped_entries()]
    assert set(df.columns) >= {"value", "low", "high", "unit", "source", "second_hand"}
    row = df.set_index("id").loc["cpas-2main-swing-period"]
    assert row["value"] == pytest.approx(14.0) and row["unit"] == "s"


def test_rows_are_immutable():
    row = load_observations()["cpas-2main-swing-period"]
    with pytest.raises(AttributeError):
        row.value = 1.0


def test_groups_pair_a_swing_mean_with_its_test_average():
    groups = load_observations().groups()
    assert groups
    for rows in groups.values():
        assert sorted(r.quantity for r in rows) == ["descent_rate_during_swing",
                                                    "descent_rate_test_average"]


GOOD = '''[[observation]]
id = "x"
quantity = "swing_period"
value = "14 s"
canopies = 2
vehicle = "v"
source = "s"
where_in_source = "p. 1"
second_hand = false
'''


@pytest.mark.parametrize(("change", "words"), [
    (('value = "14 s"', 'value = "14 ft"'), ["value = '14 ft'", "time"]),
    (('quantity = "swing_period"', 'quantity = "period"'), ["quantity = 'period'",
                                                             "swing_period"]),
    (("canopies = 2", "canopies = 0"), ["canopies = 0", "whole number"]),
    (('source = "s"', 'source = ""'), ["source", "non-empty"]),
    (("second_hand = false", "second_hand = true"), ["seen_in", "second_hand = true"]),
    (('value = "14 s"', 'low = "20 s"\nhigh = "10 s"'), ["low = '20 s'", "at most"]),
    (('value = "14 s"', 'value = "14 s"\nlow = "1 s"'), ["either value"]),
    (('vehicle = "v"', 'vehicle = "v"\ncolour = "red"'), ["unknown key 'colour'"]),
    (('vehicle = "v"\n', ""), ["missing key 'vehicle'"]),
])
def test_a_bad_entry_is_refused_naming_key_value_and_what_is_allowed(tmp_path, change, words):
    path = tmp_path / "obs.toml"
    path.write_text(GOOD.replace(*change))
    with pytest.raises(ChutedynError) as info:
        load_observations(path)
    message = str(info.value)
    assert str(path) in message and "(x)" in message
    for w in words:
        assert w in message


def test_a_good_file_loads_and_a_repeated_id_does_not(tmp_path):
    path = tmp_path / "obs.toml"
    path.write_text(GOOD)
    assert load_observations(path)["x"].value == 14.0
    path.write_text(GOOD + "\n" + GOOD)
    with pytest.raises(ChutedynError, match="used twice"):
        load_observations(path)


def test_files_that_are_not_a_table_are_refused(tmp_path):
    path = tmp_path / "obs.toml"
    path.write_bytes("# caps\u00fcle\n".encode("latin-1") + GOOD.encode())
    with pytest.raises(ChutedynError, match="not UTF-8"):
        load_observations(path)
    path.write_text("[[observation]\n")
    with pytest.raises(ChutedynError, match="not valid TOML"):
        load_observations(path)
    with pytest.raises(ChutedynError, match="cannot read"):
        load_observations(tmp_path / "missing.toml")


def test_to_dict_gives_the_records_in_a_unit_system():
    import json

    table = load_observations()
    for units, ft in (("us", 0.3048), ("si", 1.0)):
        d = table.to_dict(units)
        json.dumps(d, allow_nan=False)
        assert d["path"] == table.path and len(d["observations"]) == len(table)
        rate = next(r for r in d["observations"] if r["id"] == "apollo-2main-descent-rate")
        assert rate["unit"] == ("ft/s" if units == "us" else "m/s")
        assert rate["value"] * ft == pytest.approx(table["apollo-2main-descent-rate"].value)
    assert table.to_dict() == table.to_dict("us")
    assert table.to_dict("published")["observations"] == table.to_records()
