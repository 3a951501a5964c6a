"""Scenario files: units at the edge, round trips and every class of bad input (via the CLI)."""

import json

import pytest

from chutedyn import analyze, load_scenario, preset, scenario_to_toml
from chutedyn.model.presets import CASES

GOOD = """
[system]
parachute_count = 2
reference_area = "10563 ft^2"
riser_length = "235 ft"
capsule_weight = "20814 lbf"
parachute_dry_weight = "656 lbf"
parachute_mass = "614 slug"
gravity = "32.17 ft/s^2"

[aero]
axial_force_coefficient = 0.85
normal_force_slope = "0.85 1/rad"
damping_total = "0 s/rad"
trim_angle = "10 deg"
"""


def write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_good_file_loads(tmp_path):
    s = load_scenario(write(tmp_path, GOOD))
    assert s.flight is None
    assert round(float(analyze(s).value("L_L", "us")), 2) == 114.43


def test_si_and_us_spellings_are_the_same_physics(tmp_path):
    si = (GOOD.replace('"235 ft"', '"71.628 m"').replace('"614 slug"', '"8960.7 kg"')
          .replace('"10 deg"', '"0.174533 rad"'))
    a = analyze(load_scenario(write(tmp_path, GOOD, "us.toml")))
    b = analyze(load_scenario(write(tmp_path, si, "si.toml")))
    assert float(a.L_L) == pytest.approx(float(b.L_L), rel=1e-5)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("units", ["us", "si"])
def test_preset_round_trip_through_toml(tmp_path, case, units):
    text = scenario_to_toml(preset(case), units=units)
    back = load_scenario(write(tmp_path, text))
    a, b = analyze(preset(case)), analyze(back)
    for name in ("L_L", "omega_n", "b", "q_inf", "R_L"):
        assert float(getattr(b, name)) == pytest.approx(float(getattr(a, name)), rel=1e-9,
                                                        abs=1e-15)
    assert back.flight.airspeed == pytest.approx(preset(case).flight.airspeed, rel=1e-9)


def test_output_units(cli):
    code, out, _ = cli("analyze", "--case", "a", "--format", "json", "--units", "si")
    si = json.loads(out)
    code, out, _ = cli("analyze", "--case", "a", "--format", "json")
    us = json.loads(out)
    assert si["L_L"]["unit"] == "m" and us["L_L"]["unit"] == "ft"
    assert si["L_L"]["value"] == pytest.approx(us["L_L"]["value"] * 0.3048, rel=1e-12)
    assert us["q_inf"]["unit"] == "lbf/ft^2" and si["q_inf"]["unit"] == "Pa"


BAD = {
    "unknown key": (GOOD.replace("gravity =", "gravityy ="), "system.gravityy"),
    "missing key": (GOOD.replace('gravity = "32.17 ft/s^2"\n', ""), "system.gravity"),
    "unknown section": (GOOD + "\n[wind]\nspeed = '1 m/s'\n", "[wind]"),
    "missing section": (GOOD.split("[aero]")[0], "[aero]"),
    "wrong dimension": (GOOD.replace('"235 ft"', '"235 lbf"'), "system.riser_length"),
    "no unit": (GOOD.replace('"235 ft"', "235"), "system.riser_length"),
    "unit in string missing": (GOOD.replace('"235 ft"', '"235"'), "system.riser_length"),
    "not a number": (GOOD.replace('"235 ft"', '"long ft"'), "system.riser_length"),
    "angle without angle unit": (GOOD.replace('"10 deg"', '"10"'), "aero.trim_angle"),
    "non-finite": (GOOD.replace('"235 ft"', '"nan ft"'), "system.riser_length"),
    "infinite": (GOOD.replace('"656 lbf"', '"inf lbf"'), "system.parachute_dry_weight"),
    "zero": (GOOD.replace('"235 ft"', '"0 ft"'), "system.riser_length"),
    "negative": (GOOD.replace('"20814 lbf"', '"-20814 lbf"'), "system.capsule_weight"),
    "negative coefficient": (GOOD.replace("= 0.85\n", "= -0.85\n"),
                             "aero.axial_force_coefficient"),
    "trim angle out of range": (GOOD.replace('"10 deg"', '"95 deg"'), "aero.trim_angle"),
    "count not whole": (GOOD.replace("parachute_count = 2", "parachute_count = 2.5"),
                        "system.parachute_count"),
    "boolean": (GOOD.replace("parachute_count = 2", "parachute_count = true"),
                "system.parachute_count"),
    "mass below dry mass": (GOOD.replace('"614 slug"', '"10 slug"'), "system.parachute_mass"),
    "malformed TOML": (GOOD.replace('[aero]', '[aero'), "not valid TOML"),
}


@pytest.mark.parametrize("kind", list(BAD))
def test_bad_input_exit_code_2_and_one_clear_message(tmp_path, cli, kind):
    text, needle = BAD[kind]
    path = write(tmp_path, text)
    code, out, err = cli("analyze", path)
    assert code == 2
    assert out == ""
    assert str(path) in err and needle in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_value_message_names_value_and_allowed(tmp_path, cli):
    code, _, err = cli("analyze", write(tmp_path, GOOD.replace('"235 ft"', '"-3 ft"')))
    assert code == 2 and "'-3 ft'" in err and "> 0" in err


def test_missing_file_and_no_scenario(cli, tmp_path):
    code, _, err = cli("analyze", tmp_path / "none.toml")
    assert code == 2 and "none.toml" in err
    code, _, err = cli("analyze")
    assert code == 2 and "--case" in err
    code, _, err = cli("analyze", tmp_path / "x.toml", "--case", "a")
    assert code == 2


def test_unknown_case_is_a_usage_error(cli):
    with pytest.raises(SystemExit) as exc:
        cli("analyze", "--case", "z")
    assert exc.value.code == 2


def test_config_prints_a_loadable_preset(cli, tmp_path):
    code, out, _ = cli("config", "--case", "f")
    assert code == 0 and "[aero]" in out and "0.425" in out
    s = load_scenario(write(tmp_path, out))
    assert round(float(analyze(s).value("L_L", "us")), 2) == 135.52


def test_montecarlo_section_is_left_to_the_montecarlo_layer(tmp_path, cli):
    path = write(tmp_path, GOOD + '\n[montecarlo]\nrunner = "linear-landing"\n')
    code, out, err = cli("analyze", path)
    assert code == 0, err


@pytest.mark.parametrize("check", ["positive", "nonnegative", "finite", "count", "trim"])
def test_a_python_number_is_checked_as_an_array_would_be(check):
    """The scalar fast path of the field check gives the array path's value or error."""
    import math

    import numpy as np

    from chutedyn.model.params import ParameterError, check_value

    def verdict(value):
        try:
            out = check_value("aero", "x", value, check)
            return type(out), out
        except ParameterError as exc:
            return str(exc)

    for x in (-2.0, -0.0, 0.0, 0.5, 1.0, 1.5, 2.0, 1.5707963267948966, math.nan, math.inf,
              -math.inf, 3, 0, -1):
        assert verdict(x) == verdict(np.float64(x)), x  # np.float64: the array path
