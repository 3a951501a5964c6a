"""The validated multibody model: canopy calibration and the compiled model.

:func:`build_model` turns a :class:`~chutedyn.model.params.Scenario` and
:class:`~chutedyn.model.options.ModelOptions` into a :class:`MultibodyModel`, which holds the
compiled model of :mod:`.physics` (:class:`.physics.Model`, SI floats and arrays) and the
derived quantities it came from.

Canopies and contact (docs/multibody.md, "Contact and flyout"): the scenario's [aero]
section gives the coefficients of each canopy, the curve that the paper's effective
parachute (Eqs. 17-19) lumps ``N`` of on one axis and the dumbbell flies; in the
multibody model every canopy flies that curve itself
(:func:`chutedyn.model.aero_tables.canopy_model` without flyout, ``kappa = 1``), its axial
force times the cluster's drag efficiency
(:func:`chutedyn.core.cluster_contact.cluster_efficiency`), and its unsteady derivative
is Eq. 25 solved, ``C_N_alpha_dot = (C_N_alpha_dot)_tot - C_N_alpha L_C / V_inf``, added
to the curve or, with ``ModelOptions(unsteady_form="lag")``, acting as the lag
``C_N_alpha_dot / C_N_alpha`` of the canopy's angle of attack
(:func:`chutedyn.core.aero_models.unsteady_coefficients`). The
canopies push each other apart (:mod:`chutedyn.core.cluster_contact`); [cluster]
``flyout_angle`` sets the contact's strength so that the symmetric vertical descent at
that flyout is an equilibrium of the repulsion with each canopy's own normal force and
dry weight (:func:`chutedyn.core.cluster_contact.flyout_balance`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from chutedyn.base.errors import ChutedynWarning, ConfigError
from chutedyn.core import aero_models, aerodynamics, capsule_aero, cluster_contact, pivot
from chutedyn.core.aero_models import AeroModel
from chutedyn.core.atmosphere import EnvironmentTable, make_environment
from chutedyn.model.aero_tables import canopy_model, capsule_table
from chutedyn.model.options import ModelOptions
from chutedyn.model.params import ParameterError, Scenario, copy_with
from chutedyn.model.us1976_table import us1976_table
from chutedyn.simulation.multibody import physics as ph


@dataclass(frozen=True, eq=False)
class MultibodyModel:
    """A built model: the compiled model and what it was derived from (SI).

    Attributes
    ----------
    scenario : Scenario
    options : ModelOptions
        With the scenario's environment filled in (:meth:`ModelOptions.resolved`).
    n : int
        Number of canopies.
    rigid : bool
        6-DOF capsule.
    P : ndarray
        Scalar parameters (indices ``P_*`` of :mod:`.physics`), followed by the deployment
        schedule of a [deployment] section (:func:`schedule`).
    l0 : ndarray
        Unstretched riser lengths [m] (set by the trim, :func:`.trim.solve_trim`).
    inertia, inertia_inv : ndarray or None
        Capsule inertia tensor and inverse [kg m^2]; ``None`` for the particle capsule,
        which the compiled code resolves at compile time (:mod:`.physics`).
    r_att : ndarray
        Attachment point in body axes [m].
    environment : EnvironmentTable
    aero : AeroModel
        The canopy's coefficient model (after calibration).
    riser_length : float
        Loaded riser length in steady descent, ``L / cos(psi)`` [m].
    flyout : float
        Flyout angle ``psi`` [rad] (0 for one canopy).
    azimuth : ndarray
        Azimuth of each canopy about the cluster axis, from n1 towards n2 [rad].
    clocking : float
        The cluster's turn about its axis from the reference layout, [cluster]
        ``clocking_angle`` [rad] (0 for one canopy; :func:`canopy_azimuths`).
    rho_ref : float
        Density at which [system] parachute_mass holds, ``2 q_inf / V_inf^2`` [kg/m^3].
    unsteady : float
        Unsteady derivative of one canopy, after calibration [s/rad].
    kappa : float
        Calibration factor of the slope and unsteady derivative (module docstring).
    pivot_distance : float
        ``L_L`` of Eq. 41 [m], used for ``L_C = L - L_L`` in Eq. 25.
    capsule_table : ndarray
        The rigid capsule's aerodynamic table (:func:`chutedyn.model.aero_tables.capsule_table`).
    r_mrp : ndarray
        The rigid capsule's moment reference point from its mass centre, body axes [m]
        (zero for the particle).
    clocking : float
        (see above).
    contact_strength, contact_range : float
        The contact's ``F_c`` [N] and ``R`` [m] (:mod:`chutedyn.core.cluster_contact`;
        0 and 0 for one canopy).
    efficiency : float
        The cluster's drag efficiency on each canopy's C_A [-] (1 for one canopy).
    """

    scenario: Scenario
    options: ModelOptions
    n: int
    rigid: bool
    P: np.ndarray
    l0: np.ndarray
    inertia: np.ndarray | None
    inertia_inv: np.ndarray | None
    r_att: np.ndarray
    environment: EnvironmentTable
    aero: AeroModel
    riser_length: float
    flyout: float
    azimuth: np.ndarray
    rho_ref: float
    unsteady: float
    kappa: float
    pivot_distance: float
    capsule_table: np.ndarray
    r_mrp: np.ndarray
    clocking: float = 0.0
    contact_strength: float = 0.0
    contact_range: float = 0.0
    efficiency: float = 1.0

    @property
    def compiled(self) -> ph.Model:
        """The compiled model ``M`` of :mod:`.physics`."""
        return ph.Model(self.P, self.l0, self.inertia, self.inertia_inv, self.r_att,
                        self.environment.values, self.aero.table_array, self.capsule_table,
                        self.r_mrp)

    @property
    def state_size(self) -> int:
        """Length of the state vector."""
        return (13 if self.rigid else 6) + 6 * self.n

    @property
    def canopy_offsets(self) -> np.ndarray:
        """Canopy positions from the attachment point in the symmetric steady descent,
        cluster axis vertical [m] (read-only, :func:`cluster_geometry`)."""
        return cluster_geometry(self.n, self.flyout, self.riser_length, self.clocking)[1]

    def base(self, i: int) -> int:
        """Index of canopy ``i``'s position in the state vector."""
        return (13 if self.rigid else 6) + 6 * i

    @property
    def total_weight(self) -> float:
        """``W_tot = W_L + W_C`` [N]."""
        s = self.scenario.system
        return s.capsule_weight + s.parachute_dry_weight

    def with_l0(self, l0) -> MultibodyModel:
        """A copy with unstretched riser lengths ``l0`` [m]."""
        return copy_with(self, {"l0": np.array(l0, dtype=float)})

    @property
    def deployed(self) -> bool:
        """Whether the model flies a deployment schedule ([deployment], :func:`schedule`)."""
        return self.P[ph.P_NSTAGE] > 0

    def steady_model(self) -> MultibodyModel:
        """The model of the steady descent a run starts from, its trim: the open canopies
        (:meth:`without_deployment`), or in a run from stage ``K`` (the [deployment]
        section's ``first_stage``) the schedule without the stages from ``K`` on, which
        holds each canopy at its drag area of stage ``K - 1``."""
        dep = self.scenario.deployment
        first = -1 if dep is None else first_index(dep)
        if first < 0:
            return self.without_deployment()
        P = self.P.copy()
        P[ph.NP:].reshape(self.n, len(dep.stages), ph.NS)[:, first:, ph.S_START] = math.inf
        return copy_with(self, {"P": P})

    def without_deployment(self) -> MultibodyModel:
        """A copy with the canopies open from the start (no deployment schedule): the
        model of the trim and of the descent after the last stage."""
        if not self.deployed:
            return self
        P = self.P[:ph.NP].copy()
        P[ph.P_NSTAGE] = 0.0
        return copy_with(self, {"P": P})


def _need(scenario: Scenario, section: str, why: str):
    obj = getattr(scenario, section)
    if obj is None:
        raise ConfigError(f"{scenario.name or 'scenario'}: missing section [{section}], "
                          f"needed by {why}")
    return obj


def canopy_azimuths(n: int, clocking: float = 0.0) -> np.ndarray:
    """Azimuths of ``n`` canopies about the cluster axis, from n1 towards n2 [rad].

    The reference layout (``clocking = 0``) is symmetric about the pendulum plane n1-n3:
    ``pi/2 + 2 pi i / n``, turned by another ``pi/2`` for odd ``n``. Two canopies lie
    along n2, side by side across the plane (Fig. 2b); three have one in the plane (on
    the -n1 side); four have two in it and two across. ``clocking`` [rad] turns the
    whole layout about the axis: 90 deg puts two canopies in the plane, 60 deg turns
    three to their mirror image, 45 deg turns four to an X.
    """
    return (np.pi / 2 + 2 * np.pi * np.arange(n) / n + (np.pi / 2 if n % 2 else 0.0)
            + clocking)


def riser_directions(azimuth, flyout) -> np.ndarray:
    """Unit vectors from the attachment point to each canopy, cluster axis vertical."""
    s, c = math.sin(flyout), math.cos(flyout)
    return np.column_stack([s * np.cos(azimuth), s * np.sin(azimuth),
                            np.full(np.shape(azimuth), -c)])


@lru_cache(maxsize=16)
def cluster_geometry(n: int, flyout: float, length: float, clocking: float = 0.0):
    """The symmetric steady-descent geometry of ``n`` canopies, cluster axis vertical.

    Each canopy at ``length`` [m] from the attachment point, flown out by ``flyout``
    [rad], turned by ``clocking`` [rad] from the reference layout (:func:`canopy_azimuths`).
    Cached, and so read-only: every sample of a Monte Carlo run has the same.

    Returns
    -------
    azimuth : ndarray, shape (n,)
        :func:`canopy_azimuths` [rad].
    positions : ndarray, shape (n, 3)
        Canopy positions from the attachment point (:func:`riser_directions`) [m].
    """
    az = canopy_azimuths(n, clocking)
    pos = length * riser_directions(az, flyout)
    for a in (az, pos):
        a.setflags(write=False)
    return az, pos


def build_model(scenario: Scenario, options: ModelOptions | None = None, *,
                h_max: float = 12000.0) -> MultibodyModel:
    """Build the multibody model of ``scenario``; the risers' ``l0`` is set later by trim.

    Parameters
    ----------
    scenario : Scenario
        Needs [flight], [riser], [cluster], [capsule] for the rigid capsule and
        [apparent_mass] with ``options.apparent_mass``; its optional [environment] gives
        the density model and wind that ``options`` leaves as ``None``.
    options : ModelOptions, optional
    h_max : float
        Top of the environment table [m]; must exceed the highest altitude flown.

    Raises
    ------
    ConfigError
        If a needed section is missing or a value does not fit the model.
    """
    options = (options or ModelOptions()).resolved(scenario)
    sysp = scenario.system
    flight, riser, cluster = _sections(scenario)
    n = int(sysp.parachute_count)
    psi = cluster.flyout_angle if n > 1 else 0.0
    clocking = cluster.clocking_angle if n > 1 else 0.0
    g = sysp.gravity
    w_tot, rho_ref, l_l, unsteady_plane = _dumbbell_terms(scenario, flight.airspeed, n)
    m_l = sysp.capsule_weight / g
    # each canopy flies the [aero] curve itself (no flyout calibration: kappa = 1)
    aero, kappa = canopy_model(options.aero, scenario.aero.trim_angle,
                               scenario.aero.normal_force_slope,
                               scenario.aero.axial_force_coefficient, 0.0)
    unsteady = kappa * unsteady_plane
    env = make_environment(options.density, rho=rho_ref, wind=options.wind, h_max=h_max,
                           us1976=us1976_table() if options.density == "us1976" else None)
    inertia, inertia_inv, r_att, r_mrp, cds = _capsule(scenario, options.capsule)
    table = capsule_table()
    P = np.zeros(ph.NP)
    P[ph.P_N] = n
    P[ph.P_RIGID] = 1.0 if options.capsule == "rigid" else 0.0
    P[ph.P_G] = g
    P[ph.P_ML] = m_l
    P[ph.P_MDRY] = sysp.parachute_dry_weight / g / n
    P[ph.P_MAIR] = (sysp.parachute_mass - sysp.parachute_dry_weight / g) / n
    P[ph.P_RHOREF] = rho_ref
    P[ph.P_S] = sysp.reference_area
    P[ph.P_K] = riser.stiffness
    P[ph.P_C] = riser.damping
    P[ph.P_MODEL] = aero.code
    P[ph.P_A0] = aero.alpha_0
    P[ph.P_SLOPE] = aero.slope
    P[ph.P_CNAD] = unsteady
    if options.unsteady_form == "lag":
        P[ph.P_LAG] = aero_models.lag_time.py_func(float(unsteady_plane),
                                                   float(scenario.aero.normal_force_slope))
    P[ph.P_CA] = aero.c_a
    P[ph.P_CDS] = cds
    if options.capsule == "rigid" and cds > 0.0:
        P[ph.P_CAP_S], P[ph.P_CAP_D] = capsule_aero.reference_geometry(cds, table)
    P[ph.P_H0], P[ph.P_DH] = env.h0, env.dh
    if options.apparent_mass:
        am = _need(scenario, "apparent_mass",
                   "the apparent-mass model (ModelOptions(apparent_mass=True), --apparent-mass)")
        P[ph.P_KA], P[ph.P_KN] = am.axial_coefficient, am.normal_coefficient
    length = sysp.riser_length / math.cos(psi)
    az, _ = cluster_geometry(n, float(psi), float(length), float(clocking))
    strength, reach, eta = (_contact(scenario, aero, psi, az, length, cds, w_tot) if n > 1
                            else (0.0, 0.0, 1.0))
    P[ph.P_FC], P[ph.P_RC], P[ph.P_ETA] = strength, reach, eta
    P = _with_schedule(P, scenario, n)
    return MultibodyModel(scenario=scenario, options=options, n=n,
                          rigid=options.capsule == "rigid", P=P, l0=np.array([length] * n),
                          inertia=inertia, inertia_inv=inertia_inv, r_att=r_att,
                          environment=env, aero=aero, riser_length=length, flyout=psi,
                          azimuth=az, rho_ref=rho_ref, unsteady=unsteady,
                          kappa=kappa, pivot_distance=l_l, clocking=clocking,
                          capsule_table=np.array(table), r_mrp=r_mrp,
                          contact_strength=strength, contact_range=reach, efficiency=eta)


def _with_schedule(P: np.ndarray, scenario: Scenario, n: int):
    """``P`` followed by the scenario's deployment schedule (:func:`schedule`), or ``P``
    itself without a [deployment] section."""
    if scenario.deployment is None:
        return P
    P = np.concatenate([P, schedule(scenario, n)])
    P[ph.P_NSTAGE] = len(scenario.deployment.stages)
    return P


def schedule(scenario: Scenario, n: int) -> np.ndarray:
    """The deployment schedule of the scenario's [deployment] section for ``n`` canopies,
    as :mod:`.physics` reads it after the ``NP`` scalars (:data:`.physics.NS`): each
    stage's start (:func:`trigger_starts`; ``inf`` for a stage the canopy does not reach,
    ``opened_stages``, and for one that waits on an altitude, which the flight sets), its
    fill distance ``n D_0`` (``D_0 = sqrt(4 S / pi)`` unless ``nominal_diameter`` gives
    it), its end fraction and exponent; the fill time and start fraction are NaN until the
    stage starts in a run. A stage the canopy skips (``skipped_stages``, :func:`_skips`)
    fills to the drag area of the stage it skips to, with that stage's fill constant and
    exponent.

    Raises
    ------
    ConfigError
        If a per-canopy list does not have ``n`` entries, or a canopy's delays put one of
        its stages before the one it follows.
    """
    dep = scenario.deployment
    try:
        dep.check_canopies(n)
    except ParameterError as exc:
        raise ConfigError(f"{scenario.name or 'scenario'}: {exc}") from None
    diameter = dep.nominal_diameter or math.sqrt(4.0 * scenario.system.reference_area / math.pi)
    opened = dep.opened_stages or (len(dep.stages),) * n
    table = np.full((n, len(dep.stages), ph.NS), math.nan)
    table[:, :, ph.S_START] = trigger_starts(dep, n, {})
    first = max(first_index(dep), 0)  # the stages before it are held at their end
    for i in range(n):
        for k, stage in enumerate(dep.stages):
            row = table[i, k]
            row[ph.S_TO], row[ph.S_EXP] = stage.drag_area, stage.exponent
            row[ph.S_DIST] = stage.fill_constant * diameter
        _skips(table[i], dep, i, diameter)
        past = table[i, :first]  # held at their end from the run's start
        past[:, ph.S_FILL], past[:, ph.S_FROM] = 0.0, past[:, ph.S_TO]
        starts = table[i, first:opened[i], ph.S_START]
        starts = starts[starts < math.inf]  # those an altitude does not wait on
        if np.any(np.diff(starts) <= 0.0):
            raise ConfigError(f"{scenario.name or 'scenario'}: deployment: canopy {i + 1}'s "
                              f"stages start at {', '.join(f'{t:g}' for t in starts)} s with "
                              "their delays; each must start after the one before")
    return table.ravel()


def first_index(dep) -> int:
    """The index (0-based) of the stage at whose start a run from a stage begins
    (``first_stage`` of the [deployment] section ``dep``), or -1: from line stretch."""
    return dep.first_stage - 1 if dep.first_stage > 1 else -1


def trigger_starts(dep, n: int, crossings: dict) -> np.ndarray:
    """Each of ``n`` canopies' start of each stage of the [deployment] section ``dep`` by
    its trigger [s], shape ``(n, K)``: ``trigger_time``, the canopy's start of the stage
    before plus ``trigger_after``, or the time the capsule's altitude first fell to
    ``trigger_altitude`` (``crossings``: stage index -> that time [s]), plus the canopy's
    delay, and no earlier than its start of the stage before; ``inf`` for a stage the
    canopy does not reach (``opened_stages``) or one that waits on an altitude not yet
    reached (and the stages after it). In a run from stage ``K`` (``first_stage``) the
    stages before it start at 0 (flown before the run), stage ``K`` at 0 plus the delay,
    and the time triggers after it count from its start from line stretch
    (:meth:`~chutedyn.model.params.DeploymentParameters.nominal_starts`)."""
    opened = dep.opened_stages or (len(dep.stages),) * n
    first = first_index(dep)
    shift = dep.nominal_starts()[first] if first >= 0 else 0.0
    starts = np.full((n, len(dep.stages)), math.inf)
    for i in range(n):
        before, waited = -math.inf, False
        for k, stage in enumerate(dep.stages[:opened[i]]):
            if k <= first:  # flown before the run, or started at its t = 0
                start = 0.0
            elif stage.trigger_time is not None:
                start = stage.trigger_time - shift
            elif stage.trigger_after is not None:
                start = before + stage.trigger_after
            else:
                start, waited = crossings.get(k, math.inf), True
            if not start < math.inf:
                break
            if k >= first:
                start += stage.delays[i] if stage.delays is not None else 0.0
            if waited:  # after an altitude: the triggers alone do not keep the order
                start = max(start, before)
            starts[i, k] = before = start
    return starts


def _skips(rows: np.ndarray, dep, i: int, diameter: float) -> None:
    """Canopy ``i``'s ``rows`` of the schedule (:func:`schedule`) with its skipped stages
    (:meth:`~chutedyn.model.params.DeploymentParameters.skip_targets`): the first of a run
    of skipped stages fills, from its start, to the drag area of the stage the run skips
    to, with that stage's fill constant and exponent; the run's other stages and the stage
    skipped to hold that drag area (no fill; ``fly_schedule`` starts them when the fill
    ends, if their trigger comes before)."""
    targets = dep.skip_targets(i)
    for k, target in targets.items():
        to = dep.stages[target]
        rows[k, ph.S_TO], rows[k, ph.S_EXP] = to.drag_area, to.exponent
        rows[k, ph.S_DIST] = 0.0 if k - 1 in targets else to.fill_constant * diameter
        rows[target, ph.S_DIST] = 0.0


def _sections(scenario: Scenario):
    """The [flight], [riser] and [cluster] sections the model needs, of one parameter set
    (with a warning for the cluster's proximity stiffness, no longer used)."""
    sysp = scenario.system
    flight = _need(scenario, "flight", "the multibody model (airspeed V_inf, Eq. 25)")
    riser = _need(scenario, "riser", "the multibody model")
    cluster = _need(scenario, "cluster", "the multibody model")
    if isinstance(sysp.riser_length, np.ndarray) or isinstance(riser.stiffness, np.ndarray):
        raise ConfigError("the multibody model takes one parameter set, not arrays")
    if int(sysp.parachute_count) > 1 and cluster.proximity_stiffness is not None:
        warnings.warn("cluster.proximity_stiffness is no longer used: the canopies push "
                      "each other apart by contact, its strength set so that the steady "
                      "flyout is cluster.flyout_angle (docs/multibody.md, 'Contact and "
                      "flyout'); remove the key", ChutedynWarning, stacklevel=3)
    return flight, riser, cluster


def _dumbbell_terms(scenario: Scenario, airspeed: float, n: int):
    """``(W_tot, rho_ref, L_L, C_N_alpha_dot)`` of the scenario's dumbbell: the total weight
    [N], the equilibrium density at V_inf (Eq. 17) [kg/m^3], the pivot distance (Eq. 41) [m]
    and the unsteady derivative that gives its total damping (Eq. 25) [s/rad]."""
    sysp, aero = scenario.system, scenario.aero
    w_tot = sysp.capsule_weight + sysp.parachute_dry_weight
    c_a = aero.axial_force_coefficient
    q_inf = aerodynamics.equilibrium_dynamic_pressure(w_tot, sysp.reference_area, c_a, n)
    l_l = pivot.pivot_distance(sysp.parachute_mass, sysp.gravity, sysp.parachute_dry_weight,
                               w_tot, c_a, aero.normal_force_slope, sysp.riser_length)
    unsteady = aerodynamics.unsteady_derivative(aero.damping_total, aero.normal_force_slope,
                                                sysp.riser_length - l_l, airspeed)
    return w_tot, aerodynamics.flight_density(q_inf, airspeed), l_l, unsteady


def _capsule(scenario: Scenario, capsule: str):
    """``(inertia, its inverse, attachment point, moment reference point, drag area)`` of
    the ``"rigid"`` capsule from [capsule] [kg m^2, 1/(kg m^2), m, m, m^2]; a particle has
    no inertia tensor (``None``) and its points at its centre."""
    if capsule == "rigid":
        cap = _need(scenario, "capsule", "the rigid capsule")
        inertia = np.array(cap.inertia, dtype=float)
        return (inertia, np.linalg.inv(inertia), np.array(cap.attachment, dtype=float),
                np.array(cap.moment_reference, dtype=float), cap.drag_area)
    cap = scenario.capsule
    return None, None, np.zeros(3), np.zeros(3), cap.drag_area if cap is not None else 0.0


def _contact(scenario: Scenario, aero: AeroModel, psi: float, azimuth, length: float,
             cds: float, w_tot: float):
    """The contact's strength [N] and range [m] and the cluster efficiency of a cluster
    flown out by ``psi`` [rad] (module docstring).

    Raises
    ------
    ConfigError
        If no repulsion holds that flyout: the canopies' own normal force at ``psi`` does
        not pull them in against their dry weight (the flyout is inside the curve's own
        trim cone), or the canopies at ``psi`` are beyond the contact's range.
    """
    sysp = scenario.system
    n = len(azimuth)
    eta = cluster_contact.cluster_efficiency(n)
    reach = scenario.cluster.contact_range
    if reach is None:  # the documented assumption
        reach = cluster_contact.contact_range(sysp.reference_area)
    w_dry = sysp.parachute_dry_weight / n

    def balance(angle):
        c_n, c_a = aero(angle)
        return cluster_contact.flyout_balance(
            angle, azimuth, length, reach, float(c_n), eta * float(c_a),
            sysp.reference_area, w_dry, w_tot, cds)

    strength, _q, pull, shape = balance(psi)
    deg = math.degrees(psi)
    if pull <= 0.0:
        grid = np.radians(np.arange(0.1, 89.9, 0.1))
        ok = [a for a in grid if balance(a)[2] > 0.0]
        hint = (f"; with this curve the flyout must be at least {math.degrees(ok[0]):.1f} deg"
                if ok else "; this curve holds no flyout")
        raise ConfigError(
            f"cluster.flyout_angle = {deg:.6g} deg is not allowed with the {aero.name!r} "
            f"canopy curve: the canopies push each other apart and only their own normal "
            f"force pulls them in, but at this flyout it does not hold them against their "
            f"dry weight (C_N({deg:.4g} deg) = {float(aero(psi)[0]):.4g}){hint}")
    if shape <= 0.0:
        raise ConfigError(
            f"cluster.flyout_angle = {deg:.6g} deg is not allowed: the canopies are then "
            f"beyond the contact range {reach:.4g} m (cluster.contact_range) of each "
            f"other, and nothing holds them at that flyout; give a smaller flyout or "
            f"shorter risers")
    return strength, reach, eta
