"""What a flight test reports of a swing, computed from a finished time history.

:func:`swing_statistics` reads a :class:`~chutedyn.base.results.TimeSeries` (any model's, or
measured data put in one) and returns a :class:`SwingStatistics`:

- the **whole swing periods** in the window: from the first upward crossing of the swing
  angle through its mean to the last one (crossing times interpolated linearly between
  samples), ``n`` periods; the mean period and angular frequency ``omega = 2 pi n / (t1 -
  t0)`` and the amplitude, half the peak-to-peak swing of each period (mean, first, last);
- the **mean descent rate over those whole periods**, the trapezoidal mean of the
  vertical velocity from ``t0`` to ``t1`` (a flight test's "mean descent rate during the
  swing"; over whole periods a steady swing adds no drift of its own to it);
- the **oscillation of the vertical velocity**: the amplitudes of its components at the
  swing frequency and at twice it (least squares over the whole periods on ``1, cos,
  sin`` of ``omega tau`` and ``2 omega tau``), and the frequency of its highest
  periodogram peak (:func:`chutedyn.linear.sinusoid.dominant_frequency`) over ``omega``.

For a rigid pendulum of length ``l`` whose pivot descends steadily at ``V`` and swings as
``theta = theta_0 sin(omega t)``, the capsule's vertical velocity is
``V - l theta_dot sin(theta)``: its mean over whole periods is ``V``, it has no component
at ``omega``, and its component at ``2 omega`` has the amplitude ``4 l omega J_2(theta_0)``
(``l omega theta_0^2 / 2`` for small angles; ``J_2`` the Bessel function), which is why
flight tests see the descent rate oscillate at twice the swing frequency. The tests check
the functions against this closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import TimeSeries, quantity_entry, table_row
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.core.signals import upward_crossings
from chutedyn.linear.sinusoid import dominant_frequency

#: Fields of :class:`SwingStatistics`: name -> (kind of quantity, description).
QUANTITIES: dict[str, tuple[str, str]] = {
    "t_start": ("time", "start of the whole swing periods (upward crossing of the mean)"),
    "t_end": ("time", "end of the whole swing periods"),
    "periods": ("dimensionless", "number of whole swing periods"),
    "period": ("time", "mean swing period over them"),
    "frequency": ("frequency", "swing angular frequency 2 pi / period"),
    "offset": ("angle", "mean swing angle over the whole periods"),
    "amplitude": ("angle", "swing amplitude, half the peak-to-peak swing, mean of the periods"),
    "amplitude_first": ("angle", "swing amplitude of the first whole period"),
    "amplitude_last": ("angle", "swing amplitude of the last whole period"),
    "mean_descent_rate": ("velocity", "mean descent rate over the whole periods"),
    "vz_amplitude_1f": ("velocity", "amplitude of the vertical velocity at the swing "
                                    "frequency"),
    "vz_amplitude_2f": ("velocity", "amplitude of the vertical velocity at twice the swing "
                                    "frequency"),
    "vz_frequency_ratio": ("dimensionless", "frequency of the vertical velocity's highest "
                                            "periodogram peak over the swing frequency"),
    "h_start": ("length", "altitude of the capsule at t_start (NaN without an altitude "
                          "column)"),
    "h_end": ("length", "altitude of the capsule at t_end"),
    "vz_min": ("velocity", "smallest descent rate over the whole periods"),
    "vz_max": ("velocity", "largest descent rate over the whole periods"),
}


@dataclass(frozen=True)
class SwingStatistics:
    """Result of :func:`swing_statistics`; every field SI (see :data:`QUANTITIES`).

    Attributes
    ----------
    t_start, t_end : float
        The whole swing periods [s].
    periods : int
        Their number.
    period, frequency : float
        Mean period [s] and angular frequency [rad/s].
    offset, amplitude, amplitude_first, amplitude_last : float
        Mean swing angle and amplitudes [rad].
    mean_descent_rate : float
        Mean vertical velocity, positive down, over the whole periods [m/s].
    vz_amplitude_1f, vz_amplitude_2f : float
        Amplitudes of the vertical velocity at the swing frequency and twice it [m/s].
    vz_frequency_ratio : float
        Frequency of the vertical velocity's highest periodogram peak over the swing
        frequency [-] (2 for a pendulum).
    h_start, h_end : float
        Altitude of the capsule at ``t_start`` and ``t_end`` [m]; NaN where the time
        history has no altitude column.
    vz_min, vz_max : float
        Extremes of the vertical velocity over the whole periods [m/s].
    """

    t_start: float
    t_end: float
    periods: int
    period: float
    frequency: float
    offset: float
    amplitude: float
    amplitude_first: float
    amplitude_last: float
    mean_descent_rate: float
    vz_amplitude_1f: float
    vz_amplitude_2f: float
    vz_frequency_ratio: float
    h_start: float
    h_end: float
    vz_min: float
    vz_max: float

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """``{name: {"value", "unit"}}`` in unit system ``units`` (angles in deg)."""
        return {f.name: quantity_entry(getattr(self, f.name), QUANTITIES[f.name][0], units)
                for f in fields(self)}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` with ``"name [unit]"`` columns (display units:
        docs/model.md, "Units"; angles in degrees in both systems)."""
        return table_row(self.to_dict(units))


def window_mean(t, y, t0: float, t1: float) -> float:
    """Trapezoidal mean of ``y(t)`` from ``t0`` to ``t1`` (end values interpolated).

    Parameters
    ----------
    t : array_like
        Increasing sample times [s] covering ``[t0, t1]``.
    y : array_like
        Samples (any unit; the mean is in the same).
    t0, t1 : float
        The window [s], ``t0 < t1``.

    Returns
    -------
    float
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if not (t[0] <= t0 < t1 <= t[-1]):
        raise ChutedynError(f"the window {t0:g} s to {t1:g} s is not inside the record "
                            f"({t[0]:g} s to {t[-1]:g} s)")
    inside = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[inside], [t1]])
    yy = np.concatenate([[np.interp(t0, t, y)], y[inside], [np.interp(t1, t, y)]])
    return float(np.sum(0.5 * (yy[1:] + yy[:-1]) * np.diff(tt)) / (t1 - t0))


def harmonic_amplitudes(t, y, omega: float, t_ref: float = 0.0) -> tuple[float, float, float]:
    """Least-squares mean and amplitudes of ``y`` at ``omega`` and ``2 omega``.

    Fits ``c + a1 cos(w tau) + b1 sin(w tau) + a2 cos(2 w tau) + b2 sin(2 w tau)``,
    ``tau = t - t_ref``, to the samples.

    Parameters
    ----------
    t, y : array_like
        Samples (times [s]); over whole periods of ``omega`` the fit is the Fourier
        series truncated after the second harmonic.
    omega : float
        Angular frequency [rad/s], > 0.
    t_ref : float
        Reference time [s].

    Returns
    -------
    (float, float, float)
        ``c``, ``hypot(a1, b1)`` and ``hypot(a2, b2)`` (units of ``y``).
    """
    tau = np.asarray(t, dtype=float) - t_ref
    basis = np.column_stack([np.ones_like(tau), np.cos(omega * tau), np.sin(omega * tau),
                             np.cos(2 * omega * tau), np.sin(2 * omega * tau)])
    c, a1, b1, a2, b2 = np.linalg.lstsq(basis, np.asarray(y, dtype=float), rcond=None)[0]
    return float(c), float(math.hypot(a1, b1)), float(math.hypot(a2, b2))


def swing_statistics(series, *, start: float | None = None, end: float | None = None,
                     angle: str = "theta", vertical_velocity: str = "v_PL_n3",
                     altitude: str = "h_PL") -> SwingStatistics:
    """The swing and the vertical-velocity oscillation over whole swing periods.

    Parameters
    ----------
    series : TimeSeries or Simulation
        A finished time history (a :class:`~chutedyn.simulation.simulate.Simulation`'s series is
        taken); SI columns.
    start, end : float, optional
        The part of the record to use [s]; default all of it.
    angle : str
        The swing-angle column [rad] (``"theta"``, the signed angle in the pendulum
        plane).
    vertical_velocity : str
        The vertical-velocity column, positive down [m/s] (the capsule's ``v_PL_n3``).
    altitude : str
        The capsule's altitude column [m], for ``h_start`` and ``h_end`` (NaN if the
        time history has none).

    Returns
    -------
    SwingStatistics

    Raises
    ------
    ChutedynError
        If a column is missing, the window is empty, or it holds less than one whole
        swing period.
    """
    if not isinstance(series, TimeSeries):
        series = series.series
    for name in (angle, vertical_velocity):
        if name not in series:
            raise ChutedynError(f"no column {name!r} in the time history; columns are "
                                f"{', '.join(series.names)}")
    t = series.t
    lo = t[0] if start is None else float(start)
    hi = t[-1] if end is None else float(end)
    keep = (t >= lo) & (t <= hi)
    if keep.sum() < 3:
        raise ChutedynError(f"the window {lo:g} s to {hi:g} s holds {int(keep.sum())} "
                            f"samples; at least 3 are needed")
    h = series[altitude][keep] if altitude in series else None
    t, theta, vz = t[keep], series[angle][keep], series[vertical_velocity][keep]
    level = float(np.median(theta))
    for _ in range(2):  # the mean over whole periods, then the crossings of that mean
        up = upward_crossings(t, theta, level)
        if len(up) < 2:
            raise ChutedynError(
                f"less than one whole swing period from {t[0]:g} s to {t[-1]:g} s: the "
                f"swing angle crosses its mean upwards {len(up)} time(s), at least 2 are "
                f"needed (a longer record, or one that swings)")
        level = window_mean(t, theta, up[0], up[-1])
    t0, t1, n = float(up[0]), float(up[-1]), len(up) - 1
    omega = 2.0 * math.pi * n / (t1 - t0)
    amps = [0.5 * float(np.ptp(theta[(t >= a) & (t <= b)])) for a, b in zip(up[:-1], up[1:],
                                                                          strict=True)]
    inside = (t >= t0) & (t <= t1)
    _, a1, a2 = harmonic_amplitudes(t[inside], vz[inside], omega, t0)
    ratio = dominant_frequency(t[inside], vz[inside]) / omega
    return SwingStatistics(
        t_start=t0, t_end=t1, periods=n, period=(t1 - t0) / n, frequency=omega,
        offset=level, amplitude=float(np.mean(amps)), amplitude_first=amps[0],
        amplitude_last=amps[-1], mean_descent_rate=window_mean(t, vz, t0, t1),
        vz_amplitude_1f=a1, vz_amplitude_2f=a2, vz_frequency_ratio=float(ratio),
        h_start=float(np.interp(t0, t, h)) if h is not None else math.nan,
        h_end=float(np.interp(t1, t, h)) if h is not None else math.nan,
        vz_min=float(vz[inside].min()), vz_max=float(vz[inside].max()))


def descent_rate_between(series, top: float, bottom: float, *, altitude: str = "h_PL"
                         ) -> float:
    """Mean descent rate [m/s] of a time history from altitude ``top`` down to ``bottom``.

    ``(top - bottom) / (t_bottom - t_top)``, the times where the altitude first falls to
    ``top`` and to ``bottom`` (interpolated linearly): the rate of a run without a swing
    through the same air as a swinging run's whole periods (:attr:`SwingStatistics.h_start`,
    :attr:`SwingStatistics.h_end`).

    Parameters
    ----------
    series : TimeSeries or Simulation
        A finished time history with an altitude column.
    top, bottom : float
        Altitudes [m], ``top > bottom``.
    altitude : str
        The altitude column [m].

    Returns
    -------
    float

    Raises
    ------
    ChutedynError
        If the column is missing, ``top <= bottom``, or the record does not descend
        through the band.
    """
    if not isinstance(series, TimeSeries):
        series = series.series
    if altitude not in series:
        raise ChutedynError(f"no column {altitude!r} in the time history")
    if not top > bottom:
        raise ChutedynError(f"top = {top:g} m must be above bottom = {bottom:g} m")
    t, h = series.t, series[altitude]
    times = []
    for level in (top, bottom):
        below = np.flatnonzero(h <= level)
        if len(below) == 0 or below[0] == 0 and h[0] < level:
            raise ChutedynError(f"the record ({h.max():.6g} m to {h.min():.6g} m) does not "
                                f"descend through {level:.6g} m")
        i = below[0]
        times.append(t[i] if i == 0 else
                     t[i - 1] + (t[i] - t[i - 1]) * (h[i - 1] - level) / (h[i - 1] - h[i]))
    return float((top - bottom) / (times[1] - times[0]))
