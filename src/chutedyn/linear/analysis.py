"""Linear analysis of the dumbbell (paper Sec. III.B-G): derived quantities and regime.

:func:`linear_analysis` evaluates Eqs. 3-4, 17 (equilibrium), 31, 32, 34 and 41 for one
scenario or, when parameter fields hold NumPy arrays, for every parameter set at once
(broadcasting): a sweep of a million parameter sets takes about a second
(``benchmarks/bench_linear_sweep.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import quantity_entry, readonly
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.core import aerodynamics, linear, pivot
from chutedyn.core.aerodynamics import equilibrium_dynamic_pressure
from chutedyn.core.dynamics import mass_centre_distances
from chutedyn.core.linear import SwingModel
from chutedyn.model.params import AeroParameters, Scenario, SystemParameters

#: Output quantities: paper name -> (kind of quantity, description with equation).
QUANTITIES: dict[str, tuple[str, str]] = {
    "m_L": ("mass", "capsule mass W_L/g"),
    "R_L": ("length", "distance B* to P_L, Eq. 3"),
    "R_C": ("length", "distance B* to P_C, Eq. 4"),
    "W_tot": ("force", "total weight W_L + W_C"),
    "q_inf": ("pressure", "equilibrium dynamic pressure, W_tot = n q S_ref C_A (Eq. 17)"),
    "L_L": ("length", "distance P_L to pivot point Q, Eq. 41"),
    "L_C": ("length", "distance Q to P_C, L - L_L"),
    "b": ("rate", "damping rate, Eq. 31"),
    "omega_n": ("frequency", "natural frequency, Eq. 32 (0 if omega_n^2 <= 0)"),
    "omega_d": ("frequency", "damped frequency, Eq. 34 (0 if not oscillatory)"),
    "zeta": ("dimensionless", "damping ratio b/omega_n (undefined if omega_n^2 <= 0)"),
    "period": ("time", "period 2 pi/omega_d (infinite if not oscillatory)"),
}


@dataclass(frozen=True, eq=False)
class LinearAnalysis:
    """Result of :func:`linear_analysis`; every array field is SI and read-only.

    Attributes
    ----------
    m_L, R_L, R_C, W_tot, q_inf, L_L, L_C, b, omega_n, omega_d, zeta, period : ndarray
        See :data:`QUANTITIES` for meaning, equation and kind; SI units (kg, m, N, Pa,
        1/s, rad/s, -, s). ``zeta`` is NaN where it is undefined (``omega_n^2 <= 0``),
        ``period`` is infinite where the motion does not oscillate.
    omega_n2 : ndarray
        ``omega_n^2`` of Eq. 32 [rad^2/s^2], of any sign.
    regime_code : ndarray of int
        Index into :data:`chutedyn.core.linear.REGIMES`.
    """

    m_L: np.ndarray
    R_L: np.ndarray
    R_C: np.ndarray
    W_tot: np.ndarray
    q_inf: np.ndarray
    L_L: np.ndarray
    L_C: np.ndarray
    b: np.ndarray
    omega_n: np.ndarray
    omega_d: np.ndarray
    zeta: np.ndarray
    period: np.ndarray
    omega_n2: np.ndarray
    regime_code: np.ndarray

    def __repr__(self) -> str:
        if self.shape:
            return f"LinearAnalysis({np.prod(self.shape)} parameter sets, shape {self.shape}, SI)"
        return (f"LinearAnalysis(SI: L_L = {float(self.L_L):.6g} m, period = "
                f"{float(self.period):.6g} s, b = {float(self.b):.6g} 1/s, omega_n = "
                f"{float(self.omega_n):.6g} rad/s, regime {self.regime})")

    @property
    def regime(self):
        """Regime name (str) or array of names, from :data:`~chutedyn.core.linear.REGIMES`."""
        names = np.asarray(linear.REGIMES, dtype=object)[self.regime_code]
        return names if np.ndim(names) else str(names)

    @property
    def shape(self) -> tuple:
        """Broadcast shape of the parameter sets (``()`` for one scenario)."""
        return np.shape(self.L_L)

    def value(self, name: str, units: str = DEFAULT_UNITS):
        """Quantity ``name`` in unit system ``units`` (``"si"`` or ``"us"``; display units:
        docs/model.md, "Units", angles in degrees in both)."""
        return from_si(getattr(self, name), QUANTITIES[name][0], units)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """Quantities as ``{name: {"value": float|None, "unit": str}}`` plus ``"regime"``.

        Only for a single scenario. Undefined values (``zeta`` when ``omega_n^2 <= 0``,
        ``period`` when not oscillatory) are ``None``.
        """
        if self.shape != ():
            raise ValueError("to_dict needs a single scenario; use to_pandas for a sweep")
        out = {name: quantity_entry(getattr(self, name), kind, units)
               for name, (kind, _) in QUANTITIES.items()}
        out["regime"] = self.regime
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A :class:`pandas.DataFrame`, one row per parameter set, columns ``"name [unit]"``
        (display units: docs/model.md, "Units")."""
        import pandas as pd

        n = int(np.prod(self.shape)) if self.shape else 1
        cols = {}
        for name, (kind, _) in QUANTITIES.items():
            unit = unit_label(kind, units)
            cols[f"{name} [{unit}]"] = np.broadcast_to(self.value(name, units), self.shape).ravel()
        cols["regime"] = np.broadcast_to(np.asarray(self.regime, dtype=object),
                                         self.shape).ravel()
        return pd.DataFrame(cols, index=pd.RangeIndex(n, name="set"))


def linear_analysis(system: SystemParameters, aero: AeroParameters) -> LinearAnalysis:
    """Derived quantities, frequencies and regime of the small-angle dumbbell.

    Parameters
    ----------
    system : SystemParameters
        Masses and geometry (fields may be arrays; they broadcast with ``aero``'s).
    aero : AeroParameters
        C_A, C_N_alpha, (C_N_alpha_dot)_tot.

    Returns
    -------
    LinearAnalysis
        Eqs. 3, 4, 17 (equilibrium), 31, 32, 34, 41 and the regime.
    """
    g = np.asarray(system.gravity, dtype=float)
    L = system.riser_length
    W_L, W_C, m_C = system.capsule_weight, system.parachute_dry_weight, system.parachute_mass
    C_A, C_Na = aero.axial_force_coefficient, aero.normal_force_slope
    m_L = W_L / g
    W_tot = W_L + W_C
    R_L, R_C = mass_centre_distances(m_C, m_L, L)
    q_inf = equilibrium_dynamic_pressure(W_tot, system.reference_area, C_A,
                                         system.parachute_count)
    with np.errstate(divide="ignore"):
        L_L = pivot.pivot_distance(m_C, g, W_C, W_tot, C_A, C_Na, L)
    b = linear.damping_rate(W_tot, m_C, L, C_A, aero.damping_total)
    omega_n2 = linear.natural_frequency_squared(m_C, g, W_C, L, W_tot, C_A, C_Na)
    omega_n = np.sqrt(np.maximum(omega_n2, 0.0))
    omega_d = linear.damped_frequency(omega_n2, b)
    code = linear.regime_code(omega_n2, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(omega_n2 > 0, b / np.where(omega_n > 0, omega_n, 1.0), np.nan)
        period = np.where(omega_d > 0, 2 * np.pi / np.where(omega_d > 0, omega_d, 1.0), np.inf)
    values = dict(m_L=m_L, R_L=R_L, R_C=R_C, W_tot=W_tot, q_inf=q_inf, L_L=L_L, L_C=L - L_L,
                  b=b, omega_n=omega_n, omega_d=omega_d, zeta=zeta, period=period,
                  omega_n2=omega_n2, regime_code=code)
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    return LinearAnalysis(**{k: readonly(np.broadcast_to(v, shape), None)
                              for k, v in values.items()})


def analyze(scenario: Scenario) -> LinearAnalysis:
    """:func:`linear_analysis` of a scenario."""
    return linear_analysis(scenario.system, scenario.aero)


def swing_model(scenario: Scenario, la: LinearAnalysis | None = None) -> SwingModel:
    """The linear time-domain model of a single scenario
    (:class:`chutedyn.core.linear.SwingModel`, SI floats).

    Parameters
    ----------
    scenario : Scenario
        One case (no array fields).
    la : LinearAnalysis, optional
        Its linear analysis, if already computed.
    """
    la = analyze(scenario) if la is None else la
    sysp, aero = scenario.system, scenario.aero
    return SwingModel(float(la.omega_n2), float(la.b), float(la.W_tot),
                      float(la.m_L) + sysp.parachute_mass, float(la.q_inf), sysp.reference_area,
                      aero.normal_force_slope, aero.damping_total, sysp.parachute_count)


def flight_density(scenario: Scenario) -> float:
    """Density of the scenario's flight point, ``rho = 2 q_inf / V_inf^2`` of the equilibrium
    ``W_tot = n_p q_inf S_ref C_A`` (Eqs. 17, 20; Sec. III.E) [kg/m^3].

    Raises
    ------
    ChutedynError
        If the scenario has no [flight] section.
    """
    if scenario.flight is None:
        raise ChutedynError("the air density needs [flight] airspeed (rho = 2 q_inf/V_inf^2) "
                            "or an altitude (standard atmosphere)")
    return float(aerodynamics.flight_density(analyze(scenario).q_inf, scenario.flight.airspeed))
