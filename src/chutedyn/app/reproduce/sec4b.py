"""Sec. IV.B: the runs behind Figs. 11 and 12 -- the paper's dumbbell beside our multibody.

The paper integrates Eq. 29 with the two translational equations of Eq. 13 (black
curves) and compares with CAPDYN and FAST (blue, green). We run the same reduced
dumbbell (:func:`chutedyn.simulate`, ``model="reduced"``) and, in place of CAPDYN/FAST,
our multibody model (``model="multibody"``): particle capsule, the cluster lumped into
one canopy of the cluster's area and mass on an elastic riser
(:func:`chutedyn.stability.damping.lumped_scenario`: the paper's effective parachute; a cluster
held at its flyout by the contact descends vertically, docs/multibody.md, "Contact and
flyout", and case c's canopies, C_N_alpha = 0, hold no flyout), constant density, no
wind, linear C_N (the paper's settings), from the Sec. IV.B start (r(0) = -4500 n3 ft,
theta_0 = 0, theta_dot_0 = 0.02 rad/s, v_B*(0) of each case). The nonlinear dumbbell
(Eqs. 13, 16 with the aerodynamics at the instantaneous state) runs beside them: it
separates what the multibody model adds from what the reduced dumbbell leaves out (the
reduced variant's A_z depends on theta and theta_dot only, so a change of B*'s velocity
never changes the angle of attack). All run to the multibody's landing time. The models
write the same columns (:mod:`chutedyn.model.outputs`), so each speed is one column of all
three.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.results import TimeSeries
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.model.options import PAPER_OPTIONS, InitialCondition, SolverOptions
from chutedyn.model.presets import preset
from chutedyn.simulation.simulate import simulate
from chutedyn.stability.damping import lumped_scenario

#: Cases of Fig. 11 and of Fig. 12.
CASES_FIG11 = ("a", "b", "c")
CASES_FIG12 = ("b", "f")

#: The models of each run, in drawing order.
MODELS = ("dumbbell", "nonlinear", "multibody")

#: The compared quantities: name -> (column, sign, label). Eastward is -n1 (n1 points west
#: in the paper's simulations), downward is +n3.
SPEEDS = {
    "capsule_east": ("v_PL_n1", -1.0, "capsule eastward speed $-v^{P_L} \\cdot n_1$"),
    "parachute_east": ("v_PC_n1", -1.0, "parachute eastward speed $-v^{P_C} \\cdot n_1$"),
    "capsule_down": ("v_PL_n3", 1.0, "capsule downward speed $v^{P_L} \\cdot n_3$"),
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

    def speed(self, name: str, model: str, units: str = DEFAULT_UNITS) -> np.ndarray:
        """Speed ``name`` of :data:`SPEEDS` from ``model`` (one of :data:`MODELS`), on
        the dumbbell's times, in unit system ``units``."""
        column, sign, _ = SPEEDS[name]
        if model in ("dumbbell", "nonlinear"):
            return sign * getattr(self, model).value(column, units)
        m = self.multibody
        return sign * np.interp(self.dumbbell.t, m.t, m.value(column, units))


def sec4b_run(case: str, dt: float = 0.1) -> Sec4bRun:
    """Run the dumbbell and the multibody model for ``case`` from the Sec. IV.B start."""
    scenario = preset(case)
    start, solver = InitialCondition.sec4b(case), SolverOptions(dt_out=dt)
    paper = PAPER_OPTIONS  # Sec. IV.B: the paper's Eq. 19
    mb = simulate(lumped_scenario(scenario, stiff=False), "multibody", initial=start,
                  options=paper, solver=solver).series
    end = float(np.arange(0.0, mb.t[-1], dt)[-1])  # the last output time before the landing
    dumbbells = [simulate(scenario, model, initial=start, until=end, options=paper,
                          solver=solver).series
                 for model in ("reduced", "dumbbell")]
    return Sec4bRun(case, *dumbbells, mb)


def sec4b_runs() -> dict:
    """``{case: Sec4bRun}`` for every case of Figs. 11 and 12."""
    return {c: sec4b_run(c) for c in dict.fromkeys(CASES_FIG11 + CASES_FIG12)}
