"""The deployment of the multibody model: reefed stages, inflation, opening loads."""

from __future__ import annotations

import math

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.base.errors import ChutedynError, ConfigError
from chutedyn.core.signals import upward_crossings
from chutedyn.model.config import scenario_from_dict
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import DeploymentParameters, DeploymentStage
from chutedyn.model.presets import preset_dict
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.simulate import fly
from chutedyn.simulation.simulate import simulate

SOLVER = SolverOptions(dt_out=0.05).for_model("multibody")

#: (C_N_alpha_dot)_tot [s/rad] of case a that makes each canopy's own unsteady derivative
#: about 0 (Eq. 25 solved: -C_N_alpha L_C / V_inf is -3.0 s/rad): with the paper's 0, each
#: canopy's derivative is negative, and a reefed canopy, light for its drag, swings out
#: about its riser at line-stretch speeds (docs/deployment.md).
DAMPED = "3.0 s/rad"


def _stages(delay: str = "0 s"):
    return (DeploymentStage(drag_area=0.1, trigger_time="0 s", fill_constant=4.0),
            DeploymentStage(drag_area=1.0, trigger_time="6 s", fill_constant=2.0,
                            exponent=2.0, delays=("0 s", delay)))


def _case_a(deployment=None, damping=DAMPED):
    s = preset("a")
    s = s.replace(aero=s.aero.replace(damping_total=damping))
    return s.replace(deployment=deployment)


def _line_stretch(scenario, until, speed="150 ft/s", theta_dot="0 rad/s", solver=SOLVER,
                  options=None):
    return fly(scenario, options or ModelOptions(), solver,
               InitialCondition(altitude="6000 ft", velocity=("0 ft/s", speed),
                                theta_dot=theta_dot), until, start="line-stretch")


def test_a_schedule_open_from_the_start_flies_the_open_model_bit_for_bit():
    """One stage at the full drag area from t = 0 with no fill: the deployment's code path
    (time-dependent drag area, entrapped air ~ f^1.5, the intake term, the contact scaled by
    the fractions, the segmented flight) computes every force as the open model does."""
    scenario = preset("a")
    full = DeploymentParameters(stages=(
        DeploymentStage(drag_area=1.0, trigger_time="0 s", fill_constant=0.0),))
    initial = InitialCondition(altitude="1000 ft", theta="5 deg")
    plain = fly(scenario, ModelOptions(), SOLVER, initial, 40.0)
    deployed = fly(scenario.replace(deployment=full), ModelOptions(), SOLVER, initial, 40.0)
    assert deployed.model.deployed and not plain.model.deployed
    np.testing.assert_array_equal(deployed.t, plain.t)
    for name in plain.series.columns:
        np.testing.assert_allclose(deployed.series[name], plain.series[name], rtol=1e-15,
                                   atol=1e-15, err_msg=name)
    assert np.all(deployed.series["CDS_frac_1"] == 1.0)


def test_without_a_schedule_the_model_does_not_read_the_time():
    model = build_model(preset("a"))
    M = model.compiled
    y = np.linspace(-3.0, 3.0, model.state_size)
    y[model.base(0) + 2] -= 70.0
    y[model.base(1) + 2] -= 60.0
    out = [np.empty(model.state_size) for _ in range(2)]
    ph.evaluate(y, M, out[0], np.empty((model.n, ph.ND)))
    ph.evaluate_at(12.5, y, M, out[1], np.empty((model.n, ph.ND)))
    np.testing.assert_array_equal(out[0], out[1])


def test_area_fraction_follows_the_stages():
    """The power law between a stage's start fraction and its end, held after the fill."""
    P = np.zeros(ph.NP + ph.NS * 2)
    P[ph.P_N], P[ph.P_NSTAGE] = 1, 2
    rows = P[ph.NP:].reshape(2, ph.NS)
    rows[0, [ph.S_START, ph.S_FILL, ph.S_FROM, ph.S_TO, ph.S_EXP]] = 0.0, 2.0, 0.0, 0.2, 1.0
    rows[1, [ph.S_START, ph.S_FILL, ph.S_FROM, ph.S_TO, ph.S_EXP]] = 5.0, 4.0, 0.2, 1.0, 2.0
    frac = ph.area_fraction.py_func
    assert frac(1.0, P, 0, 2) == pytest.approx((0.1, 0.1))
    assert frac(3.0, P, 0, 2) == (0.2, 0.0)
    assert frac(7.0, P, 0, 2) == pytest.approx((0.2 + 0.8 * 0.25, 0.8 * 2 * 0.5 / 4.0))
    assert frac(9.5, P, 0, 2) == (1.0, 0.0)
    assert frac(-1.0, P, 0, 2) == (0.0, 0.0)
    rows[1, ph.S_START] = math.inf  # a stage the canopy never reaches
    assert frac(math.inf, P, 0, 2) == (0.2, 0.0)


def _heavy_payload_doc(parachute_mass: str, damping: str, stage: dict) -> dict:
    """The scenario document of one canopy of 10 m^2 (C_A = 0.85, no normal force at
    alpha = 0; ``parachute_mass`` its mass with its entrapped air, 0.1 N dry) under a
    capsule of 1e7 kg, with a gravity of 1e-3 m/s^2 so that no weight matters, a stiff
    riser with ``damping``, and one deployment stage from packed to open (``stage``: its
    fill)."""
    return {"system": {"parachute_count": 1, "reference_area": "10 m^2",
                       "riser_length": "20 m", "capsule_weight": "1e4 N",
                       "parachute_dry_weight": "0.1 N", "parachute_mass": parachute_mass,
                       "gravity": "1e-3 m/s^2"},
            "aero": {"axial_force_coefficient": 0.85, "normal_force_slope": "0.85 1/rad",
                     "damping_total": "0 s/rad", "trim_angle": "0 deg"},
            "flight": {"airspeed": "44 m/s"},  # rho about 1.2 kg/m^3
            "riser": {"stiffness": "1e6 N/m", "damping": damping},
            "cluster": {"flyout_angle": "0 deg"},
            "deployment": {"stages": [{"drag_area": 1.0, "trigger_time": "0 s", **stage}]}}


def _step_scenario(damping: str):
    """One canopy (no entrapped air, no normal force at alpha = 0) under a capsule of 1e7
    kg, with a gravity of 1e-3 m/s^2 so that neither weight matters."""
    return scenario_from_dict(_heavy_payload_doc("100 kg", damping, {"fill_constant": 0.0}),
                              source="step")


@pytest.mark.parametrize("damping", ["0 N*s/m", "2000 N*s/m"])
def test_a_drag_area_stepped_on_an_infinitely_heavy_payload_gives_the_spring_s_peak(damping):
    """The closed-form opening load of a canopy opened instantly at line stretch under an
    infinitely heavy payload moving at constant speed V.

    The riser's stretch x obeys m x'' + c x' + k x = D(V - x') with the canopy's drag
    D(u) = (1/2) rho u^2 S C_A; to first order in x'/V, D(V - x') = D0 - (2 D0 / V) x', so
    m x'' + (c + 2 D0 / V) x' + k x = D0 from rest: the suddenly applied force on a
    spring-damper-mass. With damping ratio zeta = (c + 2 D0 / V) / (2 sqrt(k m)) and
    w = sqrt(k / m), x = (D0 / k)(1 - e^(-zeta w t)(cos(w_d t) + zeta w / w_d sin(w_d t))),
    w_d = w sqrt(1 - zeta^2). The tension k x + c x' is the same expression's; without riser
    damping its peak is D0 (1 + exp(-zeta pi / sqrt(1 - zeta^2))), twice the drag for no
    damping at all. Here the peak of k x + c x' is taken on a fine grid of the closed form.
    """
    scenario = _step_scenario(damping)
    V = 50.0
    fine = SolverOptions(dt_out=1e-4, rtol=1e-10, atol=1e-10).for_model("multibody")
    run = fly(scenario, ModelOptions(aero="linear"), fine,
              InitialCondition.si(altitude=3000.0, theta_dot=0.0, velocity=(0.0, V)), 0.05,
              start="line-stretch")
    model = run.model
    rho = float(model.environment.density(3000.0))
    d0 = 0.5 * rho * V**2 * model.P[ph.P_S] * model.P[ph.P_CA]
    k, c, m = model.P[ph.P_K], model.P[ph.P_C], model.P[ph.P_MDRY]
    w = math.sqrt(k / m)
    zeta = (c + 2 * d0 / V) / (2 * math.sqrt(k * m))
    wd = w * math.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 0.05, 200001)
    decay = np.exp(-zeta * w * t)
    x = d0 / k * (1 - decay * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t)))
    xdot = d0 / k * decay * (w**2 / wd) * np.sin(wd * t)
    expected = float(np.max(k * x + c * xdot))
    if c == 0.0:
        assert expected == pytest.approx(d0 * (1 + math.exp(-zeta * math.pi
                                                            / math.sqrt(1 - zeta**2))))
    assert run.loads.peak[0, 0] == pytest.approx(expected, rel=1e-3)
    assert run.loads.peak[0, 0] > 1.5 * d0


def test_after_the_last_stage_the_cluster_descends_as_trimmed():
    """From line stretch through a reefed stage to full open: the descent rate and the
    pendulum period come back to those of the open cluster's trim and of a run from it."""
    scenario = _case_a(DeploymentParameters(stages=_stages()))
    run = _line_stretch(scenario, 120.0, theta_dot="0.05 rad/s")
    s = run.series
    late = s.t > 40.0
    assert np.mean(s["v_PL_n3"][late]) == pytest.approx(run.trim.descent_rate, rel=2e-3)
    assert np.mean(s["T_1"][late]) == pytest.approx(run.trim.tension[0], rel=5e-3)
    ref = fly(_case_a(), ModelOptions(), SOLVER,
              InitialCondition(altitude="6000 ft", theta_dot="0.05 rad/s"), 120.0)
    periods = [np.mean(np.diff(upward_crossings(r.t[r.t > 40.0],
                                                r.series["theta"][r.t > 40.0])))
               for r in (run, ref)]
    assert periods[0] == pytest.approx(periods[1], rel=0.01)


def test_the_loads_of_a_cluster_with_a_late_canopy():
    symmetric = _line_stretch(_case_a(DeploymentParameters(stages=_stages())), 15.0)
    late = _line_stretch(_case_a(DeploymentParameters(stages=_stages("0.5 s"))), 15.0)
    loads = symmetric.loads
    assert loads.peak.shape == (2, 2)
    np.testing.assert_allclose(loads.imbalance, 1.0, rtol=1e-9)
    np.testing.assert_array_equal(late.loads.start, [[0.0, 6.0], [0.0, 6.5]])
    assert late.loads.imbalance[1] > 1.05  # the first canopy open takes more of the load
    np.testing.assert_allclose(loads.opening_load_factor, loads.peak / loads.steady[:, None])
    assert np.all(loads.opening_load_factor > 1.0)
    # the fill times: n D_0 / V with the airspeed at the stage's start
    d0 = math.sqrt(4 * symmetric.model.scenario.system.reference_area / math.pi)
    assert loads.fill_time[0, 0] == pytest.approx(4.0 * d0 / (150 * 0.3048), rel=1e-9)
    table = loads.to_pandas("si")
    assert table.shape == (4, 9) and table.index.names == ["canopy", "stage"]
    assert symmetric.to_dict("si")["loads"]["peak"]["unit"] == "N"
    assert late.series["T_1"].max() == pytest.approx(late.loads.peak.max(), rel=0.02)


def test_a_canopy_that_never_opens():
    dep = DeploymentParameters(stages=_stages()[:1] + (
        DeploymentStage(drag_area=1.0, trigger_time="6 s", fill_constant=2.0),),
        opened_stages=(2, 1))
    run = _line_stretch(_case_a(dep), 12.0)
    s = run.series
    assert s["CDS_frac_2"][-1] == pytest.approx(0.1) and s["CDS_frac_1"][-1] == 1.0
    assert run.loads.start[1, 1] == math.inf and math.isnan(run.loads.peak[1, 1])


def test_the_choices_that_do_not_fly_a_deployment_are_refused():
    scenario = _case_a(DeploymentParameters(stages=_stages()))
    with pytest.raises(ChutedynError, match="dumbbell model"):
        simulate(scenario, "dumbbell")
    with pytest.raises(ChutedynError, match="start = 'deploy'"):
        simulate(preset("a"), "multibody", start="deploy")
    three = DeploymentParameters(stages=(DeploymentStage(
        drag_area=1.0, trigger_time="0 s", fill_constant=1.0, delays=("0 s",) * 3),))
    with pytest.raises(ConfigError, match=r"stages\[0\].delays"):
        build_model(scenario.replace(deployment=three))
    first_late = DeploymentParameters(stages=(
        DeploymentStage(drag_area=0.1, trigger_time="0 s", fill_constant=4.0,
                        delays=("0 s", "7 s")),) + _stages()[1:])
    with pytest.raises(ConfigError, match="canopy 2's stages start at 7, 6 s"):
        build_model(scenario.replace(deployment=first_late))


def test_a_scenario_file_with_a_deployment_section_simulates():
    doc = preset_dict("a")
    doc["aero"]["damping_total"] = DAMPED
    doc["deployment"] = {"stages": [
        {"drag_area": 0.1, "trigger_time": "0 s", "fill_constant": 4},
        {"drag_area": 1.0, "trigger_time": "6 s", "fill_constant": 2, "exponent": 2}]}
    sim = simulate(scenario_from_dict(doc), "multibody", until=10.0, start="line-stretch",
                   initial=InitialCondition(altitude="6000 ft",
                                            velocity=("0 ft/s", "150 ft/s")))
    assert sim.loads is not None and sim.meta["start"] == "line-stretch"
    assert "loads" in sim.to_dict("us")


def test_line_stretch_starts_the_risers_taut_and_unloaded_on_the_output_grid():
    """Without a schedule the canopies are open at line stretch; with one, the run's rows
    are the one output grid whatever the segments (stage starts at 0, 6 and 6.5 s, fill ends
    between grid points)."""
    open_run = _line_stretch(_case_a(), 2.0)
    s = open_run.series
    np.testing.assert_allclose([s["l_1"][0], s["l_2"][0]], open_run.model.l0, rtol=1e-12)
    assert s["T_1"][0] == pytest.approx(0.0, abs=1e-6) and s["T_1"].max() > 1e4
    run = _line_stretch(_case_a(DeploymentParameters(stages=_stages("0.5 s"))), 10.0)
    np.testing.assert_allclose(run.t, np.arange(len(run.t)) * SOLVER.dt_out, atol=1e-9)


def test_the_stages_marked_on_a_figure_are_each_stages_first_start():
    """:func:`chutedyn.simulation.plots.stage_starts`: per stage the earliest canopy's start;
    a stage no canopy reaches (``inf``) is not marked, nor one that starts with the next."""
    from chutedyn.simulation.plots import stage_starts

    start = np.array([[0.0, 6.5, np.inf], [0.0, 6.0, np.inf]])
    assert stage_starts(start) == [(1, 0.0), (2, 6.0)]
    # a run from stage 2: stage 1 "starts" with it, at t = 0, and is not flown
    assert stage_starts(np.array([[0.0, 0.0, 5.0], [0.0, 0.5, 5.0]])) == [(2, 0.0), (3, 5.0)]
