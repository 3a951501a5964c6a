"""The shipped US Standard Atmosphere 1976 density table: ambiance's values, bit for bit,
and the environment built from it the same as from ambiance."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import chutedyn
from chutedyn.core.atmosphere import (
    TABLE_STEP,
    US1976_RANGE,
    make_environment,
    table_grid,
    us1976_density,
    us1976_grid,
)
from chutedyn.model.us1976_table import us1976_table, write_us1976_table


def test_the_shipped_table_is_ambiances_density_at_every_grid_point():
    h0, dh, rho = us1976_table()
    grid = table_grid(*us1976_grid())
    assert (h0, dh, rho.size) == (grid[0], TABLE_STEP, grid.size)
    assert grid[-1] == US1976_RANGE[1]  # up to the top of the model's range
    np.testing.assert_array_equal(rho, us1976_density(grid))
    assert not rho.flags.writeable


def test_the_table_is_written_again_the_same(tmp_path):
    write_us1976_table(tmp_path / "t.npy")
    np.testing.assert_array_equal(np.load(tmp_path / "t.npy"), us1976_table()[2])


def test_an_environment_from_the_table_is_the_one_from_ambiance():
    for h_max, wind in ((3000.0, None), (12000.0, (1.0, -2.0, 0.0)), (US1976_RANGE[1], None)):
        shipped = make_environment("us1976", wind=wind, h_max=h_max, us1976=us1976_table())
        tabulated = make_environment("us1976", wind=wind, h_max=h_max)
        assert (shipped.h0, shipped.dh) == (tabulated.h0, tabulated.dh)
        np.testing.assert_array_equal(shipped.values, tabulated.values)


def test_a_table_on_another_grid_is_not_used():
    h0, dh, rho = us1976_table()
    wrong = (h0, dh, np.full(rho.size, 9.0))
    env = make_environment("us1976", h_max=1000.0, us1976=wrong)
    assert np.all(env.values[:, 0] == 9.0)  # on its own grid a given table is what is used
    other = make_environment("us1976", h_max=1000.0, dh=2.5, us1976=wrong)
    np.testing.assert_array_equal(other.values,
                                  make_environment("us1976", h_max=1000.0, dh=2.5).values)
    short = (h0, dh, np.full(10, 9.0))  # does not reach h_max
    np.testing.assert_array_equal(make_environment("us1976", h_max=1000.0, us1976=short).values,
                                  make_environment("us1976", h_max=1000.0).values)


def test_a_multibody_monte_carlo_chunk_imports_no_ambiance(tmp_path):
    """The multibody model reads the shipped table: a Monte Carlo chunk of the shipped
    multibody study imports neither ambiance nor scipy.optimize."""
    study = Path(chutedyn.__file__).parent / "data" / "montecarlo_multibody.toml"
    code = ("import sys\n"
            "from chutedyn.montecarlo import load_study\n"
            "from chutedyn.montecarlo.sampling import evaluate_chunk\n"
            f"rows = evaluate_chunk(load_study({str(study)!r}), 1, 0, 2)\n"
            "print(rows.num_rows, 'ambiance' in sys.modules, 'scipy.optimize' in sys.modules)\n")
    env = {**os.environ, "PYTHONPATH": str(Path(chutedyn.__file__).parents[1])}
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                         capture_output=True, text=True).stdout
    assert out.split() == ["2", "False", "False"]
