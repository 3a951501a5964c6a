"""What a run of the cluster study shows: its growth rate and period (a damped sinusoid
fitted to its swing), its amplitudes, and how far it leaves the pendulum plane."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.core.signals import upward_crossings
from chutedyn.studies.clusters.design import DURATION, EARLY_WINDOW, FIT_WINDOW, LATE_WINDOW


@dataclass(frozen=True)
class Measured:
    """What a run shows (:func:`measure`), SI; NaN where it does not exist.

    Attributes
    ----------
    status : str
        ``"ok"``, or the reason the run stopped or could not start.
    stopped_at : float
        Time the integration stopped before the end [s] (NaN if it did not).
    trim_alpha : float
        The multibody trim's angle of attack in the pendulum plane, ``-gamma`` [rad].
    unsteady_derivative : float
        The canopies' ``C_N_alpha_dot`` as flown [s/rad].
    growth_rate, period : float
        ``-b`` [1/s] and ``2 pi / omega_d`` [s] of Eq. 33 fitted to ``theta`` over the
        first :data:`FIT_WINDOW` seconds.
    swing_early, swing_late : float
        Largest swing from vertical in the first :data:`EARLY_WINDOW` and the last
        :data:`LATE_WINDOW` seconds [rad].
    out_of_plane : float
        Largest angle of the capsule-centroid line out of the pendulum plane [rad].
    yaw : float
        Largest turn of the cluster about the vertical from its start [rad] (NaN for one
        canopy).
    """

    status: str = "ok"
    stopped_at: float = math.nan
    trim_alpha: float = math.nan
    unsteady_derivative: float = math.nan
    growth_rate: float = math.nan
    period: float = math.nan
    swing_early: float = math.nan
    swing_late: float = math.nan
    out_of_plane: float = math.nan
    yaw: float = math.nan


def _crossing_frequency(t, y) -> float | None:
    """``2 pi`` over the mean interval of the upward zero crossings of ``y - mean(y)``
    [rad/s], the fit's starting frequency (``None`` with fewer than two crossings: the
    fit's own periodogram search)."""
    tc = upward_crossings(t, y, float(np.mean(y)))
    if tc.size < 2:
        return None
    return float(2 * np.pi / np.mean(np.diff(tc)))


def measure(run, duration: float = DURATION) -> Measured:
    """The measurements of a finished multibody run (:class:`Measured`)."""
    from chutedyn.linear.sinusoid import fit_damped_sinusoid

    s = run.series
    t, theta, swing = s.t, s["theta"], s["swing"]
    early, late = t <= EARLY_WINDOW, t >= duration - LATE_WINDOW - 1e-9
    growth = period = math.nan
    window = t <= FIT_WINDOW + 1e-9
    try:
        fit = fit_damped_sinusoid(t[window], theta[window], _crossing_frequency(
            t[window], theta[window]))
        if np.isfinite(fit.b) and fit.omega_d > 0:
            growth, period = -fit.b, fit.period
    except (ChutedynError, ValueError, np.linalg.LinAlgError):
        pass
    dx = s["r_PC_n1"] - s["r_PL_n1"]
    dy = s["r_PC_n2"] - s["r_PL_n2"]
    dz = s["r_PC_n3"] - s["r_PL_n3"]
    out_of_plane = float(np.max(np.abs(np.arctan2(dy, np.hypot(dx, dz)))))
    yaw = math.nan
    if "r_PC2_n1" in s:
        az = np.unwrap(np.arctan2(s["r_PC1_n2"] - s["r_PC_n2"], s["r_PC1_n1"] - s["r_PC_n1"]))
        yaw = float(np.max(np.abs(az - az[0])))
    return Measured("ok", math.nan, -math.radians(run.meta["trim_glide_deg"]),
                    float(run.meta["unsteady_derivative_s_per_rad"]), float(growth),
                    float(period), float(np.max(swing[early])), float(np.max(swing[late])),
                    out_of_plane, yaw)
