"""Limit cycles of the nonlinear dumbbell: the steady swing a nonlinear C_N(alpha) leads to.

- :func:`limit_cycles`: the cycles at a scenario (amplitude of the swing and of the canopy's
  angle of attack, period, Floquet multipliers and stability, descent rate), the trim's
  basin, and the harmonic-balance estimate of each cycle with its error (:mod:`.search`);
- :func:`bifurcation`: amplitude against one parameter of :data:`PARAMETERS`, with
  simulation points (:mod:`.diagram`);
- :func:`multibody_on_cycle`: the multibody model started on a predicted cycle, and
  :func:`multibody_checks` on each stable cycle (:mod:`.check`);
- :class:`Family`: the dumbbell as a function of one parameter (:mod:`.family`), with the
  model of :data:`LIMIT_CYCLE_OPTIONS` unless told otherwise.

The numerics (shooting, monodromy, continuation in amplitude) are
:mod:`chutedyn.core.periodic`; the estimate is :mod:`chutedyn.core.harmonic_balance`.
"""

from chutedyn.stability.limitcycle.check import CycleCheck, multibody_checks, multibody_on_cycle
from chutedyn.stability.limitcycle.cycle import Cycle
from chutedyn.stability.limitcycle.diagram import (
           Diagram,
           SimulationPoint,
           bifurcation,
           bifurcations,
)
from chutedyn.stability.limitcycle.family import LIMIT_CYCLE_OPTIONS, PARAMETERS, Family
from chutedyn.stability.limitcycle.search import Estimate, LimitCycles, Settling, limit_cycles

__all__ = ["LIMIT_CYCLE_OPTIONS", "PARAMETERS", "Cycle", "CycleCheck", "Diagram", "Estimate",
           "Family", "LimitCycles", "Settling", "SimulationPoint", "bifurcation", "bifurcations",
           "limit_cycles", "multibody_checks", "multibody_on_cycle"]
