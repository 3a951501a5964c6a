"""The apparent-mass study: linearisation against simulation, limits, table, CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from chutedyn import ChutedynError, preset
from chutedyn.app.cli import main
from chutedyn.stability.modes import modal_analysis
from chutedyn.studies.apparent_mass import (
    COLUMNS,
    NORMAL_COEFFICIENTS,
    apparent_mass_effect,
    normal_coefficient_sweep,
)


@pytest.fixture(scope="module")
def effect():
    return apparent_mass_effect([preset("a"), preset("f")], multibody=False, duration=60.0)


def test_linearisation_matches_the_fit_to_a_simulation(effect):
    assert np.allclose(effect["period_fit_on"], effect["period_on"], rtol=5e-3)
    assert np.allclose(effect["b_fit_on"], effect["b_on"], atol=1e-3)
    # and the fit would see the apparent mass left out
    assert np.all(np.abs(effect["period_on"] / effect["period_off"] - 1) > 2e-2)


def test_without_apparent_mass_the_study_is_the_modal_analysis(effect):
    for i, case in enumerate("af"):
        pend = modal_analysis(preset(case)).pendulum
        assert effect["period_off"][i] == 2 * np.pi / pend.omega_d
        assert effect["b_off"][i] == pend.b


def test_apparent_masses_are_the_coefficients_times_the_entrapped_air(effect):
    s = preset("a").system
    m_air = s.parachute_mass - s.parachute_dry_weight / s.gravity
    assert effect["m_axial"] == pytest.approx(effect["k_a"] * m_air, rel=1e-12)
    assert effect["m_normal"] == pytest.approx(effect["k_n"] * m_air, rel=1e-12)


def test_table_has_units_in_every_column_and_nan_without_multibody(effect):
    df = effect.to_pandas("si")
    assert list(df["scenario"]) == ["a", "f"]
    assert len(df.columns) == len(COLUMNS) + 1
    assert "period_on [s]" in df and "b_on [1/s]" in df and "L_L_on [m]" in df
    assert "L_L_on [ft]" in effect.to_pandas("us")
    assert df["period_multibody_on [s]"].isna().all()


def test_sweep_at_zero_coefficients_is_the_paper_model_and_rises_with_k_n(effect):
    sweep = normal_coefficient_sweep([preset("a")], [0.0, 0.5, 1.0], axial=0.0)
    assert sweep.period[0, 0] == effect["period_off"][0]  # k = 0: bit for bit
    assert sweep.b[0, 0] == effect["b_off"][0]
    assert np.all(np.diff(sweep.period[0]) > 0)
    with pytest.raises(ChutedynError, match="k_n"):
        normal_coefficient_sweep([preset("a")], [])
    with pytest.raises(ChutedynError, match="normal_coefficient"):
        normal_coefficient_sweep([preset("a")], [-0.5])


def test_study_needs_the_section():
    with pytest.raises(ChutedynError, match=r"\[apparent_mass\]"):
        apparent_mass_effect([preset("a").replace(apparent_mass=None)], multibody=False)


def test_cli_study_writes_the_table_and_figures(tmp_path, capsys):
    out = tmp_path / "am"
    assert main(["study", "apparent-mass", "--case", "b", "--out", str(out),
                 "--duration", "45", "--no-multibody", "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "period_on [s]" in printed and "wrote" in printed
    for name in ("apparent_mass.csv", "apparent_mass.png", "apparent_mass_sweep.png"):
        assert (out / name).stat().st_size > 0
    header = (out / "apparent_mass.csv").read_text().splitlines()[0]
    assert "period_on [s]" in header and "L_L_on [ft]" in header


def test_cli_study_refuses_a_bad_duration(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["study", "apparent-mass", "--case", "b", "--out", str(tmp_path),
              "--duration", "-3"])
    assert exc.value.code == 2
    assert "--duration" in capsys.readouterr().err


@pytest.mark.parametrize("units, length", [("si", "m"), ("us", "ft")])
def test_the_results_convert_in_both_unit_systems(effect, units, length):
    scale = 1.0 if units == "si" else 1 / 0.3048
    data = json.loads(json.dumps(effect.to_dict(units)))
    assert data["duration"] == {"value": 60.0, "unit": "s"} and data["notes"] == []
    a, f = data["rows"]
    assert (a["scenario"], f["scenario"]) == ("a", "f")
    assert a["L_L_on"] == {"value": pytest.approx(effect["L_L_on"][0] * scale), "unit": length}
    assert a["b_multibody_on"] == {"value": None, "unit": "1/s"}  # not flown
    assert a["k_n"]["unit"] == "-"
    sweep = normal_coefficient_sweep([preset("a"), preset("f")], [0.0, 0.5, 1.0])
    df = sweep.to_pandas(units)
    assert list(df["scenario"]) == ["a"] * 3 + ["f"] * 3
    assert df["k_n [-]"].tolist() == [0.0, 0.5, 1.0] * 2
    assert df["period [s]"].to_numpy() == pytest.approx(sweep.period.ravel())
    assert df["k_n_scenario [-]"].iloc[-1] == sweep.reference[1]
    rows = json.loads(json.dumps(sweep.to_dict(units)))["rows"]
    assert rows[4]["b"] == {"value": pytest.approx(sweep.b[1, 1]), "unit": "1/s"}


def test_the_sweep_runs_over_its_own_coefficients_unless_given_others():
    sweep = normal_coefficient_sweep([preset("a")])
    assert sweep.k_n == pytest.approx(NORMAL_COEFFICIENTS)
    assert NORMAL_COEFFICIENTS[0] == 0.0 and NORMAL_COEFFICIENTS[-1] == 1.0
