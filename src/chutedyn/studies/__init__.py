"""Studies on the linear analysis: sweeps of any config key, the paper's four pivot-point
conclusions, and design maps with the stability boundary.

Everything evaluates :func:`chutedyn.analysis.linear_analysis` on broadcasting arrays;
figures (:mod:`.figures`) only draw the results.
"""

from .keys import KEYS, apply_values, get_value, parameter_key
from .maps import DesignMap, coupled_model, design_map
from .pivot import PivotStudy, pivot_study
from .sweep import Sweep, SweepAxis, parse_sweep, sweep

__all__ = [
    "KEYS",
    "DesignMap",
    "PivotStudy",
    "Sweep",
    "SweepAxis",
    "apply_values",
    "coupled_model",
    "design_map",
    "get_value",
    "parameter_key",
    "parse_sweep",
    "pivot_study",
    "sweep",
]
