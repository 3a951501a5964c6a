"""Nothing is silently misread: text that is not one number and at most one unit is refused
at every front door (exit 2, one line naming the key or flag and the value), and the
plausibility warnings of a scenario print once, one line each."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from chutedyn.app.cli import main
from mc_helpers import config_text

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "src" / "chutedyn" / "data"
SCENARIO = (DATA / "drop_test.toml").read_text()


def run_cli(argv):
    """(exit code, stdout, stderr) of ``chutedyn ARGV`` in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:  # argparse usage errors
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def refused(argv, *words):
    """Assert exit 2 with one line on stderr holding ``words``; return that line."""
    code, _, err = run_cli(argv)
    assert code == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def scenario_file(tmp_path, old, new, name="s.toml"):
    assert old in SCENARIO
    p = tmp_path / name
    p.write_text(SCENARIO.replace(old, new))
    return p


@pytest.mark.parametrize(("key", "old", "new"), [
    ("aero.normal_force_slope", '"0.3 1/rad"', '"0.5.5 1/rad"'),
    ("system.riser_length", '"235 ft"', '"m"'),
    ("system.riser_length", '"235 ft"', '"2*3 m"'),
    ("system.riser_length", '"235 ft"', '"1/2 ft"'),
    ("system.riser_length", '"235 ft"', '"3 ft 2 in"'),
    ("system.capsule_weight", '"20814 lbf"', '"20,814 lbf"'),
    ("system.reference_area", '"10563 ft^2"', '"ft^2"'),
])
def test_scenario_value_is_refused(tmp_path, key, old, new):
    path = scenario_file(tmp_path, old, new)
    refused(["analyze", path], key, new.strip('"').join("''"))


def test_scenario_wind_from_is_refused(tmp_path):
    path = scenario_file(tmp_path, "[flight]", '[environment]\nwind_speed = "5 m/s"\n'
                                               'wind_from = "deg"\n\n[flight]')
    refused(["analyze", path], "environment.wind_from", "'deg'", "no number")


def test_wind_profile_header_is_a_unit_alone(tmp_path):
    csv = tmp_path / "wind.csv"
    csv.write_text("altitude [2 ft],speed [kn],from [deg]\n0,5,90\n1000,10,90\n")
    path = scenario_file(tmp_path, "[flight]",
                         f'[environment]\nwind_profile = "{csv.name}"\n\n[flight]')
    refused(["analyze", path], "altitude [2 ft]", "no number other than an exponent")
    csv.write_text("altitude [ft],speed [kn],from [deg]\n0,5,90\n1000,10,90\n")
    code, _, err = run_cli(["analyze", path])
    assert code == 0, err


@pytest.mark.parametrize(("flag", "value"), [
    ("--theta0", "deg"), ("--theta0", "0.5.5 deg"), ("--altitude", "m"),
    ("--theta-dot0", "1/2 deg/s"), ("--wind-n1", "2*3 m/s"),
])
def test_simulate_flag_is_refused(tmp_path, flag, value):
    refused(["simulate", "--case", "a", "--model", "dumbbell", "--until", "1",
             flag, value, "--out", tmp_path / "x.csv"], flag, repr(value))
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.parametrize("bound", ["0.5.5", "1/2 1/rad", "2*0.3 1/rad", "/rad"])
def test_sweep_bound_is_refused(tmp_path, bound):
    refused(["study", "sweep", "--case", "a", "--sweep",
             f"aero.normal_force_slope={bound}:1.2:3", "--out", tmp_path / "s.csv"],
            "aero.normal_force_slope", repr(bound))


def test_study_pivot_altitude_is_refused(tmp_path):
    refused(["study", "pivot", "--case", "a", "--altitude", "ft", "--out", tmp_path / "p"],
            "--altitude", "'ft'", "no number")


def test_montecarlo_input_is_refused(tmp_path):
    text = config_text()
    assert 'low = "-0.05 s/rad"' in text
    cfg = tmp_path / "mc.toml"
    cfg.write_text(text.replace('low = "-0.05 s/rad"', 'low = "0.1.2 s/rad"'))
    refused(["montecarlo", cfg, "--samples", "2", "--seed", "1", "--out",
             tmp_path / "r.parquet", "--scheduler", "serial"],
            "aero.damping_total.low", "'0.1.2 s/rad'")


def test_observation_value_is_refused(tmp_path):
    obs = tmp_path / "obs.toml"
    obs.write_text('[[observation]]\nid = "x"\nquantity = "swing_period"\nvalue = "14.0.1 s"\n'
                   'canopies = 2\nvehicle = "v"\nsource = "s"\nsecond_hand = false\n')
    refused(["observations", "--observations", obs, "--list"], "value", "'14.0.1 s'",
            "more than one number")


@pytest.mark.parametrize(("unit", "words"), [("2 ft", "no number other than an exponent"),
                                             ("ft,m", "comma")])
def test_identify_length_unit_is_a_unit_alone(unit, words):
    refused(["identify", DATA / "drop_test.csv", "--time", "t [s]", "--capsule",
             "capsule_n,capsule_e,capsule_d", "--canopy", "canopy1_n,canopy1_e,canopy1_d",
             "--length-unit", unit], repr(unit), words)


# ---- plausibility warnings: printed once per run, one line each, the run goes on -----------

def test_plausibility_warnings_print_once_one_line_each(tmp_path):
    path = scenario_file(tmp_path, '"0.3 1/rad"', '"0.1 1/deg"')
    path.write_text(path.read_text().replace('"235 ft"', '"50 ft"'))
    for _ in range(2):  # each run prints them again, once
        code, out, err = run_cli(["analyze", path])
        assert code == 0, err
        assert "L_L" in out
        lines = err.strip().splitlines()
        assert len(lines) == 2, err
        assert lines[0].startswith("chutedyn analyze: warning: aero.normal_force_slope = "
                                   "'0.1 1/deg'")
        assert lines[1].startswith("chutedyn analyze: warning: system.riser_length = '50 ft'")


def test_a_warning_of_a_scenario_read_twice_prints_once(tmp_path):
    # study sweep reads the scenario, and the sweep rebuilds it per row: one line
    path = scenario_file(tmp_path, '"10 deg"', '"40 deg"')
    code, _, err = run_cli(["study", "sweep", path, "--sweep",
                            "aero.normal_force_slope=0.1:0.5:3", "--out", tmp_path / "s.csv"])
    assert code == 0, err
    assert err.count("warning:") == 1 and "aero.trim_angle = '40 deg'" in err


def test_a_plausible_scenario_prints_no_warning(tmp_path):
    code, _, err = run_cli(["analyze", DATA / "drop_test.toml"])
    assert code == 0 and err == ""
