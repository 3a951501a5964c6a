"""The predicted cycle in the multibody model: does the swing stay on it?

:func:`multibody_on_cycle` starts :func:`chutedyn.simulate`'s multibody model at the cycle's
start (B*'s velocity, the swing angle at its maximum, at rest in rate), at constant density
and with the same canopy curve, and measures the swing over the last periods of the run.
Two ways to fly the dumbbell's canopies:

- ``lumped``: one canopy with the cluster's area, mass and dry weight, flown out by nothing,
  on the scenario's elastic riser -- the dumbbell's parachute with a riser that stretches
  and a capsule that is a particle;
- ``cluster``: the scenario's canopies at its flyout angle, each seeing its own angle of
  attack (docs/clusters.md): what the dumbbell leaves out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.core.signals import upward_crossings
from chutedyn.model.options import DEFAULT_UNSTEADY_FORM, InitialCondition, ModelOptions
from chutedyn.model.params import Scenario
from chutedyn.simulation.simulate import simulate
from chutedyn.stability.limitcycle.cycle import Cycle
from chutedyn.stability.limitcycle.family import Family

#: Layouts of :func:`multibody_on_cycle`.
LAYOUTS = ("lumped", "cluster")


@dataclass(frozen=True)
class CycleCheck:
    """The multibody swing started on a cycle (SI).

    Attributes
    ----------
    layout : str
        One of :data:`LAYOUTS`.
    swing_amplitude : float
        Half the range of the planar swing angle over the last ``periods`` periods [rad].
    period : float
        Mean time between the swing's upward crossings of its mid-range over those
        periods (linear interpolation between samples) [s].
    amplitude_error, period_error : float
        Relative to the cycle.
    t, theta : ndarray
        The run's time [s] and swing angle theta [rad] (for a figure).
    """

    layout: str
    swing_amplitude: float
    period: float
    amplitude_error: float
    period_error: float
    t: np.ndarray
    theta: np.ndarray


def _lumped(scenario: Scenario) -> Scenario:
    """The scenario's canopies as one: the cluster's area, mass and dry weight, no flyout."""
    s = scenario.system
    n = s.parachute_count
    one = s.replace(parachute_count=1, reference_area=n * s.reference_area)
    return scenario.replace(system=one, cluster=scenario.cluster.replace(flyout_angle=0.0))


def multibody_on_cycle(scenario: Scenario, aero: str, cycle: Cycle, *, layout: str = "lumped",
                       periods: float = 10.0, measured: float = 3.0,
                       altitude: float = 4000.0, unsteady_form: str = DEFAULT_UNSTEADY_FORM
                       ) -> CycleCheck:
    """Fly the multibody model from ``cycle``'s start for ``periods`` periods and measure
    the swing over the last ``measured`` of them (module docstring).

    Parameters
    ----------
    scenario : Scenario
        The scenario of the cycle, with the multibody sections ([riser], [cluster]).
    aero : str
        The cycle's coefficient model.
    cycle : Cycle
        From :func:`~chutedyn.stability.limitcycle.limit_cycles` (its ``start`` is
        ``(v_x, v_z, theta, theta_dot)`` [m/s, m/s, rad, rad/s]).
    layout : {"lumped", "cluster"}
    periods, measured : float
        Length of the run and of the measured end, in periods of the cycle.
    altitude : float
        Start altitude of B* [m] (constant density: it only keeps the run in the air).
    unsteady_form : {"lag", "additive"}
        Form of the canopies' unsteady term, as the cycle was computed with.

    Returns
    -------
    CycleCheck
    """
    # a table's own trim, slope and C_A
    p = Family(scenario, aero, unsteady_form=unsteady_form).base
    flown = scenario.replace(aero=scenario.aero.replace(
        trim_angle=p.alpha_0, normal_force_slope=p.C_N_alpha, axial_force_coefficient=p.C_A))
    flown = _lumped(flown) if layout == "lumped" else flown
    v_x, v_z, theta, theta_dot = cycle.start
    t_end = periods * cycle.period
    run = simulate(flown, "multibody",
                   initial=InitialCondition.si(altitude=altitude + v_z * t_end, theta=theta,
                                               theta_dot=theta_dot, velocity=(v_x, v_z)),
                   until=t_end, options=ModelOptions(aero=aero, density="constant",
                                                     unsteady_form=unsteady_form))
    s = run.series
    t, th = s.t, s["theta"]
    late = t >= t_end - measured * cycle.period
    amplitude = 0.5 * float(th[late].max() - th[late].min())
    x = th[late] - 0.5 * float(th[late].max() + th[late].min())
    crossings = upward_crossings(t[late], x)  # upward crossings of the mid-range
    period = float(np.mean(np.diff(crossings))) if crossings.size >= 2 else math.nan
    return CycleCheck(layout, amplitude, period, amplitude / cycle.swing_amplitude - 1.0,
                      period / cycle.period - 1.0, t, th)
