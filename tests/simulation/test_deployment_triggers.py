"""The triggers of a deployment stage: a time from line stretch, a time after the stage
before, the capsule's altitude (docs/deployment.md, "Triggers")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import DeploymentParameters, DeploymentStage
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.simulate import fly

SOLVER = SolverOptions(dt_out=0.05).for_model("multibody")
#: The reefed cluster turns slowly about the vertical in these short runs (docs/multibody.md,
#: "Spin about the vertical"); the warning says so, and is not what is tested here.
pytestmark = pytest.mark.filterwarnings("ignore:the cluster turned")
FT = 0.3048


def _case_a(*stages, **section):
    """Case a (its canopies' own unsteady derivative about 0, test_deployment.py) with
    the stages given as keyword dictionaries of DeploymentStage.si."""
    s = preset("a")
    return s.replace(aero=s.aero.replace(damping_total="3.0 s/rad"),
                     deployment=DeploymentParameters.si(stages, **section))


def _reefed(**trigger):
    return {"drag_area": 0.1, "fill_constant": 4.0, **(trigger or {"trigger_time": 0.0})}


def _open(delays=None, **trigger):
    return {"drag_area": 1.0, "fill_constant": 2.0, "exponent": 2.0, "delays": delays,
            **trigger}


def _fly(scenario, until, altitude="6000 ft"):
    return fly(scenario, ModelOptions(), SOLVER,
               InitialCondition(altitude=altitude, velocity=("0 ft/s", "150 ft/s")), until,
               start="line-stretch")


def _same_run(a, b, rtol):
    for name in ("start", "fill_time", "peak"):
        np.testing.assert_allclose(getattr(a.loads, name), getattr(b.loads, name), rtol=rtol,
                                   err_msg=name)
    np.testing.assert_allclose(a.states, b.states, rtol=rtol, atol=1e-9)


def test_a_stage_after_the_stage_before_starts_at_its_start_plus_the_time():
    """Canopy 2 disreefs 0.5 s late into stage 2; stage 3, 3 s after stage 2 with a delay
    of 0.25 s, starts for it at 2.5 + 3 + 0.25 s: the run is the one with stage 3 at 5 s
    from line stretch and canopy 2's delay 0.75 s."""
    middle = {"drag_area": 0.3, "fill_constant": 2.0, "trigger_time": 2.0,
              "delays": (0.0, 0.5)}
    after = _fly(_case_a(_reefed(), middle, _open((0.0, 0.25), trigger_after=3.0)), 7.0)
    np.testing.assert_array_equal(after.loads.start, [[0.0, 2.0, 5.0], [0.0, 2.5, 5.75]])
    timed = _fly(_case_a(_reefed(), middle, _open((0.0, 0.75), trigger_time=5.0)), 7.0)
    _same_run(after, timed, rtol=0.0)


def test_an_altitude_starts_the_stage_where_the_capsule_reaches_it():
    """Stage 2 at 5,700 ft (canopy 2 0.5 s late): the capsule's altitude is the trigger's
    at the start (1e-6 m), and the run is the one with stage 2 triggered at that time."""
    h = 5700 * FT
    run = _fly(_case_a(_reefed(), _open((0.0, 0.5), trigger_altitude=h)), 6.0)
    t_k = run.loads.start[0, 1]
    assert 0.5 < t_k < 3.0 and run.loads.start[1, 1] == t_k + 0.5
    timed = _case_a(_reefed(), _open((0.0, 0.5), trigger_time=t_k))
    _same_run(run, _fly(timed, 6.0), rtol=1e-9)
    to_start = _fly(timed, t_k)
    assert to_start.t[-1] == t_k
    assert -to_start.states[-1, 2] == pytest.approx(h, abs=1e-6)
    # the capsule (state 0:3) is below the start altitude's body, the line-stretch start's
    assert -run.states[0, 2] > h and -run.states[-1, 2] < h


def test_an_altitude_reached_before_the_stage_before_starts_with_it():
    """Stage 3 at an altitude the capsule passes in the reefed stage 1: it starts with
    stage 2 (at 3 s), which holds for no time, and the canopy fills to stage 3's area."""
    middle = {"drag_area": 0.3, "fill_constant": 2.0, "trigger_time": 3.0}
    run = _fly(_case_a(_reefed(), middle, _open(trigger_altitude=5800 * FT)), 6.0)
    np.testing.assert_array_equal(run.loads.start, [[0.0, 3.0, 3.0]] * 2)
    assert np.all(np.isnan(run.loads.peak[:, 1])) and np.all(run.loads.peak[:, 2] > 0.0)
    assert run.series["CDS_frac_1"][-1] == 1.0
    assert np.all(run.series["CDS_frac_1"] <= 1.0)
    # a time that comes before an altitude-triggered stage before it: it starts with it
    waits = _fly(_case_a(_reefed(), {**middle, "trigger_time": None, "trigger_altitude":
                                     5800 * FT}, _open(trigger_time=0.2)), 3.0)
    start = waits.loads.start
    assert start[0, 1] > 0.2 and np.all(start[:, 2] == start[0, 1])
    # an altitude above the start: the stage starts at line stretch
    high = _fly(_case_a(_reefed(trigger_altitude=7000 * FT), _open(trigger_after=2.0)), 3.0)
    np.testing.assert_array_equal(high.loads.start, [[0.0, 2.0]] * 2)


def test_a_ground_run_stops_at_the_ground_and_an_altitude_not_reached_starts_nothing():
    scenario = _case_a(_reefed(), _open(trigger_altitude=600 * FT))
    landed = _fly(scenario, "ground", altitude="1000 ft")
    assert landed.landing is not None and landed.meta["status"] == "the capsule reached the ground"
    assert -landed.states[-1, 2] == pytest.approx(0.0, abs=1e-6)
    assert 0.0 < landed.loads.start[0, 1] < landed.t[-1]
    assert landed.model.P[ph.P_EVENT_H] == 0.0
    early = _fly(scenario, 1.0, altitude="1000 ft")
    assert np.all(early.loads.start[:, 1] == math.inf) and np.all(np.isnan(early.loads.peak[:, 1]))
    assert early.t[-1] == 1.0


def test_a_schedule_without_altitudes_flies_without_the_altitude_event():
    """The ground event's altitude stays 0 in the model of every run (its default)."""
    run = _fly(_case_a(_reefed(), _open(trigger_after=1.0)), 1.5)
    assert run.model.P[ph.P_EVENT_H] == 0.0 and run.loads.start[0, 1] == 1.0
    assert DeploymentStage.si(drag_area=1.0, trigger_altitude=1000.0, fill_constant=1.0) \
        .trigger_altitude == 1000.0


def test_a_canopy_skipping_into_an_altitude_stage_holds_it_from_its_fill_end():
    """Canopy 1 skips stage 1 and fills to stage 2's drag area; stage 2 comes by altitude
    before that fill ends: canopy 1 holds it from the fill's end, and stage 3, 3 s after
    stage 2, counts from the trigger for both canopies (docs/deployment.md)."""
    scenario = _case_a(_reefed(), {"drag_area": 0.3, "fill_constant": 2.0,
                                   "trigger_altitude": 5850 * FT},
                       _open(trigger_after=3.0), skipped_stages=((1,), ()))
    loads = _fly(scenario, 5.0).loads
    crossing = loads.start[1, 1]
    assert 0.0 < crossing < loads.fill_time[0, 0]
    assert loads.start[0, 1] == loads.fill_time[0, 0] and loads.fill_time[0, 1] == 0.0
    np.testing.assert_array_equal(loads.start[:, 2], crossing + 3.0)
