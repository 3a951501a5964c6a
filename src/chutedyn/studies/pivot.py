"""The paper's four conclusions on the pivot point (Sec. III.G after Eq. 46; Sec. V).

Eq. 41, ``L_L = m_C g C_A L / D`` with ``D = (m_C g - W_C) C_A + W_tot C_N_alpha``, and
Eq. 32, ``omega_n^2 = D / (m_C L C_A)``, are evaluated along one parameter at a time,
through :func:`chutedyn.linear.analysis.linear_analysis` (vectorised), from the scenario's values:

1. C_N_alpha up -> L_L down. ``dL_L/dC_N_alpha = -W_tot L_L / D < 0`` wherever ``D > 0``:
   holds for every statically stable C_N_alpha, ``C_N_alpha > -(m_C g - W_C) C_A / W_tot``.
2. C_A down -> L_L down, at the cost of the descent rate ``sqrt(2 W_tot/(rho n_p S_ref C_A))``.
   ``L_L = m_C g L / [(m_C g - W_C) + W_tot C_N_alpha / C_A]``: holds only for
   ``C_N_alpha > 0``; L_L does not depend on C_A at ``C_N_alpha = 0`` and the trend reverses
   for ``C_N_alpha < 0``.
3. payload mass down -> L_L up. W_tot enters only through ``W_tot C_N_alpha`` in D: holds
   only for ``C_N_alpha > 0`` (no effect at 0, reversed below).
4. density up -> entrapped-air mass up -> L_L up.
   ``dL_L/dm_C = g C_A L (W_tot C_N_alpha - W_C C_A) / D^2``: holds only for
   ``C_N_alpha > C_A W_C / W_tot``; at equality ``L_L = L`` at every density.

For the altitude study the entrapped-air mass is modelled as ``(m_C - W_C/g)`` scaled by
``rho(h) / rho_ref`` (the canopies hold the same volume of air at every altitude), with
``rho_ref`` the density of the scenario's flight point (:func:`.atmosphere.flight_density`)
and rho(h) the US Standard Atmosphere 1976; the Table 2 point sits at the altitude where
``rho(h) = rho_ref``.

Each conclusion carries curves at the scenario's C_N_alpha and, where the claim has an edge
in C_N_alpha, at values on and across it, each with the trend it shows.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from chutedyn.base.errors import ChutedynError, named
from chutedyn.base.results import readonly
from chutedyn.base.units import from_si, unit_label
from chutedyn.core.aerodynamics import equilibrium_airspeed
from chutedyn.core.dynamics import mass_at_density
from chutedyn.linear.analysis import linear_analysis
from chutedyn.model.params import Scenario
from chutedyn.studies.atmosphere import flight_density, standard_altitude, standard_density
from chutedyn.studies.sweep import parse_range

#: Output quantities of the curves: name -> (kind, description).
CURVE_QUANTITIES = {
    "L_L": ("length", "distance P_L to pivot point Q, Eq. 41"),
    "period": ("time", "period 2 pi/omega_d, Eqs. 32, 34"),
    "descent_rate": ("velocity", "steady descent speed sqrt(2 W_tot/(rho n_p S_ref C_A))"),
}

#: The swept variable of each conclusion: name -> (kind, default range spec in SI).
STUDY_AXES = {
    "aero.normal_force_slope": ("per_angle", "-1:1.5:251"),
    "aero.axial_force_coefficient": ("dimensionless", "0.2:1.2:201"),
    "system.capsule_weight": ("force", None),  # 0.25 to 2 times the scenario's weight
    "altitude": ("length", "0:12000:201"),
}

#: Trend names; ``"as stated"`` means the direction the paper states.
TRENDS = ("as stated", "reversed", "no effect", "mixed")


@dataclass(frozen=True, eq=False)
class Curve:
    """L_L, period (and descent rate) along a conclusion's variable, at one C_N_alpha.

    Attributes
    ----------
    normal_force_slope : float
        C_N_alpha of the curve [1/rad].
    label : str
        Legend text.
    values : dict
        ``name -> ndarray`` over the variable, SI, for names of :data:`CURVE_QUANTITIES`;
        NaN where the system is statically divergent (omega_n^2 <= 0) or not oscillatory.
    trend : str
        One of :data:`TRENDS`: the direction of L_L along the variable against the claim.
    base : bool
        True for the scenario's own C_N_alpha.
    """

    normal_force_slope: float
    label: str
    values: dict
    trend: str
    base: bool


@dataclass(frozen=True, eq=False)
class Edge:
    """A value of the variable where the claim's validity ends (a vertical line on a plot).

    Attributes
    ----------
    value : float
        SI.
    label : str
    """

    value: float
    label: str


@dataclass(frozen=True, eq=False)
class Conclusion:
    """One of the paper's four conclusions, evaluated.

    Attributes
    ----------
    number : int
        1-4, as numbered in the paper after Eq. 46.
    statement : str
        What the paper says.
    holds_for : str
        The parameter range over which it holds (see the module docstring).
    variable : str
        The swept key (``"aero.normal_force_slope"``, ...) or ``"altitude"``.
    kind : str
        Kind of quantity of the variable.
    x : ndarray
        The variable's values, SI.
    curves : tuple of Curve
        The scenario's curve first.
    base_x : float
        The variable at the scenario (Table 2 point) [SI].
    base_values : dict
        ``name -> float`` of the scenario, SI.
    edges : tuple of Edge
        Edges of validity inside the plotted range.
    holds : bool
        True if the scenario's curve shows the stated trend.
    """

    number: int
    statement: str
    holds_for: str
    variable: str
    kind: str
    x: np.ndarray
    curves: tuple
    base_x: float
    base_values: dict
    edges: tuple
    holds: bool

    def x_label(self, units: str = "us") -> str:
        return f"{self.variable} [{unit_label(self.kind, units)}]"

    def to_pandas(self, units: str = "us"):
        """Long table: the variable, the curve's C_N_alpha, and each quantity ``"name [unit]"``
        (display units: docs/model.md, "Units")."""
        import pandas as pd

        frames = []
        for c in self.curves:
            cols = {self.x_label(units): from_si(self.x, self.kind, units),
                    "C_N_alpha [1/rad]": np.full(self.x.shape, c.normal_force_slope),
                    "trend": c.trend}
            for name, v in c.values.items():
                kind = CURVE_QUANTITIES[name][0]
                cols[f"{name} [{unit_label(kind, units)}]"] = from_si(v, kind,
                                                                                     units)
            frames.append(pd.DataFrame(cols))
        return pd.concat(frames, ignore_index=True)


@dataclass(frozen=True, eq=False)
class PivotStudy:
    """The four conclusions for one scenario.

    Attributes
    ----------
    scenario : str
        Scenario name.
    reference_density : float
        rho_ref [kg/m^3] used for the descent rate and the altitude study.
    reference_altitude : float
        Standard-atmosphere altitude of rho_ref [m].
    conclusions : tuple of Conclusion
    """

    scenario: str
    reference_density: float
    reference_altitude: float
    conclusions: tuple


def _curve_values(system, aero, rho, n_p):
    """L_L, period, descent rate (SI arrays) of the linear analysis; NaN where undefined."""
    la = linear_analysis(system, aero)
    valid = la.omega_n2 > 0
    L_L = np.where(valid, la.L_L, np.nan)
    period = np.where(valid & np.isfinite(la.period), la.period, np.nan)
    v = equilibrium_airspeed(la.W_tot, rho, system.reference_area, aero.axial_force_coefficient,
                             n_p)
    return {"L_L": readonly(L_L), "period": readonly(period),
            "descent_rate": readonly(np.broadcast_to(v, L_L.shape))}


def trend(x, y, direction: int, rtol: float = 1e-9) -> str:
    """Compare the direction of ``y(x)`` with ``direction`` (+1: increasing, -1: decreasing).

    Only finite points count. Returns one of :data:`TRENDS`.
    """
    ok = np.isfinite(y)
    dy = np.diff(np.asarray(y)[ok])
    if dy.size == 0:
        return "mixed"
    scale = np.nanmax(np.abs(y[ok]))
    if np.all(np.abs(dy) <= rtol * scale):
        return "no effect"
    signs = np.sign(dy[np.abs(dy) > rtol * scale]) * np.sign(np.diff(x)[0])
    if np.all(signs == direction):
        return "as stated"
    if np.all(signs == -direction):
        return "reversed"
    return "mixed"


def _axis(variable, ranges, scenario):
    kind, default = STUDY_AXES[variable]
    spec = ranges.get(variable, default)
    if spec is None:  # capsule weight: relative to the scenario's
        w = scenario.system.capsule_weight
        return np.linspace(0.25 * w, 2.0 * w, 201)
    return parse_range(variable, spec, kind, f"{named('ranges')} {variable}={spec}")


def _slopes(base: float, *others: float) -> list[float]:
    """The scenario's C_N_alpha first, then the other values not equal to it."""
    out = [float(base)]
    for v in others:
        if not np.isclose(v, out[0]) and v not in out:
            out.append(float(v))
    return out


def _label(cna: float, base: bool, note: str = "") -> str:
    text = f"C_N_alpha = {cna:.4g}/rad"
    if base:
        text += " (scenario)"
    return f"{text}{note}"


def pivot_study(scenario: Scenario, *, ranges: dict | None = None,
                reference_density: float | None = None,
                contrast_slopes=(0.0, -0.1)) -> PivotStudy:
    """Evaluate the paper's four conclusions for ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        The Table 2 point (a single case, no array fields).
    ranges : dict, optional
        ``{variable: "START:STOP:COUNT"}`` overriding :data:`STUDY_AXES` (units as in
        :mod:`chutedyn.studies.sweep`; ``"altitude"`` is a length).
    reference_density : float, optional
        rho_ref [kg/m^3]; by default that of the scenario's flight point,
        ``2 q_inf / V_inf^2``.
    contrast_slopes : sequence of float
        C_N_alpha values [1/rad] drawn beside the scenario's for conclusions 2 and 3, to
        show the edge ``C_N_alpha = 0``.

    Returns
    -------
    PivotStudy

    Raises
    ------
    ChutedynError
        If a range is bad, the scenario has no flight point and no density is given, the
        density is outside the standard atmosphere, or the scenario is statically divergent.
    """
    ranges = dict(ranges or {})
    unknown = sorted(set(ranges) - set(STUDY_AXES))
    if unknown:
        raise ChutedynError(f"unknown study range {unknown[0]!r}; the pivot study varies "
                            f"{', '.join(STUDY_AXES)}")
    sysp, aero = scenario.system, scenario.aero
    base = linear_analysis(sysp, aero)
    if not float(base.omega_n2) > 0:
        raise ChutedynError("the scenario is statically divergent (omega_n^2 <= 0): "
                            "Eq. 41 has no pivot point")
    rho_ref = flight_density(scenario) if reference_density is None else float(reference_density)
    h_ref = standard_altitude(rho_ref)
    n_p = sysp.parachute_count
    cna0, C_A = aero.normal_force_slope, aero.axial_force_coefficient
    m_C, W_C, g = sysp.parachute_mass, sysp.parachute_dry_weight, sysp.gravity
    W_tot = float(base.W_tot)
    base_values = {k: float(v[()]) for k, v in _curve_values(sysp, aero, rho_ref, n_p).items()}
    static_edge = -(m_C * g - W_C) * C_A / W_tot
    air_edge = C_A * W_C / W_tot

    out = []
    # 1: C_N_alpha
    x = _axis("aero.normal_force_slope", ranges, scenario)
    vals = _curve_values(sysp, replace(aero, normal_force_slope=x), rho_ref, n_p)
    c = Curve(cna0, "scenario", vals, trend(x, vals["L_L"], -1), True)
    edges = [Edge(static_edge, "static divergence: omega_n^2 = 0")]
    out.append(_conclusion(1, "increasing C_N_alpha moves the pivot point towards the payload",
                           "every statically stable C_N_alpha, C_N_alpha > "
                           f"-(m_C g - W_C) C_A / W_tot = {static_edge:.4g}/rad",
                           "aero.normal_force_slope", x, [c], cna0, base_values, edges))
    # 2: C_A
    x = _axis("aero.axial_force_coefficient", ranges, scenario)
    curves = []
    for cna in _slopes(cna0, *contrast_slopes):
        vals = _curve_values(sysp, replace(aero, axial_force_coefficient=x,
                                           normal_force_slope=cna), rho_ref, n_p)
        curves.append(Curve(cna, _label(cna, cna == cna0), vals, trend(x, vals["L_L"], +1),
                            cna == cna0))
    out.append(_conclusion(2, "decreasing C_A (more porosity) moves the pivot point towards the "
                              "payload, at the cost of a higher descent rate",
                           "C_N_alpha > 0 only (no effect at 0, reversed below)",
                           "aero.axial_force_coefficient", x, curves, C_A, base_values, []))
    # 3: payload mass
    x = _axis("system.capsule_weight", ranges, scenario)
    curves = []
    for cna in _slopes(cna0, *contrast_slopes):
        vals = _curve_values(replace(sysp, capsule_weight=x),
                             replace(aero, normal_force_slope=cna), rho_ref, n_p)
        curves.append(Curve(cna, _label(cna, cna == cna0), vals, trend(x, vals["L_L"], -1),
                            cna == cna0))
    out.append(_conclusion(3, "decreasing the payload mass moves the pivot point towards the "
                              "parachutes",
                           "C_N_alpha > 0 only (no effect at 0, reversed below)",
                           "system.capsule_weight", x, curves, sysp.capsule_weight, base_values,
                           []))
    # 4: altitude -> density -> entrapped-air mass
    x = _axis("altitude", ranges, scenario)
    rho = standard_density(x)
    m_C_h = mass_at_density(W_C / g, m_C - W_C / g, rho, rho_ref)
    curves = []
    for cna in _slopes(cna0, air_edge, 0.0):
        vals = _curve_values(replace(sysp, parachute_mass=m_C_h),
                             replace(aero, normal_force_slope=cna), rho, n_p)
        note = " (edge C_A W_C/W_tot)" if np.isclose(cna, air_edge) else ""
        # L_L grows with density, i.e. falls with altitude
        curves.append(Curve(cna, _label(cna, cna == cna0, note), vals,
                            trend(x, vals["L_L"], -1), cna == cna0))
    out.append(_conclusion(4, "a higher air density (lower altitude) adds entrapped-air mass "
                              "and moves the pivot point towards the parachutes",
                           f"C_N_alpha > C_A W_C / W_tot = {air_edge:.4g}/rad only "
                           "(L_L = L at equality, reversed below)",
                           "altitude", x, curves, h_ref, base_values, []))
    return PivotStudy(scenario.name, rho_ref, h_ref, tuple(out))


def _conclusion(number, statement, holds_for, variable, x, curves, base_x, base_values, edges):
    kind = STUDY_AXES[variable][0]
    x = readonly(x)
    lo, hi = float(np.min(x)), float(np.max(x))
    inside = tuple(e for e in edges if lo <= e.value <= hi)
    return Conclusion(number, statement, holds_for, variable, kind, x, tuple(curves),
                      float(base_x), dict(base_values), inside, curves[0].trend == "as stated")
