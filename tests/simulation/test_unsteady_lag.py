"""The canopies' unsteady term as the curve at a lagged angle of attack
(``ModelOptions(unsteady_form="lag")``, the default).

Both forms are Eq. 19 on the linear curve; on a nonlinear curve the lag makes the unsteady
force follow the curve's local slope (docs/dumbbell.md, coefficient models).
"""

import numpy as np
import pytest
from test_multibody_contact import flyouts, released

from chutedyn import ChutedynError, InitialCondition, ModelOptions, preset, simulate
from chutedyn.linear.sinusoid import fit_damped_sinusoid
from chutedyn.model.options import DEFAULT_UNSTEADY_FORM
from chutedyn.simulation.multibody import build_model
from chutedyn.simulation.multibody.physics import P_LAG
from chutedyn.stability.limitcycle import Family


def test_the_form_is_checked_and_recorded():
    with pytest.raises(ChutedynError, match=r"ModelOptions.unsteady_form = 'lagged'"):
        ModelOptions(unsteady_form="lagged")
    assert ModelOptions().unsteady_form == DEFAULT_UNSTEADY_FORM == "lag"
    r = simulate(preset("a"), until=1.0, options=ModelOptions(unsteady_form="additive"))
    assert r.meta["unsteady_form"] == "additive"
    assert simulate(preset("a"), until=1.0).meta["unsteady_form"] == "lag"
    m = build_model(preset("a"))
    assert m.P[P_LAG] == pytest.approx(m.unsteady / preset("a").aero.normal_force_slope)
    assert build_model(preset("a"), ModelOptions(unsteady_form="additive")).P[P_LAG] == 0.0
    with pytest.raises(ChutedynError, match="unsteady_form = 'x'"):
        Family(preset("a"), ModelOptions(unsteady_form="x"))


@pytest.mark.parametrize("model", ["dumbbell", "multibody"])
def test_on_the_linear_curve_both_forms_are_eq19(model):
    runs = [simulate(preset("b"), model, until=40.0, initial=InitialCondition.si(theta_dot=0.02),
                     options=ModelOptions(aero="linear", unsteady_form=u)).series
            for u in ("additive", "lag")]
    scale = np.max(np.abs(runs[0]["theta"]))
    np.testing.assert_allclose(runs[1]["theta"], runs[0]["theta"], atol=1e-9 * scale)


@pytest.mark.parametrize("case, b", [("a", 0.0009), ("d", -0.0096), ("e", 0.0165)])
def test_with_the_lag_the_unstable_curve_follows_the_total_damping(case, b):
    """Fig. 1's solid curve in the nonlinear dumbbell: the swing grows with a negative total
    damping (case d, -0.16 s/rad) and decays with a positive one (case e, +0.304 s/rad);
    with zero (case a) the coupling with translation leaves a slow decay."""
    r = simulate(preset(case), until=100.0, initial=InitialCondition.si(theta_dot=0.02),
                 options=ModelOptions(aero="unstable", unsteady_form="lag")).series
    assert fit_damped_sinusoid(r.t, r["theta"]).b == pytest.approx(b, abs=1e-4)


def test_with_the_lag_a_release_inside_the_flyout_returns_on_the_cubic():
    """docs/multibody.md: two canopies released 5 deg inside their 12 deg flyout on the
    bounded cubic overshoot to 16.0 deg and settle at 12 deg within 0.05 deg after 200 s."""
    m, (t, Y, status, *_) = released(ModelOptions(aero="cubic", unsteady_form="lag"))
    assert status == 0 and t[-1] == pytest.approx(200.0)
    psi = np.rad2deg(flyouts(m, Y))
    assert psi.max() == pytest.approx(15.96, abs=0.01)
    assert psi[-1] == pytest.approx([12.0, 12.0], abs=0.05)
