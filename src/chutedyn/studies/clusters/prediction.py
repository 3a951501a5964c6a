"""The linear prediction of a case: the cluster as the paper's effective parachute, and
the growth rate of its pendulum mode."""

from __future__ import annotations

import math
from dataclasses import dataclass

from chutedyn.base.errors import ChutedynError
from chutedyn.core import aerodynamics, dynamics, pivot
from chutedyn.model.options import InitialCondition
from chutedyn.model.params import AeroParameters, Scenario
from chutedyn.studies.clusters.curves import model_trims
from chutedyn.studies.clusters.design import ClusterCase
from chutedyn.studies.clusters.scenario import cluster_options, cluster_scenario


@dataclass(frozen=True)
class Prediction:
    """The linear prediction of a case (:func:`predict`), SI; NaN where it does not exist.

    Attributes
    ----------
    alpha : float
        The cluster curve's trim [rad] (paper sign, ``alpha_0 = -gamma``).
    slope, axial, rate : float
        The cluster's ``C_N_alpha`` [1/rad], ``C_A`` and share ``D`` of the unsteady term.
    unsteady, induced, spread : float
        The parts of the cluster's total damping (Eq. 25) [s/rad]: the canopies' unsteady
        term ``D C_N_alpha_dot``, the induced ``C_N_alpha L_C / V``, and the spread
        damping of the canopies offset in the swing plane.
    growth_rate, period : float
        ``-b`` [1/s] and ``2 pi / omega_d`` [s] of the pendulum mode: of the coupled
        dumbbell with these coefficients for one canopy, of the linearised multibody
        model for a cluster (:func:`predict`).
    """

    alpha: float = math.nan
    slope: float = math.nan
    axial: float = math.nan
    rate: float = math.nan
    unsteady: float = math.nan
    induced: float = math.nan
    spread: float = math.nan
    growth_rate: float = math.nan
    period: float = math.nan

    @property
    def total(self) -> float:
        """The cluster's ``(C_N_alpha_dot)_tot`` [s/rad]."""
        return self.unsteady + self.induced + self.spread


def predict(base: Scenario, case: ClusterCase, alpha_si: float | None = None) -> Prediction:
    """The cluster of ``case`` as the paper's effective parachute, and its growth rate.

    The cluster curve of the canopies as the model flies them
    (:func:`chutedyn.core.cluster_aero.cluster_trims`) gives the trim nearest
    ``alpha_si`` [rad] (the multibody trim, paper sign; the smallest positive one if
    ``None``), the cluster's ``C_N_alpha``, ``C_A`` and ``D``. Its total damping is Eq. 25
    for the cluster,

        (C_N_alpha_dot)_tot = D C_N_alpha_dot + C_N_alpha L_C / V
                              + (l / V) [C_N_Omega - (l / R_C) C_m_Omega],

    with ``V`` the airspeed of the cluster's equilibrium (Sec. III.E with its ``C_A``),
    ``L_C = L - L_L`` (Eq. 41 with its coefficients), ``l`` the riser length, ``R_C`` the
    distance from B* to P_C (Eq. 4); the last term is the spread damping, the couple
    ``C_m_Omega`` of the canopies' differing drag turned into the normal force at P_C
    that has its moment about B* (Eq. 15). For one canopy (and a lumped cluster) the
    growth rate is ``-b`` of the pendulum mode of
    :func:`chutedyn.stability.modes.modal_analysis` with these coefficients. A cluster
    flown out by its contact descends vertically (docs/multibody.md, "Contact and
    flyout"), which the gliding effective parachute does not: for two or more canopies the
    growth rate and period are those of the pendulum mode of the multibody model itself,
    linearised about its steady descent (:func:`chutedyn.simulation.multibody.linearise`,
    the damping budget's machinery); the damping parts above stay the effective
    parachute's breakdown.

    Returns
    -------
    Prediction
        NaN fields where the cluster curve has no stable trim.
    """
    from chutedyn.simulation.multibody.model import build_model

    scn = cluster_scenario(base, case)
    model = build_model(scn, cluster_options(case))
    trims = model_trims(model)
    if alpha_si is None:
        trims = [t for t in trims if t.alpha >= 0] or trims
        alpha_si = min((t.alpha for t in trims), default=0.0)
    if not trims:
        return Prediction()
    t = min(trims, key=lambda t: abs(t.alpha - alpha_si))
    speed, unsteady, induced, spread = _damping(scn, model, t)
    if case.is_cluster:
        growth, period = _linearised(model)
    else:
        growth, period = _effective_mode(scn, t, speed, unsteady + induced + spread)
    return Prediction(t.alpha, t.slope, t.axial, t.rate, unsteady, induced, spread,
                      growth, period)


def _damping(scn: Scenario, model, t) -> tuple[float, float, float, float]:
    """The equilibrium airspeed [m/s] of the cluster trimmed at ``t`` and the unsteady,
    induced and spread parts of its total damping [s/rad] (:func:`predict`)."""
    sysp = scn.system
    n, length, g = sysp.parachute_count, sysp.riser_length, sysp.gravity
    w_tot = sysp.capsule_weight + sysp.parachute_dry_weight
    speed = float(aerodynamics.equilibrium_airspeed(w_tot, model.rho_ref, sysp.reference_area,
                                                    t.axial, n))
    l_l = pivot.pivot_distance(sysp.parachute_mass, g, sysp.parachute_dry_weight, w_tot,
                               t.axial, t.slope, length)
    unsteady = model.unsteady * t.rate
    induced = float(aerodynamics.total_damping(0.0, t.slope, length - l_l, speed))
    ell = model.riser_length
    r_c = dynamics.mass_centre_distances(sysp.parachute_mass, sysp.capsule_weight / g,
                                         length)[1]
    spread = ell / speed * (t.spin_normal - ell / r_c * t.spin_moment)
    return speed, unsteady, induced, spread


def _effective_mode(scn: Scenario, t, speed: float, total: float) -> tuple[float, float]:
    """Growth rate ``-b`` [1/s] and period [s] of the pendulum mode of the coupled dumbbell
    flying the effective parachute trimmed at ``t`` (:func:`predict`); NaN unless its
    slope and ``C_A`` are positive."""
    from chutedyn.stability import modes

    if not (t.slope > 0 and t.axial > 0):
        return math.nan, math.nan
    eff = scn.replace(aero=AeroParameters.si(axial_force_coefficient=t.axial,
                                             normal_force_slope=t.slope,
                                             damping_total=total, trim_angle=abs(t.alpha)),
                      flight=scn.flight.replace_si(airspeed=speed))
    mode = modes.modal_analysis(eff).pendulum
    period = 2 * math.pi / float(mode.omega_d) if mode.omega_d > 0 else math.nan
    return -float(mode.b), period


def _linearised(model) -> tuple[float, float]:
    """Growth rate ``Re(lambda)`` [1/s] and period ``2 pi / Im(lambda)`` [s] of the
    pendulum mode of the multibody ``model`` linearised about its steady descent at the
    runs' start altitude (:func:`chutedyn.simulation.multibody.linearise`); NaN if it has
    none."""
    from chutedyn.simulation.multibody.linear import linearise

    try:
        lin = linearise(model, InitialCondition().altitude, compiled=True)
    except ChutedynError:
        return math.nan, math.nan
    return float(lin.pendulum.real), float(lin.period)
