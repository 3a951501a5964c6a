"""chutedyn.model.aero_tables: coefficient tables read from files, by name or path, and handed to
the numeric core."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.base.errors import ChutedynError
from chutedyn.core import aero_models
from chutedyn.model.aero_tables import TABLES, canopy_model, cubic_ceiling, envelope, read_table


@pytest.mark.parametrize("name", list(TABLES))
def test_a_shipped_table_by_name_is_the_core_parse_of_its_file(name):
    from importlib import resources

    m = read_table(name)
    text = resources.files("chutedyn").joinpath("data", TABLES[name][0]).read_text("utf-8")
    assert m.kind == "table" and m.name == TABLES[name][0]
    np.testing.assert_array_equal(m.table, aero_models.parse_table(text).table)


def test_a_table_file_by_path(tmp_path):
    path = tmp_path / "mine.csv"
    path.write_text("alpha [deg],C_N,C_A\n0,0,1\n10,0.2,0.9\n")
    m = read_table(path)
    assert m.name == "mine.csv"
    assert m(math.radians(5.0))[0] == pytest.approx(0.1)


def test_a_bad_table_file_names_its_path(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("a,b,c\n0,0,1\n")
    with pytest.raises(ChutedynError, match=r"bad\.csv: the header"):
        read_table(path)


def test_missing_table_file_is_reported(tmp_path):
    with pytest.raises(ChutedynError, match="cannot read"):
        read_table(tmp_path / "none.csv")


def test_the_canopy_model_reads_tables_and_calibrates_the_analytic_models():
    model, kappa = canopy_model("unstable", 0.1, 0.5, 0.85, 0.2)
    assert (model.kind, kappa) == ("table", 1.0)
    psi = math.radians(12.0)
    model, kappa = canopy_model("cubic", 0.2, 0.5, 0.85, psi)
    alpha_t = math.acos(math.cos(0.2) * math.cos(psi))
    core, core_kappa = aero_models.canopy_model("cubic", 0.2, 0.5, 0.85, psi,
                                                c_n_max=cubic_ceiling(alpha_t))
    assert kappa == pytest.approx(core_kappa)
    assert model.c_n_max == core.c_n_max == cubic_ceiling(alpha_t)
    with pytest.raises(ChutedynError, match="c_n_max = None"):
        aero_models.canopy_model("cubic", 0.2, 0.5, 0.85, psi)


@settings(max_examples=40, deadline=None)
@given(a0=st.floats(0.01, 0.8), k=st.floats(0.05, 5.0), psi=st.floats(0.0, 0.5),
       x=st.floats(0.0, 1.0))
def test_calibrated_cubic_stays_inside_the_tables_envelope_beyond_twice_its_trim(a0, k, psi, x):
    """The ``cubic`` canopy of [aero] at a flyout: its trim alpha_t and slope kappa
    C_N_alpha (the calibration to first order), and ``|C_N|`` at most the shipped tables'
    envelope beyond ``2 alpha_t``."""
    model, kappa = canopy_model("cubic", a0, k, 0.85, psi)
    alpha_t = math.acos(math.cos(a0) * math.cos(psi))
    assert model.trims() == pytest.approx([alpha_t])
    h = 1e-7 * alpha_t
    assert (model(alpha_t + h)[0] - model(alpha_t - h)[0]) / (2 * h) == pytest.approx(
        kappa * k, rel=1e-6)
    alpha = 2 * alpha_t + x * (math.pi - 2 * alpha_t)
    for a in (alpha, -alpha):
        assert abs(float(model(a)[0])) <= float(envelope(a)) + 1e-12


def test_the_cubic_ceiling_is_the_least_envelope_beyond_twice_the_trim():
    grid = np.radians(np.linspace(0.0, 90.0, 90001))
    env = envelope(grid)
    for a0 in np.radians([1.0, 5.0, 10.0, 14.1, 15.3, 20.0, 25.0, 40.0]):
        least = env[grid >= 2 * a0].min()
        assert least - 1e-6 <= cubic_ceiling(a0) <= least
    # the paper's trim of 10 deg: the stable table's C_N at 20 deg
    assert cubic_ceiling(math.radians(10.0)) == pytest.approx(0.09182, abs=1e-12)
