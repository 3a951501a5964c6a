"""The result of a flight-test reconstruction: frozen, SI inside, ``to_dict(units)`` outside."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from chutedyn.base.results import quantity_entries, quantity_entry, readonly, table_row
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.flight.identify.inversion import ModelComparison
from chutedyn.flight.identify.pivot_search import PivotSearch
from chutedyn.linear.sinusoid import DampedSinusoidFit

if TYPE_CHECKING:  # chutedyn.flight.identify.modal needs chutedyn.stability.modes, which may be
    # absent
    from chutedyn.flight.identify.modal import CoupledInversion

#: Measured quantities: name -> (kind of quantity, description).
QUANTITIES: dict[str, tuple[str, str]] = {
    "L_L": ("length", "capsule to the point of least acceleration across the line "
                      "(pivot, Eq. 38)"),
    "L_L_total": ("length", "capsule to the point of least total acceleration"),
    "L": ("length", "mean measured distance capsule to cluster"),
    "period": ("time", "swing period 2 pi / omega_d"),
    "b": ("rate", "damping rate, Eq. 30 (> 0: decay)"),
    "omega_d": ("frequency", "damped frequency, Eq. 34"),
    "omega_n": ("frequency", "natural frequency sqrt(omega_d^2 + b^2), Eq. 34"),
    "theta_amplitude": ("angle", "swing amplitude at mid-record, Eq. 33"),
    "theta_offset": ("angle", "mean swing angle (trim offset)"),
    "theta_residual": ("angle", "RMS residual of the damped-sinusoid fit"),
    "phi_rms": ("angle", "RMS swing across the pendulum plane"),
    "azimuth": ("angle", "pendulum plane direction, from north towards east"),
    "acceleration_min": ("acceleration", "RMS acceleration across the line at L_L, "
                                         "noise removed"),
}

@dataclass(frozen=True, eq=False)
class IdentifyResult:
    """Period, damping, pendulum plane and pivot point measured from a trajectory (SI).

    Attributes
    ----------
    source : str
        The data file (or a label).
    t, theta, theta_fit, phi : ndarray
        Times [s] of the samples used, the swing angle in the pendulum plane [rad], the
        fitted damped sinusoid (Eq. 33) there [rad], the swing across the plane [rad].
    azimuth : float
        Direction of the pendulum plane from north towards east [rad].
    in_plane_fraction : float
        Share of the line's horizontal variance in the pendulum plane (1: planar).
    fit : DampedSinusoidFit
        Period and damping with their covariance.
    pivot : PivotSearch
        Measured L_L (acceleration across the line, Eq. 38) with its standard error and
        the acceleration profile along the line.
    pivot_total : PivotSearch
        The same for the whole acceleration.
    model : ModelComparison or None
        Eq. 41 and the inferred C_N_alpha, (C_N_alpha_dot)_tot, with a scenario.
    coupled : CoupledInversion or None
        The same coefficients from the coupled pendulum mode
        (:mod:`chutedyn.flight.identify.modal`),
        where :mod:`chutedyn.stability.modes` is available and the scenario has a [flight] section.
    samples, outliers, missing, segments, canopy_count : int
        Samples used, rejected as outliers, dropped for empty values; gap-free segments;
        canopies averaged into the cluster point.
    cutoff : float
        Cut-off of the smoothing splines [rad/s].
    acceleration_from : str
        ``"positions"`` or ``"velocities"``.
    """

    source: str
    t: np.ndarray
    theta: np.ndarray
    theta_fit: np.ndarray
    phi: np.ndarray
    azimuth: float
    in_plane_fraction: float
    fit: DampedSinusoidFit
    pivot: PivotSearch
    pivot_total: PivotSearch
    model: ModelComparison | None
    coupled: CoupledInversion | None
    samples: int
    outliers: int
    missing: int
    segments: int
    canopy_count: int
    cutoff: float
    acceleration_from: str

    def __post_init__(self):
        for name in ("t", "theta", "theta_fit", "phi"):
            object.__setattr__(self, name, readonly(getattr(self, name)))

    def values(self) -> dict[str, tuple[float, float | None]]:
        """Measured quantities in SI: ``name -> (value, standard error or None)``."""
        f = self.fit
        w_n = math.hypot(f.omega_d, f.b)
        g = np.array([f.b, f.omega_d]) / w_n
        return {
            "L_L": (self.pivot.L_L, self.pivot.L_L_sigma),
            "L_L_total": (self.pivot_total.L_L, self.pivot_total.L_L_sigma),
            "L": (self.pivot.L, None),
            "period": (f.period, f.period_sigma),
            "b": (f.b, f.sigma("b")),
            "omega_d": (f.omega_d, f.sigma("omega_d")),
            "omega_n": (w_n, float(np.sqrt(g @ f.covariance[3:5, 3:5] @ g))),
            "theta_amplitude": (f.amplitude, f.amplitude_sigma),
            "theta_offset": (float(f.params[0]), f.sigma("c0")),
            "theta_residual": (f.rms, None),
            "phi_rms": (float(np.sqrt(np.mean(self.phi**2))), None),
            "azimuth": (self.azimuth, None),
            "acceleration_min": (self.pivot.rms_min, None),
        }

    def model_values(self) -> dict[str, tuple[float, float | None]]:
        """The comparison with the scenario in SI (empty without one;
        :meth:`ModelComparison.values`)."""
        return {} if self.model is None else self.model.values()

    def coupled_values(self) -> dict[str, tuple[float, float | None]]:
        """The coupled-mode inversion in SI (empty without one;
        :meth:`CoupledInversion.values`)."""
        return {} if self.coupled is None else self.coupled.values()

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready dictionary in unit system ``units`` (``"us"`` or ``"si"``).

        Every quantity is ``{"value", "unit"}``, plus ``"sigma"`` (its standard error, in
        the same unit) where one is estimated; ``"model"`` holds the comparison with a
        scenario (or ``None``), ``"coupled"`` the coupled-mode inversion (or ``None``),
        ``"data"`` the sample counts and options.
        """
        out = quantity_entries(self.values(), QUANTITIES, units)
        out["in_plane_fraction"] = self.in_plane_fraction
        out["model"] = self.model.to_dict(units) if self.model is not None else None
        out["coupled"] = self.coupled.to_dict(units) if self.coupled is not None else None
        out["data"] = {"source": self.source, "samples": self.samples,
                       "outliers": self.outliers, "missing": self.missing,
                       "segments": self.segments, "canopies": self.canopy_count,
                       "acceleration_samples": self.pivot.samples,
                       "acceleration_from": self.acceleration_from,
                       "cycles": self.fit.cycles,
                       "cutoff": quantity_entry(self.cutoff, "frequency", units)}
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` of :meth:`to_dict`: ``"name [unit]"`` and
        ``"name_sigma [unit]"`` columns, those of the comparison with a scenario prefixed
        ``"model."``, of the coupled inversion ``"coupled."``, the data's ``"data."``
        (:func:`chutedyn.base.results.table_row`). The samples are :attr:`t`,
        :attr:`theta`, :attr:`theta_fit` and :attr:`phi`; the profile of the pivot search
        is :meth:`PivotSearch.to_pandas`."""
        return table_row(self.to_dict(units))
