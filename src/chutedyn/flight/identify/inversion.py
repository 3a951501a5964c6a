"""Aerodynamic coefficients from the measured swing: Eqs. 31, 32 and 34 solved backwards.

With the masses, L and C_A of a scenario, the measured damped frequency ``omega_d`` and
damping rate ``b`` give ``omega_n^2 = omega_d^2 + b^2`` (Eq. 34), then

- ``C_N_alpha`` from Eq. 32, which is affine in it:
  ``omega_n^2 = w(0) + C_N_alpha [w(1) - w(0)]`` with ``w(x)`` Eq. 32 at ``C_N_alpha = x``;
- ``(C_N_alpha_dot)_tot`` from Eq. 31, which is proportional to it:
  ``b = (C_N_alpha_dot)_tot r(1)`` with ``r(1)`` Eq. 31 at unit damping.

Both evaluate the core's own Eqs. 31-32 (:mod:`chutedyn.core.linear`), so the inversion
cannot drift from the forward model. Standard errors follow to first order from the
fit's covariance of ``(b, omega_d)``. Eq. 41 is evaluated twice: with the scenario's
nominal C_N_alpha (the prediction to compare with the measured L_L) and with the
inferred one (Eq. 41 then equals ``g / omega_n^2``, the simple pendulum of the measured
frequency).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.results import quantity_entries, table_row
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.core import linear, pivot
from chutedyn.linear.analysis import analyze
from chutedyn.model.params import Scenario

#: Quantities of the comparison with a scenario (:class:`ModelComparison`): name -> (kind,
#: description).
MODEL_QUANTITIES: dict[str, tuple[str, str]] = {
    "L_L_eq41": ("length", "Eq. 41 with the scenario's C_N_alpha"),
    "L_L_inferred": ("length", "Eq. 41 with the inferred C_N_alpha (= g / omega_n^2)"),
    "C_N_alpha": ("per_angle", "normal-force slope inferred from omega_n, Eqs. 32, 34"),
    "damping_total": ("time_per_angle", "(C_N_alpha_dot)_tot inferred from b, Eq. 31"),
    "L": ("length", "the scenario's L"),
    "nominal_C_N_alpha": ("per_angle", "the scenario's C_N_alpha"),
    "nominal_damping_total": ("time_per_angle", "the scenario's (C_N_alpha_dot)_tot"),
    "nominal_period": ("time", "the scenario's period, Eqs. 32, 34"),
    "nominal_b": ("rate", "the scenario's damping rate, Eq. 31"),
}

#: Quantities of the coupled-mode inversion (:class:`chutedyn.flight.identify.modal.
#: CoupledInversion`): name -> (kind, description).
COUPLED_QUANTITIES: dict[str, tuple[str, str]] = {
    "C_N_alpha": ("per_angle", "normal-force slope whose coupled pendulum mode is the swing"),
    "damping_total": ("time_per_angle", "(C_N_alpha_dot)_tot of that mode"),
    "L_L": ("length", "the coupled model's pivot distance with them"),
}



@dataclass(frozen=True)
class ModelComparison:
    """The measured swing against a scenario (SI).

    Attributes
    ----------
    L : float
        The scenario's L [m].
    L_L_eq41 : float
        Eq. 41 with the scenario's C_N_alpha [m].
    L_L_inferred : float
        Eq. 41 with the inferred C_N_alpha [m].
    L_L_inferred_sigma : float
        Its standard error [m].
    C_N_alpha, C_N_alpha_sigma : float
        Inferred normal-force slope and standard error [1/rad].
    damping_total, damping_total_sigma : float
        Inferred total damping (C_N_alpha_dot)_tot and standard error [s/rad].
    nominal_C_N_alpha, nominal_damping_total : float
        The scenario's values [1/rad], [s/rad].
    nominal_period, nominal_b : float
        The scenario's period [s] (Eq. 34) and damping rate [1/s] (Eq. 31).
    """

    L: float
    L_L_eq41: float
    L_L_inferred: float
    L_L_inferred_sigma: float
    C_N_alpha: float
    C_N_alpha_sigma: float
    damping_total: float
    damping_total_sigma: float
    nominal_C_N_alpha: float
    nominal_damping_total: float
    nominal_period: float
    nominal_b: float

    def values(self) -> dict[str, tuple[float, float | None]]:
        """``name -> (SI value, standard error or None)`` of :data:`MODEL_QUANTITIES`."""
        sig = {"L_L_inferred": self.L_L_inferred_sigma, "C_N_alpha": self.C_N_alpha_sigma,
               "damping_total": self.damping_total_sigma}
        return {name: (getattr(self, name), sig.get(name)) for name in MODEL_QUANTITIES}

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """``{name: {"value", "unit"}}`` of :data:`MODEL_QUANTITIES` in unit system
        ``units``, with ``"sigma"`` where a standard error is estimated."""
        return quantity_entries(self.values(), MODEL_QUANTITIES, units)

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` with ``"name [unit]"`` and
        ``"name_sigma [unit]"`` columns."""
        return table_row(self.to_dict(units))


def invert_linear_model(scenario: Scenario, b: float, omega_d: float,
                        covariance) -> ModelComparison:
    """Infer C_N_alpha and (C_N_alpha_dot)_tot from a measured ``b`` and ``omega_d``.

    Parameters
    ----------
    scenario : Scenario
        Masses, L, g and C_A (and the nominal aerodynamics to compare with).
    b : float
        Measured damping rate [1/s].
    omega_d : float
        Measured damped frequency [rad/s].
    covariance : array_like, shape (2, 2)
        Covariance of ``(b, omega_d)``.
    """
    sysp, aero = scenario.system, scenario.aero
    g, L = sysp.gravity, sysp.riser_length
    m_C, W_C, C_A = sysp.parachute_mass, sysp.parachute_dry_weight, aero.axial_force_coefficient
    W_tot = sysp.capsule_weight + W_C
    cov = np.asarray(covariance, dtype=float)

    def eq32(c_n_alpha):
        return linear.natural_frequency_squared(m_C, g, W_C, L, W_tot, C_A, c_n_alpha)

    omega_n2 = omega_d**2 + b**2  # Eq. 34
    slope = eq32(1.0) - eq32(0.0)
    c_n_alpha = (omega_n2 - eq32(0.0)) / slope
    g_c = np.array([2 * b, 2 * omega_d]) / slope  # d C_N_alpha / d (b, omega_d)
    rate = linear.damping_rate(W_tot, m_C, L, C_A, 1.0)

    def eq41(c_n_alpha):
        return pivot.pivot_distance(m_C, g, W_C, W_tot, C_A, c_n_alpha, L)

    h = 1e-6 * max(abs(c_n_alpha), 1.0)
    dL_dc = (eq41(c_n_alpha + h) - eq41(c_n_alpha - h)) / (2 * h)
    la = analyze(scenario)
    return ModelComparison(
        L=float(L), L_L_eq41=float(la.L_L), L_L_inferred=float(eq41(c_n_alpha)),
        L_L_inferred_sigma=float(abs(dL_dc) * np.sqrt(g_c @ cov @ g_c)),
        C_N_alpha=float(c_n_alpha), C_N_alpha_sigma=float(np.sqrt(g_c @ cov @ g_c)),
        damping_total=float(b / rate), damping_total_sigma=float(np.sqrt(cov[0, 0]) / rate),
        nominal_C_N_alpha=float(aero.normal_force_slope),
        nominal_damping_total=float(aero.damping_total),
        nominal_period=float(la.period), nominal_b=float(la.b))
