"""Sec. IV.B: the runs behind Figs. 11 and 12 -- the paper's dumbbell beside our multibody.

The paper integrates Eq. 29 with the two translational equations of Eq. 13 (black
curves) and compares with CAPDYN and FAST (blue, green). We run the same reduced dumbbell
(:func:`chutedyn.simulate_dumbbell`, ``variant="reduced"``) and, in place of CAPDYN/FAST,
our multibody model (:func:`chutedyn.multibody.simulate.simulate_multibody`): particle
capsule, two canopies on elastic risers, constant density, no wind, linear C_N (the
paper's settings), from the Sec. IV.B start (r(0) = -4500 n3 ft, theta_0 = 0,
theta_dot_0 = 0.02 rad/s, v_B*(0) of each case). The nonlinear dumbbell (Eqs. 13, 16 with
the aerodynamics at the instantaneous state) runs beside them: it separates what the
multibody model adds from what the reduced dumbbell leaves out (the reduced variant's
A_z depends on theta and theta_dot only, so a change of B*'s velocity never changes the
angle of attack). All run to the multibody's landing time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dumbbell import simulate_dumbbell
from ..multibody.model import MultibodyOptions
from ..multibody.simulate import InitialCondition, simulate_multibody
from ..presets import preset, sec4b_start
from ..results import TimeSeries

#: Cases of Fig. 11 and of Fig. 12.
CASES_FIG11 = ("a", "b", "c")
CASES_FIG12 = ("b", "f")

#: The models of each run, in drawing order.
MODELS = ("dumbbell", "nonlinear", "multibody")

#: The compared quantities: name -> (dumbbell column, multibody column, sign, label).
#: Eastward is -n1 (n1 points west in the paper's simulations), downward is +n3.
SPEEDS = {
    "capsule_east": ("v_PL_n1", "v1_L", -1.0, "capsule eastward speed $-v^{P_L} \\cdot n_1$"),
    "parachute_east": ("v_PC_n1", "v1_C", -1.0,
                       "parachute eastward speed $-v^{P_C} \\cdot n_1$"),
    "capsule_down": ("v_PL_n3", "v3_L", 1.0, "capsule downward speed $v^{P_L} \\cdot n_3$"),
}


@dataclass(frozen=True, eq=False)
class Sec4bRun:
    """One case of Sec. IV.B: both models on the dumbbell's time grid.

    Attributes
    ----------
    case : str
    dumbbell : TimeSeries
        The reduced dumbbell (Eqs. 13, 29), the paper's black curves.
    nonlinear : TimeSeries
        The nonlinear dumbbell (Eqs. 13, 16, 19, 22), on the same times.
    multibody : TimeSeries
        Our multibody run (CAPDYN/FAST class).
    """

    case: str
    dumbbell: TimeSeries
    nonlinear: TimeSeries
    multibody: TimeSeries

    def speed(self, name: str, model: str, units: str = "us") -> np.ndarray:
        """Speed ``name`` of :data:`SPEEDS` from ``model`` (one of :data:`MODELS`), on
        the dumbbell's times, in unit system ``units``."""
        col_d, col_m, sign, _ = SPEEDS[name]
        if model in ("dumbbell", "nonlinear"):
            return sign * getattr(self, model).value(col_d, units)
        m = self.multibody
        return sign * np.interp(self.dumbbell.t, m.t, m.value(col_m, units))


def sec4b_run(case: str, dt: float = 0.1) -> Sec4bRun:
    """Run the dumbbell and the multibody model for ``case`` from the Sec. IV.B start."""
    scenario = preset(case)
    start = sec4b_start(case)
    mb = simulate_multibody(scenario, MultibodyOptions(dt_out=dt),
                            initial=InitialCondition(**start), until="ground").series
    t = np.arange(0.0, mb.t[-1], dt)
    dumbbells = [simulate_dumbbell(scenario, t_end=float(t[-1]), theta0=start["theta"],
                                   theta_dot0=start["theta_dot"], r0=(0.0, -start["altitude"]),
                                   v0=start["velocity"], variant=variant, t_eval=t)
                 for variant in ("reduced", "nonlinear")]
    return Sec4bRun(case, *dumbbells, mb)


def sec4b_runs() -> dict:
    """``{case: Sec4bRun}`` for every case of Figs. 11 and 12."""
    return {c: sec4b_run(c) for c in dict.fromkeys(CASES_FIG11 + CASES_FIG12)}
