"""The apparent mass of a deploying canopy: on the enclosed volume of its drag area, its
growth the added-mass opening force d/dt(M_a u) (docs/deployment.md, "The model")."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_deployment import SOLVER, _case_a, _heavy_payload_doc, _line_stretch, _stages
from test_deployment_pflanz import FIG, _aerodynamic_forces, _trapezoid

from chutedyn.core.apparent_mass import fluid_kinetic_energy, fluid_momentum
from chutedyn.core.dynamics import enclosed_volume, mass_at_density
from chutedyn.core.signals import upward_crossings
from chutedyn.model.config import scenario_from_dict
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import ApparentMassParameters, DeploymentParameters, DeploymentStage
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.simulate import fly

#: The reference coefficients of the presets (docs/apparent-mass.md).
K_A, K_N = 1.11506, 0.309586
AM = ModelOptions(apparent_mass=True)
LINEAR_AM = ModelOptions(aero="linear", apparent_mass=True)


def _heavy_payload(fill_constant: float, exponent: float):
    """One canopy of 10 m^2 (C_A = 0.85, no normal force at alpha = 0) with 14 kg of
    entrapped air when open (about a hemisphere's of its radius) and the reference
    coefficients, under a capsule of 1e7 kg, gravity 1e-3 m/s^2 so that no weight matters,
    a stiff undamped riser; one stage from packed to open over ``n D_0 / V``."""
    doc = _heavy_payload_doc("114 kg", "0 N*s/m", {"fill_constant": fill_constant,
                                                    "exponent": exponent})
    doc["apparent_mass"] = {"axial_coefficient": K_A, "normal_coefficient": K_N}
    return scenario_from_dict(doc, source="heavy payload")


def test_the_filling_canopy_pulls_the_rate_of_its_apparent_mass_momentum():
    """An infinitely heavy payload descending at constant V, its canopy's drag area growing
    from 0 as (t / t_f)^2: the riser's tension with the apparent mass exceeds the one
    without by the rate of the apparent-mass momentum along the axis,
    d/dt(k_a rho V_enc) V = k_a rho V_open 1.5 f^0.5 (df/dt) V, with V_enc = V_open f^1.5.

    The canopy moves at V less the riser's stretch rate (0.14 % at the end of the fill),
    and its own acceleration is that of the stretch, (dT/dt) / k changing over the fill
    time: the two runs' difference is within 0.7 % of the closed form's largest value over
    the fill (the test allows 1 %), where the growth adds 25 % to the tension without it.
    The growth's start is smooth (j = 2), so the stiff riser does not ring before the fill
    ends. The opening's peak: 20,670 N against 16,600 N (docs/deployment.md).
    """
    V = 50.0
    scenario = _heavy_payload(8.0, 2.0)
    solver = SolverOptions(dt_out=1e-4, rtol=1e-10, atol=1e-10).for_model("multibody")
    start = InitialCondition.si(altitude=3000.0, theta_dot=0.0, velocity=(0.0, V))
    on, off = (fly(scenario, ModelOptions(aero="linear", apparent_mass=am), solver, start,
                   0.8, start="line-stretch") for am in (True, False))
    P = on.model.P
    rho = float(on.model.environment.density(3000.0))
    fill = on.loads.fill_time[0, 0]
    assert fill == pytest.approx(8.0 * math.sqrt(40.0 / math.pi) / V, rel=1e-12)
    tau = on.t / fill
    inside = (tau > 0.2) & (tau < 0.98)
    f, f_rate = tau[inside] ** 2, 2.0 * tau[inside] / fill
    v_open = P[ph.P_MAIR] / P[ph.P_RHOREF]
    assert v_open == pytest.approx(14.0 / rho, rel=1e-12)
    closed = K_A * rho * v_open * 1.5 * np.sqrt(f) * f_rate * V
    difference = on.series["T_1"][inside] - off.series["T_1"][inside]
    assert np.max(np.abs(difference - closed)) < 0.01 * np.max(closed)
    assert np.max(closed) > 0.2 * np.max(off.series["T_1"][inside])
    assert (round(on.loads.peak[0, 0], -1), round(off.loads.peak[0, 0], -1)) == (20670, 16600)


def test_momentum_and_energy_through_a_stage_change_with_the_apparent_mass():
    """The level canopy of test_deployment_pflanz's balances (10 % to full over about
    0.04 s, constant density, calm air) with its apparent mass.

    The momentum: m_L v_L + m_C v_C + M_a u (u = v_C) changes by the impulse of gravity and
    of the aerodynamic forces, the couple of T_f's position derivatives at the capsule and
    the canopy cancelling at a constant density. The energy: T_f joins the kinetic energy,
    and the outside air set moving from rest takes u . (dM_a/dt) u / 2 from it as M_a grows
    (like the air taken in, an inelastic intake): dT_f/dt at the fixed velocity and axis.
    The integrals are the trapezoidal rule on a 5e-5 s output grid: the momentum closes to
    1e-8 of the aerodynamic impulse, the energy to 2e-7 of its work (the test allows 1e-6
    for both; the quadrature's error, 1e-6 of the work on a 1e-4 s grid, falls as the
    spacing squared), where leaving out the apparent mass's momentum misses by 6.8 % of the
    impulse, and the outside air's intake is 3.7 % of the work.
    """
    stages = [{"drag_area": 0.1, "trigger_time": "0 s", "fill_constant": 0.0},
              {"drag_area": 1.0, "trigger_time": "0.5 s", "fill_constant": 1.0}]
    scenario = FIG.level_canopy(500.0, stages, air=10.0, damping="2000 N*s/m").replace(
        apparent_mass=ApparentMassParameters(K_A, K_N))
    run = FIG.fly_level(scenario, 0.9, SolverOptions(dt_out=5e-5, rtol=1e-10, atol=1e-10),
                        LINEAR_AM)
    P, s = run.model.P, run.series
    keep = run.t >= 0.4 - 1e-9
    t, Y = run.t[keep], run.states[keep]
    aero = _aerodynamic_forces(run)[keep]
    tension, length = s["T_1"][keep], s["l_1"][keep]
    assert np.all(tension > 0.0)
    rho = float(run.model.environment.density(3000.0))
    frac = s["CDS_frac_1"][keep] ** 1.5  # the enclosed volume's fraction
    m_l, m_dry, g = P[ph.P_ML], P[ph.P_MDRY], P[ph.P_G]
    m_c = mass_at_density(m_dry, P[ph.P_MAIR] * frac, rho, P[ph.P_RHOREF])
    mu = rho * enclosed_volume(P[ph.P_MAIR], P[ph.P_RHOREF]) * frac
    v_l, v_c = Y[:, 3:6], Y[:, 9:12]
    axis = (Y[:, 0:3] - Y[:, 6:9]) / length[:, None]
    air = np.array([fluid_momentum(tuple(u), tuple(c), m, K_A, K_N)
                    for u, c, m in zip(v_c, axis, mu, strict=True)])
    momentum = m_l * v_l + m_c[:, None] * v_c + air
    impulse = (_trapezoid(aero.sum(axis=1), t)
               + np.array([0.0, 0.0, (m_l + m_dry) * g]) * (t[-1] - t[0]))
    scale = np.linalg.norm(_trapezoid(aero.sum(axis=1), t))
    np.testing.assert_allclose(momentum[-1] - momentum[0], impulse, atol=1e-6 * scale)
    bodies = momentum - air
    assert np.linalg.norm(bodies[-1] - bodies[0] - impulse) > 0.05 * scale
    # energy
    t_f = np.array([fluid_kinetic_energy(tuple(u), tuple(c), m, K_A, K_N)
                    for u, c, m in zip(v_c, axis, mu, strict=True)])
    stretch = length - run.model.l0[0]
    energy = (0.5 * m_l * np.sum(v_l**2, axis=1) + 0.5 * m_c * np.sum(v_c**2, axis=1) + t_f
              - (m_l * Y[:, 2] + m_dry * Y[:, 8]) * g + 0.5 * P[ph.P_K] * stretch**2)
    work = _trapezoid(np.sum(aero[:, 0] * v_c, axis=1) + np.sum(aero[:, 1] * v_l, axis=1), t)
    damper = _trapezoid((tension - P[ph.P_K] * stretch) ** 2 / P[ph.P_C], t)
    speed2 = np.sum(v_c**2, axis=1)
    intake = np.sum(0.25 * (speed2[1:] + speed2[:-1]) * np.diff(m_c))
    per_mu = t_f / mu  # T_f / mu: u . (dM_a/dt) u / 2 = (T_f / mu) dmu/dt
    outside = np.sum(0.5 * (per_mu[1:] + per_mu[:-1]) * np.diff(mu))
    assert energy[-1] - energy[0] == pytest.approx(work - damper - intake - outside,
                                                   abs=1e-6 * abs(work))
    assert outside > 0.02 * abs(work)


def test_a_schedule_open_from_the_start_flies_the_open_apparent_mass_model_bit_for_bit():
    """One stage at the full drag area from t = 0 with no fill: the filling canopy's volume
    is the open canopy's and does not grow, so the run is the open apparent-mass model's."""
    full = DeploymentParameters(stages=(
        DeploymentStage(drag_area=1.0, trigger_time="0 s", fill_constant=0.0),))
    scenario = _case_a()
    initial = InitialCondition(altitude="1000 ft", theta="5 deg")
    plain = fly(scenario, AM, SOLVER, initial, 40.0)
    deployed = fly(scenario.replace(deployment=full), AM, SOLVER, initial, 40.0)
    assert deployed.model.deployed and deployed.model.P[ph.P_KA] == K_A
    np.testing.assert_array_equal(deployed.t, plain.t)
    for name in plain.series.columns:
        np.testing.assert_array_equal(deployed.series[name], plain.series[name], err_msg=name)
    off = fly(scenario, ModelOptions(), SOLVER, initial, 40.0)
    assert not np.allclose(off.series["theta"], plain.series["theta"], rtol=1e-3)


def test_the_packed_canopy_has_no_apparent_mass():
    """Drag area 0, filling or not yet started: V_enc = 0, so neither the apparent mass nor
    the growth of its momentum acts (finite, and every derivative the model's without the
    apparent mass); part-filled, it does."""
    scenario = _case_a(DeploymentParameters(stages=_stages()))
    model = build_model(scenario, AM)
    P = model.P.copy()
    rows = P[ph.NP:].reshape(model.n, 2, ph.NS)
    rows[:, 0, ph.S_FILL], rows[:, 0, ph.S_FROM] = 1.0, 0.0  # filling from 0 over 1 s
    M = model.compiled._replace(P=P)
    no_am = M._replace(P=P.copy())
    no_am.P[ph.P_KA] = no_am.P[ph.P_KN] = 0.0
    y = np.linspace(-3.0, 3.0, model.state_size)
    y[3:6] = (1.0, -2.0, 40.0)
    y[model.base(0) + 2] -= 70.0
    y[model.base(1) + 2] -= 60.0
    y[model.base(0) + 3:model.base(0) + 6] = (4.0, 1.0, 38.0)
    y[model.base(1) + 3:model.base(1) + 6] = (-3.0, 2.0, 41.0)
    diag = np.empty((model.n, ph.ND))
    dy, dy_off = np.empty(model.state_size), np.empty(model.state_size)
    for t in (-1.0, 0.0):  # before the first stage; at its start, f = 0 and df/dt = 0.1 / s
        assert ph.area_fraction(t, P, 0, 2)[0] == 0.0
        ph.evaluate_at(t, y, M, dy, diag)
        ph.evaluate_at(t, y, no_am, dy_off, diag)
        assert np.all(np.isfinite(dy))
        np.testing.assert_array_equal(dy, dy_off)
    ph.evaluate_at(0.5, y, M, dy, diag)
    ph.evaluate_at(0.5, y, no_am, dy_off, diag)
    assert not np.allclose(dy[model.base(0) + 3:], dy_off[model.base(0) + 3:], rtol=1e-3)


def test_the_apparent_mass_raises_the_opening_peak_and_the_run_settles_to_its_trim():
    """Case a's two canopies from line stretch at 150 ft/s, reefed at 10 %, full open from
    6 s: with the apparent mass the full-open peak is 6.9 % higher (143,560 against
    134,280 N; the reefed stage's 0.3 % lower, 80,310 against 80,520 N, at the end of the
    reefed fill, when the apparent mass's pull has slowed the canopies more, to 43.6
    against 44.2 m/s), and after the last stage the run settles to the open apparent-mass
    model's trim: the descent rate and riser tension within 0.13 % and 0.05 % of it (the
    test allows 0.2 % and 0.5 %), the pendulum period within 0.12 % of a run from that
    trim (1 % allowed), 14.1 s, 10 % shorter than the 15.7 s without the apparent mass
    (docs/deployment.md)."""
    scenario = _case_a(DeploymentParameters(stages=_stages()))
    start = InitialCondition(altitude="6000 ft", theta_dot="0.05 rad/s")
    runs, periods = {}, {}
    for am in (True, False):
        options = ModelOptions(apparent_mass=am)
        runs[am] = _line_stretch(scenario, 120.0, theta_dot="0.05 rad/s", options=options)
        ref = fly(_case_a(), options, SOLVER, start, 120.0)
        assert runs[am].trim.descent_rate == ref.trim.descent_rate  # the open trim
        periods[am] = [np.mean(np.diff(upward_crossings(r.t[r.t > 40.0],
                                                        r.series["theta"][r.t > 40.0])))
                       for r in (runs[am], ref)]
    on, off = runs[True], runs[False]
    assert on.model.scenario.aero.damping_total == off.model.scenario.aero.damping_total
    np.testing.assert_array_less(1.05 * off.loads.peak[:, 1], on.loads.peak[:, 1])
    np.testing.assert_array_equal(np.round(on.loads.peak, -1), [[80310, 143560]] * 2)
    np.testing.assert_array_equal(np.round(off.loads.peak, -1), [[80520, 134280]] * 2)
    speeds = []  # canopy 1's descent rate at the reefed stage's peak tension [m/s]
    for run in (on, off):
        reefed = run.series.t < 6.0
        speeds.append(round(run.series["v_PC1_n3"][reefed][np.argmax(
            run.series["T_1"][reefed])], 1))
    assert speeds == [43.6, 44.2]
    late = on.series.t > 40.0
    assert np.mean(on.series["v_PL_n3"][late]) == pytest.approx(on.trim.descent_rate,
                                                                rel=2e-3)
    assert np.mean(on.series["T_1"][late]) == pytest.approx(on.trim.tension[0], rel=5e-3)
    assert periods[True][0] == pytest.approx(periods[True][1], rel=0.01)
    assert periods[True][1] < 0.95 * periods[False][1]
    assert (round(periods[True][1], 1), round(periods[False][1], 1)) == (14.1, 15.7)
