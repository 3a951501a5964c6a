"""The nonlinear dumbbell with C_N(alpha), C_A(alpha) models and a varying atmosphere."""

import numpy as np
import pytest

from chutedyn import InitialCondition, ModelOptions, preset, simulate
from chutedyn.base.errors import ChutedynError
from chutedyn.core import dumbbell_rhs
from chutedyn.core.atmosphere import us1976_density
from chutedyn.linear.sinusoid import fit_damped_sinusoid
from chutedyn.model.options import DEFAULT_AERO
from chutedyn.simulation.dumbbell import dumbbell_parameters


def run(case, until, aero="linear", density=None, theta_dot=0.02, unsteady_form="lag"):
    """The nonlinear dumbbell's time history, every 0.1 s."""
    return simulate(preset(case), until=until, initial=InitialCondition.si(theta_dot=theta_dot),
                    options=ModelOptions(aero=aero, density=density,
                                         unsteady_form=unsteady_form)).series


@pytest.mark.parametrize("aero", ["linear", "cubic", "stable", "unstable"])
def test_trim_is_an_equilibrium_of_every_model(aero):
    p = dumbbell_parameters(preset("a"), aero=aero)
    dy = dumbbell_rhs.rhs(0.0, dumbbell_rhs.trim_state(p, z=-1371.6), p)
    np.testing.assert_allclose(dy[2:], 0.0, atol=1e-12)


def test_table_sets_its_own_trim_and_slope():
    p = dumbbell_parameters(preset("a"), aero="unstable")
    assert np.degrees(p.alpha_0) == pytest.approx(20.0, abs=1e-9)  # Fig. 1's alpha_0
    cn, ca = p.aero(np.array([p.alpha_0]))
    assert cn[0] == pytest.approx(0.0, abs=1e-12) and p.C_A == pytest.approx(ca[0])
    h = 1e-3
    slope = (p.aero(np.array([p.alpha_0 + h]))[0] - p.aero(np.array([p.alpha_0 - h]))[0]) / (2 * h)
    assert p.C_N_alpha == pytest.approx(float(slope[0]), rel=1e-6)


def test_cubic_agrees_with_linear_for_tiny_swings():
    """Same trim and slope: at 1e-4 rad/s the quadratic term of the cubic is negligible."""
    runs = {a: run("b", 60.0, aero=a, theta_dot=1e-4) for a in ("linear", "cubic")}
    scale = np.max(np.abs(runs["linear"]["theta"]))
    np.testing.assert_allclose(runs["cubic"]["theta"], runs["linear"]["theta"],
                               atol=2e-3 * scale)


def test_cubic_curvature_changes_moderate_swings():
    lin, cub = run("b", 60.0), run("b", 60.0, aero="cubic")
    assert np.max(np.abs(cub["theta"] - lin["theta"])) > 0.05 * np.max(np.abs(lin["theta"]))


def test_unstable_curve_with_the_unsteady_term_added_grows_into_pendulum_motion():
    """Fig. 1's solid curve with zero total damping at trim and the unsteady term added to
    the curve: the swing grows (with the lag it decays slowly: test_unsteady_lag.py)."""
    r = run("a", 100.0, aero="unstable", unsteady_form="additive")
    assert fit_damped_sinusoid(r.t, r["theta"]).b < 0


def test_entrapped_air_follows_the_density():
    """Conclusion 4 in the model: m_C = W_C/g + (m_C,ref - W_C/g) rho / rho_ref."""
    p = dumbbell_parameters(preset("a"))
    y = dumbbell_rhs.trim_state(p, z=-1371.6)
    same = dumbbell_rhs.local_parameters(y, p, lambda h: p.rho + 0.0 * h)
    assert same.m_C == pytest.approx(p.m_C, rel=1e-14)
    dense = dumbbell_rhs.local_parameters(y, p, lambda h: 2 * p.rho + 0.0 * h)
    m_dry = p.W_C / p.g
    assert dense.m_C - m_dry == pytest.approx(2 * (p.m_C - m_dry), rel=1e-14)
    assert dense.rho == pytest.approx(2 * p.rho)


def test_us1976_descent_lengthens_the_period():
    """Descending from 4500 ft into denser air: more entrapped air, larger L_L (Eq. 41 with
    C_N_alpha above C_A W_C / W_tot), a longer period than at constant density."""
    const, atmo = run("a", 100.0), run("a", 100.0, density="us1976")
    p_const = 2 * np.pi / fit_damped_sinusoid(const.t, const["theta"]).omega_d
    p_atmo = 2 * np.pi / fit_damped_sinusoid(atmo.t, atmo["theta"]).omega_d
    assert p_atmo > p_const * 1.005
    assert us1976_density(0.0) > dumbbell_parameters(preset("a")).rho


@pytest.mark.parametrize("model, options, needle", [
    ("reduced", {"aero": "unstable"}, "reduced"),
    ("reduced", {"density": "us1976"}, "reduced"),
    ("dumbbell", {"density": "thick"}, "density"),
    ("dumbbell", {"aero": "nonsense"}, "nonsense"),
])
def test_bad_model_choices(model, options, needle):
    with pytest.raises(ChutedynError, match=needle):
        simulate(preset("a"), model, until=1.0, options=ModelOptions(**options))


def test_cli_dumbbell_with_table_and_atmosphere(cli, tmp_path):
    out = tmp_path / "d.csv"
    code, _, err = cli("simulate", "--case", "a", "--model", "dumbbell", "--until", "20",
                       "--aero", "unstable", "--density", "us1976", "--out", out)
    assert code == 0, err
    import pandas as pd

    df = pd.read_csv(out)
    assert len(df) == 201 and "theta [deg]" in df.columns


def test_the_reduced_dumbbell_flies_eq29_with_the_default_cubic():
    """The reduced dumbbell is the linearisation (Eqs. 26, 29): the default cubic, whose trim
    and slope are Eq. 19's, gives the linear run bit for bit, recorded as linear."""
    assert ModelOptions().aero == DEFAULT_AERO == "cubic"
    cubic = simulate(preset("a"), "reduced", until=20.0).series
    linear = simulate(preset("a"), "reduced", until=20.0,
                      options=ModelOptions(aero="linear")).series
    np.testing.assert_array_equal(cubic["theta"], linear["theta"])
    assert cubic.meta["aero"] == linear.meta["aero"] == "linear"


@pytest.mark.slow
def test_the_bounded_cubic_from_the_sec_ivb_start():
    """docs/dumbbell.md: preset a's swing grows to 4.9 deg within 200 s and then decays
    below 1 deg by 300 s; preset b's settles at 6.0 deg; the linear curve holds both within
    2.5 deg; with the unsteady term added, preset a's angle of attack reaches 90 deg at
    15.4 s."""
    def window(r, t0, t1):
        return float(np.degrees(np.abs(r["theta"][(r.t >= t0) & (r.t < t1)]).max()))

    a = run("a", 400.0, aero="cubic")
    assert window(a, 100.0, 200.0) == pytest.approx(4.9, abs=0.05)
    assert window(a, 300.0, 400.0) < 1.0
    b = run("b", 600.0, aero="cubic")
    assert window(b, 500.0, 600.0) == pytest.approx(6.0, abs=0.05)
    for case in "ab":
        assert window(run(case, 200.0), 0.0, 200.0) < 2.5
    with pytest.raises(ChutedynError, match=r"t = 15\.4"):
        run("a", 100.0, aero="cubic", unsteady_form="additive")
