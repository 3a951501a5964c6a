"""chutedyn.simulate: every model from one signature, one result type, one naming scheme."""

import dataclasses
import math

import numpy as np
import pytest

import chutedyn
import chutedyn.simulation.multibody
from chutedyn import (
    ChutedynError,
    InitialCondition,
    ModelOptions,
    Simulation,
    SolverOptions,
    preset,
    simulate,
)
from chutedyn.core.dumbbell_rhs import trim_velocity
from chutedyn.linear.response import closed_form_response
from chutedyn.model.options import PAPER_OPTIONS
from chutedyn.simulation.dumbbell import dumbbell_parameters
from chutedyn.stability.damping import lumped_scenario

#: The paper's canopy curve (Eq. 19): these runs are the paper's model.
PAPER = PAPER_OPTIONS

MODELS = ("dumbbell", "reduced", "multibody")

#: Columns every model writes, with their kind.
COMMON = {
    **{f"{q}_{p}_{n}": kind for p in ("PL", "PC", "Q", "Bstar") for n in ("n1", "n3")
       for q, kind in (("r", "length"), ("v", "velocity"))},
    "h_PL": "length", "theta": "angle", "theta_dot": "angular_rate", "swing": "angle",
    "swing_rate": "angular_rate",
}


@pytest.fixture(scope="module")
def runs():
    return {m: simulate(preset("a"), m, initial=InitialCondition.sec4b("a"), until=20.0,
                        options=PAPER)
            for m in MODELS}


def test_every_model_from_one_signature(runs):
    for model, run in runs.items():
        assert isinstance(run, Simulation) and run.model == model == run.meta["model"]
        assert run.landing is None  # ended in the air
        s = run.series
        np.testing.assert_allclose(s.t, np.arange(201) * 0.1, rtol=0, atol=1e-12)
        for name, kind in COMMON.items():
            assert s.kind(name) == kind, (model, name)
        np.testing.assert_array_equal(s["h_PL"], -s["r_PL_n3"])
        assert np.all(s["swing"] >= 0)
    assert "T_1" in runs["multibody"].series and "A_z" in runs["dumbbell"].series
    assert "r_PL_n2" in runs["multibody"].series and "r_PL_n2" not in runs["dumbbell"].series
    with pytest.raises(dataclasses.FrozenInstanceError):
        runs["dumbbell"].model = "multibody"


def lumped_a():
    """Case a's cluster as one lumped canopy (:func:`chutedyn.stability.damping.lumped_scenario`):
    the dumbbell's effective parachute in the multibody model. The two-canopy cluster
    flown out by its contact descends vertically and is not the dumbbell's gliding
    parachute (docs/multibody.md, "Contact and flyout")."""
    return lumped_scenario(preset("a"), stiff=False)


def test_the_models_agree_on_the_common_columns(runs):
    """The same start, 20 s: the capsule's path and speed, and the swing, agree across the
    models to the differences of their physics (the multibody risers' axial mode moves
    the capsule's descent speed by about 0.1 m/s in the first seconds); the multibody
    model with one lumped canopy, the system the dumbbells model."""
    d, r = runs["dumbbell"].series, runs["reduced"].series
    m = simulate(lumped_a(), "multibody", initial=InitialCondition.sec4b("a"),
                 until=20.0, options=PAPER).series
    for other in (r, m):
        assert np.max(np.abs(other["r_PL_n1"] - d["r_PL_n1"])) < 0.5
        assert np.max(np.abs(other["v_PL_n3"] - d["v_PL_n3"])) < 0.02 * d["v_PL_n3"][0]
        assert np.max(np.abs(other["theta"] - d["theta"])) < 0.1 * np.max(np.abs(d["theta"]))


def test_each_model_keeps_its_solver_defaults(runs):
    assert runs["dumbbell"].meta["rtol"] == runs["reduced"].meta["atol"] == 1e-10
    assert runs["dumbbell"].meta["method"] == "DOP853"
    assert runs["multibody"].meta["rtol"] == runs["multibody"].meta["atol"] == 1e-6
    solver = SolverOptions(rtol=1e-7).for_model("multibody")
    assert (solver.rtol, solver.atol, solver.max_steps, solver.trim, solver.method) == (
        1e-7, 1e-6, 2_000_000, "interpreted", "DOPRI5")


def test_closed_form_response_has_the_simulations_point_columns(runs):
    cf = closed_form_response(preset("a"), np.arange(0.0, 10.0, 0.05))
    for name, kind in COMMON.items():
        assert cf.kind(name) == kind
    assert {"a_PL_n1", "a_Q_b3", "v_PC_mag"} <= set(cf.names)


@pytest.mark.parametrize("model", ["dumbbell", "reduced"])
def test_dumbbells_stop_at_the_ground(model):
    sim = simulate(preset("a"), model, initial=InitialCondition.sec4b("a"), options=PAPER)
    s, land = sim.series, sim.landing
    assert s["h_PL"][-1] == pytest.approx(0.0, abs=1e-6) and np.all(s["h_PL"][:-1] > 0)
    assert land.time == s.t[-1] and np.all(np.diff(s.t) > 0)
    assert land.vertical_speed == s["v_PL_n3"][-1]
    assert land.horizontal_speed == abs(s["v_PL_n1"][-1])
    assert land.swing_angle == abs(land.theta) == s["swing"][-1]
    assert math.isnan(land.peak_tension) and math.isnan(land.tilt)
    trim = trim_velocity(dumbbell_parameters(preset("a")))  # constant density: the trim's
    assert land.trim_descent_rate == pytest.approx(trim[1], rel=1e-12)
    multibody = simulate(lumped_a(), "multibody", initial=InitialCondition.sec4b("a"),
                         options=PAPER).landing
    assert land.time == pytest.approx(multibody.time, rel=0.02)
    assert land.vertical_speed == pytest.approx(multibody.vertical_speed, rel=0.02)


@pytest.mark.parametrize("model, width", [("dumbbell", None), ("multibody", 18)])
def test_output_size_is_checked_on_the_real_columns(model, width, monkeypatch):
    """The guard counts the time history's columns (and t, and the solver's states): a
    limit of exactly 201 rows lets 20 s at 0.1 s through and refuses 20.1 s."""
    s = simulate(preset("a"), model, until=1.0, options=PAPER).series
    states = 6 if width is None else width
    row = 8 * (len(s.names) + 1 + states)
    monkeypatch.setattr("chutedyn.base.limits.MAX_BYTES", 201 * row)
    assert len(simulate(preset("a"), model, until=20.0, options=PAPER).series) == 201
    with pytest.raises(ChutedynError, match=r"until = 20.1 s at dt_out = 0.1 s would store "
                                            r"202 samples"):
        simulate(preset("a"), model, until=20.1, options=PAPER)


@pytest.mark.parametrize("call, message", [
    (lambda: ModelOptions(capsule="jelly"),
     r"ModelOptions.capsule = 'jelly' is not allowed: must be one of 'particle', 'rigid'"),
    (lambda: ModelOptions(aero=3), r"ModelOptions.aero = 3 is not allowed: must be 'linear'"),
    (lambda: ModelOptions(density="thick"),
     r"ModelOptions.density = 'thick' is not allowed: must be one of 'constant', 'us1976' or "
     r"None"),
    (lambda: ModelOptions(wind=(1.0, 2.0)), r"ModelOptions.wind = \(1.0, 2.0\) is not allowed"),
    (lambda: SolverOptions(atol=-1e-6),
     r"SolverOptions.atol = -1e-06 is not allowed: must be a finite number > 0"),
    (lambda: SolverOptions(dt_out=math.inf), r"SolverOptions.dt_out = inf is not allowed"),
    (lambda: SolverOptions(max_steps=2.5),
     r"SolverOptions.max_steps = 2.5 is not allowed: must be a whole number >= 1"),
    (lambda: SolverOptions(trim="fast"),
     r"SolverOptions.trim = 'fast' is not allowed: must be one of 'interpreted', 'compiled'"),
    (lambda: SolverOptions(method="RK4"), r"SolverOptions.method = 'RK4' is not allowed"),
    (lambda: InitialCondition.si(altitude=0.0),
     r"InitialCondition.altitude = 0.0 is not allowed: must be a finite number > 0"),
    (lambda: InitialCondition.si(theta_dot=math.nan), r"InitialCondition.theta_dot = nan"),
    (lambda: simulate(preset("a"), "capdyn"), r"model = 'capdyn' is not allowed"),
    (lambda: simulate(preset("a"), "multibody", solver=SolverOptions(method="LSODA")),
     r"SolverOptions.method = 'LSODA' is not allowed: must be one of 'DOPRI5'"),
    (lambda: simulate(preset("a"), "reduced", solver=SolverOptions(trim="compiled")),
     r"SolverOptions.trim = 'compiled' is not allowed: must be None with model 'reduced'"),
    (lambda: simulate(preset("a"), "reduced", options=ModelOptions(aero="stable")),
     r"ModelOptions.aero = 'stable' is not allowed with model 'reduced': must be 'linear' or "
     r"'cubic'"),
    (lambda: simulate(preset("a"), until="soon"), r"until = 'soon' s is not allowed"),
])
def test_options_are_validated_naming_field_value_and_what_is_allowed(call, message):
    with pytest.raises(ChutedynError, match=message):
        call()


def test_public_api():
    for name in ("simulate", "Simulation", "ModelOptions", "SolverOptions", "InitialCondition"):
        assert name in chutedyn.__all__ and getattr(chutedyn, name)
    for gone in ("simulate_dumbbell", "simulate_multibody", "MultibodyOptions"):
        assert not hasattr(chutedyn, gone) and not hasattr(chutedyn.simulation.multibody, gone)


@pytest.mark.parametrize("model", ["dumbbell", "reduced"])
def test_an_end_time_off_the_output_grid(model):
    run = chutedyn.simulate(chutedyn.preset("b"), model, until=130.19, options=PAPER)
    assert run.series.t[-1] <= 130.19 and run.series.t[-1] == pytest.approx(130.1)


def test_python_objects_say_they_hold_si():
    series = chutedyn.simulate(chutedyn.preset("a"), "dumbbell", until=2.0, options=PAPER).series
    assert "SI: r_Bstar_n1 [m]" in repr(series) and "t = 0 .. 2 s" in repr(series)
    la = chutedyn.analyze(chutedyn.preset("a"))
    assert repr(la).startswith("LinearAnalysis(SI: L_L = 34.8767 m")


@pytest.fixture(scope="module")
def landed():
    """Case a to the ground: the reduced dumbbell, and the multibody run with its trim."""
    from chutedyn.simulation.multibody.simulate import fly

    mb = fly(preset("a"), ModelOptions(), SolverOptions().for_model("multibody"),
             InitialCondition.sec4b("a"), "ground")
    return simulate(preset("a"), "reduced", options=PAPER), mb


@pytest.mark.parametrize("units, ft", [("us", 0.3048), ("si", 1.0)])
def test_a_run_converts_to_plain_data_in_both_unit_systems(landed, units, ft):
    import json

    reduced, mb = landed
    for run in (reduced, mb):
        d = run.to_dict(units)
        json.dumps(d, allow_nan=False)
        speed = d["landing"]["vertical_speed"]
        assert speed["unit"] == ("ft/s" if units == "us" else "m/s")
        assert speed["value"] * ft == pytest.approx(run.landing.vertical_speed, rel=1e-12)
        swing = d["landing"]["swing_angle"]
        assert (swing["unit"], swing["value"]) == ("deg", pytest.approx(
            math.degrees(run.landing.swing_angle)))
        assert d["landing"]["tilt"]["value"] is None  # a particle capsule has none
        df = run.to_pandas(units)
        column = "v_PL_n3 [ft/s]" if units == "us" else "v_PL_n3 [m/s]"
        np.testing.assert_allclose(df[column] * ft, run.series["v_PL_n3"], rtol=1e-12)
    assert reduced.to_dict(units)["meta"]["model"] == "reduced"
    landing = reduced.landing.to_pandas(units)
    assert landing["time [s]"].iloc[0] == reduced.landing.time
    assert landing[column.replace("v_PL_n3", "vertical_speed")].iloc[0] * ft == pytest.approx(
        reduced.landing.vertical_speed)
    trim = mb.to_dict(units)["trim"]
    assert trim["canopies"] == 2 and len(trim["offsets"]["value"]) == 2
    assert trim["descent_rate"]["value"] * ft == pytest.approx(mb.trim.descent_rate)
    assert trim["tension"]["unit"] == ("lbf" if units == "us" else "N")
    np.testing.assert_allclose(trim["flyout"]["value"], np.degrees(mb.trim.flyout))
    table = mb.trim.to_pandas(units)
    assert list(table.index) == [1, 2]
    np.testing.assert_allclose(table[f"offset_n2 [{'ft' if units == 'us' else 'm'}]"] * ft,
                               mb.trim.offsets[:, 1])


def test_a_run_in_the_air_has_no_landing(runs):
    for run in runs.values():
        assert run.to_dict()["landing"] is None
    assert run.to_xarray("si")["v_PL_n3"].attrs["units"] == "m/s"
