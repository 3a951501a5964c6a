"""The steady-descent solver runs compiled or interpreted: the same source, the same trim."""

import numpy as np
import pytest

from chutedyn import ModelOptions, SolverOptions, preset
from chutedyn.base.errors import ChutedynError
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.trim import solve_trim


@pytest.mark.parametrize("case", ["a", "f"])
def test_compiled_and_interpreted_trims_agree(case):
    model = build_model(preset(case), ModelOptions())
    a = solve_trim(model, 1371.6, compiled=False)
    b = solve_trim(model, 1371.6, compiled=True)
    np.testing.assert_allclose(a.velocity, b.velocity, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.offsets, b.offsets, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(a.model.l0, b.model.l0, rtol=1e-10)  # l0


@pytest.mark.parametrize("compiled", [False, True])
def test_a_trim_warns_of_nothing(compiled):
    """No warning from the solver's least squares, whatever the NumPy version (NumPy 1
    warns of a ``lstsq`` called without ``rcond``)."""
    import warnings

    model = build_model(preset("a"), ModelOptions())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        solve_trim(model, 1371.6, compiled=compiled)


def test_trim_solver_option_is_checked():
    with pytest.raises(ChutedynError, match="trim = 'fast'"):
        SolverOptions(trim="fast")
