"""The multibody-landing runner: the model called as it is, its frame, the cluster, errors."""

import math
from importlib import resources

import numpy as np
import pandas as pd
import pytest

from chutedyn import InitialCondition, preset, simulate
from chutedyn.montecarlo import ResultStore, load_study, resolve_runner, run_montecarlo
from chutedyn.montecarlo.multibody_landing import (
    MAX_STEPS,
    MULTIBODY_LANDING,
    MULTIBODY_LANDING_RIGID,
    OPTIONS,
    SOLVER,
    TOLERANCE,
    multibody_runner,
)
from chutedyn.montecarlo.sampling import column, evaluate, evaluate_chunk
from chutedyn.montecarlo.spec import MonteCarloSpec, Study
from chutedyn.simulation.multibody.model import build_model

EXAMPLE = resources.files("chutedyn") / "data" / "montecarlo_multibody.toml"

#: n1 to the north (swing_azimuth 0): n2 points east and the map components are exact.
INPUTS = dict(altitude=250.0, initial_swing_angle=0.05, initial_swing_rate=0.03,
              initial_cross_rate=0.0, wind_speed=4.0, wind_direction=math.radians(30.0),
              swing_azimuth=0.0, final_window=8.0)


def test_builtin_runners_and_their_outputs():
    assert resolve_runner("multibody-landing") is MULTIBODY_LANDING
    assert resolve_runner("multibody-landing-rigid") is MULTIBODY_LANDING_RIGID
    assert "tilt" not in MULTIBODY_LANDING.outputs  # a particle has no attitude
    assert list(MULTIBODY_LANDING_RIGID.outputs) == [*MULTIBODY_LANDING.outputs, "tilt",
                                                     "pitch", "roll"]


@pytest.mark.slow
def test_outputs_are_those_of_simulate_called_directly():
    s = preset("a")
    got = MULTIBODY_LANDING(s, INPUTS, 0)
    w = INPUTS["wind_speed"]
    # n1 north, n2 east: the wind from 30 deg blows towards -(sin 30, cos 30) (east, north)
    wind = (-w * math.cos(INPUTS["wind_direction"]), -w * math.sin(INPUTS["wind_direction"]),
            0.0)
    run = simulate(s, "multibody", initial=InitialCondition.si(250.0, 0.05, 0.03),
                   options=OPTIONS.with_wind_si(wind), solver=SOLVER)
    land, ser = run.landing, run.series
    window = ser.t >= land.time - INPUTS["final_window"]
    assert got == {
        "time_to_ground": land.time,
        "horizontal_speed": land.horizontal_speed,
        "vertical_speed": land.vertical_speed,
        "swing_angle": land.swing_angle,
        "swing_rate": land.swing_rate,
        "max_swing_final": ser["swing"][window].max(),
        "max_swing_in_plane_final": np.abs(ser["theta"][window]).max(),
        "max_swing_out_of_plane_final": np.abs(np.arctan2(
            ser["r_PL_n2"][window] - ser["r_PC_n2"][window],
            ser["r_PL_n3"][window] - ser["r_PC_n3"][window])).max(),
        "peak_riser_tension": land.peak_tension,
        "landing_east": ser["r_PL_n2"][-1] - ser["r_PL_n2"][0],
        "landing_north": ser["r_PL_n1"][-1] - ser["r_PL_n1"][0],
    }
    assert ser.t[-1] == land.time and ser["h_PL"][-1] == pytest.approx(0.0, abs=1e-6)
    assert window.sum() == pytest.approx(INPUTS["final_window"] / SOLVER.dt_out, abs=1.0)


def test_calm_cluster_descends_vertically_and_wind_carries_it():
    """Two canopies flown out to 12 deg, beyond their own trim cone, do not glide: the
    calm cluster lands straight below its release at the vertical descent of the
    cluster's balance ``W_tot = q N S (eta C_A cos psi + C_N(psi) sin psi)``
    (docs/multibody.md, "Contact and flyout"), here at sea-level density."""
    s = preset("a")
    calm = MULTIBODY_LANDING(s, {**INPUTS, "initial_swing_angle": 0.0, "initial_swing_rate": 0.0,
                                 "wind_speed": 0.0, "swing_azimuth": math.radians(270.0)}, 0)
    rho0 = 1.225  # [kg/m^3] US Standard Atmosphere 1976 at sea level
    sysp = s.system
    model = build_model(s, OPTIONS)
    psi = model.flyout
    c_n, c_a = (float(c) for c in model.aero(psi))
    force = model.efficiency * c_a * math.cos(psi) + c_n * math.sin(psi)
    v_air = math.sqrt(2 * (sysp.capsule_weight + sysp.parachute_dry_weight)
                      / (rho0 * sysp.parachute_count * sysp.reference_area * force))
    assert calm["vertical_speed"] == pytest.approx(v_air, rel=0.01)
    assert calm["horizontal_speed"] < 1e-9 * calm["vertical_speed"]
    assert math.hypot(calm["landing_east"], calm["landing_north"]) < 1e-6
    assert calm["max_swing_final"] < math.radians(0.5)
    share = (sysp.capsule_weight / 2) / math.cos(psi)  # the capsule hangs on two risers
    assert calm["peak_riser_tension"] == pytest.approx(share, rel=0.05)
    # a steady wind from the north moves the air and the landing point south, nothing else
    windy = MULTIBODY_LANDING(s, {**INPUTS, "initial_swing_angle": 0.0,
                                  "initial_swing_rate": 0.0, "wind_speed": 5.0,
                                  "wind_direction": 0.0, "swing_azimuth": math.radians(270.0)}, 0)
    assert windy["time_to_ground"] == pytest.approx(calm["time_to_ground"], rel=1e-6)
    assert windy["landing_north"] == pytest.approx(-5.0 * windy["time_to_ground"], rel=1e-6)
    assert abs(windy["landing_east"]) < 1e-6
    assert windy["horizontal_speed"] == pytest.approx(5.0, rel=1e-6)


@pytest.mark.slow
def test_rigid_capsule_reports_its_tilt():
    got = MULTIBODY_LANDING_RIGID(preset("a"), INPUTS, 0)
    run = simulate(preset("a"), "multibody", initial=InitialCondition.si(250.0, 0.05, 0.03),
                   options=OPTIONS.replace(capsule="rigid").with_wind_si((
                       -4.0 * math.cos(math.radians(30)), -4.0 * math.sin(math.radians(30)),
                       0.0)), solver=SOLVER)
    assert got["tilt"] == run.landing.tilt
    assert 0 < got["tilt"] < math.radians(10)
    # pitch and roll resolve the tilt in the frame of the horizontal velocity
    assert math.tan(got["pitch"]) ** 2 + math.tan(got["roll"]) ** 2 == pytest.approx(
        math.tan(got["tilt"]) ** 2, rel=1e-9)


def _four_canopies():
    """Preset a with four canopies clocked as an x: the same cluster after a quarter turn."""
    s = preset("a")
    return s.replace(system=s.system.replace(parachute_count=4),
                     cluster=s.cluster.replace(clocking_angle="45 deg"))


@pytest.mark.slow
def test_a_swing_across_the_plane_is_the_swing_in_it_a_quarter_turn_on():
    """Four canopies are the same cluster a quarter turn on, so a start spun at r across
    the swing plane (about n1, the plane at azimuth 90 deg) is the start spun at r in it
    (about n2, the plane at azimuth 0), both spinning about the east: the same descent,
    with the in-plane and out-of-plane swings exchanged."""
    tight = multibody_runner("tight", OPTIONS, SOLVER.replace(rtol=1e-10, atol=1e-10))
    base = {**INPUTS, "wind_speed": 0.0, "initial_swing_angle": 0.0, "altitude": 300.0}
    spun_in = tight(_four_canopies(), {**base, "initial_swing_rate": 0.04,
                                        "initial_cross_rate": 0.0, "swing_azimuth": 0.0}, 0)
    spun_across = tight(_four_canopies(), {**base, "initial_swing_rate": 0.0,
                                            "initial_cross_rate": 0.04,
                                            "swing_azimuth": math.radians(90.0)}, 0)
    assert spun_in["max_swing_in_plane_final"] > math.radians(0.5)
    assert spun_in["max_swing_out_of_plane_final"] < 1e-6
    assert spun_across["max_swing_out_of_plane_final"] == pytest.approx(
        spun_in["max_swing_in_plane_final"], rel=1e-6)
    assert spun_across["max_swing_in_plane_final"] < 1e-6
    for name in ("time_to_ground", "max_swing_final", "landing_east", "landing_north",
                 "peak_riser_tension"):
        assert spun_across[name] == pytest.approx(spun_in[name], rel=1e-6, abs=1e-6), name


def test_both_rates_make_the_swing_cone():
    """Spun in the plane and across it the start swings in both planes: a coning start
    (a particle capsule under preset a's two canopies, calm air)."""
    base = {**INPUTS, "wind_speed": 0.0, "initial_swing_angle": 0.0, "altitude": 200.0}
    planar = MULTIBODY_LANDING(preset("a"), {**base, "initial_swing_rate": 0.05}, 0)
    coning = MULTIBODY_LANDING(preset("a"), {**base, "initial_swing_rate": 0.05,
                                             "initial_cross_rate": 0.05}, 0)
    assert planar["max_swing_out_of_plane_final"] < 1e-9  # symmetric about the plane
    assert coning["max_swing_out_of_plane_final"] > math.radians(0.2)
    assert coning["max_swing_in_plane_final"] > math.radians(0.2)


def test_drawn_input_out_of_range_is_a_sample_status_naming_it(tmp_path):
    below = 'altitude = { distribution = "uniform", low = "-50 ft", high = "-5 ft" }'
    cfg = tmp_path / "mc.toml"
    cfg.write_text(EXAMPLE.read_text().replace('altitude = "4500 ft"', below))
    run_montecarlo(load_study(cfg), tmp_path / "r.parquet", 2, 1, scheduler="serial")
    status = ResultStore(tmp_path / "r.parquet").read()["status"]
    assert status.str.match(r"montecarlo.inputs.altitude = -[\d.]+ is not allowed: must be a "
                            r"finite number > 0").all()


@pytest.mark.parametrize("edit, message", [
    (('altitude = "4500 ft"', ""), "missing input montecarlo.inputs.altitude"),
    (('final_window = "10 s"', 'final_window = "10 ft"'), "montecarlo.inputs.final_window"),
    (('altitude = "4500 ft"', 'altitude = "4500 ft"\ntilt = "1 deg"'),
     "unknown input montecarlo.inputs.tilt"),
    # fixed values out of range: refused at load time, with what is allowed
    (('altitude = "4500 ft"', 'altitude = "-100 ft"'), "montecarlo.inputs.altitude = "
     "'-100 ft' is not allowed: must be a finite number > 0"),
    (('final_window = "10 s"', 'final_window = "0 s"'), "montecarlo.inputs.final_window = "
     "'0 s' is not allowed: must be a finite number > 0"),
    (('wind_speed = { distribution = "triangular", low = "0 ft/s", mode = "10 ft/s", '
      'high = "30 ft/s" }', 'wind_speed = "-1 ft/s"'), "montecarlo.inputs.wind_speed = "
     "'-1 ft/s' is not allowed: must be a finite number >= 0"),
])
def test_bad_inputs_exit_2_naming_the_key(tmp_path, cli, edit, message):
    cfg = tmp_path / "mc.toml"
    cfg.write_text(EXAMPLE.read_text().replace(*edit))
    code, _, err = cli("montecarlo", cfg, "--samples", 2, "--seed", 1, "--out",
                       tmp_path / "r.parquet", "--scheduler", "serial")
    assert code == 2 and message in err
    assert not (tmp_path / "r.parquet").exists()  # refused before any sample


@pytest.mark.slow
def test_local_cluster_gives_the_serial_results(tmp_path):
    study = load_study(EXAMPLE)
    n = 8
    run_montecarlo(study, tmp_path / "serial.parquet", n, 7, chunk_size=3,
                   scheduler="serial")
    report = run_montecarlo(study, tmp_path / "local.parquet", n, 7, chunk_size=2,
                            scheduler="local", workers=2)
    assert report.workers == 2
    serial = ResultStore(tmp_path / "serial.parquet").read()
    local = ResultStore(tmp_path / "local.parquet").read()
    # on the default bounded cubic most of the example's samples stop (a physical runaway,
    # docs/montecarlo.md): a stop is a result too, and must be the same in both
    assert len(serial) == n and (serial["status"] == "ok").any()
    pd.testing.assert_frame_equal(local, serial, check_exact=True)


def _with_runner(study, runner):
    return Study(study.scenario, MonteCarloSpec(runner, study.spec.inputs), study.texts)


def test_tolerance_is_recorded_and_part_of_the_digest():
    study = load_study(EXAMPLE)
    settings = study.describe()["runner_settings"]
    assert settings["rtol"] == settings["atol"] == TOLERANCE == SOLVER.rtol
    assert settings["max_steps"] == MAX_STEPS
    tighter = multibody_runner("multibody-landing", OPTIONS,
                               SOLVER.replace(rtol=1e-6, atol=1e-6))
    assert _with_runner(study, tighter).digest() != study.digest()  # no resuming across it


#: Bounds of the convergence test (docs/montecarlo.md, "Integration tolerance"): error
#: relative to the quantity's spread across samples (its standard deviation).
MEDIAN_ERROR, P90_ERROR, PERCENTILE_ERROR = 3e-3, 1.5e-2, 3e-2
#: A sample is "sensitive" where a quantity is off by more than this share of the spread;
#: at most SENSITIVE_SHARE of the samples may be.
SENSITIVE_ERROR, SENSITIVE_SHARE = 0.05, 0.05


def test_runner_tolerance_converges_against_a_tight_reference():
    """The built-in runner (rtol = atol = TOLERANCE) against rtol = atol = 1e-8, 100 samples
    of the shipped example from the paper's 4,500 ft (docs/montecarlo.md, "Integration
    tolerance": at 1e-9 two of the first 200 samples stall, a canopy's axis passing close
    to its relative wind in a coning swing). The same samples stop at both tolerances (a
    stop is the model's, not the integration's); those that land are compared."""
    study = load_study(EXAMPLE)
    n = 100
    got = evaluate_chunk(study, 1, 0, n).to_pandas()
    tight = multibody_runner("tight", OPTIONS, SOLVER.replace(rtol=1e-8, atol=1e-8))
    ref = evaluate_chunk(_with_runner(study, tight), 1, 0, n).to_pandas()
    landed = got["status"] == "ok"
    assert (landed == (ref["status"] == "ok")).all() and landed.sum() >= 5
    got, ref = got[landed], ref[landed]
    n = int(landed.sum())
    sensitive = set()
    for name, q in MULTIBODY_LANDING.outputs.items():
        c = column(name, q.kind)
        spread = ref[c].std()
        error = (got[c] - ref[c]).abs() / spread
        assert error.median() < MEDIAN_ERROR and error.quantile(0.9) < P90_ERROR, name
        points = [5, 50, 95]
        gap = np.abs(np.percentile(got[c], points) - np.percentile(ref[c], points)) / spread
        assert gap.max() < PERCENTILE_ERROR, name
        sensitive |= set(error.index[error > SENSITIVE_ERROR])
    assert len(sensitive) <= SENSITIVE_SHARE * n


def _three_canopies():
    s = preset("a")
    return s.replace(system=s.system.replace_si(parachute_count=3))


def test_the_records_descent_rate_is_the_capsules_at_touchdown():
    """``vertical_speed`` is the capsule's own last state; with a swing it is not the start
    trim's descent rate (the landing record's ``trim_descent_rate``)."""
    from chutedyn.simulation.multibody.simulate import fly

    scenario, options = _three_canopies(), OPTIONS.replace(aero="linear")
    inputs = {**INPUTS, "altitude": 600.0, "wind_speed": 0.0, "initial_swing_rate": 0.0,
              "initial_swing_angle": math.radians(10.0)}  # a swing still there at touchdown
    out = MULTIBODY_LANDING.function(scenario, inputs, 0, options=options,
                                     solver=SOLVER.for_model("multibody"))
    run = fly(scenario, options.with_wind_si((0.0, 0.0, 0.0)), SOLVER.for_model("multibody"),
              InitialCondition.si(600.0, inputs["initial_swing_angle"], 0.0), "ground")
    assert out["vertical_speed"] == run.landing.vertical_speed == run.states[-1, 5]
    assert abs(out["vertical_speed"] - run.landing.trim_descent_rate) > 0.1


def test_an_unexcited_symmetric_start_lands_without_a_swing():
    """Three canopies around the axis trim in a vertical descent; from that trim, without
    an initial swing angle or rate, in calm air or a steady wind (which only carries the
    system along), nothing breaks the symmetry: the swing at touchdown is exactly zero.
    A 3 deg start is measured as a swing (the flown-out cluster damps it to about 0.1 deg
    by touchdown)."""
    scenario, options = _three_canopies(), OPTIONS.replace(aero="linear")
    calm = {**INPUTS, "altitude": 600.0, "initial_swing_angle": 0.0,
            "initial_swing_rate": 0.0}
    solver = SOLVER.for_model("multibody")
    for wind in (0.0, 5.0):
        out = MULTIBODY_LANDING.function(scenario, {**calm, "wind_speed": wind}, 0,
                                         options=options, solver=solver)
        assert out["swing_angle"] == 0.0 and out["max_swing_final"] == 0.0
    kicked = MULTIBODY_LANDING.function(scenario, {**calm, "initial_swing_angle":
                                                   math.radians(3.0)}, 0,
                                        options=options, solver=solver)
    assert kicked["max_swing_final"] > math.radians(0.05)


@pytest.mark.slow
def test_none_of_the_examples_first_thousand_samples_stops():
    """docs/montecarlo.md: with the default lag form no sample of the example's first 1,000
    (seed 1) stops."""
    study = load_study(EXAMPLE)
    assert study.describe()["runner_settings"]["unsteady_form"] == "lag"
    rows = evaluate_chunk(study, 1, 0, 1000).to_pandas()
    assert (rows["status"] == "ok").all(), rows.loc[rows["status"] != "ok", "status"]


@pytest.mark.slow
def test_a_sample_sensitive_to_the_integration_itself():
    """docs/montecarlo.md: sample 7's largest in-plane swing over the last 10 s is 0.0059
    rad at 1e-5, 0.0103 rad at 1e-6 and 0.0113 rad at 1e-8."""
    study = load_study(EXAMPLE)
    for tol, swing in ((1e-5, 0.0059), (1e-6, 0.0103), (1e-8, 0.0113)):
        runner = multibody_runner("t", OPTIONS, SOLVER.replace(rtol=tol, atol=tol))
        row = evaluate(_with_runner(study, runner), 1, 7)
        assert row["max_swing_in_plane_final [rad]"] == pytest.approx(swing, abs=5e-5), tol


@pytest.mark.slow
def test_with_the_unsteady_term_added_84_of_the_first_100_samples_stop(tmp_path):
    """docs/montecarlo.md: ModelOptions(unsteady_form="additive") on the same example."""
    added = multibody_runner("multibody-landing-added", OPTIONS.replace(unsteady_form="additive"),
                             SOLVER)
    study = _with_runner(load_study(EXAMPLE), added)
    run_montecarlo(study, tmp_path / "added.parquet", 100, 1, scheduler="serial")
    rows = ResultStore(tmp_path / "added.parquet").read()
    assert int((rows["status"] != "ok").sum()) == 84
