"""``chutedyn identify`` on the shipped drop test, its outputs, and bad input (exit 2)."""

import json

import numpy as np
import pandas as pd
import pytest

from chutedyn import InitialCondition, analyze, load_scenario, preset
from chutedyn.base.errors import ChutedynError
from chutedyn.flight.identify import (
    DROP_TEST,
    DROP_TEST_SCENARIO,
    identify,
    identify_file,
    read_trajectory,
    synthetic_flight_data,
)
from chutedyn.linear.response import closed_form_response


@pytest.fixture(scope="module")
def drop_test():
    return identify_file(DROP_TEST, scenario=load_scenario(DROP_TEST_SCENARIO))


def test_worked_example(drop_test):
    """docs/identify.md's numbers: the drop test against its scenario."""
    r = drop_test
    la = analyze(load_scenario(DROP_TEST_SCENARIO))
    assert r.canopy_count == 2 and r.segments == 2 and r.outliers > 0 and r.missing > 0
    assert r.fit.period == pytest.approx(float(la.period), rel=0.005)
    assert r.pivot.L_L == pytest.approx(float(la.L_L), rel=0.02)
    assert r.azimuth == pytest.approx(np.radians(35.0), abs=np.radians(1.0))
    assert r.model.C_N_alpha == pytest.approx(0.3, abs=0.005)
    assert r.model.damping_total == pytest.approx(0.08, rel=0.05)
    assert r.model.L_L_eq41 == pytest.approx(float(la.L_L))


def test_shipped_drop_test_is_what_its_script_writes():
    """benchmarks/make_drop_test.py still writes the shipped files (the docs' numbers)."""
    import importlib.util
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "make_drop_test.py"
    spec = importlib.util.spec_from_file_location("make_drop_test", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    df, scenario = module.build()
    shipped = pd.read_csv(DROP_TEST)
    assert list(shipped.columns) == list(df.columns)
    np.testing.assert_allclose(shipped.to_numpy(), df.to_numpy(), rtol=1e-10, atol=1e-6)
    assert load_scenario(DROP_TEST_SCENARIO).aero.damping_total == pytest.approx(
        scenario.aero.damping_total)


def test_result_is_frozen(drop_test):
    with pytest.raises(AttributeError):
        drop_test.samples = 3
    assert not drop_test.theta.flags.writeable and not drop_test.pivot.rms.flags.writeable


def test_table_output(cli):
    code, out, err = cli("identify", DROP_TEST, "--config", DROP_TEST_SCENARIO)
    assert code == 0 and err == ""
    for word in ("L_L ", "period", "L_L_eq41", "C_N_alpha", "damping_total", "ft", "±"):
        assert word in out


def test_json_output_and_units(cli, drop_test):
    code, out, _ = cli("identify", DROP_TEST, "--format", "json", "--units", "si")
    assert code == 0
    d = json.loads(out)
    for key, unit in (("L_L", "m"), ("period", "s"), ("b", "1/s")):
        assert set(d[key]) == {"value", "unit", "sigma"} and d[key]["unit"] == unit
        assert d[key]["sigma"] > 0
    assert d["L_L"]["value"] == pytest.approx(drop_test.pivot.L_L)
    assert d["model"] is None
    code, out, _ = cli("identify", DROP_TEST, "--format", "json", "--config",
                       DROP_TEST_SCENARIO)
    us = json.loads(out)
    assert us["L_L"]["unit"] == "ft"
    assert us["L_L"]["value"] == pytest.approx(d["L_L"]["value"] / 0.3048)
    assert us["model"]["C_N_alpha"]["unit"] == "1/rad"
    assert us["model"]["damping_total"]["sigma"] > 0


def test_plots(cli, tmp_path):
    code, out, _ = cli("identify", DROP_TEST, "--config", DROP_TEST_SCENARIO, "--plot",
                       tmp_path / "plots")
    assert code == 0
    for name in ("swing.png", "pivot.png", "plane.png"):
        path = tmp_path / "plots" / name
        assert path.stat().st_size > 10_000
        assert str(path) in out


def test_inline_and_file_column_maps(cli, tmp_path):
    ts = closed_form_response(preset("b"), np.arange(0.0, 100.0, 0.02),
                              InitialCondition.sec4a().replace(theta_dot="0.05 rad/s"))
    df = synthetic_flight_data(ts, rate=5.0, noise=0.05, seed=2)
    df = df.rename(columns=lambda c: c.split(" [")[0].replace("capsule_", "L_")
                   .replace("canopy_", "C_"))
    df[["L_n", "L_e", "L_d", "C_n", "C_e", "C_d"]] /= 0.3048
    path = tmp_path / "renamed.csv"
    df.to_csv(path, index=False)
    code, out, err = cli("identify", path, "--format", "json")
    assert code == 2 and "no capsule columns" in err
    code, out, _ = cli("identify", path, "--format", "json", "--time", "t", "--capsule",
                       "L_n,L_e,L_d", "--canopy", "C_n,C_e,C_d", "--length-unit", "ft")
    assert code == 0
    inline = json.loads(out)
    assert inline["L_L"]["value"] == pytest.approx(float(analyze(preset("b")).value("L_L", "us")),
                                                   rel=0.02)
    cmap = tmp_path / "map.toml"
    cmap.write_text('time = "t"\nlength_unit = "ft"\n[capsule]\nnorth = "L_n"\neast = "L_e"\n'
                    'down = "L_d"\n[[canopy]]\nnorth = "C_n"\neast = "C_e"\ndown = "C_d"\n')
    code, out, _ = cli("identify", path, "--format", "json", "--columns", cmap)
    assert code == 0 and json.loads(out)["L_L"] == inline["L_L"]
    code, _, err = cli("identify", path, "--columns", cmap, "--time", "t")
    assert code == 2 and "either --columns" in err
    code, _, err = cli("identify", path, "--time", "t")
    assert code == 2 and "go together" in err
    code, _, err = cli("identify", path, "--columns", cmap, "--length-unit", "ft")
    assert code == 2 and "--length-unit goes with" in err


def _write(tmp_path, df, name="bad.csv"):
    path = tmp_path / name
    df.to_csv(path, index=False)
    return path


@pytest.fixture(scope="module")
def good_frame():
    ts = closed_form_response(preset("a"), np.arange(0.0, 80.0, 0.02))
    return synthetic_flight_data(ts, rate=5.0, noise=0.05, seed=4)


def test_bad_input_exits_2(cli, tmp_path, good_frame):
    cases = {
        "missing column": (good_frame.drop(columns=["canopy_e [m]"]), "no canopy columns"),
        "too few samples": (good_frame.iloc[:20], "too few samples"),
        "too short": (good_frame.iloc[:40], "no oscillation found"),
        "non-monotonic time": (good_frame.iloc[[*range(10), 5, *range(10, 60)]],
                               "not strictly increasing"),
    }
    rng = np.random.default_rng(0)
    noise = good_frame.copy()
    for c in noise.columns[1:]:
        noise[c] = good_frame[c].mean() + rng.standard_normal(len(noise))
    noise["canopy_d [m]"] -= 70.0
    cases["pure noise"] = (noise, "no oscillation found")
    swapped = good_frame.rename(columns=lambda c: c.replace("capsule", "x").replace(
        "canopy", "capsule").replace("x", "canopy"))
    cases["capsule above the cluster"] = (swapped, "not below the cluster")
    for what, (df, message) in cases.items():
        code, out, err = cli("identify", _write(tmp_path, df))
        assert code == 2, what
        assert message in err, what
        assert out == "" and "Traceback" not in err
    code, _, err = cli("identify", tmp_path / "nothing.csv")
    assert code == 2 and "no such file" in err
    code, _, err = cli("identify", DROP_TEST, "--config", tmp_path / "nothing.toml")
    assert code == 2 and "cannot read" in err


def test_fragmented_record_is_refused(tmp_path, good_frame):
    gaps = tuple((s, s + 3.0) for s in np.arange(3.0, 80.0, 6.0))
    ts = closed_form_response(preset("a"), np.arange(0.0, 80.0, 0.02))
    df = synthetic_flight_data(ts, rate=5.0, noise=0.05, gaps=gaps, seed=4)
    with pytest.raises(ChutedynError, match="too fragmented"):
        identify(read_trajectory(_write(tmp_path, df)))


@pytest.mark.parametrize("option, value", [("cutoff_factor", 1.0), ("gap_factor", np.nan),
                                           ("outlier_threshold", 1.0)])
def test_bad_options(drop_test, option, value):
    tr = read_trajectory(DROP_TEST)
    with pytest.raises(ChutedynError, match=option):
        identify(tr, **{option: value})


def test_parquet_equals_csv(tmp_path, good_frame):
    good_frame.to_parquet(tmp_path / "g.parquet")
    good_frame.to_csv(tmp_path / "g.csv", index=False)
    a = identify_file(tmp_path / "g.parquet").to_dict("si")
    b = identify_file(tmp_path / "g.csv").to_dict("si")
    a["data"].pop("source"), b["data"].pop("source")
    assert a["L_L"]["value"] == pytest.approx(b["L_L"]["value"], rel=1e-9)
    assert isinstance(pd.read_parquet(tmp_path / "g.parquet"), pd.DataFrame)


@pytest.mark.parametrize("units, ft", [("us", 0.3048), ("si", 1.0)])
def test_every_part_of_the_result_converts_in_both_unit_systems(drop_test, units, ft):
    r, length = drop_test, "ft" if units == "us" else "m"
    d = r.to_dict(units)
    json.dumps(d, allow_nan=False)
    assert d["L_L"]["value"] * ft == pytest.approx(r.pivot.L_L)
    assert d["L_L"]["sigma"] * ft == pytest.approx(r.pivot.L_L_sigma)
    assert d["model"] == r.model.to_dict(units) and d["coupled"] == r.coupled.to_dict(units)
    assert d["model"]["L_L_eq41"]["value"] * ft == pytest.approx(r.model.L_L_eq41)
    assert d["coupled"]["C_N_alpha"] == {"value": pytest.approx(r.coupled.C_N_alpha),
                                         "unit": "1/rad",
                                         "sigma": pytest.approx(r.coupled.C_N_alpha_sigma)}
    row = r.to_pandas(units)
    assert len(row) == 1 and row[f"L_L [{length}]"].iloc[0] * ft == pytest.approx(r.pivot.L_L)
    assert row[f"model.L_L_inferred_sigma [{length}]"].iloc[0] * ft == pytest.approx(
        r.model.L_L_inferred_sigma)
    assert row["data.samples"].iloc[0] == r.samples
    assert r.model.to_pandas(units)["damping_total [s/rad]"].iloc[0] == pytest.approx(
        r.model.damping_total)
    assert r.coupled.to_pandas(units)["residual"].iloc[0] == r.coupled.residual
    pivot = r.pivot.to_dict(units)
    assert pivot["transverse"] and pivot["samples"] == r.pivot.samples
    assert pivot["profile"]["s"]["value"][-1] * ft == pytest.approx(r.pivot.s[-1])
    profile = r.pivot.to_pandas(units)
    np.testing.assert_allclose(profile[f"s [{length}]"] * ft, r.pivot.s)
    np.testing.assert_allclose(profile[f"rms [{length}/s^2]"] * ft, r.pivot.rms)
    fit = r.fit.to_dict(units)
    assert fit["kind"] == "angle" and fit["amplitude"]["unit"] == "deg"
    assert fit["amplitude"]["value"] == pytest.approx(np.degrees(r.fit.amplitude))
    assert fit["b"] == {"value": pytest.approx(r.fit.b), "unit": "1/s",
                        "sigma": pytest.approx(r.fit.sigma("b"))}
    assert fit["period"]["value"] == pytest.approx(r.fit.period)
    assert np.diag(fit["correlation"]) == pytest.approx(np.ones(5))
    assert r.fit.to_pandas(units)["C1_sigma [deg]"].iloc[0] == pytest.approx(
        np.degrees(r.fit.sigma("C1")))


def test_the_swing_angle_converts_in_both_unit_systems():
    from chutedyn.flight.identify.swing import swing_angle

    t = np.linspace(0.0, 20.0, 50)
    canopy = np.zeros((50, 3))
    capsule = np.column_stack([10 * np.sin(0.3 * np.sin(t)), np.zeros(50),
                               10 * np.cos(0.3 * np.sin(t))])
    swing = swing_angle(capsule, canopy)
    for units, ft in (("us", 0.3048), ("si", 1.0)):
        d = swing.to_dict(units)
        json.dumps(d, allow_nan=False)
        np.testing.assert_allclose(d["theta"]["value"], np.degrees(swing.theta))
        assert d["length"]["value"][0] * ft == pytest.approx(10.0)
        assert d["in_plane_fraction"] == swing.in_plane_fraction
        df = swing.to_pandas(units)
        np.testing.assert_allclose(df[f"length [{'ft' if units == 'us' else 'm'}]"] * ft,
                                   swing.length)
        np.testing.assert_allclose(df["phi [deg]"], np.degrees(swing.phi))
