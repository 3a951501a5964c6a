"""The stability results in both unit systems (chutedyn.base.results.Result): ``to_dict`` is
strict JSON, ``to_pandas`` names each column's unit, and a converted number is the SI
attribute it comes from."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.model.options import InitialCondition, ModelOptions
from chutedyn.simulation.multibody.linear import linearise
from chutedyn.simulation.multibody.model import build_model
from chutedyn.stability.damping import damping_budget, dumbbell_vs_multibody
from chutedyn.stability.limitcycle import (
    LIMIT_CYCLE_OPTIONS,
    Cycle,
    CycleCheck,
    Diagram,
    Estimate,
    LimitCycles,
    Settling,
    SimulationPoint,
)
from chutedyn.stability.modes import modal_analysis

FT = 0.3048


def strict_json(d):
    """``d`` through strict JSON (no NaN, no infinity)."""
    return json.loads(json.dumps(d, allow_nan=False))


@pytest.fixture(scope="module")
def cycle():
    """A cycle as :func:`~chutedyn.stability.limitcycle.cycle.describe` gives it (SI)."""
    return Cycle(swing_amplitude=0.5, swing_centre=0.0, alpha_amplitude=0.6, alpha_min=-0.6,
                 alpha_max=0.6, period=15.0, multipliers=(0.29 + 0j, 0.01 - 0.02j),
                 descent_rate=10.0, descent_rate_swing=3.0, parameter=0.7, closure=1e-9,
                 start=(-1.0, 10.0, 0.5, 0.0))


@pytest.fixture(scope="module")
def checks(cycle):
    t = np.linspace(0.0, 30.0, 4)
    empty = np.zeros(0)
    return (CycleCheck("lumped", cycle, 0.49, 15.1, -0.02, 0.0067, t, 0.5 * np.cos(t)),
            CycleCheck("cluster", cycle, math.nan, math.nan, math.nan, math.nan, empty, empty,
                       "the canopies push each other apart"))


@pytest.fixture(scope="module")
def cycles(cycle, checks):
    return LimitCycles("example", LIMIT_CYCLE_OPTIONS, 0.7, -0.03, 14.4, (cycle,),
                       (Estimate(0.49, 14.0, -0.02, -1 / 15),),
                       None, (Settling(0.1, "trim", 432.0),
                              Settling(0.4, "cycle", 432.0, 0.5, 15.0, (0.0,) * 4)),
                       {"cycles through both trims": (cycle,)}, None, checks)


def test_a_cycle(cycle):
    us, si = strict_json(cycle.to_dict("us")), strict_json(cycle.to_dict("si"))
    assert us["descent_rate"] == {"value": pytest.approx(10.0 / FT), "unit": "ft/s"}
    assert si["descent_rate"] == {"value": 10.0, "unit": "m/s"}
    assert us["swing_amplitude"] == si["swing_amplitude"] == {
        "value": pytest.approx(math.degrees(0.5)), "unit": "deg"}
    assert us["start"]["vz"]["value"] == pytest.approx(10.0 / FT)
    assert us["stable"] and us["through_both_trims"]
    frame = cycle.to_pandas()
    assert frame.loc[0, "descent_rate_swing [ft/s]"] == pytest.approx(3.0 / FT)
    assert cycle.to_pandas("si").loc[0, "period [s]"] == 15.0


def test_the_limit_cycles(cycles):
    us, si = strict_json(cycles.to_dict()), strict_json(cycles.to_dict("si"))
    assert us["aero"] == LIMIT_CYCLE_OPTIONS.aero and us["apparent_mass"] is False
    (c,) = us["cycles"]
    assert c["descent_rate"]["value"] == pytest.approx(10.0 / FT)
    assert si["cycles"][0]["hb_swing_amplitude"]["value"] == pytest.approx(math.degrees(0.49))
    assert si["damping_total"] == {"value": 0.7, "unit": "s/rad"}
    assert [m["layout"] for m in us["multibody"]] == ["lumped"]
    assert us["multibody"][0]["swing_amplitude"]["value"] == pytest.approx(math.degrees(0.49))
    (refused,) = us["multibody_not_flown"]
    assert refused["period"]["value"] is None and "apart" in refused["reason"]
    assert us["simulations"][0]["period"] is None
    assert us["simulations"][1]["period"]["value"] == 15.0
    frame = cycles.to_pandas("us")
    assert frame.loc[0, "descent_rate [ft/s]"] == pytest.approx(10.0 / FT)
    assert frame.loc[0, "hb_period [s]"] == 14.0
    assert cycles.to_pandas("si").loc[0, "descent_rate [m/s]"] == 10.0


def test_no_cycle_is_a_table_with_its_columns(cycles):
    from dataclasses import replace

    none = replace(cycles, cycles=(), estimates=())
    assert len(none.to_pandas()) == 0
    assert list(none.to_pandas().columns) == list(cycles.to_pandas().columns)


def test_a_multibody_check(checks):
    flown, refused = checks
    d = strict_json(flown.to_dict("si"))
    assert d["cycle_swing_amplitude"]["value"] == pytest.approx(math.degrees(0.5))
    assert d["period"] == {"value": 15.1, "unit": "s"} and d["reason"] is None
    assert strict_json(refused.to_dict())["amplitude_error"] is None
    frame = flown.to_pandas()
    assert list(frame.columns) == ["t [s]", "theta [deg]"]
    np.testing.assert_allclose(frame["theta [deg]"], np.degrees(flown.theta))


def test_a_diagram(cycle):
    diagram = Diagram("riser_length", 20.0, {"cycles about the trim": (cycle,)},
                      (SimulationPoint(18.0, 0.05, "trim", 0.0, math.nan),))
    us, si = strict_json(diagram.to_dict()), strict_json(diagram.to_dict("si"))
    assert us["value"] == {"value": pytest.approx(20.0 / FT), "unit": "ft"}
    assert si["branches"]["cycles about the trim"][0]["parameter"] == {"value": 0.7,
                                                                        "unit": "m"}
    assert us["simulations"][0]["value"]["value"] == pytest.approx(18.0 / FT)
    assert us["simulations"][0]["period"]["value"] is None
    frame = diagram.to_pandas()
    assert frame.loc[0, "riser_length [ft]"] == pytest.approx(0.7 / FT)
    assert frame.loc[0, "family"] == "cycles about the trim"


def test_the_modes():
    ma = modal_analysis(preset("a"))
    us, si = strict_json(ma.to_dict()), strict_json(ma.to_dict("si"))
    assert us["trim"]["vz"]["value"] == pytest.approx(ma.trim[3] / FT)
    assert si["trim"]["vz"]["value"] == pytest.approx(ma.trim[3])
    frame = ma.to_pandas()
    assert list(frame["mode"]) == [m.name for m in ma.modes]
    assert frame.loc[0, "b [1/s]"] == pytest.approx(ma.pendulum.b)
    assert frame.loc[0, "period [s]"] == pytest.approx(2 * math.pi / ma.pendulum.omega_d)
    one = ma.pendulum.to_pandas("si")
    assert one.loc[0, "participation theta [-]"] == pytest.approx(ma.pendulum.participation[4])
    assert strict_json(ma.pendulum.to_dict())["eigenvector"]["vz"]["unit"] == "(ft/s)/deg"


def test_the_damping_budget_defaults_to_the_package_units():
    budget = damping_budget(preset("a"))
    d = strict_json(budget.to_dict())
    full = d["rows"][-1]
    assert full["b"] == {"value": pytest.approx(budget.b), "unit": "1/s"}
    assert d["eigenvalue"]["imag"] == pytest.approx(budget.omega_d)
    assert budget.to_pandas().loc["full", "omega_d [rad/s]"] == pytest.approx(budget.omega_d)


@pytest.fixture(scope="module")
def linearised():
    model = build_model(preset("a"), ModelOptions(aero="linear"))
    return linearise(model, InitialCondition().altitude)


def test_the_multibody_linearisation(linearised):
    us, si = strict_json(linearised.to_dict()), strict_json(linearised.to_dict("si"))
    assert us["trim"]["airspeed"] == {"value": pytest.approx(linearised.trim.airspeed / FT),
                                      "unit": "ft/s"}
    assert si["trim"]["altitude"]["value"] == pytest.approx(linearised.trim.altitude)
    assert us["pendulum"]["b"]["value"] == pytest.approx(linearised.b)
    assert sum(e["pendulum"] for e in us["eigenvalues"]) == 1
    frame = linearised.to_pandas()
    assert frame.loc[linearised.pendulum_index, "imag [1/s]"] == linearised.omega_d
    assert frame["swing_share [-]"].sum() == pytest.approx(1.0)
    assert frame.attrs["airspeed [ft/s]"] == pytest.approx(linearised.trim.airspeed / FT)


def test_the_comparison_of_the_dumbbell_and_the_multibody_model(linearised):
    c = dumbbell_vs_multibody(preset("a"))
    d = strict_json(c.to_dict("si"))
    rows = {r["model"]: r for r in d["models"]}
    assert rows["multibody"]["b"]["value"] == pytest.approx(linearised.b, abs=1e-12)
    assert rows["coupled"]["b_difference"] == pytest.approx(c.differences("coupled")[0])
    assert rows["paper"]["far"] == c.far("paper")
    frame = c.to_pandas()
    assert frame.loc["multibody", "period [s]"] == pytest.approx(linearised.period, abs=1e-9)
    assert math.isnan(frame.loc["multibody", "b_difference [-]"])
