"""Damped-sinusoid fit: period, damping rate and amplitude of a swing (paper Eqs. 30, 33-34).

The one fit of the package: flight-test identification fits the measured swing angle
with it (:mod:`chutedyn.flight.identify`), the coupled-mode checks and the reproduction of
Figs. 11-12 fit simulated series. The model is Eq. 33 about a reference time ``t_ref``
(the middle of the record, which decorrelates the damping rate from the amplitude), plus
a constant offset::

    theta(t) = c0 + exp(-b tau) [C1 sin(omega_d tau) + C2 cos(omega_d tau)],  tau = t - t_ref

``b`` is the damping rate of Eq. 30 (positive: decay) and ``omega_d`` the damped
frequency of Eq. 34. The starting frequency is the highest peak of the Lomb-Scargle
periodogram (which takes irregular sampling); :func:`scipy.optimize.least_squares`
refines all five parameters with the analytic Jacobian. Their covariance is
``s^2 (J^T J)^-1``, ``s^2`` the residual variance, inflated by ``(1 + rho)/(1 - rho)``
for the lag-one autocorrelation ``rho`` of the residuals (model error and coloured
noise make neighbouring residuals alike; white residuals leave it at 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import jsonable, quantity_entry, table_row
from chutedyn.base.units import DEFAULT_UNITS, SI_UNITS
from chutedyn.core.periodogram import lomb_scargle

#: Parameter order of :attr:`DampedSinusoidFit.params`.
PARAMS = ("c0", "C1", "C2", "b", "omega_d")

#: Fewest cycles of the swing in the record for a fit to be trusted.
MIN_CYCLES = 1.5

#: Smallest amplitude, in standard errors of the amplitude, of a detected oscillation.
#: A sinusoid fitted to white noise at the best of ~10^4 trial frequencies reaches about
#: 4 standard errors, so 8 leaves no room for a fit to noise.
MIN_AMPLITUDE_SIGMAS = 8.0

#: Most samples used by the coarse periodogram search.
COARSE_SAMPLES = 2000

#: Smallest standard error of an amplitude [rad] (noise-free data have none).
ANGLE_RESOLUTION = 1e-9


@dataclass(frozen=True, eq=False)
class DampedSinusoidFit:
    """Result of :func:`fit_damped_sinusoid`.

    Attributes
    ----------
    params : ndarray, shape (5,)
        ``c0``, ``C1``, ``C2`` (units of the data: [rad] for a swing angle), ``b`` [1/s],
        ``omega_d`` [rad/s] (:data:`PARAMS`).
    covariance : ndarray, shape (5, 5)
        Their covariance (see the module docstring).
    t_ref : float
        Reference time of the model [s].
    rms : float
        Root-mean-square residual (units of the data).
    span : float
        Time spanned by the data [s].
    n : int
        Number of samples.
    inflation : float
        Factor applied to the covariance for correlated residuals (>= 1).
    kind : str
        Kind of quantity of the data (:data:`chutedyn.base.units.SI_UNITS`; ``"angle"``
        for a swing angle in rad): the unit of ``c0``, ``C1``, ``C2`` and ``rms`` in
        :meth:`to_dict`.
    """

    params: np.ndarray
    covariance: np.ndarray
    t_ref: float
    rms: float
    span: float
    n: int
    inflation: float
    kind: str = "dimensionless"

    def __post_init__(self):
        for name in ("params", "covariance"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.kind not in SI_UNITS:
            raise ChutedynError(f"kind = {self.kind!r} is not allowed: must be one of "
                                f"{', '.join(SI_UNITS)}")

    def model(self, t):
        """The fitted curve at times ``t`` (units of the data)."""
        c0, C1, C2, b, w = self.params
        tau = np.asarray(t, dtype=float) - self.t_ref
        return c0 + np.exp(-b * tau) * (C1 * np.sin(w * tau) + C2 * np.cos(w * tau))

    def sigma(self, name: str) -> float:
        """Standard error of parameter ``name`` (one of :data:`PARAMS`)."""
        i = PARAMS.index(name)
        return float(np.sqrt(self.covariance[i, i]))

    @property
    def b(self) -> float:
        """Damping rate (Eq. 30) [1/s]."""
        return float(self.params[3])

    @property
    def omega_d(self) -> float:
        """Damped frequency (Eq. 34) [rad/s]."""
        return float(self.params[4])

    @property
    def period(self) -> float:
        """Period ``2 pi / omega_d`` [s]."""
        return 2.0 * np.pi / self.omega_d

    @property
    def period_sigma(self) -> float:
        """Standard error of the period [s]."""
        return 2.0 * np.pi * self.sigma("omega_d") / self.omega_d**2

    @property
    def amplitude(self) -> float:
        """Amplitude ``sqrt(C1^2 + C2^2)`` at ``t_ref`` (units of the data)."""
        return float(np.hypot(self.params[1], self.params[2]))

    def amplitude_at(self, t: float) -> float:
        """Amplitude of the oscillation at time ``t`` [s]: :attr:`amplitude` times
        ``exp(-b (t - t_ref))`` (units of the data)."""
        return self.amplitude * float(np.exp(-self.b * (t - self.t_ref)))

    @property
    def offset(self) -> float:
        """The constant ``c0`` about which the data oscillate (units of the data)."""
        return float(self.params[0])

    @property
    def amplitude_sigma(self) -> float:
        """Standard error of :attr:`amplitude` (first-order propagation)."""
        g = np.array([0.0, self.params[1], self.params[2], 0.0, 0.0]) / self.amplitude
        return float(np.sqrt(g @ self.covariance @ g))

    @property
    def cycles(self) -> float:
        """Number of swing periods spanned by the data."""
        return self.span / self.period

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units`` (display units: docs/model.md,
        "Units"; data of kind ``"angle"`` in degrees in both).

        The parameters of :data:`PARAMS`, ``period`` and ``amplitude`` (at ``t_ref``) are
        ``{"value", "unit", "sigma"}``; ``offset`` is ``c0``; ``t_ref``, ``span`` and ``rms``
        are ``{"value", "unit"}``; ``correlation`` is the parameters' correlation matrix
        (dimensionless, in the order of :data:`PARAMS`), with ``n``, ``inflation``,
        ``cycles`` and ``kind``.
        """
        kinds = dict(zip(PARAMS, (self.kind,) * 3 + ("rate", "frequency"), strict=True))
        out = {name: quantity_entry(self.params[i], kinds[name], units, self.sigma(name))
               for i, name in enumerate(PARAMS)}
        out["period"] = quantity_entry(self.period, "time", units, self.period_sigma)
        out["amplitude"] = quantity_entry(self.amplitude, self.kind, units,
                                          self.amplitude_sigma)
        out["t_ref"] = quantity_entry(self.t_ref, "time", units)
        out["span"] = quantity_entry(self.span, "time", units)
        out["rms"] = quantity_entry(self.rms, self.kind, units)
        sd = np.sqrt(np.diag(self.covariance))
        with np.errstate(divide="ignore", invalid="ignore"):
            out["correlation"] = jsonable(self.covariance / np.outer(sd, sd))
        out.update(n=int(self.n), inflation=float(self.inflation), cycles=float(self.cycles),
                   kind=self.kind)
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` of :meth:`to_dict`: ``"name [unit]"`` and
        ``"name_sigma [unit]"`` columns (:func:`chutedyn.base.results.table_row`; the
        correlation matrix left out)."""
        return table_row(self.to_dict(units))


def dominant_frequency(t, y) -> float:
    """Angular frequency [rad/s] of the highest Lomb-Scargle peak of ``y(t)``.

    The periodogram of unevenly sampled data (Lomb, 1976; Scargle, 1982:
    :func:`chutedyn.core.periodogram.lomb_scargle`).

    The search runs from one cycle per record to the lower of the mean Nyquist frequency
    (of the samples searched) and 2 Hz (pendulum periods of parachute systems are seconds
    to minutes): first on a grid of two points per peak width (on at most
    :data:`COARSE_SAMPLES` evenly picked samples), then at ten per peak width around the
    best three, on all samples.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    y = y - y.mean()
    span = t[-1] - t[0]
    width = 2.0 * np.pi / span
    k = max(1, len(t) // COARSE_SAMPLES)
    coarse = np.arange(width, min(np.pi * (len(t[::k]) - 1) / span, 4.0 * np.pi), width / 2.0)
    best = coarse[np.argsort(lomb_scargle(t[::k], y[::k], coarse))[-3:]]
    fine = np.concatenate([np.linspace(w - width / 2.0, w + width / 2.0, 11) for w in best])
    fine = fine[fine > 0]
    return float(fine[np.argmax(lomb_scargle(t, y, fine))])


def fit_damped_sinusoid(t, y, omega0: float | None = None, *,
                        kind: str = "dimensionless") -> DampedSinusoidFit:
    """Fit Eq. 33 with an offset to samples ``y(t)`` (module docstring).

    Parameters
    ----------
    t : array_like
        Increasing times [s] (any spacing).
    y : array_like
        Values: a swing angle [rad], a speed [m/s], ...
    omega0 : float, optional
        Starting frequency [rad/s]; default :func:`dominant_frequency`.
    kind : str
        Kind of quantity of ``y`` in SI (``"angle"`` for a swing angle in rad; see
        :attr:`DampedSinusoidFit.kind`); the fit itself does not depend on it.

    Returns
    -------
    DampedSinusoidFit
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    t_ref = 0.5 * (t[0] + t[-1])
    tau = t - t_ref
    w0 = dominant_frequency(t, y) if omega0 is None else float(omega0)
    basis = np.column_stack([np.ones_like(tau), np.sin(w0 * tau), np.cos(w0 * tau)])
    lin = np.linalg.lstsq(basis, y, rcond=None)[0]

    def residual(p):
        c0, C1, C2, b, w = p
        e = np.exp(-b * tau)
        return c0 + e * (C1 * np.sin(w * tau) + C2 * np.cos(w * tau)) - y

    def jacobian(p):
        _, C1, C2, b, w = p
        e = np.exp(-b * tau)
        s, c = np.sin(w * tau), np.cos(w * tau)
        osc = e * (C1 * s + C2 * c)
        return np.column_stack([np.ones_like(tau), e * s, e * c, -tau * osc,
                                e * tau * (C1 * c - C2 * s)])

    sol = least_squares(residual, [*lin, 0.0, w0], jac=jacobian, method="lm",
                        x_scale="jac")
    r = sol.fun
    dof = max(len(t) - len(PARAMS), 1)
    s2 = float(r @ r) / dof
    rho = 0.0
    if len(r) > 3 and np.std(r[:-1]) > 0 and np.std(r[1:]) > 0:
        rho = float(np.clip(np.corrcoef(r[:-1], r[1:])[0, 1], 0.0, 0.99))
    inflation = (1.0 + rho) / (1.0 - rho)
    J = sol.jac
    try:
        cov = np.linalg.inv(J.T @ J) * s2 * inflation
    except np.linalg.LinAlgError:
        cov = np.full((5, 5), np.inf)
    params = sol.x.copy()
    if params[4] < 0:  # the same curve with omega_d > 0
        params[4], params[1] = -params[4], -params[1]
        flip = np.diag([1.0, -1.0, 1.0, 1.0, -1.0])
        cov = flip @ cov @ flip
    return DampedSinusoidFit(params=params, covariance=cov, t_ref=t_ref,
                             rms=float(np.sqrt(np.mean(r * r))), span=float(t[-1] - t[0]),
                             n=len(t), inflation=inflation, kind=kind)


def check_oscillation(fit: DampedSinusoidFit) -> None:
    """Raise :class:`ChutedynError` unless the fit found a real, resolved oscillation.

    The fit's damping b and frequency omega_d are those of the paper's Eqs. 33-34.

    Requires a finite covariance, a positive frequency, at least :data:`MIN_CYCLES`
    periods in the record and an amplitude of at least :data:`MIN_AMPLITUDE_SIGMAS`
    standard errors (the standard error taken as at least :data:`ANGLE_RESOLUTION`).
    """
    if not np.all(np.isfinite(fit.covariance)) or not fit.omega_d > 0:
        raise ChutedynError("no oscillation found: the damped-sinusoid fit of the swing angle "
                            "did not converge to a finite frequency")
    if fit.cycles < MIN_CYCLES:
        raise ChutedynError(f"no oscillation found: the best fit has a period of "
                            f"{fit.period:.4g} s, {fit.cycles:.2f} cycles in the "
                            f"{fit.span:.4g} s record; at least {MIN_CYCLES} cycles are needed")
    ratio = fit.amplitude / max(fit.amplitude_sigma, ANGLE_RESOLUTION)
    if not ratio >= MIN_AMPLITUDE_SIGMAS:
        raise ChutedynError(
            f"no oscillation found: the swing-angle amplitude {np.degrees(fit.amplitude):.3g} "
            f"deg is only {ratio:.2g} standard errors above the noise (residual "
            f"{np.degrees(fit.rms):.3g} deg); at least {MIN_AMPLITUDE_SIGMAS:g} are needed")
