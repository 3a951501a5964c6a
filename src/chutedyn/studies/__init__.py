"""Studies: sweeps of any config key, the paper's four pivot-point conclusions, design maps
with the stability boundary, and the cluster mechanism study.

The first three evaluate :func:`chutedyn.linear.analysis.linear_analysis` on broadcasting arrays;
the cluster study (:mod:`.clusters`) flies the multibody model over canopy count, layout,
unsteady derivative, flyout, interference and canopy curve, and sets the cluster's effective
parachute beside each run. Figures (:mod:`.figures`) only draw the results.

Imports the layers below it (:mod:`chutedyn.stability` and down), never
:mod:`chutedyn.montecarlo`, :mod:`chutedyn.flight` or :mod:`chutedyn.app`.
"""

from chutedyn.model.keys import KEYS, apply_values, get_value, parameter_key
from chutedyn.studies.clusters import (
    ClusterCase,
    ClusterCurve,
    ClusterGrid,
    ClusterStudy,
    Measured,
    Prediction,
    cluster_initial,
    cluster_options,
    cluster_scenario,
    cluster_study,
    measure,
    predict,
    symmetric_clockings,
)
from chutedyn.studies.maps import DesignMap, coupled_model, design_map
from chutedyn.studies.pivot import PivotStudy, pivot_study
from chutedyn.studies.sweep import Sweep, SweepAxis, parse_sweep, sweep

__all__ = [
    "KEYS",
    "ClusterCase",
    "ClusterCurve",
    "ClusterGrid",
    "ClusterStudy",
    "Measured",
    "Prediction",
    "cluster_initial",
    "cluster_options",
    "cluster_scenario",
    "cluster_study",
    "measure",
    "predict",
    "symmetric_clockings",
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
