"""Why two main parachutes swing and three do not: the cluster mechanism study.

In drop tests a capsule under two main parachutes swings in a large pendulum and under
the nominal three it does not (paper Sec. I). This study flies the multibody model
(docs/multibody.md) of one capsule under ``n`` identical canopies and measures the swing,
over the factors that could make the difference:

- the *canopy count* and the cluster's *layout*: ``n`` canopies flown out by ``psi`` at a
  *clocking* about the cluster axis (for each ``n`` the two layouts symmetric about the
  pendulum plane, :func:`symmetric_clockings`), or ``lumped`` into one canopy of ``n``
  times the area and mass (the same loading, no cluster geometry);
- the canopy's *curve* ``C_N(alpha)`` (the shipped ``unstable`` and ``stable`` tables, the
  ``cubic`` and ``linear`` models calibrated from [aero]);
- the canopy's *unsteady derivative* as a fraction ``lambda`` of the one that cancels the
  damping induced by the swing (Eq. 25): ``C_N_alpha_dot = -lambda C_N_alpha L_C / V_inf``
  in the pendulum plane, so ``lambda = 0`` is quasi-steady aerodynamics and ``lambda = 1``
  the paper's cases a-c, ``(C_N_alpha_dot)_tot = 0``;
- the *flyout* ``psi`` and the *range* of the canopies' contact repulsion (the model's
  interference: it pushes the canopies apart and, with their own normal force, holds
  the flyout; docs/multibody.md, "Contact and flyout");
- the size of the disturbance, the Sec. IV.B swing rate ``theta_dot_0``.

Each case keeps the canopies of the base scenario (per canopy: area, dry weight,
entrapped-air mass) and its capsule, so more canopies mean a lighter loading. Every run
is :func:`chutedyn.simulate` with the multibody model from the cluster's own steady
descent, for a fixed time; its swing angle is fitted with :mod:`chutedyn.linear.sinusoid`
(growth rate ``-b`` of Eq. 33 over the first :data:`FIT_WINDOW` seconds) and its amplitude
read at the end (largest swing from vertical in the last :data:`LATE_WINDOW` seconds).

Beside each run stands the linear prediction of the cluster as the paper's effective
parachute (:func:`predict`): the cluster's own curve (:mod:`chutedyn.core.cluster_aero`)
gives its trim, ``C_N_alpha``, ``C_A`` and the share ``D`` of the canopies' unsteady term;
the canopies spread in the swing plane add a damping that a lumped parachute lacks
(:func:`chutedyn.core.cluster_aero.spin_derivatives`); the coupled modes of the dumbbell
(:mod:`chutedyn.stability.modes`) with these coefficients give the growth rate. The figures are in
:mod:`chutedyn.studies.figures`, the findings in docs/clusters.md.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from chutedyn.base.errors import ChutedynError, ConfigError
from chutedyn.base.limits import check_duration
from chutedyn.base.results import readonly
from chutedyn.base.units import from_si, unit_label
from chutedyn.core import aerodynamics, cluster_contact, dynamics, pivot
from chutedyn.core.cluster_aero import cluster_trims
from chutedyn.core.signals import upward_crossings
from chutedyn.model.aero_tables import TABLES, read_table
from chutedyn.model.options import SEC4B_THETA_DOT, InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import AeroParameters, Scenario

#: The canopy curves of the study: the shipped tables and the calibrated analytic models.
CURVES = ("unstable", "stable", "cubic", "linear")

#: Layouts: the canopies flown out about the cluster axis, or lumped into one canopy.
LAYOUTS = ("cluster", "lumped")

#: Most canopies in a case.
MAX_CANOPIES = 8

#: The base point's curve: the ``linear`` model calibrated from the base scenario's
#: [aero] trim and slope. A cluster holds its flyout only beyond its canopies' own trim
#: cone (docs/multibody.md, "Contact and flyout"); the shipped ``unstable`` table (trim
#: 20 deg) holds none at the presets' 12 deg, and such cases are reported as
#: :data:`NO_EQUILIBRIUM` rows.
BASE_CURVE = "linear"

#: The base flyout [rad]: the presets' 12 deg (:data:`chutedyn.model.presets.MULTIBODY`).
BASE_FLYOUT = math.radians(12.0)

#: The status of a case whose cluster has no steady descent at its flyout.
NO_EQUILIBRIUM = "no cluster equilibrium: flyout inside the canopy's trim cone"
NO_CONTACT = "no cluster equilibrium: canopies beyond the contact range"

#: Time flown [s], the window of the growth-rate fit [s] and the late window of the
#: amplitude [s].
DURATION, FIT_WINDOW, LATE_WINDOW, EARLY_WINDOW = 100.0, 60.0, 20.0, 20.0

#: Output spacing of the runs [s].
DT_OUT = 0.1


def symmetric_clockings(n: int) -> tuple[float, ...]:
    """The clockings [rad] at which ``n`` canopies are symmetric about the pendulum plane.

    ``0`` and ``pi / n`` (:func:`chutedyn.simulation.multibody.model.canopy_azimuths`): two canopies
    across the plane and along it; three with one canopy ahead of the glide and with
    one behind it; four as a + and as an x. One canopy has the single layout ``0``.
    """
    return (0.0,) if n == 1 else (0.0, math.pi / n)


@dataclass(frozen=True)
class ClusterCase:
    """One run of the study (SI).

    Parameters
    ----------
    canopies : int
        ``n`` (1 to :data:`MAX_CANOPIES`).
    layout : {"cluster", "lumped"}
        ``n`` canopies around the axis, or one canopy of ``n`` times the area and mass.
    clocking : float
        [cluster] ``clocking_angle`` [rad] (0 for one canopy and a lumped one).
    flyout : float
        ``psi`` [rad], in (0, 90) deg for a cluster (ignored otherwise).
    curve : str
        One of :data:`CURVES`.
    unsteady : float
        ``lambda``: the unsteady derivative as a fraction of the zero-total one.
    reach : float
        Factor (> 0) on the contact's range (the base scenario's [cluster]
        ``contact_range``, or :func:`chutedyn.core.cluster_contact.contact_range`).
    kick : float
        Initial swing rate ``theta_dot_0`` [rad/s] (> 0).
    """

    canopies: int
    layout: str = "cluster"
    clocking: float = 0.0
    flyout: float = BASE_FLYOUT
    curve: str = BASE_CURVE
    unsteady: float = 1.0
    reach: float = 1.0
    kick: float = SEC4B_THETA_DOT

    def __post_init__(self):
        def refuse(name, allowed):
            raise ChutedynError(f"ClusterCase.{name} = {getattr(self, name)!r} is not "
                                f"allowed: must be {allowed}")

        n = self.canopies
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or not (
                1 <= n <= MAX_CANOPIES):
            refuse("canopies", f"a whole number from 1 to {MAX_CANOPIES}")
        if self.layout not in LAYOUTS:
            refuse("layout", " or ".join(map(repr, LAYOUTS)))
        if self.curve not in CURVES:
            refuse("curve", "one of " + ", ".join(map(repr, CURVES)))
        for name in ("clocking", "unsteady"):
            if not _finite(getattr(self, name)):
                refuse(name, "a finite number")
        if self.is_cluster and not (_finite(self.flyout) and 0 < self.flyout < math.pi / 2):
            refuse("flyout", "an angle in (0, 90) deg for a cluster of two or more canopies")
        for name in ("reach", "kick"):
            if not (_finite(getattr(self, name)) and getattr(self, name) > 0):
                refuse(name, "a finite number > 0")

    @property
    def is_cluster(self) -> bool:
        """Two or more canopies flown out around the axis."""
        return self.layout == "cluster" and self.canopies > 1

    @property
    def lumped(self) -> bool:
        """Two or more canopies lumped into one."""
        return self.canopies > 1 and not self.is_cluster

    @property
    def label(self) -> str:
        """The layout in words: ``"1 canopy"``, ``"2 across"``, ``"3 at 60 deg"``, ..."""
        if self.canopies == 1:
            return "1 canopy"
        if not self.is_cluster:
            return f"{self.canopies} lumped"
        deg = math.degrees(self.clocking) % (360.0 / self.canopies)
        if self.canopies == 2 and abs(deg) < 1e-9:
            return "2 across"
        if self.canopies == 2 and abs(deg - 90.0) < 1e-9:
            return "2 along"
        return f"{self.canopies} at {deg:g} deg"

    def key(self) -> tuple:
        """The values that make the run: equal keys give the same run."""
        geometry = (self.clocking, self.flyout) if self.is_cluster else (0.0, 0.0)
        return (self.canopies, self.layout if self.canopies > 1 else "cluster", *geometry,
                self.curve, self.unsteady, self.reach if self.is_cluster else 1.0,
                self.kick)


def _finite(x) -> bool:
    return not isinstance(x, bool) and isinstance(x, int | float | np.floating | np.integer) \
        and math.isfinite(x)


@dataclass(frozen=True)
class ClusterGrid:
    """The study's design: each factor swept around a base point, for every layout.

    Every layout (for each canopy count, its :func:`symmetric_clockings` and the lumped
    canopy) is flown

    - at each ``unsteady`` value, with the base and the small disturbance (``kicks[0]``
      and ``base_kick``): the growth against the unsteady derivative;
    - at each ``kicks`` value with ``lambda = 1``: the growth against the amplitude;
    - with each ``curves`` and ``lambda`` 0 and 1;

    and every cluster (two or more canopies flown out) at each ``flyouts`` and
    ``reach`` value with ``lambda`` 0 and 1. The other factors stay at the base:
    ``base_flyout``, the :data:`BASE_CURVE`, ``lambda = 1``, the base contact range,
    ``base_kick``. Cases with no cluster equilibrium (a curve whose trim cone holds the
    flyout, canopies beyond the contact range) are rows of status :data:`NO_EQUILIBRIUM`
    or :data:`NO_CONTACT`. Equal runs are flown once.

    Parameters
    ----------
    canopies : tuple of int
    flyouts : tuple of float
        [rad].
    curves : tuple of str
    unsteady : tuple of float
        ``lambda`` values.
    reach : tuple of float
        Factors on the contact range.
    kicks : tuple of float
        ``theta_dot_0`` [rad/s]; the first is the small disturbance of the unsteady sweep.
    base_flyout : float
        [rad].
    base_kick : float
        [rad/s].
    duration : float
        Time flown [s] (> the fit window and the late window).
    lumped : bool
        Fly the lumped canopies.
    """

    canopies: tuple = (1, 2, 3, 4)
    flyouts: tuple = tuple(math.radians(d) for d in (8.0, 11.0, 12.0, 14.0))
    curves: tuple = CURVES
    unsteady: tuple = (0.0, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25)
    reach: tuple = (1.0, 1.25, 1.5)
    kicks: tuple = (0.005, 0.01, SEC4B_THETA_DOT, 0.04)
    base_flyout: float = BASE_FLYOUT
    base_kick: float = SEC4B_THETA_DOT
    duration: float = DURATION
    lumped: bool = True

    def __post_init__(self):
        for name in ("canopies", "flyouts", "curves", "unsteady", "reach", "kicks"):
            values = tuple(getattr(self, name))
            if not values:
                raise ChutedynError(f"ClusterGrid.{name} is empty: give at least one value")
            object.__setattr__(self, name, values)
        for n in self.canopies:  # each count is a valid case before its layouts are made
            ClusterCase(n, flyout=self.base_flyout, kick=self.base_kick)
        check_duration("duration", self.duration)
        if self.duration <= max(FIT_WINDOW, LATE_WINDOW + EARLY_WINDOW):
            raise ChutedynError(f"duration = {self.duration:g} s is not allowed: must be "
                                f"longer than the {FIT_WINDOW:g} s fit window")
        self.cases()  # every case validated now

    def layouts(self) -> list[ClusterCase]:
        """One base case per layout, in canopy order."""
        out = []
        for n in self.canopies:
            base = dict(flyout=self.base_flyout, kick=self.base_kick)
            for clocking in symmetric_clockings(n):
                out.append(ClusterCase(int(n), "cluster", clocking, **base))
            if n > 1 and self.lumped:
                out.append(ClusterCase(int(n), "lumped", **base))
        return out

    def cases(self) -> list[ClusterCase]:
        """Every run of the design, each once, in design order."""
        from dataclasses import replace

        seen, out = set(), []

        def add(case):
            if case.key() not in seen:
                seen.add(case.key())
                out.append(case)

        for c in self.layouts():
            for lam in self.unsteady:
                for kick in dict.fromkeys((self.kicks[0], self.base_kick)):
                    add(replace(c, unsteady=float(lam), kick=float(kick)))
            for kick in self.kicks:
                add(replace(c, kick=float(kick)))
            for curve in self.curves:
                for lam in (0.0, 1.0):
                    add(replace(c, curve=curve, unsteady=lam))
            if c.is_cluster:
                for lam in (0.0, 1.0):
                    for psi in self.flyouts:
                        add(replace(c, flyout=float(psi), unsteady=lam))
                    for k in self.reach:
                        add(replace(c, reach=float(k), unsteady=lam))
        return out


def cluster_scenario(base: Scenario, case: ClusterCase) -> Scenario:
    """The scenario flown by ``case``: the base scenario's capsule and canopies.

    Per canopy the base scenario's area, dry weight and entrapped-air mass (its totals
    divided by its canopy count); ``n`` of them (or one of ``n`` times the area and mass
    for a lumped case); [cluster] flyout and clocking from the case, the contact range
    times its factor; [aero] trim and slope of the curve (:func:`curve_trim`),
    and the total damping that gives the case's ``lambda`` (Eq. 25 with Eq. 41's
    ``L_C``, module docstring).

    Raises
    ------
    ChutedynError
        If the base scenario lacks a multibody section or the curve has no stable trim.
    """
    for section in ("flight", "riser", "cluster"):
        if getattr(base, section) is None:
            raise ChutedynError(f"{base.name or 'scenario'}: the cluster study needs a "
                                f"[{section}] section (the multibody model)")
    s = base.system
    per = 1.0 / s.parachute_count
    n = case.canopies
    lumped = not case.is_cluster
    sysp = s.replace(parachute_count=1 if lumped else n,
                     reference_area=s.reference_area * (n if lumped else 1),
                     parachute_mass=s.parachute_mass * per * n,
                     parachute_dry_weight=s.parachute_dry_weight * per * n)
    trim, slope, c_a = curve_trim(case.curve, base.aero)
    w_tot = sysp.capsule_weight + sysp.parachute_dry_weight
    l_l = pivot.pivot_distance(sysp.parachute_mass, sysp.gravity, sysp.parachute_dry_weight,
                               w_tot, c_a, slope, sysp.riser_length)
    induced = aerodynamics.total_damping(0.0, slope, sysp.riser_length - l_l,
                                         base.flight.airspeed)
    aero = AeroParameters(axial_force_coefficient=c_a, normal_force_slope=slope,
                          damping_total=(1.0 - case.unsteady) * induced, trim_angle=trim)
    cluster = base.cluster.replace(
        flyout_angle=case.flyout if case.is_cluster else base.cluster.flyout_angle,
        clocking_angle=case.clocking if case.is_cluster else 0.0,
        contact_range=case.reach * (
            base.cluster.contact_range if base.cluster.contact_range is not None
            else cluster_contact.contact_range(sysp.reference_area)))
    return base.replace(system=sysp, aero=aero, cluster=cluster,
                        name=f"{base.name or 'scenario'}: {case.label}, {case.curve}, "
                             f"lambda={case.unsteady:g}")


def curve_trim(curve: str, aero: AeroParameters) -> tuple[float, float, float]:
    """[aero] ``(trim_angle [rad], normal_force_slope [1/rad], axial_force_coefficient)``
    of a curve.

    A table's first stable trim, its slope there (central difference over 0.1 deg) and its
    ``C_A`` there; ``cubic`` and ``linear``: the base scenario's [aero] ``aero`` (trim,
    slope and ``C_A``), as calibrated in every other command.
    """
    if curve not in TABLES:
        return aero.trim_angle, aero.normal_force_slope, aero.axial_force_coefficient
    model = read_table(curve)
    trims = model.trims()
    if not trims.size:
        raise ChutedynError(f"curve {curve!r} has no stable trim")
    h = math.radians(0.05)
    cn, ca = model(np.array([trims[0] - h, trims[0] + h, trims[0]]))
    return float(trims[0]), float((cn[1] - cn[0]) / (2 * h)), float(ca[2])


def cluster_options(case: ClusterCase) -> ModelOptions:
    """The model options of ``case``: particle capsule, the case's curve, the scenario's
    density (constant for the presets)."""
    return ModelOptions(capsule="particle", aero=case.curve)


def cluster_initial(case: ClusterCase) -> InitialCondition:
    """The start of ``case``: Sec. IV.B's altitude, ``theta_0 = 0`` and the case's swing
    rate, from the cluster's own steady descent."""
    return InitialCondition.si(theta_dot=case.kick)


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


_TRIMS: dict = {}


def _trims(model) -> list:
    """The cluster curve's trims of a built model (cached by curve and geometry).

    The model's azimuths run from n1 towards n2; the curve's from b3 (= -n1 at
    ``theta = 0``) towards b2 = n2 (:mod:`chutedyn.core.cluster_aero`).
    """
    a = model.aero
    key = (a.kind, a.alpha_0, a.slope, a.c_a, None if a.table is None else a.table.tobytes(),
           model.flyout, tuple(model.azimuth.tolist()))
    if key not in _TRIMS:
        if len(_TRIMS) > 256:
            _TRIMS.clear()
        _TRIMS[key] = cluster_trims(a, model.flyout, math.pi - model.azimuth)
    return _TRIMS[key]


def predict(base: Scenario, case: ClusterCase, alpha: float | None = None) -> Prediction:
    """The cluster of ``case`` as the paper's effective parachute, and its growth rate.

    The cluster curve of the canopies as the model flies them
    (:func:`chutedyn.core.cluster_aero.cluster_trims`) gives the trim nearest ``alpha``
    (the multibody trim, paper sign; the smallest positive one if ``None``), the cluster's
    ``C_N_alpha``, ``C_A`` and ``D``. Its total damping is Eq. 25 for the cluster,

        (C_N_alpha_dot)_tot = D C_N_alpha_dot + C_N_alpha L_C / V
                              + (l / V) [C_N_Omega - (l / R_C) C_m_Omega],

    with ``V`` the airspeed of the cluster's equilibrium (Sec. III.E with its ``C_A``),
    ``L_C = L - L_L`` (Eq. 41 with its coefficients), ``l`` the riser length, ``R_C`` the
    distance from B* to P_C (Eq. 4); the last term is the spread damping, the couple
    ``C_m_Omega`` of the canopies' differing drag turned into the normal force at P_C
    that has its moment about B* (Eq. 15). For one canopy (and a lumped cluster) the
    growth rate is ``-b`` of the pendulum mode of :func:`chutedyn.stability.modes.modal_analysis`
    with these coefficients. A cluster flown out by its contact descends vertically
    (docs/multibody.md, "Contact and flyout"), which the gliding effective parachute does
    not: for two or more canopies the growth rate and period are those of the pendulum
    mode of the multibody model itself, linearised about its steady descent
    (:func:`chutedyn.simulation.multibody.linearise`, the damping budget's machinery); the damping
    parts above stay the effective parachute's breakdown.

    Returns
    -------
    Prediction
        NaN fields where the cluster curve has no stable trim.
    """
    from chutedyn.simulation.multibody.model import build_model
    from chutedyn.stability import modes

    scn = cluster_scenario(base, case)
    model = build_model(scn, cluster_options(case))
    trims = _trims(model)
    if alpha is None:
        trims = [t for t in trims if t.alpha >= 0] or trims
        alpha = min((t.alpha for t in trims), default=0.0)
    if not trims:
        return Prediction()
    t = min(trims, key=lambda t: abs(t.alpha - alpha))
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
    total = unsteady + induced + spread
    growth, period = math.nan, math.nan
    if case.is_cluster:
        growth, period = _linearised(model)
    elif t.slope > 0 and t.axial > 0:
        eff = scn.replace(aero=AeroParameters(axial_force_coefficient=t.axial,
                                              normal_force_slope=t.slope,
                                              damping_total=total, trim_angle=abs(t.alpha)),
                          flight=scn.flight.replace(airspeed=speed))
        mode = modes.modal_analysis(eff).pendulum
        growth = -float(mode.b)
        period = 2 * math.pi / float(mode.omega_d) if mode.omega_d > 0 else math.nan
    return Prediction(t.alpha, t.slope, t.axial, t.rate, unsteady, induced, spread,
                      growth, period)


def _linearised(model) -> tuple[float, float]:
    """Growth rate ``Re(lambda)`` [1/s] and period ``2 pi / Im(lambda)`` [s] of the
    pendulum mode of the multibody ``model`` linearised about its steady descent at the
    runs' start altitude (:func:`chutedyn.simulation.multibody.linearise`); NaN if it has none."""
    from chutedyn.simulation.multibody.linear import linearise

    try:
        lin = linearise(model, InitialCondition().altitude)
    except ChutedynError:
        return math.nan, math.nan
    return float(lin.pendulum.real), float(lin.period)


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


#: The integrator's own message when it stops: "... stopped at t = <time> s: <cause>".
_STOPPED = re.compile(r"stopped at t = ([-+0-9.eE]+) s")


def fly_case(base: Scenario, case: ClusterCase, duration: float = DURATION):
    """Fly ``case`` with :func:`chutedyn.simulate` (the multibody model) for ``duration``
    seconds; returns the :class:`~chutedyn.simulation.simulate.Simulation`."""
    from chutedyn.simulation.simulate import simulate

    return simulate(cluster_scenario(base, case), "multibody", initial=cluster_initial(case),
                    until=duration, options=cluster_options(case),
                    solver=SolverOptions(dt_out=DT_OUT))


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


def no_equilibrium(exc: Exception) -> str | None:
    """:data:`NO_EQUILIBRIUM` or :data:`NO_CONTACT` if ``exc`` is the model's refusal of a
    flyout it cannot hold (:func:`chutedyn.simulation.multibody.model.build_model`), else
    ``None``."""
    if not isinstance(exc, ConfigError) or "cluster.flyout_angle" not in str(exc):
        return None
    return NO_CONTACT if "beyond the contact range" in str(exc) else NO_EQUILIBRIUM


def run_case(base: Scenario, case: ClusterCase, duration: float = DURATION):
    """Fly, measure and predict one case.

    Returns
    -------
    measured : Measured
        ``status`` holds the message if the run could not start or stopped early.
    prediction : Prediction
    history : (ndarray, ndarray) or None
        Time [s] and swing angle ``theta`` in the pendulum plane [rad] of the run
        (read-only).
    """
    history = None
    try:
        run = fly_case(base, case, duration)
    except ChutedynError as exc:
        text = no_equilibrium(exc) or str(exc)
        stop = _STOPPED.search(text)
        measured = Measured(text, float(stop.group(1)) if stop else math.nan)
        alpha = None
    else:
        measured = measure(run, duration)
        alpha = measured.trim_alpha
        history = (readonly(run.series.t), readonly(run.series["theta"]))
    try:
        prediction = predict(base, case, alpha)
    except ChutedynError:
        prediction = Prediction()
    return measured, prediction, history


#: The columns of the study's table: (name, kind, source, attribute); kind ``None`` for
#: text, ``"dimensionless"`` for plain numbers.
COLUMNS = (
    ("canopies", "dimensionless", "case", "canopies"),
    ("layout", None, "case", "label"),
    ("lumped", None, "case", "lumped"),
    ("clocking", "angle", "case", "clocking"),
    ("flyout", "angle", "case", "flyout"),
    ("curve", None, "case", "curve"),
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
class ClusterCurve:
    """A cluster's effective normal-force curve (:mod:`chutedyn.core.cluster_aero`), SI.

    Attributes
    ----------
    case : ClusterCase
        The layout, flyout and canopy curve it belongs to.
    alpha : ndarray
        The cluster's angle of attack in the pendulum plane [rad] (paper sign).
    normal : ndarray
        ``C_N,cl(alpha)`` per canopy.
    trims : ndarray
        Its stable trims [rad].
    """

    case: ClusterCase
    alpha: np.ndarray
    normal: np.ndarray
    trims: np.ndarray


#: Angles at which the study's curves are tabulated [rad].
CURVE_ANGLES = np.radians(np.linspace(-40.0, 40.0, 321))


def cluster_curve(base: Scenario, case: ClusterCase) -> ClusterCurve:
    """The effective curve of the canopies of ``case`` as the model flies them (their
    calibration included, :func:`chutedyn.simulation.multibody.model.build_model`)."""
    from chutedyn.core.cluster_aero import cluster_coefficients
    from chutedyn.simulation.multibody.model import build_model

    model = build_model(cluster_scenario(base, case), cluster_options(case))
    normal = cluster_coefficients(model.aero, CURVE_ANGLES, model.flyout,
                                  math.pi - model.azimuth)[0]
    trims = [t.alpha for t in _trims(model)]
    return ClusterCurve(case, readonly(CURVE_ANGLES), readonly(normal), readonly(trims))


def study_curves(base: Scenario, grid: ClusterGrid) -> tuple:
    """The curves a study shows: every layout at the base flyout with the ``unstable``
    curve (one canopy and each cluster), and two canopies across and three at clocking 0
    at each flyout."""
    from dataclasses import replace

    cases = [c for c in grid.layouts() if not c.lumped]
    for n in (2, 3):
        if n in grid.canopies:
            cases += [replace(ClusterCase(n, flyout=grid.base_flyout, kick=grid.base_kick),
                              flyout=float(psi))
                      for psi in grid.flyouts if abs(psi - grid.base_flyout) > 1e-12]
    out = []
    for c in cases:
        try:
            out.append(cluster_curve(base, c))
        except ConfigError as exc:  # no cluster equilibrium: no curve to show
            if no_equilibrium(exc) is None:
                raise
    return tuple(out)


@dataclass(frozen=True, eq=False)
class ClusterStudy:
    """Result of :func:`cluster_study`: one row per case, SI.

    Attributes
    ----------
    scenario : Scenario
        The base scenario.
    grid : ClusterGrid
    cases : tuple of ClusterCase
    measured : tuple of Measured
    predictions : tuple of Prediction
    histories : mapping
        ``case.key() -> (t [s], theta [rad])`` of every run that flew (a read-only mapping
        of read-only arrays).
    curves : tuple of ClusterCurve
        The effective curves (:func:`study_curves`).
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

    def to_pandas(self, units: str = "us"):
        """The table: one row per case, columns ``"name [unit]"`` in unit system ``units``
        (display units: docs/model.md, "Units"; angles in degrees), text columns without
        a unit."""
        import pandas as pd

        cols = {}
        for name, kind, _, _ in COLUMNS:
            values = self.column(name)
            if kind is None:
                cols[name] = list(values)
            elif kind == "dimensionless":
                cols[f"{name} [-]"] = values
            else:
                unit = unit_label(kind, units)
                cols[f"{name} [{unit}]"] = from_si(values, kind, units)
        df = pd.DataFrame(cols)
        df["canopies [-]"] = df["canopies [-]"].astype(int)
        return df


def cluster_study(base: Scenario, grid: ClusterGrid | None = None, *,
                  progress: Callable[[ClusterCase], None] | None = None,
                  cases: Iterable[ClusterCase] | None = None) -> ClusterStudy:
    """Run the study: every case of ``grid`` (or ``cases``) flown, measured and predicted.

    Parameters
    ----------
    base : Scenario
        Its capsule and canopies (per canopy), [flight], [riser], [cluster].
    grid : ClusterGrid, optional
        The design (default :class:`ClusterGrid`).
    progress : callable, optional
        Called with each case after it has run.
    cases : iterable of ClusterCase, optional
        Instead of the grid's cases.

    Returns
    -------
    ClusterStudy
    """
    grid = grid or ClusterGrid()
    todo = tuple(grid.cases() if cases is None else cases)
    measured, predicted, histories = [], [], {}
    for case in todo:
        m, p, h = run_case(base, case, grid.duration)
        measured.append(m)
        predicted.append(p)
        if h is not None:
            histories[case.key()] = h
        if progress is not None:
            progress(case)
    return ClusterStudy(base, grid, todo, tuple(measured), tuple(predicted),
                        MappingProxyType(histories), study_curves(base, grid))
