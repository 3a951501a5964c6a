"""Multibody model: a capsule (particle or rigid body) under N canopy particles.

Modules: :mod:`.physics` (the compiled right-hand side, the model's only physics),
:mod:`.integrator` (a generic compiled Dormand-Prince 5(4), dense output, terminal
event), :mod:`.model` (calibration, the compiled model), :mod:`.trim` (steady descent
and initial state), :mod:`.linear` (the linearisation about the trim, the pendulum
mode), :mod:`.outputs` (derived outputs, landing record), :mod:`.simulate`
(the run that :func:`chutedyn.simulate` makes for ``model="multibody"``),
:mod:`.touchdown` (a descent from the trim to the ground in two compiled calls, the
Monte Carlo sample),
:mod:`.deployment` (a [deployment] section flown from event to event, its riser loads),
:mod:`.interpreted` (the same physics as plain Python and NumPy for SciPy's
``solve_ivp``). The equations are in docs/multibody.md.
"""

from chutedyn.simulation.multibody.linear import MultibodyLinearisation, linearise
from chutedyn.simulation.multibody.model import MultibodyModel, build_model
from chutedyn.simulation.multibody.trim import Trim, solve_trim

__all__ = ["MultibodyLinearisation", "MultibodyModel", "Trim", "build_model", "linearise",
           "solve_trim"]
