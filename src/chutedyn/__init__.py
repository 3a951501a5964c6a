"""chutedyn: pendulum dynamics of a payload under a cluster of parachutes.

The reference is "Linear Analysis of a Two-Parachute System Undergoing Pendulum
Motion" (NESC, 2019); docstrings cite its equation numbers.

Layers: :mod:`chutedyn.core` (pure numeric functions, SI) under the validated model
layer (:mod:`chutedyn.params`, :mod:`chutedyn.config`, :mod:`chutedyn.analysis`, ...)
under I/O, plots and the command line (:mod:`chutedyn.cli`).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("chutedyn")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

from .analysis import LinearAnalysis, analyze, linear_analysis
from .config import load_scenario, scenario_from_dict, scenario_to_toml
from .dumbbell import simulate_dumbbell
from .errors import ChutedynError, ConfigError
from .modes import ModalAnalysis, modal_analysis
from .params import AeroParameters, FlightParameters, Scenario, SystemParameters
from .presets import CASES, preset

__all__ = [
    "AeroParameters",
    "CASES",
    "ChutedynError",
    "ConfigError",
    "FlightParameters",
    "LinearAnalysis",
    "ModalAnalysis",
    "Scenario",
    "SystemParameters",
    "__version__",
    "analyze",
    "linear_analysis",
    "load_scenario",
    "modal_analysis",
    "preset",
    "scenario_from_dict",
    "scenario_to_toml",
    "simulate_dumbbell",
]
