"""The cluster study's result: one row per case (the case, what its run shows and what the
linear model predicts), as a table with units in its column names."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from chutedyn.base.results import quantity_entry, readonly
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.model.params import Scenario
from chutedyn.studies.clusters.design import ClusterGrid
from chutedyn.studies.tables import records

#: The columns of the study's table: (name, kind, source, attribute); kind ``None`` for
#: text, ``"dimensionless"`` for jsonable numbers.
COLUMNS = (
    ("canopies", "dimensionless", "case", "canopies"),
    ("layout", None, "case", "label"),
    ("lumped", None, "case", "lumped"),
    ("clocking", "angle", "case", "clocking"),
    ("flyout", "angle", "case", "flyout"),
    ("aero", None, "case", "aero"),
    ("unsteady_fraction", "dimensionless", "case", "unsteady"),
    ("contact_range_factor", "dimensionless", "case", "reach"),
    ("kick", "angular_rate", "case", "kick"),
    ("status", None, "measured", "status"),
    ("stopped_at", "time", "measured", "stopped_at"),
    ("C_N_alpha_dot", "time_per_angle", "measured", "unsteady_derivative"),
    ("trim_alpha", "angle", "measured", "trim_alpha"),
    ("trim_alpha_curve", "angle", "prediction", "alpha"),
    ("C_N_alpha_cluster", "per_angle", "prediction", "slope"),
    ("C_A_cluster", "dimensionless", "prediction", "axial"),
    ("unsteady_share", "dimensionless", "prediction", "rate"),
    ("damping_unsteady", "time_per_angle", "prediction", "unsteady"),
    ("damping_induced", "time_per_angle", "prediction", "induced"),
    ("damping_spread", "time_per_angle", "prediction", "spread"),
    ("damping_total", "time_per_angle", "prediction", "total"),
    ("growth_rate_predicted", "rate", "prediction", "growth_rate"),
    ("period_predicted", "time", "prediction", "period"),
    ("growth_rate", "rate", "measured", "growth_rate"),
    ("period", "time", "measured", "period"),
    ("swing_early", "angle", "measured", "swing_early"),
    ("swing_late", "angle", "measured", "swing_late"),
    ("out_of_plane", "angle", "measured", "out_of_plane"),
    ("yaw", "angle", "measured", "yaw"),
)


def _value(source, attribute):
    value = getattr(source, attribute)
    return value if not isinstance(value, np.integer) else int(value)


@dataclass(frozen=True, eq=False)
class ClusterStudy:
    """Result of :func:`~chutedyn.studies.clusters.runner.cluster_study`: one row per
    case, SI.

    Attributes
    ----------
    scenario : Scenario
        The base scenario.
    grid : ClusterGrid
        The design, its base flyout set (:meth:`ClusterGrid.for_scenario`).
    cases : tuple of ClusterCase
        Each with its flyout set.
    measured : tuple of Measured
    predictions : tuple of Prediction
    histories : mapping
        ``case.key() -> (t [s], theta [rad])`` of every run that flew (a read-only mapping
        of read-only arrays).
    curves : tuple of ClusterCurve
        The effective curves (:func:`~chutedyn.studies.clusters.curves.study_curves`).
    """

    scenario: Scenario
    grid: ClusterGrid
    cases: tuple
    measured: tuple
    predictions: tuple
    histories: MappingProxyType = field(repr=False)
    curves: tuple = ()

    def column(self, name: str) -> np.ndarray:
        """A column of the table by name (:data:`COLUMNS`), SI, read-only."""
        for col, kind, source, attribute in COLUMNS:
            if col == name:
                rows = {"case": self.cases, "measured": self.measured,
                        "prediction": self.predictions}[source]
                values = [_value(r, attribute) for r in rows]
                return readonly(values, dtype=object if kind is None else float)
        raise KeyError(f"no column {name!r}")

    def select(self, **values) -> list[int]:
        """Indices of the rows whose case fields equal ``values`` (floats to 1e-12)."""
        out = []
        for i, c in enumerate(self.cases):
            ok = True
            for k, v in values.items():
                x = c.label if k == "label" else getattr(c, k)
                ok &= (abs(x - v) <= 1e-12) if isinstance(v, float) else (x == v)
            if ok:
                out.append(i)
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """The table: one row per case, columns ``"name [unit]"`` in unit system ``units``
        (display units: docs/model.md, "Units"; angles in degrees), text columns without
        a unit."""
        import pandas as pd

        cols = {}
        for name, kind, _, _ in COLUMNS:
            values = self.column(name)
            if kind is None:
                cols[name] = list(values)
            else:
                cols[f"{name} [{unit_label(kind, units)}]"] = from_si(values, kind, units)
        df = pd.DataFrame(cols)
        df["canopies [-]"] = df["canopies [-]"].astype(int)
        return df

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready: the base scenario's name, the design (:meth:`ClusterGrid.to_dict`),
        the rows of :meth:`to_pandas` (each quantity ``{"value", "unit"}``) and the stable
        trims of each effective curve, in unit system ``units``."""
        return {"scenario": self.scenario.name, "grid": self.grid.to_dict(units),
                "rows": records(self.to_pandas(units)),
                "curves": [{"layout": cu.case.label, "aero": cu.case.aero,
                            "flyout": quantity_entry(cu.case.flyout, "angle", units),
                            "trims": quantity_entry(cu.trims, "angle", units)}
                           for cu in self.curves]}
