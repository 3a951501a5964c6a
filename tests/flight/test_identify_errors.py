"""Bad trajectory files and column maps: exit 2 naming the column, the line or row, the value."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from chutedyn.flight.identify import DROP_TEST, DROP_TEST_SCENARIO

LINES = Path(DROP_TEST).read_text().splitlines()
HEADER = LINES[0].split(",")


def _csv(lines) -> str:
    return "\n".join(lines) + "\n"


def _cell(line: int, column: str, value: str, lines=LINES) -> list[str]:
    """The file's lines with ``column`` on ``line`` (the header is line 1) set to ``value``."""
    out = list(lines)
    fields = out[line - 1].split(",")
    fields[HEADER.index(column)] = value
    out[line - 1] = ",".join(fields)
    return out


def _column(column: str, value: str) -> list[str]:
    """The file's lines with every value of ``column`` set to ``value``."""
    k = HEADER.index(column)
    return [LINES[0]] + [",".join(value if i == k else v for i, v in enumerate(line.split(",")))
                         for line in LINES[1:]]


def _header(old: str, new: str) -> list[str]:
    return [LINES[0].replace(old, new, 1), *LINES[1:]]


T, LAT, LON, ALT = "t [s]", "capsule_lat [deg]", "capsule_lon [deg]", "capsule_alt [m]"
#: Line 5's time, which line 6's "0.30" comes after once line 5 is dropped for an empty value.
T4 = LINES[3].split(",")[0]

#: (file text, what the message must hold).
BAD_CSV = {
    "empty column": (_column(ALT, ""), [f"column '{ALT}' is empty"]),
    "all-NaN column": (_column("canopy2_lon [deg]", "nan"),
                       ["column 'canopy2_lon [deg]' is empty"]),
    "text column": (_column(LAT, "abc"), [f"column '{LAT}' line 2 holds 'abc'",
                                          "not a finite number"]),
    "text among numbers": (_cell(6, LON, "abc"), [f"column '{LON}' line 6 holds 'abc'"]),
    "bool text": (_cell(9, LON, "True"), [f"column '{LON}' line 9 holds 'True'"]),
    "inf in a position": (_cell(9, LAT, "inf"), [f"column '{LAT}' line 9 holds 'inf'"]),
    "text in time": (_cell(6, T, "abc"), [f"column '{T}' line 6 holds 'abc'",
                                          "not a finite number"]),
    "text first in time": (_cell(2, T, "noon"), [f"column '{T}' line 2 holds 'noon'",
                                                 "neither a number nor a date-time"]),
    "inf in time": (_cell(6, T, "inf"), [f"column '{T}' line 6 holds 'inf'"]),
    "overflow in time": (_cell(6, T, "1e999"), [f"column '{T}' line 6 holds '1e999'"]),
    "time going back": (_cell(6, T, "0.10"), [
        "time is not strictly increasing", f"column '{T}' line 6 holds '0.10'",
        f"after {LINES[4].split(',')[0]!r} on line 5"]),
    "time going back past a dropped row": (_cell(6, T, "0.20", _cell(5, ALT, "")), [
        f"column '{T}' line 6 holds '0.20', after {T4!r} on line 4"]),
    "time going back after a blank line": (_cell(7, T, "0.20", [*LINES[:3], "", *LINES[3:]]), [
        f"column '{T}' line 7 holds '0.20', after {LINES[4].split(',')[0]!r} on line 6"]),
    "empty time": (_column(T, ""), [f"column '{T}' is empty"]),
    "NaN time": (_column(T, "nan"), [f"column '{T}' is empty"]),
    "repeated header": (_header("canopy2_alt [m]", "canopy1_alt [m]"),
                        ["column 'canopy1_alt' is ambiguous", "7: 'canopy1_alt [m]'",
                         "10: 'canopy1_alt [m]'"]),
    "one name, two units": (_header("canopy2_alt [m]", "canopy1_alt [ft]"),
                            ["column 'canopy1_alt' is ambiguous", "'canopy1_alt [ft]'"]),
    "repeated time": (_header("canopy2_alt [m]", T), ["column 't' is ambiguous"]),
    "header only": (LINES[:1], ["the file has no rows"]),
}


def _exit_2(cli, path, *options):
    code, out, err = cli("identify", path, "--config", DROP_TEST_SCENARIO, *options)
    assert code == 2
    assert "Traceback" not in err and out == ""
    return err


@pytest.mark.parametrize("lines, expected", BAD_CSV.values(), ids=BAD_CSV.keys())
def test_bad_csv_exits_2_naming_column_line_and_value(tmp_path, cli, lines, expected):
    path = tmp_path / "bad.csv"
    path.write_text(_csv(lines))
    err = _exit_2(cli, path)
    assert str(path) in err
    for part in expected:
        assert part in err


def _frame():
    return pd.read_csv(DROP_TEST)


def _row(column, value, row=4):
    """The drop test with ``column`` at 0-based row ``row`` set to ``value`` (a text value
    makes the column text)."""
    df = _frame()
    cast = str if isinstance(value, str) else float
    df[column] = [value if i == row else cast(v) for i, v in enumerate(df[column])]
    return df


#: (table, what the message must hold); Parquet rows count from 1.
BAD_PARQUET = {
    "time going back": (_row(T, 0.1), [f"column '{T}' row 5 holds 0.1, after "
                                       f"{float(_frame()[T][3])!r} on row 4"]),
    "inf in time": (_row(T, np.inf), [f"column '{T}' row 5 holds inf"]),
    "text among numbers": (_row(LAT, "abc", 7), [f"column '{LAT}' row 8 holds 'abc'"]),
    "booleans": (_frame().assign(**{LAT: True}), [f"column '{LAT}' row 1 holds True"]),
    "empty column": (_frame().assign(**{LAT: np.nan}), [f"column '{LAT}' is empty"]),
    "no date-time in time": (_frame().assign(**{T: pd.NaT}), [f"column '{T}' is empty"]),
    "no rows": (_frame().iloc[0:0], ["the file has no rows"]),
}


@pytest.mark.parametrize("df, expected", BAD_PARQUET.values(), ids=BAD_PARQUET.keys())
def test_bad_parquet_exits_2_naming_column_row_and_value(tmp_path, cli, df, expected):
    path = tmp_path / "bad.parquet"
    df.to_parquet(path)
    err = _exit_2(cli, path)
    for part in expected:
        assert part in err


GEODETIC = ["--time", "t", "--canopy", "canopy1_lat,canopy1_lon,canopy1_alt", "--geodetic"]
MAP = ('time = "t"\n{extra}\n[capsule]\nlat = "capsule_lat"\nlon = "capsule_lon"\n'
       'alt = "{alt}"\n[[canopy]]\nlat = "canopy1_lat"\nlon = "canopy1_lon"\n'
       'alt = "canopy1_alt"\n')

#: (options, column-map file text or None, what the message must hold).
BAD_MAPS = {
    "no such column": (["--capsule", "capsule_lat,capsule_lon,nope", *GEODETIC], None,
                       ["no column 'nope'", "'capsule_alt [m]'"]),
    "no such time column": (["--capsule", "capsule_lat,capsule_lon,capsule_alt", *GEODETIC[2:],
                             "--time", "clock"], None, ["no column 'clock'"]),
    "a column mapped twice": (["--capsule", "capsule_lat,capsule_lat,capsule_alt", *GEODETIC],
                              None, ["column 'capsule_lat' is mapped twice",
                                     "capsule.lat", "capsule.lon"]),
    "capsule and canopy the same": (["--capsule", "canopy1_lat,canopy1_lon,canopy1_alt",
                                     *GEODETIC], None,
                                    ["column 'canopy1_lat' is mapped twice", "canopy[0].lat"]),
    "length unit of another kind": (["--capsule", "capsule_lat,capsule_lon,capsule_alt",
                                     *GEODETIC, "--length-unit", "kg"], None,
                                    ["the column map's length_unit", "'kg'"]),
    "length unit an exponent bomb": (["--capsule", "capsule_lat,capsule_lon,capsule_alt",
                                      *GEODETIC, "--length-unit", "m**9**9**9"], None,
                                     ["'m**9**9**9'", "too large"]),
    "map: no such column": ([], MAP.format(extra="", alt="nope"), ["no column 'nope'"]),
    "map: time unit of another kind": ([], MAP.format(extra='time_unit = "kg"',
                                                      alt="capsule_alt"),
                                       ["the column map's time_unit", "'kg'"]),
    "map: numbers read as date-times": ([], MAP.format(extra='time_unit = "datetime"',
                                                       alt="capsule_alt"),
                                        [f"column '{T}' line 2 holds {LINES[1].split(',')[0]!r}",
                                         "not a date-time"]),
    "map: time is a position": ([], 'time = "capsule_alt"\n' + MAP.split("\n", 1)[1].format(
        extra="", alt="capsule_alt"), ["column 'capsule_alt' is mapped twice", "time"]),
}


@pytest.mark.parametrize("options, text, expected", BAD_MAPS.values(), ids=BAD_MAPS.keys())
def test_bad_column_map_exits_2_naming_the_column(tmp_path, cli, options, text, expected):
    if text is not None:
        (tmp_path / "map.toml").write_text(text)
        options = ["--columns", tmp_path / "map.toml"]
    err = _exit_2(cli, DROP_TEST, *options)
    for part in expected:
        assert part in err
