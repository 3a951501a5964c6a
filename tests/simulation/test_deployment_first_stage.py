"""A run from a stage: the steady descent reefed at the stage before, at the stage's start
(docs/deployment.md, "Starting at a stage")."""

from __future__ import annotations

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.base.errors import ChutedynError
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import DeploymentParameters
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.simulate import fly
from chutedyn.simulation.multibody.trim import mass_centre
from chutedyn.simulation.simulate import simulate

SOLVER = SolverOptions(dt_out=0.05).for_model("multibody")
#: The reefed cluster turns slowly about the vertical (docs/multibody.md, "Spin about the
#: vertical"); the warning says so, and is not what is tested here.
pytestmark = pytest.mark.filterwarnings("ignore:the cluster turned")
#: Case a's full-open stage after the reefed one, from line stretch (s).
DISREEF = 40.0


def _case_a(stages, first_stage=1):
    s = preset("a")
    return s.replace(aero=s.aero.replace(damping_total="3.0 s/rad"),
                     deployment=DeploymentParameters.si(stages, first_stage=first_stage))


def _two(first_stage=1, **full):
    return _case_a([{"drag_area": 0.1, "trigger_time": 0.0, "fill_constant": 4.0},
                    {"drag_area": 1.0, "trigger_time": DISREEF, "fill_constant": 2.0,
                     "exponent": 2.0, **full}], first_stage)


def _from_stage(scenario, until, altitude="1300 ft"):
    return fly(scenario, ModelOptions(), SOLVER,
               InitialCondition(altitude=altitude, theta_dot="0 rad/s"), until, start="stage")


def test_a_run_from_a_stage_starts_in_the_reefed_steady_descent():
    """At t = 0 every body's acceleration is the reefed trim's (the fill's rate is 0 at
    its start for j = 2), and the canopies fill from the reefed drag area."""
    run = _from_stage(_two(2), 3.0)
    y0 = run.states[0]
    dy, diag = np.empty_like(y0), np.empty((run.model.n, ph.ND))
    ph.evaluate_at(0.0, y0, run.model.compiled, dy, diag)
    accelerations = np.concatenate([dy[3:6]] + [dy[b + 3:b + 6] for b in
                                                 (run.model.base(i) for i in range(2))])
    assert np.max(np.abs(accelerations)) < 1e-6
    open_trim = fly(_two(), ModelOptions(), SOLVER, InitialCondition(altitude="1300 ft"),
                    0.1).trim
    assert run.trim.descent_rate > 2.5 * open_trim.descent_rate  # reefed at 10 %
    frac = run.series["CDS_frac_1"]
    assert frac[0] == 0.1 and 0.1 < frac[1] < frac[-1]
    loads = run.loads
    np.testing.assert_array_equal(loads.start, [[0.0, 0.0]] * 2)
    assert np.all(loads.fill_time[:, 0] == 0.0) and np.all(np.isnan(loads.peak[:, 0]))
    table = ph.NP + ph.NS  # canopy 1, stage 2
    assert run.model.P[table + ph.S_FROM] == 0.1 and run.model.P[table + ph.S_FILL] > 0.0


def test_the_disreef_from_a_stage_peaks_as_the_settled_run_from_line_stretch():
    """Case a's disreef at 40 s from line stretch, against the same stage flown from the
    reefed trim at the altitude of B* then: the peaks agree to 1e-3 (measured 1.8e-4).
    At 40 s the run from line stretch still carries what is left of the line-stretch snatch
    and the reefed opening, and descends through a density that changes (a quasi-steady
    descent, not the trim at one altitude), which a tighter bound would test instead."""
    line = fly(_two(), ModelOptions(), SOLVER,
               InitialCondition(altitude="6000 ft", velocity=("0 ft/s", "150 ft/s")),
               DISREEF + 8.0, start="line-stretch")
    k = int(np.searchsorted(line.t, DISREEF))
    altitude = -mass_centre(line.model, line.states[k])[2]
    stage = fly(_two(2), ModelOptions(), SOLVER, InitialCondition.si(altitude=altitude), 8.0,
                start="stage")
    np.testing.assert_allclose(stage.loads.peak[:, 1], line.loads.peak[:, 1], rtol=1e-3)
    assert stage.trim.velocity[2] == pytest.approx(line.states[k][5], rel=1e-4)


def test_the_triggers_after_the_first_stage_count_from_its_start():
    stages = [{"drag_area": 0.08, "trigger_time": 0.0, "fill_constant": 4.0},
              {"drag_area": 0.25, "trigger_time": 6.0, "fill_constant": 2.0},
              {"drag_area": 0.5, "trigger_time": 9.0, "fill_constant": 2.0,
               "delays": (0.0, 0.5)},
              {"drag_area": 1.0, "trigger_after": 2.0, "fill_constant": 2.0}]
    run = _from_stage(_case_a(stages, 2), 6.0)
    np.testing.assert_allclose(run.loads.start, [[0.0, 0.0, 3.0, 5.0], [0.0, 0.0, 3.5, 5.5]])
    assert run.series["CDS_frac_1"][0] == 0.08
    stages[3] = {"drag_area": 1.0, "trigger_altitude": 1300 * 0.3048, "fill_constant": 2.0}
    high = _from_stage(_case_a(stages, 3), 4.0, altitude="1500 ft")
    assert high.series["CDS_frac_1"][0] == 0.25 and 0.0 < high.loads.start[0, 3] < 4.0
    np.testing.assert_array_equal(high.loads.start[:, :3], [[0.0, 0.0, 0.0], [0.0, 0.0, 0.5]])


def test_a_run_from_a_stage_needs_a_first_stage_and_that_start():
    with pytest.raises(ChutedynError, match="start = 'stage' is not allowed without"):
        _from_stage(_two(), 1.0)
    with pytest.raises(ChutedynError, match="first_stage = 2 is not allowed with start = "
                                            "'line-stretch'"):
        fly(_two(2), ModelOptions(), SOLVER, InitialCondition(), 1.0, start="line-stretch")
    with pytest.raises(ChutedynError, match="start = 'stage' is not allowed for the dumbbell"):
        simulate(_two(2), "dumbbell", start="stage")
