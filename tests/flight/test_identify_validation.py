"""Validation of ``chutedyn.flight.identify`` on closed-form trajectories (Sec. IV.A) with noise,
gaps, irregular sampling and outliers: period within 0.5 %, L_L within 2 % of Eq. 41 for
undamped small swings; damping, C_N_alpha and (C_N_alpha_dot)_tot recovered."""

import numpy as np
import pandas as pd
import pytest

from chutedyn import InitialCondition, analyze, preset
from chutedyn.base.units import ureg
from chutedyn.flight.identify import identify, read_trajectory, synthetic_flight_data
from chutedyn.linear.response import closed_form_response

T = np.arange(0.0, 150.0 + 1e-9, 0.02)
ROUGH = dict(rate=10.0, jitter=0.6, azimuth=np.radians(-50.0), gaps=((60.0, 64.0),),
             outliers=0.004, outlier_size=20.0)


def trajectory(tmp_path, case, theta_dot0, seed=3, **options):
    ts = closed_form_response(preset(case), T, InitialCondition.sec4a().replace(
        theta_dot=ureg.Quantity(theta_dot0, "rad/s")))
    df = synthetic_flight_data(ts, seed=seed, **{**ROUGH, **options})
    path = tmp_path / f"{case}.csv"
    df.to_csv(path, index=False)
    return read_trajectory(path)


def relative(measured, reference):
    return abs(measured / reference - 1.0)


@pytest.mark.parametrize("case", "abc")
def test_undamped_small_swing_period_and_pivot(case, tmp_path):
    """theta_dot0 = 0.02 rad/s (2-3 deg swing), 5 cm noise, a gap, jitter, 0.4 % outliers."""
    la = analyze(preset(case))
    r = identify(trajectory(tmp_path, case, 0.02, noise=0.05), preset(case))
    assert relative(r.fit.period, float(la.period)) < 0.005
    assert relative(r.pivot.L_L, float(la.L_L)) < 0.02
    # the estimate is within 3 standard errors of Eq. 41: the uncertainty is honest
    assert abs(r.pivot.L_L - float(la.L_L)) < 3 * r.pivot.L_L_sigma + 0.002 * float(la.L_L)
    assert r.model.L_L_eq41 == pytest.approx(float(la.L_L))
    assert r.model.C_N_alpha == pytest.approx(preset(case).aero.normal_force_slope, abs=0.01)
    assert abs(r.fit.b) < 3 * r.fit.sigma("b") + 1e-4


@pytest.mark.parametrize("case", "de")
def test_damped_and_growing_period_and_damping(case, tmp_path):
    la = analyze(preset(case))
    r = identify(trajectory(tmp_path, case, 0.0873, noise=0.3), preset(case))
    assert relative(r.fit.period, float(la.period)) < 0.005
    assert r.fit.b == pytest.approx(float(la.b), rel=0.05)
    assert abs(r.fit.b - float(la.b)) < 4 * r.fit.sigma("b")
    assert r.model.damping_total == pytest.approx(preset(case).aero.damping_total, rel=0.05)
    assert r.model.C_N_alpha == pytest.approx(0.85, abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("case", "abc")
@pytest.mark.parametrize("noise", [0.0, 0.3])
def test_moderate_swing_pivot_within_two_percent(case, noise, tmp_path):
    """Sec. IV.A's theta_dot0 = 0.0873 rad/s (10-14 deg): still within 2 % of Eq. 41 across
    the line; the total-acceleration minimum moves by up to ~2 % (centripetal terms)."""
    la = analyze(preset(case))
    r = identify(trajectory(tmp_path, case, 0.0873, noise=noise))
    assert relative(r.fit.period, float(la.period)) < 0.005
    assert relative(r.pivot.L_L, float(la.L_L)) < 0.02
    assert relative(r.pivot_total.L_L, float(la.L_L)) < 0.03


def test_plane_and_angle_are_recovered(tmp_path):
    """theta(t) in the identified plane equals the simulation's theta (Table 1 sign)."""
    ts = closed_form_response(preset("b"), T, InitialCondition.sec4a())
    r = identify(trajectory(tmp_path, "b", 0.0873, noise=0.0, outliers=0.0, gaps=()))
    assert r.azimuth == pytest.approx(np.radians(-50.0), abs=1e-6)
    assert r.in_plane_fraction > 1 - 1e-9
    np.testing.assert_allclose(r.theta, np.interp(r.t, ts.t, ts["theta"]), atol=1e-4)
    assert r.outliers == 0


def test_geodetic_several_canopies_velocities(tmp_path):
    """GPS-style file: lat/lon/alt, three canopies, velocity columns, dropouts."""
    la = analyze(preset("b"))
    tr = trajectory(tmp_path, "b", 0.04, noise=0.05, canopies=3, spread=12.0,
                    origin=(45.0, 7.0, 300.0), velocity=True, velocity_noise=0.05,
                    dropout=0.02)
    assert tr.canopy_count == 3 and tr.has_velocity and tr.missing > 0
    r = identify(tr)
    assert r.acceleration_from == "velocities"
    assert relative(r.fit.period, float(la.period)) < 0.005
    assert relative(r.pivot.L_L, float(la.L_L)) < 0.02
    assert r.pivot.L == pytest.approx(preset("b").system.riser_length, rel=1e-3)


def _leaves(d, prefix=""):
    """``{path: value}`` of a nested ``to_dict``."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_leaves(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def test_results_are_reproducible(tmp_path):
    """The same file and seed give the same result: every value to 1e-12 relative (the
    linear algebra's threads may order a sum differently, in the last bit), every word
    exactly."""
    tr = trajectory(tmp_path, "e", 0.0873, noise=0.3)
    a, b = _leaves(identify(tr, seed=4).to_dict("si")), _leaves(identify(tr, seed=4)
                                                               .to_dict("si"))
    assert a.keys() == b.keys()
    for key, value in a.items():
        if isinstance(value, float):
            assert b[key] == pytest.approx(value, rel=1e-12, abs=1e-300), key
        else:
            assert b[key] == value, key
    other = _leaves(identify(tr, seed=5).to_dict("si"))
    assert any(isinstance(v, float) and v != pytest.approx(other[k], rel=1e-12)
               for k, v in a.items()), "another seed gives the same result"


def _dumbbell_frame(case, theta_dot0, seed=1):
    """A noisy, gappy file of the nonlinear dumbbell (the simulation issue's model)."""
    from chutedyn import InitialCondition, ModelOptions, SolverOptions, simulate

    # the paper's model (Eq. 19), whose coefficients the identification recovers
    ts = simulate(preset(case), until=150.0, initial=InitialCondition.si(theta_dot=theta_dot0),
                  options=ModelOptions(aero="linear"), solver=SolverOptions(dt_out=0.02)).series
    names = ("PL", "PC")
    return synthetic_flight_data(ts, capsule=names[0], canopy=names[1], noise=0.05, seed=seed,
                                 **ROUGH)


@pytest.mark.parametrize("case", "abc")
def test_dumbbell_simulation(case, tmp_path):
    """Undamped small swings of the nonlinear dumbbell: period within 0.5 %, L_L within 2 %
    of Eq. 41 (runs once chutedyn.simulation.dumbbell is merged)."""
    df = _dumbbell_frame(case, 0.02)
    df.to_csv(tmp_path / "d.csv", index=False)
    la = analyze(preset(case))
    r = identify(read_trajectory(tmp_path / "d.csv"))
    assert relative(r.fit.period, float(la.period)) < 0.005
    assert relative(r.pivot.L_L, float(la.L_L)) < 0.02


@pytest.mark.parametrize("case", "be")
def test_coupled_modes_recover_the_coefficients(case, tmp_path):
    """On the nonlinear dumbbell the coupled-mode inversion finds the scenario's C_N_alpha
    and (C_N_alpha_dot)_tot (case e: Eqs. 31-32 give 0.77 and 0.18 instead of 0.85 and
    0.304, the coupled modes 0.850 and 0.302)."""
    df = _dumbbell_frame(case, 0.02)
    df.to_csv(tmp_path / "d.csv", index=False)
    sc = preset(case)
    r = identify(read_trajectory(tmp_path / "d.csv"), sc)
    c = r.coupled
    assert c is not None
    assert c.C_N_alpha == pytest.approx(sc.aero.normal_force_slope, abs=0.01)
    assert c.damping_total == pytest.approx(sc.aero.damping_total, abs=0.01)
    assert abs(c.C_N_alpha - sc.aero.normal_force_slope) < 4 * c.C_N_alpha_sigma + 1e-3
    d = r.to_dict("us")["coupled"]
    assert set(d) == {"C_N_alpha", "damping_total", "L_L"}


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["lumped", "cluster"])
@pytest.mark.parametrize("case", "ab")
def test_multibody_simulation(case, layout, tmp_path):
    """Capsule under canopy particles (the 3-D multibody model), written as a NED file
    with the canopies and 5 cm noise. The cluster lumped into one canopy is the paper's
    effective parachute: period within 0.5 % of Eq. 34, L_L within 2 % of Eq. 41. The two
    canopies held at their flyout descend vertically, a pendulum the dumbbell does not
    describe: the identified period is within 0.5 % of the linearised multibody model's
    (``chutedyn.simulation.multibody.linearise``). Slow: the first run compiles the model."""
    from chutedyn import InitialCondition, ModelOptions, SolverOptions, simulate
    from chutedyn.simulation.multibody.linear import linearise
    from chutedyn.simulation.multibody.model import build_model
    from chutedyn.stability.damping import lumped_scenario

    scenario = preset(case) if layout == "cluster" else lumped_scenario(preset(case),
                                                                         stiff=False)
    options = ModelOptions(aero="linear")
    res = simulate(scenario, "multibody", until=150.0,
                   initial=InitialCondition.si(altitude=1300.0, theta_dot=0.02),
                   options=options, solver=SolverOptions(dt_out=0.05))
    ts = res.series
    rng = np.random.default_rng(0)
    count = sum(1 for name in ts.names if name.startswith("T_"))
    bodies = {"capsule": "PL", **{f"canopy{i + 1}": f"PC{i + 1}" for i in range(count)}}
    data = {"t": ts.t}
    for body, key in bodies.items():
        for k, axis in enumerate("ned"):
            data[f"{body}_{axis}"] = ts[f"r_{key}_n{k + 1}"] + 0.05 * rng.standard_normal(len(ts))
    pd.DataFrame(data).to_csv(tmp_path / "m.csv", index=False)
    r = identify(read_trajectory(tmp_path / "m.csv"))
    assert r.canopy_count == count == scenario.system.parachute_count
    if layout == "lumped":
        la = analyze(scenario)
        assert relative(r.fit.period, float(la.period)) < 0.005
        assert relative(r.pivot.L_L, float(la.L_L)) < 0.02
    else:
        lin = linearise(build_model(scenario, options), 1300.0)
        assert count == 2
        assert relative(r.fit.period, 2 * np.pi / lin.pendulum.imag) < 0.005
        if case == "a":  # docs/identify.md: the cluster swings about a point higher up
            assert r.pivot.L_L == pytest.approx(62.8, rel=0.02)
            assert float(analyze(preset(case)).L_L) == pytest.approx(34.9, abs=0.05)
