"""chutedyn.aero_tables: coefficient tables read from files, by name or path, and handed to
the numeric core."""

import math

import numpy as np
import pytest

from chutedyn.aero_tables import TABLES, canopy_model, read_table
from chutedyn.core import aero_models
from chutedyn.errors import ChutedynError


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
    assert canopy_model("cubic", 0.2, 0.5, 0.85, psi)[1] == pytest.approx(
        aero_models.canopy_model("cubic", 0.2, 0.5, 0.85, psi)[1])
