"""The descent in two compiled calls (:mod:`chutedyn.simulation.multibody.touchdown`) against
:func:`~chutedyn.simulation.multibody.simulate.fly`: the same start, landing and final-window
measures, the same errors."""

import math

import numpy as np
import pytest

from chutedyn import InitialCondition, preset
from chutedyn.base.errors import ChutedynError
from chutedyn.model.options import ModelOptions, SolverOptions
from chutedyn.model.params import DeploymentParameters, DeploymentStage
from chutedyn.simulation.multibody.outputs import plane_angles, swing_angle
from chutedyn.simulation.multibody.simulate import fly
from chutedyn.simulation.multibody.touchdown import descend

SOLVER = SolverOptions(rtol=1e-6, atol=1e-6, trim="compiled").for_model("multibody")
WINDOW = 8.0
LANDING = ("time", "horizontal_speed", "vertical_speed", "swing_angle", "swing_rate",
           "theta", "theta_dot", "peak_tension")


def _both(scenario, options, initial, solver=SOLVER):
    return (descend(scenario, options, solver, initial, WINDOW),
            fly(scenario, options, solver, initial, "ground"))


@pytest.mark.parametrize("capsule", ["particle", pytest.param("rigid", marks=pytest.mark.slow)])
@pytest.mark.filterwarnings("ignore:the cluster turned about the vertical")
def test_the_compiled_descent_is_flys_run_to_the_ground(capsule):
    """From a swing and cross rate in a wind, the start, the end and every measure agree
    with fly's run to round-off (the same functions, compiled and interpreted). The cross
    rate turns the cluster about the vertical, of which fly warns (descend does not: a
    Monte Carlo sample's warnings are not shown)."""
    options = ModelOptions(capsule=capsule).with_wind_si((2.0, -3.0, 0.0))
    initial = InitialCondition.si(250.0, 0.05, 0.03, cross_rate=0.02)
    down, run = _both(preset("a"), options, initial)
    np.testing.assert_allclose(down.start, run.states[0], rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(down.end, run.states[-1], rtol=1e-9, atol=1e-9)
    for name in LANDING:
        assert getattr(down.landing, name) == pytest.approx(getattr(run.landing, name),
                                                            rel=1e-9, abs=1e-12), name
    if capsule == "rigid":
        assert down.landing.tilt == pytest.approx(run.landing.tilt, rel=1e-9)
        assert 0 < down.landing.tilt < math.radians(10)
    else:
        assert math.isnan(down.landing.tilt)
    last = run.states[run.t.searchsorted(run.landing.time - WINDOW):]
    in_plane, out_of_plane = plane_angles(run.model, last)
    assert down.max_swing == pytest.approx(swing_angle(run.model, last).max(), rel=1e-9)
    assert down.max_in_plane == pytest.approx(np.abs(in_plane).max(), rel=1e-9)
    assert down.max_out_of_plane == pytest.approx(np.abs(out_of_plane).max(), rel=1e-9)
    assert down.max_out_of_plane > 1e-3  # the cross rate made a cone


def test_a_given_start_velocity_is_flown_as_fly_flies_it():
    initial = InitialCondition.si(200.0, 0.0, 0.0, (1.5, 9.0))
    down, run = _both(preset("a"), ModelOptions(), initial)
    np.testing.assert_allclose(down.start, run.states[0], rtol=1e-13, atol=1e-12)
    assert down.start[3] != pytest.approx(descend(preset("a"), ModelOptions(), SOLVER,
                                                  InitialCondition.si(200.0, 0.0, 0.0),
                                                  WINDOW).start[3])
    assert down.landing.time == pytest.approx(run.landing.time, rel=1e-9)


def _same_error(solver, initial) -> str:
    """The message with which both descend and fly refuse case a (asserted the same)."""
    with pytest.raises(ChutedynError) as compiled:
        descend(preset("a"), ModelOptions(), solver, initial, WINDOW)
    with pytest.raises(ChutedynError) as interpreted:
        fly(preset("a"), ModelOptions(), solver, initial, "ground")
    assert str(compiled.value) == str(interpreted.value)
    return str(compiled.value)


def test_an_integration_that_stops_is_flys_error():
    solver = SOLVER.replace(max_steps=20)
    initial = InitialCondition.si(250.0, 0.05, 0.03)
    message = _same_error(solver, initial)
    assert "multibody simulation stopped at t = " in message


def test_no_trim_is_flys_error(monkeypatch):
    """A trim search allowed no iteration leaves its guess's residual: both refuse it with
    the same message."""
    from chutedyn.simulation.multibody import touchdown, trim

    for module in (touchdown, trim):
        monkeypatch.setattr(module, "GAUSS_NEWTON", (0, *trim.GAUSS_NEWTON[1:]))
    initial = InitialCondition.si(250.0, 0.0, 0.0)
    assert _same_error(SOLVER, initial).startswith("no steady descent found at altitude")


def test_a_deployment_is_refused():
    dep = DeploymentParameters(stages=(
        DeploymentStage(drag_area=1.0, trigger_time="0 s", fill_constant=0.0),))
    with pytest.raises(ChutedynError, match=r"\[deployment\] section is flown by fly\(\)"):
        descend(preset("a").replace(deployment=dep), ModelOptions(), SOLVER,
                InitialCondition.si(250.0, 0.0, 0.0), WINDOW)
