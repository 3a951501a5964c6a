"""Eqs. 31-32 solved backwards, and the result object's dictionary."""

import numpy as np
import pytest

from chutedyn import analyze, preset
from chutedyn.flight.identify.inversion import invert_linear_model
from chutedyn.model.presets import CASES


@pytest.mark.parametrize("case", CASES)
def test_round_trip_through_eqs_31_32(case):
    sc = preset(case)
    la = analyze(sc)
    m = invert_linear_model(sc, float(la.b), float(la.omega_d), np.zeros((2, 2)))
    assert m.C_N_alpha == pytest.approx(sc.aero.normal_force_slope, abs=1e-12)
    assert m.damping_total == pytest.approx(sc.aero.damping_total, abs=1e-12)
    assert m.L_L_inferred == pytest.approx(float(la.L_L), rel=1e-12)
    assert m.L_L_eq41 == float(la.L_L)
    assert m.L_L_inferred == pytest.approx(sc.system.gravity / float(la.omega_n) ** 2)
    assert m.nominal_period == float(la.period) and m.C_N_alpha_sigma == 0.0


def test_uncertainties_follow_to_first_order():
    sc = preset("e")
    la = analyze(sc)
    b, w = float(la.b), float(la.omega_d)
    cov = np.array([[1e-8, 2e-9], [2e-9, 4e-8]])
    m = invert_linear_model(sc, b, w, cov)
    rng = np.random.default_rng(0)
    draws = rng.multivariate_normal([b, w], cov, 800)
    c = [invert_linear_model(sc, x, y, cov).C_N_alpha for x, y in draws]
    d = [invert_linear_model(sc, x, y, cov).damping_total for x, y in draws]
    assert np.std(c) == pytest.approx(m.C_N_alpha_sigma, rel=0.1)
    assert np.std(d) == pytest.approx(m.damping_total_sigma, rel=0.1)
