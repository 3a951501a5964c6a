"""Validation 1: the planar two-canopy multibody model against the nonlinear dumbbell.

Stiff risers (ten times the presets' stiffness, damping ratio kept), a symmetric flyout
of 5 deg, the riser length projected on the pendulum plane equal to L (the model's
definition: riser length L / cos(psi)), the paper's Sec. IV.B start, 60 s: the swing
period within 1 % and the amplitude within 5 % for cases a, b, c and f. At the presets'
10 deg flyout the cluster's flyout-breathing coupling moves case f's amplitude by
about 5 % (docs/multibody.md, "Validation").

Needs :func:`chutedyn.dumbbell.simulate_dumbbell` (built on a parallel branch); the
test is skipped until that module is present.
"""

import math

import numpy as np
import pytest

from chutedyn import preset
from chutedyn.multibody import InitialCondition, MultibodyOptions, simulate_multibody
from chutedyn.presets import sec4b_start


def period_and_amplitude(t, theta):
    """Mean interval between upward zero crossings [s] and the largest |theta| [rad]."""
    i = np.nonzero((theta[:-1] < 0) & (theta[1:] >= 0))[0]
    crossings = t[i] - theta[i] * (t[i + 1] - t[i]) / (theta[i + 1] - theta[i])
    return float(np.mean(np.diff(crossings))), float(np.max(np.abs(theta)))


def planar_scenario(case):
    scen = preset(case)
    return scen.replace(
        riser=scen.riser.replace(stiffness=10 * scen.riser.stiffness,
                                 damping=math.sqrt(10) * scen.riser.damping),
        cluster=scen.cluster.replace(flyout_angle=math.radians(5.0)))


@pytest.mark.parametrize("case", ["a", "b", "c", "f"])
def test_multibody_agrees_with_nonlinear_dumbbell(case):
    from chutedyn import dumbbell

    scen = planar_scenario(case)
    start = sec4b_start(case)
    ref = dumbbell.simulate_dumbbell(scen, t_end=60.0, theta0=start["theta"],
                                     theta_dot0=start["theta_dot"],
                                     r0=(0.0, -start["altitude"]), v0=start["velocity"],
                                     rtol=1e-10, atol=1e-10)
    mb = simulate_multibody(scen, MultibodyOptions(rtol=1e-8, atol=1e-8, dt_out=0.02),
                            initial=InitialCondition.sec4b(case), until=60.0).series
    p_ref, a_ref = period_and_amplitude(np.asarray(ref.t), np.asarray(ref["theta"]))
    p_mb, a_mb = period_and_amplitude(mb.t, mb["theta"])
    assert p_mb == pytest.approx(p_ref, rel=0.01)
    assert a_mb == pytest.approx(a_ref, rel=0.05)


def test_cli_simulate_dumbbell_writes_its_series(tmp_path):
    from chutedyn.cli import main

    out = tmp_path / "d.csv"
    assert main(["simulate", "--case", "b", "--model", "dumbbell", "--until", "20",
                 "--out", str(out)]) == 0
    assert "theta [rad]" in out.read_text().splitlines()[0]
