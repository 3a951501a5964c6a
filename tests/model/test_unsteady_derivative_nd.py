"""The canopy's unsteady derivative given nondimensionally, ``[aero] unsteady_derivative_nd``:
``C_N_alpha_dot = (C_N_alpha_dot)_nd D0 / (2 V_inf)``, resolved once into the total of
Eq. 25 that every model reads."""

import math
import tomllib

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.base.errors import ChutedynError
from chutedyn.core import aerodynamics
from chutedyn.model.config import ConfigError, scenario_from_dict, scenario_to_toml
from chutedyn.model.keys import apply_values
from chutedyn.model.options import ModelOptions
from chutedyn.model.presets import CASES, TABLE3, preset_dict
from chutedyn.simulation.dumbbell import dumbbell_parameters
from chutedyn.simulation.multibody import build_model


def nd_scenario(nd=-2.0, case="a"):
    d = preset_dict(case)
    d["aero"].pop("damping_total")
    d["aero"]["unsteady_derivative_nd"] = nd
    return scenario_from_dict(d, name=f"{case}-nd")


def expected(scenario, nd):
    """``(C_N_alpha_dot)_nd D0 / (2 V)`` written out: D0 = sqrt(4 S_ref / pi)."""
    d0 = math.sqrt(4.0 * scenario.system.reference_area / math.pi)
    return nd * d0 / (2.0 * scenario.flight.airspeed)


def test_the_core_conversion_is_the_reference_time_d0_over_2v():
    assert aerodynamics.unsteady_derivative_from_nondimensional(1.0, math.pi, 2.0) == \
        pytest.approx(0.5, rel=1e-15)  # D0 = 2 m, D0 / 2V = 0.5 s
    s = np.array([100.0, 400.0])
    np.testing.assert_allclose(aerodynamics.unsteady_derivative_from_nondimensional(
        -1.0, s, 10.0), -np.sqrt(4 * s / np.pi) / 20.0, rtol=1e-15)


@pytest.mark.parametrize("nd", [-2.0, 0.0, 0.7])
def test_every_model_reads_the_same_unsteady_derivative(nd):
    s = nd_scenario(nd)
    want = expected(s, nd)
    assert dumbbell_parameters(s).C_N_alpha_dot == pytest.approx(want, rel=1e-12, abs=1e-14)
    for aero in ("linear", "cubic"):  # the multibody model: kappa times the plane's
        m = build_model(s, ModelOptions(aero=aero))
        assert m.unsteady == pytest.approx(m.kappa * want, rel=1e-12, abs=1e-14)
    # the total that the linear analysis (Eq. 31) reads is Eq. 25 of the same derivative
    la_total = s.aero.damping_total
    p = dumbbell_parameters(s)
    assert la_total == pytest.approx(
        aerodynamics.total_damping(want, p.C_N_alpha, p.L_C, p.V_inf), rel=1e-12)


def test_the_same_nondimensional_value_scales_with_speed_and_size():
    s = nd_scenario(-2.0)
    faster = apply_values(s, {"flight.airspeed": 1.5 * s.flight.airspeed,
                              "system.reference_area": 2.0 * s.system.reference_area})
    ratio = math.sqrt(2.0) / 1.5  # D0 grows as sqrt(S_ref), the reference time falls as 1/V
    assert dumbbell_parameters(faster).C_N_alpha_dot == pytest.approx(
        ratio * dumbbell_parameters(s).C_N_alpha_dot, rel=1e-12)
    assert dumbbell_parameters(faster).C_N_alpha_dot == pytest.approx(
        expected(faster, -2.0), rel=1e-12)
    # canopy count and loading change L_C, hence the total, not the canopy's derivative
    heavier = apply_values(s, {"system.capsule_weight": 1.3 * s.system.capsule_weight,
                               "system.parachute_count": 3})
    assert heavier.aero.damping_total != pytest.approx(s.aero.damping_total, rel=1e-3)
    assert dumbbell_parameters(heavier).C_N_alpha_dot == pytest.approx(
        expected(heavier, -2.0), rel=1e-12)


def test_a_sweep_of_the_nondimensional_value_resolves_element_wise():
    s = nd_scenario(-2.0)
    values = np.array([-1.0, 0.0, 1.0])
    swept = apply_values(s, {"aero.unsteady_derivative_nd": values})
    p = dumbbell_parameters(s)
    np.testing.assert_allclose(
        swept.aero.damping_total,
        aerodynamics.total_damping(values * expected(s, 1.0), p.C_N_alpha, p.L_C, p.V_inf),
        rtol=1e-12)


def test_the_toml_round_trip_keeps_the_canopy_property():
    s = nd_scenario(-2.0)
    text = scenario_to_toml(s, units="si")
    assert "unsteady_derivative_nd = -2" in text and "\ndamping_total" not in text
    back = scenario_from_dict(tomllib.loads(text))
    assert back.aero.unsteady_derivative_nd == -2.0
    assert back.aero.damping_total == pytest.approx(s.aero.damping_total, rel=1e-9)
    assert dumbbell_parameters(back).C_N_alpha_dot == pytest.approx(expected(s, -2.0),
                                                                    rel=1e-9)


@pytest.mark.parametrize("case", CASES)
def test_the_paper_presets_keep_the_dimensional_total(case):
    s = preset(case)
    assert s.aero.unsteady_derivative_nd is None
    assert s.aero.damping_total == pytest.approx(TABLE3[case]["damping"])
    assert "unsteady_derivative_nd" not in scenario_to_toml(s)


def test_both_forms_at_once_are_refused_naming_both():
    d = preset_dict("a")
    d["aero"]["unsteady_derivative_nd"] = -2.0
    with pytest.raises(ConfigError, match=r"aero\.damping_total = '0\.0 s/rad' and "
                                          r"aero\.unsteady_derivative_nd = -2\.0 are both given"):
        scenario_from_dict(d, source="both.toml")


def test_the_nondimensional_form_needs_the_airspeed():
    d = preset_dict("a")
    d["aero"].pop("damping_total")
    d["aero"]["unsteady_derivative_nd"] = -2.0
    d.pop("flight")
    with pytest.raises(ConfigError, match=r"nd\.toml: aero\.unsteady_derivative_nd = -2\.0 is "
                                          r"not allowed: must be given with a \[flight\]"):
        scenario_from_dict(d, source="nd.toml")


def test_a_study_cannot_vary_the_total_of_a_nondimensional_scenario():
    with pytest.raises(ChutedynError, match="vary aero.unsteady_derivative_nd instead"):
        apply_values(nd_scenario(-2.0), {"aero.damping_total": 0.1})


def test_a_bad_nondimensional_value_names_the_key():
    d = preset_dict("a")
    d["aero"].pop("damping_total")
    d["aero"]["unsteady_derivative_nd"] = "fast"
    with pytest.raises(ConfigError, match="aero.unsteady_derivative_nd"):
        scenario_from_dict(d, source="bad.toml")
