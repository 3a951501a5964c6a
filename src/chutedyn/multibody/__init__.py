"""Multibody model: a capsule (particle or rigid body) under N canopy particles.

Modules: :mod:`.physics` (the compiled right-hand side, the model's only physics),
:mod:`.integrator` (a generic compiled Dormand-Prince 5(4), dense output, terminal
event), :mod:`.model` (options, calibration, the compiled model), :mod:`.trim` (steady
descent and initial state), :mod:`.results` (derived outputs, landing record),
:mod:`.simulate` (the entry point), :mod:`.interpreted` (the same physics as plain Python
and NumPy for SciPy's ``solve_ivp``). The equations are in docs/multibody.md.
"""

from .model import MultibodyModel, MultibodyOptions, build_model
from .results import Landing
from .simulate import InitialCondition, MultibodyResult, simulate_multibody
from .trim import Trim, solve_trim

__all__ = ["InitialCondition", "Landing", "MultibodyModel", "MultibodyOptions",
           "MultibodyResult", "Trim", "build_model", "simulate_multibody", "solve_trim"]
