"""The closed-form response's trajectory (Eq. 13 integrated twice) against SciPy's DOP853 at
tight tolerances: the quadrature is the reference's equal to a few 1e-11 m."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from chutedyn import preset
from chutedyn.core import linear
from chutedyn.core.dynamics import acceleration_mass_centre_n
from chutedyn.linear.analysis import swing_model
from chutedyn.linear.response import closed_form_response
from chutedyn.model.options import InitialCondition


@pytest.mark.parametrize("case", ["a", "b", "e"])
def test_the_trajectory_is_eq_13_integrated(case):
    t = np.arange(0.0, 60.0 + 1e-9, 0.02)
    m, start = swing_model(preset(case)), InitialCondition.sec4a()
    r = closed_form_response(preset(case), t)

    def rhs(tt, y):
        th, _, _, A_x, A_z, _, _ = linear.swing_response(tt, start.theta, start.theta_dot, m)
        a1, a3 = acceleration_mass_centre_n(th, A_x, A_z, m.W_tot, m.m_tot)
        return [y[2], y[3], a1, a3]

    names = ("r_Bstar_n1", "r_Bstar_n3", "v_Bstar_n1", "v_Bstar_n3")
    ref = solve_ivp(rhs, (0.0, t[-1]), [r[n][0] for n in names], method="DOP853",
                    t_eval=t, rtol=1e-13, atol=1e-13).y
    for name, row in zip(names, ref, strict=True):
        np.testing.assert_allclose(r[name], row, rtol=0, atol=5e-10, err_msg=name)
