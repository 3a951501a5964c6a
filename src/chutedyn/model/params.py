"""Validated, frozen parameter dataclasses (SI inside).

Each dataclass is one section of a scenario TOML file; each field is one key and
carries in its metadata the *kind* of quantity (see :data:`chutedyn.base.units.SI_UNITS`),
the check it must pass, the paper's symbol and a one-line description. The same
metadata drive validation here, the TOML reader (:mod:`chutedyn.model.config`), the TOML
writer and the documentation, so that they cannot drift.

A section's constructor and :meth:`~_Validated.replace` take each dimensional value as a
quantity, text with its unit (``"53 ft"``, ``"0.85 1/rad"``) or a pint quantity, and
refuse a bare number, whose unit would be a guess (is 0.85 a slope per radian or per
degree?); a dimensionless value (a count, a coefficient) is a plain number. SI numbers go
in through the names that say so, :meth:`~_Validated.si` and :meth:`~_Validated.replace_si`
(the scenario reader, sweeps, Monte Carlo samples, identification). The attributes are SI:
m, kg, N, s, rad.

Fields may hold NumPy arrays instead of floats: every check is element-wise, and
the analysis functions broadcast (a sweep is :meth:`~_Validated.replace_si` with an array).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import MISSING, dataclass, field, fields
from functools import cache

import numpy as np

from chutedyn.base.errors import ChutedynError, ChutedynWarning
from chutedyn.model.choices import DENSITY_MODELS

#: Checks a field can carry, with the words that say what they allow.
CHECKS = {
    "positive": "a finite number > 0",
    "nonnegative": "a finite number >= 0",
    "finite": "a finite number",
    "count": "a whole number >= 1",
    "whole": "a whole number >= 0",
    "trim": "an angle in [0, 90) deg",
}


class ParameterError(ChutedynError):
    """A parameter value is not allowed.

    Attributes
    ----------
    section : str
        The dataclass' TOML section (``"system"``, ``"aero"``, ...).
    key : str
        The field name, which is also the TOML key.
    value : object
        The rejected value (SI).
    allowed : str
        What values are allowed.
    """

    def __init__(self, section: str, key: str, value, allowed: str):
        self.section, self.key, self.value, self.allowed = section, key, value, allowed
        super().__init__(f"{section}.{key} = {value!r} is not allowed: must be {allowed}")


def qfield(kind: str, check: str, symbol: str, doc: str, si_default=None, **kw):
    """Declare a parameter field with its quantity kind, check, paper symbol and doc.

    A dimensional field with a default gives it as text (``default="0 deg"``, what the
    constructor takes) and as the SI number ``si_default`` (what :meth:`_Validated.si`
    fills in).
    """
    return field(metadata={"kind": kind, "check": check, "symbol": symbol, "doc": doc,
                           "si_default": si_default}, **kw)


#: The rule of each check on finite values, for a float or an array alike (element-wise).
_RULES = {
    "positive": lambda x: x > 0,
    "nonnegative": lambda x: x >= 0,
    "finite": lambda x: True,
    "count": lambda x: (x >= 1) & (x == np.floor(x)),
    "whole": lambda x: (x >= 0) & (x == np.floor(x)),
    "trim": lambda x: (x >= 0) & (x < np.pi / 2),
}


def check_value(section: str, name: str, value, check: str):
    """Return ``value`` as float or read-only float array, or raise ParameterError.

    ``check`` is a key of :data:`CHECKS`; ``section`` and ``name`` name the value in the
    error (``section.name = value is not allowed: must be ...``).

    A Python float or int (a Monte Carlo sample's value, a TOML number) is checked without
    building an array: the same rule, a few microseconds less per field.
    """
    if isinstance(value, bool):
        raise ParameterError(section, name, value, CHECKS[check])
    if type(value) is float or type(value) is int:
        x = float(value)
        if not (math.isfinite(x) and _RULES[check](x)):
            raise ParameterError(section, name, x, CHECKS[check])
        return int(x) if check == "count" else x
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(section, name, value, CHECKS[check]) from None
    ok = np.isfinite(arr) & _RULES[check](arr)
    if not np.all(ok):
        bad = arr if arr.ndim == 0 else arr[~ok].flat[0]
        raise ParameterError(section, name, float(bad), CHECKS[check])
    if arr.ndim == 0:
        return int(arr) if check == "count" else float(arr)
    arr.setflags(write=False)
    return arr


@cache
def _checks(cls) -> dict:
    """``{field name: its check, or None}`` of the dataclass ``cls``."""
    return {f.name: f.metadata.get("check") for f in fields(cls)}


@cache
def _kinds(cls) -> dict:
    """``{field name: its kind of quantity}`` of the dimensional fields of section ``cls``."""
    return {f.name: f.metadata["kind"] for f in fields(cls)
            if f.metadata.get("kind", "dimensionless") != "dimensionless"}


@cache
def _si_defaults(cls) -> dict:
    """``{field name: its SI default}`` of the fields of section ``cls`` that have one."""
    return {f.name: f.default if f.metadata.get("si_default") is None
            else f.metadata["si_default"] for f in fields(cls) if f.default is not MISSING}


def _in_si(cls, values: dict) -> dict:
    """``values`` of section ``cls`` with each dimensional one, given as text or a pint
    quantity, in SI (:func:`chutedyn.base.units.checked_quantity`); a bare number for one
    is refused, naming the field, the value and the forms allowed."""
    from chutedyn.base.units import checked_quantity, unit_label

    kinds, name = _kinds(cls), cls.__name__
    out = dict(values)
    for key, raw in values.items():
        if key in kinds and raw is not None:
            forms = (f"text such as '<number> {unit_label(kinds[key], 'us')}' or a pint "
                     f"quantity ({name}.si takes SI numbers)")
            out[key] = checked_quantity(raw, kinds[key], f"{name}.{key}", forms=forms)
    return out


def _new_si(cls, values: dict):
    """An instance of section ``cls`` holding ``values`` (SI) and the defaults of the
    fields they leave out, unchecked; a missing or unknown field is a TypeError, as
    to the constructor."""
    names = _checks(cls)
    unknown = [k for k in values if k not in names]
    if unknown:
        raise TypeError(f"{cls.__name__} has no field {unknown[0]!r}")
    given = {**_si_defaults(cls), **values}
    missing = [k for k in names if k not in given]
    if missing:
        raise TypeError(f"{cls.__name__}.si() missing field {missing[0]!r}")
    new = object.__new__(cls)
    new.__dict__.update({k: given[k] for k in names})
    return new


def copy_with(obj, changes: dict):
    """A copy of the frozen dataclass instance ``obj`` with the fields ``changes`` set.

    The copy is made without ``__init__`` (and so without ``__post_init__``), which costs
    a fraction of :func:`dataclasses.replace`: the caller checks what it changes. Only
    for dataclasses whose instance dictionary holds their fields alone.

    Raises
    ------
    TypeError
        If a name in ``changes`` is not a field of ``obj`` (as
        :func:`dataclasses.replace`).
    """
    cls = type(obj)
    names = _checks(cls)
    for name in changes:
        if name not in names:
            raise TypeError(f"{cls.__name__} has no field {name!r}")
    new = object.__new__(cls)
    new.__dict__.update(obj.__dict__)
    new.__dict__.update(changes)
    return new


class _Validated:
    """Mixin: take every dimensional :func:`qfield` as a quantity and validate every field
    on construction; :meth:`si` and :meth:`replace_si` take SI numbers."""

    SECTION = ""

    def __post_init__(self):
        self.__dict__.update(_in_si(type(self), self.__dict__))
        self._check_fields(_checks(type(self)))
        self._check_relations()

    @classmethod
    def si(cls, **values):
        """The section from SI numbers, checked as the constructor checks its values.

        Parameters
        ----------
        **values : float or numpy.ndarray
            Each field in the SI unit of its kind (m, m^2, kg, N, s, rad; a float array
            for a sweep); a field left out takes its default.

        Raises
        ------
        ParameterError
            If a value is not allowed (naming the field, the value and what is allowed).
        TypeError
            If a field is unknown, or one without a default is left out.
        """
        new = _new_si(cls, values)
        new._check_fields(_checks(cls))
        new._check_relations()
        return new

    def _check_fields(self, names):
        """Check the fields ``names`` (:func:`check_value`) and store the checked values."""
        checks = _checks(type(self))
        for name in names:
            if checks[name] is not None and getattr(self, name) is not None:
                object.__setattr__(self, name, check_value(self.SECTION, name,
                                                           getattr(self, name), checks[name]))

    def _check_relations(self):
        """Cross-field checks; overridden where a section has them."""

    def replace(self, **changes):
        """Return a copy with ``changes`` applied, each dimensional one a quantity as to
        the constructor (:meth:`replace_si` takes SI numbers).

        Parameters
        ----------
        **changes : str, pint.Quantity, float or int
            New field values: text with its unit or a pint quantity for a dimensional
            field, a plain number for a dimensionless one.
        """
        return self.replace_si(**_in_si(type(self), changes))

    def replace_si(self, **changes):
        """Return a copy with ``changes`` applied, given as SI numbers.

        The changed fields are checked (:func:`check_value`), then the relations between
        fields; the others were checked when this instance was made.

        Parameters
        ----------
        **changes : float or numpy.ndarray
            New field values in the SI unit of their kind (a float array for a sweep).
        """
        new = copy_with(self, changes)
        new._check_fields(changes)
        new._check_relations()
        return new


@dataclass(frozen=True, eq=False)
class SystemParameters(_Validated):
    """Mass and geometry of the capsule-parachute system (paper Sec. III.A, Table 2).

    Each dimensional value is a quantity (``riser_length="53 ft"``) or, through
    :meth:`~_Validated.si`, an SI number; the attributes are SI: m, m^2, N, kg, m/s^2.
    """

    SECTION = "system"

    parachute_count: int = qfield("dimensionless", "count", "N_p",
                                  "number of parachutes in the cluster (the paper: 2)")
    reference_area: float = qfield("area", "positive", "S_ref",
                                   "reference area of one parachute [m^2]")
    riser_length: float = qfield("length", "positive", "L",
                                 "distance from P_C to P_L [m]")
    capsule_weight: float = qfield("force", "positive", "W_L", "capsule weight [N]")
    parachute_dry_weight: float = qfield("force", "nonnegative", "W_C",
                                         "dry weight of all parachutes together [N]")
    parachute_mass: float = qfield("mass", "positive", "m_C",
                                   "mass of all parachutes, dry plus entrapped air [kg]")
    gravity: float = qfield("acceleration", "positive", "g",
                            "gravitational acceleration [m/s^2]")

    def _check_relations(self):
        # m_C includes the dry mass W_C/g: the entrapped-air mass cannot be negative.
        air = self.parachute_mass * self.gravity - self.parachute_dry_weight
        if (air < 0).any() if isinstance(air, np.ndarray) else air < 0:  # a sweep, or a float
            raise ParameterError(
                self.SECTION, "parachute_mass", self.parachute_mass,
                "at least the dry mass parachute_dry_weight/gravity (entrapped air >= 0)")


@dataclass(frozen=True, eq=False)
class AeroParameters(_Validated):
    """Parachute aerodynamics about trim (paper Sec. III.E, Eqs. 17-19, 25).

    Coefficients are those of one parachute, plain numbers; the slope, damping and trim
    are quantities (``normal_force_slope="0.85 1/rad"``, ``trim_angle="10 deg"``) or,
    through :meth:`~_Validated.si`, SI numbers; the attributes are in rad, 1/rad and s/rad.

    The damping is given one of two ways: ``damping_total``, the paper's dimensional
    ``(C_N_alpha_dot)_tot`` (Eq. 25; the presets), or ``unsteady_derivative_nd``, the
    canopy's unsteady derivative made nondimensional by ``D_0 / (2 V_inf)``
    (:func:`chutedyn.core.aerodynamics.unsteady_derivative_from_nondimensional`), which
    stays a property of the canopy when speed, density, size or canopy count change. With
    ``unsteady_derivative_nd`` set, ``damping_total`` holds the total it implies for the
    scenario (:func:`resolve_unsteady_derivative`, applied where a scenario is read or its
    values changed), so that every model reads one number.
    """

    SECTION = "aero"

    axial_force_coefficient: float = qfield("dimensionless", "positive", "C_A",
                                            "axial force coefficient of one parachute")
    normal_force_slope: float = qfield("per_angle", "finite", "C_N_alpha",
                                       "normal force slope at trim [1/rad]")
    damping_total: float = qfield("time_per_angle", "finite", "(C_N_alpha_dot)_tot",
                                  "total aerodynamic damping, Eq. 25 [s/rad]")
    trim_angle: float = qfield("angle", "trim", "alpha_0", "trim angle of attack [rad]")
    unsteady_derivative_nd: float | None = qfield(
        "dimensionless", "finite", "(C_N_alpha_dot)_nd",
        "the canopy's unsteady normal-force derivative per D_0 / (2 V_inf); instead of "
        "damping_total (optional)", default=None)

    def _check_fields(self, names):
        # unsteady_derivative_nd is optional: None leaves it out (damping_total is given)
        super()._check_fields([n for n in names if not (
            n == "unsteady_derivative_nd" and self.unsteady_derivative_nd is None)])


@dataclass(frozen=True, eq=False)
class FlightParameters(_Validated):
    """Flight condition of the simulations (paper Sec. IV.B); optional section [flight].

    The air density of a constant-density run follows from equilibrium,
    ``rho = 2 q_inf / V_inf^2`` with ``q_inf`` from ``W_tot = n_p q_inf S_ref C_A``.
    The airspeed is a quantity (``"33.67 ft/s"``) or, through :meth:`~_Validated.si`, an SI
    number; the attribute is in m/s.
    """

    SECTION = "flight"

    airspeed: float = qfield("velocity", "positive", "V_inf",
                             "speed of the pivot point Q in steady descent, Eq. 20 [m/s]")


@dataclass(frozen=True, eq=False)
class Scenario:
    """A complete scenario: the sections of one TOML file.

    Attributes
    ----------
    system : SystemParameters
    aero : AeroParameters
    flight : FlightParameters or None
        Optional [flight] section (needed by the simulations).
    riser, cluster, capsule : RiserParameters, ClusterParameters, CapsuleParameters or None
        Optional sections of the multibody model (:mod:`chutedyn.simulation.multibody`).
    apparent_mass : ApparentMassParameters or None
        Optional [apparent_mass] section: the canopies' added-mass coefficients, used when
        a simulation turns the model on (``ModelOptions(apparent_mass=True)``).
    deployment : DeploymentParameters or None
        Optional [deployment] section: the canopies' reefed stages and inflation, flown by
        the multibody model (docs/deployment.md).
    environment : EnvironmentParameters or None
        Optional [environment] section: density model and wind of the multibody model.
    name : str
        A label (the preset letter or the file name).
    """

    system: SystemParameters
    aero: AeroParameters
    flight: FlightParameters | None = None
    name: str = ""
    riser: RiserParameters | None = None
    cluster: ClusterParameters | None = None
    capsule: CapsuleParameters | None = None
    environment: EnvironmentParameters | None = None
    apparent_mass: ApparentMassParameters | None = None
    deployment: DeploymentParameters | None = None

    def replace(self, **changes):
        """Return a copy with whole sections (or the name) replaced."""
        return copy_with(self, changes)


#: The scenario sections, in file order: TOML section name -> dataclass.
SECTIONS: dict[str, type] = {
    "system": SystemParameters,
    "aero": AeroParameters,
    "flight": FlightParameters,
}

#: Sections a file may leave out (the scenario then has ``None`` there).
OPTIONAL_SECTIONS = frozenset({"flight"})


@dataclass(frozen=True, eq=False)
class RiserParameters(_Validated):
    """Riser lines of the multibody model; optional section [riser].

    Each riser is a massless, tension-only spring-damper from the capsule's attachment
    point to one canopy, ``T = max(0, k (l - l0) + c dl/dt)``; ``l0`` is derived so that
    the loaded length in steady descent is ``riser_length / cos(flyout_angle)``.
    The values are quantities (``stiffness="5000 lbf/ft"``) or, through
    :meth:`~_Validated.si`, SI numbers; the attributes are in N/m and N s/m.
    """

    SECTION = "riser"

    stiffness: float = qfield("stiffness", "positive", "k", "axial stiffness of one riser [N/m]")
    damping: float = qfield("damping", "nonnegative", "c", "axial damping of one riser [N s/m]")


@dataclass(frozen=True, eq=False)
class ClusterParameters(_Validated):
    """Flyout and canopy-canopy contact of the multibody model; optional section [cluster].

    The canopies push each other apart by a contact repulsion that never pulls and
    vanishes beyond a range of 1.5 inflated diameters
    (:mod:`chutedyn.core.cluster_contact`); ``flyout_angle`` sets its strength so that the
    symmetric steady descent at that flyout is the equilibrium of the repulsion with each
    canopy's own normal force and dry weight (docs/multibody.md, "Contact and flyout").
    ``proximity_stiffness`` (the former spring) is optional and unused: a file that
    gives it still reads, and the multibody model warns.
    ``clocking_angle`` turns the canopies about the cluster axis relative to the pendulum
    plane n1-n3 (:func:`chutedyn.simulation.multibody.model.canopy_azimuths`): 0 is Fig. 2b's layout
    (two canopies side by side across the plane), 90 deg puts two canopies in it.
    The values are quantities (``flyout_angle="15 deg"``) or, through
    :meth:`~_Validated.si`, SI numbers; the attributes are in rad, N/m and m.
    """

    SECTION = "cluster"

    flyout_angle: float = qfield("angle", "trim", "psi",
                                 "angle of each riser from the cluster axis, steady descent [rad]")
    clocking_angle: float = qfield("angle", "finite", "phi_c",
                                   "turn of the cluster about its axis from the reference "
                                   "layout, from n1 towards n2 (optional, default 0) [rad]",
                                   default="0 deg", si_default=0.0)
    proximity_stiffness: float | None = qfield(
        "stiffness", "nonnegative", "k_p",
        "deprecated: read and ignored with a warning (the canopies are held apart by "
        "their contact) [N/m]",
        default=None)
    contact_range: float | None = qfield(
        "length", "positive", "R_c",
        "range of the canopy-canopy repulsion (optional; left out, 1.05 D_0, an "
        "assumption: chutedyn.core.cluster_contact.contact_range) [m]", default=None)


@dataclass(frozen=True, eq=False)
class CapsuleParameters(_Validated):
    """Rigid-body capsule of the multibody model; optional section [capsule].

    Body axes x, y, z coincide with n1, n2, n3 at zero attitude (z down). The inertia
    tensor is about the mass centre, in body axes.

    Capsule aerodynamics (:mod:`chutedyn.core.capsule_aero`; none in the paper, Sec.
    III.A): ``drag_area`` is the capsule's drag area heat shield first, ``C_D S``. The
    particle capsule (the dumbbell's P_L, the multibody particle) feels the drag
    ``-(1/2) rho |u| C_D S u``; the rigid capsule the axial and normal force and pitching
    moment of the shipped table (:func:`chutedyn.model.aero_tables.capsule_table`) against its
    angle of attack, scaled to the same drag heat shield first, at the moment reference
    point ``moment_reference_x/y/z`` (body axes, from the mass centre). 0 turns the
    capsule's aerodynamics off (the paper's presets). The values are quantities
    (``inertia_xx="5000 slug*ft^2"``, ``attachment_z="-3 ft"``) or, through
    :meth:`~_Validated.si`, SI numbers; the attributes are in kg m^2, m and m^2.
    """

    SECTION = "capsule"

    inertia_xx: float = qfield("inertia", "positive", "I_xx", "moment of inertia about x [kg m^2]")
    inertia_yy: float = qfield("inertia", "positive", "I_yy", "moment of inertia about y [kg m^2]")
    inertia_zz: float = qfield("inertia", "positive", "I_zz", "moment of inertia about z [kg m^2]")
    inertia_xy: float = qfield("inertia", "finite", "I_xy", "product of inertia xy [kg m^2]")
    inertia_xz: float = qfield("inertia", "finite", "I_xz", "product of inertia xz [kg m^2]")
    inertia_yz: float = qfield("inertia", "finite", "I_yz", "product of inertia yz [kg m^2]")
    attachment_x: float = qfield("length", "finite", "r_x",
                                 "riser attachment point from the mass centre, x [m]")
    attachment_y: float = qfield("length", "finite", "r_y",
                                 "riser attachment point from the mass centre, y [m]")
    attachment_z: float = qfield("length", "finite", "r_z",
                                 "riser attachment point from the mass centre, z (down) [m]")
    drag_area: float = qfield("area", "nonnegative", "C_D S",
                              "capsule drag area heat shield first; 0: no capsule "
                              "aerodynamics [m^2]")
    moment_reference_x: float = qfield("length", "finite", "r_m,x",
                                       "rigid capsule's aerodynamic moment reference point "
                                       "from the mass centre, x (optional, default 0) [m]",
                                       default="0 m", si_default=0.0)
    moment_reference_y: float = qfield("length", "finite", "r_m,y",
                                       "moment reference point, y (optional, default 0) [m]",
                                       default="0 m", si_default=0.0)
    moment_reference_z: float = qfield("length", "finite", "r_m,z",
                                       "moment reference point, z (down; optional, default "
                                       "0) [m]", default="0 m", si_default=0.0)

    @property
    def inertia(self) -> np.ndarray:
        """The inertia tensor [kg m^2], 3 x 3, body axes (products with a minus sign)."""
        return np.array([[self.inertia_xx, -self.inertia_xy, -self.inertia_xz],
                         [-self.inertia_xy, self.inertia_yy, -self.inertia_yz],
                         [-self.inertia_xz, -self.inertia_yz, self.inertia_zz]])

    @property
    def attachment(self) -> np.ndarray:
        """Attachment point from the mass centre in body axes [m]."""
        return np.array([self.attachment_x, self.attachment_y, self.attachment_z])

    @property
    def moment_reference(self) -> np.ndarray:
        """Aerodynamic moment reference point from the mass centre in body axes [m]."""
        return np.array([self.moment_reference_x, self.moment_reference_y,
                         self.moment_reference_z])

    def _check_relations(self):
        if np.ndim(self.inertia_xx) == 0:
            eig = np.linalg.eigvalsh(self.inertia)
            if eig[0] <= 0 or 2 * eig.max() > eig.sum() * (1 + 1e-12):
                raise ParameterError(self.SECTION, "inertia_xx", self.inertia_xx,
                                     "part of a physical inertia tensor (positive principal "
                                     "moments, each at most the sum of the other two)")


@dataclass(frozen=True, eq=False)
class ApparentMassParameters(_Validated):
    """Apparent (added) mass of the canopies; optional section [apparent_mass].

    Each canopy drags along outside air when it accelerates relative to the air: the mass
    ``k rho V_enc`` along its axis (``k = axial_coefficient``) and across it
    (``normal_coefficient``), on the volume of the air it encloses, ``V_enc = (m_C -
    W_C / g) / rho_ref`` (:func:`chutedyn.core.dynamics.enclosed_volume`), at the local
    density. Used only where a simulation turns it on (``ModelOptions(apparent_mass=True)``,
    ``--apparent-mass``); docs/apparent-mass.md gives the model and its reference values.
    """

    SECTION = "apparent_mass"

    axial_coefficient: float = qfield("dimensionless", "nonnegative", "k_a",
                                      "added-mass coefficient along the canopy axis, on the "
                                      "enclosed-air volume")
    normal_coefficient: float = qfield("dimensionless", "nonnegative", "k_n",
                                       "added-mass coefficient across the canopy axis, on "
                                       "the enclosed-air volume")


SECTIONS.update({"riser": RiserParameters, "cluster": ClusterParameters,
                 "capsule": CapsuleParameters, "apparent_mass": ApparentMassParameters})
OPTIONAL_SECTIONS = OPTIONAL_SECTIONS | {"riser", "cluster", "capsule", "apparent_mass"}


def wind_components(speed, wind_from):
    """Wind velocity ``(w1, w2)`` along n1 (west) and n2 (north) [m/s].

    ``speed`` [m/s] and ``wind_from`` [rad], the meteorological direction the wind blows
    *from*, clockwise from north: 0 a north wind (blowing south), pi/2 an east wind.
    The axes are CAPDYN's and FAST's, n1 west, n2 north, n3 down (paper Sec. IV.B).
    """
    speed, wind_from = np.asarray(speed, dtype=float), np.asarray(wind_from, dtype=float)
    return speed * np.sin(wind_from), -speed * np.cos(wind_from)


#: What each dimensional value of :class:`EnvironmentParameters` is: its kind and an example.
_ENVIRONMENT = {"wind_speed": ("velocity", "20 kn"), "wind_from": ("angle", "270 deg")}

#: The kinds of the columns of :attr:`EnvironmentParameters.wind_profile`.
_PROFILE = (("altitude", "length", "ft"), ("speed", "velocity", "kn"), ("from", "angle", "deg"))

#: The kinds of the columns of :attr:`EnvironmentParameters.density_profile`.
_DENSITY_PROFILE = (("altitude", "length", "ft"), ("density", "density", "kg/m^3"))


def _environment_in_si(changes: dict) -> dict:
    """``changes`` of :class:`EnvironmentParameters` with the wind, given as quantities,
    in SI (:func:`chutedyn.base.units.checked_quantity`; a bare number is refused)."""
    from chutedyn.base.units import checked_quantity

    out = dict(changes)
    for key, (kind, example) in _ENVIRONMENT.items():
        if changes.get(key) is not None:
            out[key] = checked_quantity(
                changes[key], kind, f"EnvironmentParameters.{key}",
                forms=f"text such as {example!r} or a pint quantity (EnvironmentParameters.si "
                      "takes SI numbers)")
    for key, spec in (("wind_profile", _PROFILE), ("density_profile", _DENSITY_PROFILE)):
        profile = changes.get(key)
        if profile is None:
            continue
        if not isinstance(profile, tuple | list) or len(profile) != len(spec):
            raise ParameterError("environment", key, profile,
                                 f"{len(spec)} columns ({', '.join(c[0] for c in spec)}), each "
                                 "a pint quantity or a sequence of quantities")
        out[key] = tuple(_profile_column(col, key, k, *c) for k, (col, c) in enumerate(zip(
            profile, spec, strict=True)))
    return out


def _profile_column(column, key: str, k: int, name: str, kind: str, unit: str):
    """The SI values of column ``k`` (``name``, of ``kind``) of the profile ``key`` given
    as a pint quantity or a sequence of quantities (text or pint)."""
    from chutedyn.base.units import checked_quantity

    where = f"EnvironmentParameters.{key}[{k}] ({name})"
    forms = (f"a pint quantity or a sequence of quantities such as '1 {unit}' "
             "(EnvironmentParameters.si takes SI numbers)")
    if isinstance(column, tuple | list):
        return [checked_quantity(c, kind, f"{where}[{i}]", forms=forms)
                for i, c in enumerate(column)]
    return checked_quantity(column, kind, where, forms=forms)


@dataclass(frozen=True, eq=False)
class EnvironmentParameters:
    """Air of the multibody model; optional section [environment] (docs/multibody.md).

    Every field may be left out (``None``): the model then uses constant density and
    calm air. The wind is either constant (``wind_speed`` with ``wind_from``) or a
    profile against altitude, linearly interpolated in its n1, n2 components between
    rows and held beyond the first and last. The wind is given as quantities (text with
    its unit or pint; a bare number is refused) or, through :meth:`si`, as SI numbers;
    the attributes are SI: m, m/s, rad.

    Attributes
    ----------
    density : {"constant", "us1976"} or None
        Constant ``rho = 2 q_inf / V_inf^2`` (Sec. IV.B) or the US Standard Atmosphere 1976.
    wind_speed, wind_from : float or None
        Constant wind speed [m/s] and the direction it blows from, clockwise from north
        [rad] (:func:`wind_components`); given as ``"20 kn"``, ``"270 deg"``.
    wind_profile : (altitude, speed, from) arrays or None
        Rows of altitude above the ground point O [m] (increasing), speed [m/s] and
        direction blown from [rad]; given as three pint quantities (or sequences of
        quantities), one per column.
    density_profile : (altitude, density) arrays or None
        Rows of altitude above O [m] (increasing) and air density [kg/m^3] (> 0), linearly
        interpolated (a sounding's ``rho = p / (R T)``,
        :class:`~chutedyn.model.soundings.Sounding`), in place of ``density``.
    """

    SECTION = "environment"

    density: str | None = None
    wind_speed: float | None = None
    wind_from: float | None = None
    wind_profile: tuple | None = None
    density_profile: tuple | None = None

    def __post_init__(self):
        self.__dict__.update(_environment_in_si(self.__dict__))
        self._check()

    @classmethod
    def si(cls, density: str | None = None, wind_speed: float | None = None,
           wind_from: float | None = None, wind_profile=None,
           density_profile=None) -> EnvironmentParameters:
        """The section from SI numbers, checked as the constructor checks its values.

        Parameters
        ----------
        density : {"constant", "us1976"} or None
            The density model.
        wind_speed : float or None
            Constant wind speed [m/s].
        wind_from : float or None
            Direction the constant wind blows from, clockwise from north [rad].
        wind_profile : (altitude, speed, from) sequences or None
            Altitudes [m] (increasing), speeds [m/s] and directions blown from [rad].
        density_profile : (altitude, density) sequences or None
            Altitudes [m] (increasing) and densities [kg/m^3].
        """
        new = object.__new__(cls)
        new.__dict__.update(density=density, wind_speed=wind_speed, wind_from=wind_from,
                            wind_profile=wind_profile, density_profile=density_profile)
        new._check()
        return new

    def _check(self) -> None:
        """Check the fields (SI) and store the checked values."""
        sec = self.SECTION
        if self.density is not None and self.density not in DENSITY_MODELS:
            raise ParameterError(sec, "density", self.density,
                                 f"one of {', '.join(map(repr, DENSITY_MODELS))}")
        constant = (self.wind_speed, self.wind_from)
        if (constant[0] is None) != (constant[1] is None):
            key = "wind_from" if constant[1] is None else "wind_speed"
            raise ParameterError(sec, key, None, "given with "
                                 f"{'wind_speed' if key == 'wind_from' else 'wind_from'} "
                                 "(a constant wind is a speed and a direction)")
        if constant[0] is not None:
            if self.wind_profile is not None:
                raise ParameterError(sec, "wind_profile", "...", "left out when wind_speed "
                                     "and wind_from give a constant wind")
            object.__setattr__(self, "wind_speed",
                               check_value(sec, "wind_speed", self.wind_speed, "nonnegative"))
            object.__setattr__(self, "wind_from",
                               check_value(sec, "wind_from", self.wind_from, "finite"))
        if self.wind_profile is not None:
            object.__setattr__(self, "wind_profile", self._checked_profile(self.wind_profile))
        if self.density_profile is not None:
            if self.density is not None:
                raise ParameterError(sec, "density", self.density, "left out when "
                                     "density_profile gives the density")
            object.__setattr__(self, "density_profile",
                               self._checked_density(self.density_profile))

    @classmethod
    def _checked_density(cls, profile):
        allowed = ("rows of altitude and density: at least two, altitudes increasing, "
                   "densities > 0, all finite")
        try:
            h, rho = (np.array(a, dtype=float) for a in profile)
        except (TypeError, ValueError):
            raise ParameterError(cls.SECTION, "density_profile", profile, allowed) from None
        ok = h.ndim == 1 and h.size >= 2 and rho.shape == h.shape
        if not (ok and np.all(np.isfinite(h)) and np.all(np.isfinite(rho))
                and np.all(np.diff(h) > 0) and np.all(rho > 0)):
            raise ParameterError(cls.SECTION, "density_profile", profile, allowed)
        h.setflags(write=False)
        rho.setflags(write=False)
        return h, rho

    @property
    def air_density(self):
        """The density as :func:`chutedyn.core.atmosphere.make_environment` takes it: the
        table ``(h, rho)`` of ``density_profile``, else the ``density`` model (or None)."""
        return self.density_profile if self.density_profile is not None else self.density

    @classmethod
    def _checked_profile(cls, profile):
        allowed = ("rows of altitude, speed and direction: at least two, altitudes "
                   "increasing, speeds >= 0, all finite")
        try:
            h, speed, wind_from = (np.array(a, dtype=float) for a in profile)
        except (TypeError, ValueError):
            raise ParameterError(cls.SECTION, "wind_profile", profile, allowed) from None
        ok = (h.ndim == 1 and h.size >= 2 and speed.shape == h.shape
              and wind_from.shape == h.shape)
        ok = ok and bool(np.all(np.isfinite(h)) and np.all(np.isfinite(speed))
                         and np.all(np.isfinite(wind_from)))
        if not (ok and np.all(np.diff(h) > 0) and np.all(speed >= 0)):
            raise ParameterError(cls.SECTION, "wind_profile", profile, allowed)
        for a in (h, speed, wind_from):
            a.setflags(write=False)
        return h, speed, wind_from

    @property
    def wind(self):
        """The wind as :func:`chutedyn.core.atmosphere.make_environment` takes it.

        ``None`` (calm), ``(w1, w2, 0)`` [m/s], or ``(h, w)`` with ``w`` of shape
        ``(len(h), 3)``.
        """
        if self.wind_speed is not None:
            w1, w2 = wind_components(self.wind_speed, self.wind_from)
            return (float(w1), float(w2), 0.0)
        if self.wind_profile is not None:
            h, speed, wind_from = self.wind_profile
            w1, w2 = wind_components(speed, wind_from)
            return h, np.column_stack([w1, w2, np.zeros_like(h)])
        return None

    def replace(self, **changes):
        """Return a copy with ``changes`` applied, the wind as quantities as to the
        constructor (validated again).

        Parameters
        ----------
        **changes : str, pint.Quantity or None
            New field values.
        """
        return self.replace_si(**_environment_in_si(changes))

    def replace_si(self, **changes):
        """Return a copy with ``changes`` applied, the wind in SI numbers (validated again).

        Parameters
        ----------
        **changes : str, float, tuple or None
            New field values: the density model, ``wind_speed`` [m/s], ``wind_from``
            [rad], ``wind_profile`` (altitudes [m], speeds [m/s], directions [rad]),
            ``density_profile`` (altitudes [m], densities [kg/m^3]).
        """
        new = copy_with(self, changes)
        new._check()
        return new


#: Bounds of the plausibility warnings (:func:`check_plausibility`), SI.
PLAUSIBLE = {
    "normal_force_slope": 5.0,           # |C_N_alpha| [1/rad]: above, a 1/deg value?
    "trim_angle": math.radians(30.0),    # alpha_0 [rad]
    "density_margin": 1e-3,              # rho_ref may exceed sea level by this fraction
}


def check_plausibility(scenario: Scenario, written: dict | None = None,
                       warn: bool = True) -> list[str]:
    """Warn of values that are allowed but probably not meant (:class:`ChutedynWarning`).

    The checks, each on one key of a validated scenario:

    - ``flight.airspeed``: the reference density it implies, ``rho = 2 q_inf / V_inf^2``
      with ``W_tot = n_p q_inf S_ref C_A``, denser than the sea-level standard
      1.225 kg/m^3 (by more than 0.1 %): an airspeed too low for the weight?
    - ``aero.normal_force_slope``: ``|C_N_alpha|`` above 5 1/rad: a slope per degree
      written per radian?
    - ``system.riser_length``: shorter than the canopy's nominal diameter
      ``D_0 = sqrt(4 S_ref / pi)``;
    - ``aero.trim_angle``: above 30 deg.

    Parameters
    ----------
    scenario : Scenario
        A validated scenario (one parameter set; array fields of a sweep are not checked).
    written : dict, optional
        The scenario's document as read (``{"system": {"riser_length": "50 ft"}, ...}``),
        so that each message quotes the value as written; else the SI value is quoted.
    warn : bool
        Issue each message as a :class:`~chutedyn.base.errors.ChutedynWarning` (Python's
        :mod:`warnings`), besides returning it.

    Returns
    -------
    list of str
        One message per suspicious value, naming the key, its value and why.
    """
    value = functools.partial(_quoted, written if isinstance(written, dict) else {})
    out = [message for check in _PLAUSIBILITY if (message := check(scenario, value)) is not None]
    if warn:
        for message in out:
            warnings.warn(message, ChutedynWarning, stacklevel=2)
    return out


def _scalar(x) -> bool:
    return x is not None and np.ndim(x) == 0


def _quoted(written: dict, section: str, key: str, si, kind: str) -> str:
    """``section.key = value`` as written in the document ``written`` (with its SI value
    where that reads otherwise), else as the SI value."""
    from chutedyn.base.units import format_si

    table = written.get(section)
    raw = table.get(key) if isinstance(table, dict) else None
    text = format_si(si, kind, "si", digits=4)
    if raw is None:
        return f"{section}.{key} = {text}"
    return f"{section}.{key} = {raw!r}" + ("" if str(raw) == text else f" ({text})")


def _dense_air(scenario: Scenario, value) -> str | None:
    """``flight.airspeed`` implies a reference density above sea level's."""
    from chutedyn.core.aerodynamics import equilibrium_dynamic_pressure, flight_density
    from chutedyn.core.atmosphere import SEA_LEVEL_DENSITY

    sysp, aero, flight = scenario.system, scenario.aero, scenario.flight
    if flight is None or not all(_scalar(x) for x in (
            flight.airspeed, sysp.capsule_weight, sysp.parachute_dry_weight,
            sysp.reference_area, aero.axial_force_coefficient, sysp.parachute_count)):
        return None
    q_inf = equilibrium_dynamic_pressure(sysp.capsule_weight + sysp.parachute_dry_weight,
                                         sysp.reference_area, aero.axial_force_coefficient,
                                         sysp.parachute_count)
    rho = float(flight_density(q_inf, flight.airspeed))
    if rho <= SEA_LEVEL_DENSITY * (1 + PLAUSIBLE["density_margin"]):
        return None
    return (f"{value('flight', 'airspeed', flight.airspeed, 'velocity')} implies an "
            f"air density of {rho:.4g} kg/m^3 (rho = 2 q_inf / V_inf^2, W_tot = n_p "
            f"q_inf S_ref C_A), denser than sea level ({SEA_LEVEL_DENSITY} kg/m^3): "
            "is the airspeed too low for the weights, reference_area and "
            "axial_force_coefficient?")


def _slope_per_degree(scenario: Scenario, value) -> str | None:
    """``|C_N_alpha|`` above :data:`PLAUSIBLE`'s bound."""
    slope = scenario.aero.normal_force_slope
    if not (_scalar(slope) and abs(slope) > PLAUSIBLE["normal_force_slope"]):
        return None
    return (f"{value('aero', 'normal_force_slope', slope, 'per_angle')} is above "
            f"{PLAUSIBLE['normal_force_slope']:g} 1/rad in size: a slope per degree "
            "written per radian? (0.1 1/deg is 5.7 1/rad)")


def _short_risers(scenario: Scenario, value) -> str | None:
    """Risers shorter than the canopy's nominal diameter."""
    from chutedyn.base.units import format_si
    from chutedyn.core.aerodynamics import nominal_diameter

    sysp = scenario.system
    if not (_scalar(sysp.riser_length) and _scalar(sysp.reference_area)):
        return None
    d0 = float(nominal_diameter(sysp.reference_area))
    if sysp.riser_length >= d0:
        return None
    return (f"{value('system', 'riser_length', sysp.riser_length, 'length')} is "
            f"shorter than the canopy's nominal diameter D0 = sqrt(4 S_ref / pi) = "
            f"{format_si(d0, 'length', 'si', digits=4)} (from "
            f"{value('system', 'reference_area', sysp.reference_area, 'area')}): "
            "risers are normally longer than the canopy is wide")


def _steep_trim(scenario: Scenario, value) -> str | None:
    """A trim angle above :data:`PLAUSIBLE`'s bound."""
    trim = scenario.aero.trim_angle
    if not (_scalar(trim) and trim > PLAUSIBLE["trim_angle"]):
        return None
    return (f"{value('aero', 'trim_angle', trim, 'angle')} is above "
            f"{math.degrees(PLAUSIBLE['trim_angle']):g} deg: "
            "parachutes trim at much smaller angles of attack (the paper's: 10 deg); "
            "is it the angle of attack at trim, in the right unit?")


#: The checks of :func:`check_plausibility`, in the order of its messages: each takes the
#: scenario and the quoting of a value (:func:`_quoted`), and gives a message or None.
_PLAUSIBILITY = (_dense_air, _slope_per_degree, _short_risers, _steep_trim)


def resolve_unsteady_derivative(scenario: Scenario) -> Scenario:
    """``scenario`` with ``aero.damping_total`` the total that its
    ``aero.unsteady_derivative_nd`` implies (unchanged when that is ``None``).

    ``C_N_alpha_dot = (C_N_alpha_dot)_nd D_0 / (2 V_inf)``
    (:func:`chutedyn.core.aerodynamics.unsteady_derivative_from_nondimensional`) and, by
    Eq. 25, ``(C_N_alpha_dot)_tot = C_N_alpha_dot + C_N_alpha L_C / V_inf`` with
    ``L_C = L - L_L`` (Eq. 41). Every model then recovers the same ``C_N_alpha_dot`` from
    the total (:func:`chutedyn.core.aerodynamics.unsteady_derivative`). Arrays (a sweep)
    are resolved element-wise.

    Raises
    ------
    ParameterError
        If ``unsteady_derivative_nd`` is set and the scenario has no [flight] section
        (the reference time needs ``V_inf``).
    """
    aero = scenario.aero
    if aero.unsteady_derivative_nd is None:
        return scenario
    if scenario.flight is None:
        raise ParameterError("aero", "unsteady_derivative_nd", aero.unsteady_derivative_nd,
                             "given with a [flight] section (its airspeed V_inf sets the "
                             "reference time D_0 / (2 V_inf)), or left out for damping_total")
    from chutedyn.core import aerodynamics, pivot

    sysp, V = scenario.system, scenario.flight.airspeed
    w_tot = sysp.capsule_weight + sysp.parachute_dry_weight
    l_c = sysp.riser_length - pivot.pivot_distance(
        sysp.parachute_mass, sysp.gravity, sysp.parachute_dry_weight, w_tot,
        aero.axial_force_coefficient, aero.normal_force_slope, sysp.riser_length)
    unsteady = aerodynamics.unsteady_derivative_from_nondimensional(
        aero.unsteady_derivative_nd, sysp.reference_area, V)
    total = aerodynamics.total_damping(unsteady, aero.normal_force_slope, l_c, V)
    if isinstance(total, np.ndarray):
        total = np.array(total, dtype=float)
        total.setflags(write=False)
    else:
        total = float(total)
    return scenario.replace(aero=copy_with(aero, {"damping_total": total}))


@dataclass(frozen=True, eq=False, kw_only=True)
class DeploymentStage(_Validated):
    """One stage of a canopy's deployment: its drag area grows to ``drag_area`` of the
    full ``S C_D``, from the stage's start, over the fill time ``t_f = n D_0 / V``.

    ``V`` is the canopy's airspeed when the stage starts (Knacke, *Parachute Recovery
    Systems Design Manual*, NWC TP 6575, 1991: the fill constant ``n``, the distance the
    canopy travels while it fills in nominal diameters ``D_0``); the growth in between is
    ``(t / t_f)^j`` of the step from the drag area at the start (an assumed shape, with
    ``j`` the ``exponent``). The values are quantities (``trigger_time="2 s"``) or, through
    :meth:`~_Validated.si`, SI numbers.

    The stage has one trigger, one of ``trigger_time``, ``trigger_after`` and
    ``trigger_altitude`` (the others ``None``); each canopy's start of the stage is the
    trigger's time plus the canopy's delay, and never before the canopy's start of the
    stage before (docs/deployment.md, "Triggers").

    Attributes
    ----------
    drag_area : float
        Drag area at the end of the stage, a fraction of the full ``S C_D`` (0 to 1).
    trigger_time : float or None
        Start of the stage from line stretch [s].
    trigger_after : float or None
        Start of the stage after the same canopy's start of the stage before, its delay
        included [s] (not on the first stage).
    trigger_altitude : float or None
        The capsule's altitude above the ground at which the stage starts, where it first
        falls to it [m] (a baroswitch).
    fill_constant : float
        ``n`` [-] (0: the drag area steps at the start).
    exponent : float
        ``j`` of the growth ``(t / t_f)^j`` [-], at least 1; default 1, growth at a
        constant rate.
    delays : tuple of float or None
        The stage's start of each canopy after its trigger [s], one per canopy (a
        canopy that disreefs late), given as quantities; ``None``: all at once.
    """

    SECTION = "deployment"
    #: The fields that trigger a stage; a stage gives exactly one.
    TRIGGERS = ("trigger_time", "trigger_after", "trigger_altitude")

    drag_area: float = qfield("dimensionless", "positive", "(C_D S)_k / C_D S",
                              "drag area at the end of the stage, a fraction of the full")
    trigger_time: float | None = qfield("time", "nonnegative", "t_k",
                                        "start of the stage from line stretch (one trigger "
                                        "per stage) [s]", default=None)
    trigger_after: float | None = qfield("time", "positive", "dt_k",
                                         "start of the stage after the canopy's start of "
                                         "the stage before (one trigger per stage) [s]",
                                         default=None)
    trigger_altitude: float | None = qfield("length", "positive", "h_k",
                                            "the capsule's altitude above the ground where "
                                            "the stage starts (one trigger per stage) [m]",
                                            default=None)
    fill_constant: float = qfield("dimensionless", "nonnegative", "n",
                                  "fill constant: t_f = n D_0 / V at the stage's start")
    exponent: float = qfield("dimensionless", "positive", "j",
                             "exponent of the drag area's growth (t / t_f)^j, >= 1",
                             default=1.0)
    delays: tuple | None = None

    def __post_init__(self):
        if self.delays is not None:
            self.__dict__["delays"] = _delays_in_si(self.delays)
        super().__post_init__()

    def _check_relations(self):
        given = {name: getattr(self, name) for name in self.TRIGGERS
                 if getattr(self, name) is not None}
        if len(given) != 1:
            raise ParameterError(self.SECTION, "trigger", given,
                                 f"exactly one of {', '.join(self.TRIGGERS)} per stage")
        if self.exponent < 1.0:
            raise ParameterError(self.SECTION, "exponent", self.exponent,
                                 "a number >= 1 (a finite rate of growth at the start)")
        if self.drag_area > 1.0:
            raise ParameterError(self.SECTION, "drag_area", self.drag_area,
                                 "a fraction of the full drag area, in (0, 1]")
        if self.delays is not None:
            if not isinstance(self.delays, tuple | list) or not self.delays:
                raise ParameterError(self.SECTION, "delays", self.delays,
                                     "one time >= 0 per canopy, or left out")
            object.__setattr__(self, "delays", tuple(
                check_value(self.SECTION, f"delays[{i}]", d, "nonnegative")
                for i, d in enumerate(self.delays)))


def _stage_si(k: int, stage):
    """``stage`` itself, or the :class:`DeploymentStage` of its SI keyword arguments, its
    ParameterError naming the stage ``stages[k]``."""
    if isinstance(stage, DeploymentStage):
        return stage
    try:
        return DeploymentStage.si(**stage)
    except ParameterError as exc:
        raise ParameterError(exc.section, f"stages[{k}].{exc.key}", exc.value,
                             exc.allowed) from None


def _delays_in_si(delays):
    """The SI values [s] of a stage's per-canopy delays given as quantities."""
    from chutedyn.base.units import checked_quantity

    if not isinstance(delays, tuple | list):
        raise ParameterError("deployment", "delays", delays, "a list of times, one per canopy")
    return tuple(checked_quantity(d, "time", f"DeploymentStage.delays[{i}]",
                                  forms="text such as '0.5 s' or a pint quantity "
                                        "(DeploymentStage.si takes SI numbers)")
                 for i, d in enumerate(delays))


@dataclass(frozen=True, eq=False)
class DeploymentParameters:
    """The canopies' deployment from line stretch; optional section [deployment].

    Each canopy goes through the same ``stages`` (reefed stages, then full open), each
    from its trigger (plus the canopy's delay, if the stage gives one); the drag
    area (and so the axial and normal force) and the entrapped air grow as
    :class:`DeploymentStage` says. Flown by the multibody model from the start of a run
    (docs/deployment.md).

    Attributes
    ----------
    stages : tuple of DeploymentStage
        At least one; drag areas increasing, the last 1 (full); the starts from line
        stretch that the triggers give (:meth:`nominal_starts`) increasing, and the
        trigger altitudes decreasing; the first stage's trigger not ``trigger_after``.
    nominal_diameter : float or None
        ``D_0`` of the fill time [m]; ``None``: that of the reference area,
        ``sqrt(4 S / pi)``. Given as a quantity (``"18 ft"``).
    opened_stages : tuple of int or None
        How many of the stages each canopy goes through, one per canopy: fewer than all
        leaves it reefed, 0 never opens it (a failure). ``None``: every canopy opens.
    skipped_stages : tuple of tuple of int or None
        The stages each canopy skips, one tuple of stage numbers (1-based, increasing, of
        the stages before the last it reaches) per canopy: a canopy whose reefing fails
        fills at the skipped stage's start straight on to the drag area of the next stage
        it does not skip, and holds it through that stage (:meth:`skip_targets`,
        docs/deployment.md, "A skipped stage"). ``None``: no canopy skips a stage.
    first_stage : int
        The stage (1-based) at whose start a run from a stage begins (``start="stage"``
        of :func:`chutedyn.simulate`), from the steady descent reefed at the stage before;
        1 (the default): the stages from line stretch. The stages before it are flown
        before the run, and its time triggers and those after count from its start
        (docs/deployment.md, "Starting at a stage").
    """

    SECTION = "deployment"

    stages: tuple
    nominal_diameter: float | None = None
    opened_stages: tuple | None = None
    skipped_stages: tuple | None = None
    first_stage: int = 1

    def __post_init__(self):
        if self.nominal_diameter is not None:
            from chutedyn.base.units import checked_quantity

            self.__dict__["nominal_diameter"] = checked_quantity(
                self.nominal_diameter, "length", "DeploymentParameters.nominal_diameter",
                forms="text such as '18 ft' or a pint quantity (DeploymentParameters.si "
                      "takes SI numbers)")
        self._check()

    @classmethod
    def si(cls, stages, nominal_diameter: float | None = None,
           opened_stages=None, skipped_stages=None, first_stage: int = 1
           ) -> DeploymentParameters:
        """The section from SI numbers, checked as the constructor checks its values.

        Parameters
        ----------
        stages : sequence of DeploymentStage or of dict
            The stages, or the keyword arguments of :meth:`DeploymentStage.si` for each.
        nominal_diameter : float or None
            ``D_0`` [m].
        opened_stages : sequence of int or None
            Stages each canopy goes through.
        skipped_stages : sequence of sequence of int or None
            Stages each canopy skips (1-based).
        first_stage : int
            The stage (1-based) a run from a stage begins at.
        """
        new = object.__new__(cls)
        new.__dict__.update(stages=tuple(_stage_si(k, s) for k, s in enumerate(stages)),
                            nominal_diameter=nominal_diameter, opened_stages=opened_stages,
                            skipped_stages=skipped_stages, first_stage=first_stage)
        new._check()
        return new

    def _check(self) -> None:
        """Check the fields (SI) and store the checked values."""
        sec = self.SECTION
        stages = self.stages
        if (not isinstance(stages, tuple | list) or not stages
                or not all(isinstance(s, DeploymentStage) for s in stages)):
            raise ParameterError(sec, "stages", stages, "one or more DeploymentStage")
        object.__setattr__(self, "stages", tuple(stages))
        self._check_triggers()
        for k in range(1, len(stages)):
            if stages[k].drag_area <= stages[k - 1].drag_area:
                raise ParameterError(sec, f"stages[{k}].drag_area", stages[k].drag_area,
                                     "more than the drag area of the stage before")
        if stages[-1].drag_area != 1.0:
            raise ParameterError(sec, f"stages[{len(stages) - 1}].drag_area",
                                 stages[-1].drag_area, "1 (the last stage opens the canopy "
                                 "fully; opened_stages keeps a canopy reefed)")
        if self.nominal_diameter is not None:
            object.__setattr__(self, "nominal_diameter", check_value(
                sec, "nominal_diameter", self.nominal_diameter, "positive"))
        if self.opened_stages is not None:
            opened = self.opened_stages
            ok = (isinstance(opened, tuple | list) and len(opened) > 0
                  and all(not isinstance(m, bool) and isinstance(m, int | float)
                          and m == int(m) and 0 <= m <= len(stages) for m in opened))
            if not ok:
                raise ParameterError(sec, "opened_stages", opened,
                                     f"one whole number in 0 ... {len(stages)} per canopy")
            object.__setattr__(self, "opened_stages", tuple(int(m) for m in opened))
        if self.skipped_stages is not None:
            self._check_skipped()
        self._check_first_stage()

    def _check_first_stage(self) -> None:
        """Check and store :attr:`first_stage`: a stage number; after a stage that an
        altitude triggers, no time from line stretch; no canopy skipping the stage before
        it (the run starts from the steady descent reefed there)."""
        sec, first, k = self.SECTION, self.first_stage, len(self.stages)
        if isinstance(first, bool) or not (isinstance(first, int | float) and first == int(first)
                                           and 1 <= first <= k):
            raise ParameterError(sec, "first_stage", first, f"a stage number in 1 ... {k}")
        first = int(first)
        object.__setattr__(self, "first_stage", first)
        if first == 1:
            return
        if self.nominal_starts()[first - 1] is None:
            for j in range(first, k):
                if self.stages[j].trigger_time is not None:
                    raise ParameterError(
                        sec, f"stages[{j}].trigger_time", self.stages[j].trigger_time,
                        f"trigger_after or trigger_altitude in a run from stage {first} "
                        "(first_stage), whose start from line stretch waits on an altitude")
        for i, row in enumerate(self.skipped_stages or ()):
            if first - 1 in row:
                raise ParameterError(sec, f"skipped_stages[{i}]", list(row),
                                     f"without stage {first - 1} in a run from stage {first} "
                                     f"(first_stage), which starts reefed at stage "
                                     f"{first - 1}")

    def _check_triggers(self) -> None:
        """Refuse triggers that put a stage at or before the one before it whatever the
        flight: ``trigger_after`` on the first stage, a start from line stretch
        (:meth:`nominal_starts`) at or before an earlier stage's, a trigger altitude at or
        above an earlier stage's."""
        sec, stages = self.SECTION, self.stages
        if stages[0].trigger_after is not None:
            raise ParameterError(sec, "stages[0].trigger_after", stages[0].trigger_after,
                                 "left out of the first stage, which has no stage before it "
                                 "to count from (give trigger_time or trigger_altitude)")
        starts = self.nominal_starts()
        for k in range(1, len(stages)):
            known = [j for j in range(k) if starts[j] is not None]
            if starts[k] is not None and known and starts[k] <= starts[known[-1]]:
                raise ParameterError(sec, f"stages[{k}].trigger_time", starts[k],
                                     f"after the start of stage {known[-1] + 1} "
                                     f"({starts[known[-1]]:g} s from line stretch)")
            high = [j for j in range(k) if stages[j].trigger_altitude is not None]
            h = stages[k].trigger_altitude
            if h is not None and high and h >= stages[high[-1]].trigger_altitude:
                raise ParameterError(sec, f"stages[{k}].trigger_altitude", h,
                                     f"below the trigger altitude of stage {high[-1] + 1} "
                                     f"({stages[high[-1]].trigger_altitude:g} m)")

    def nominal_starts(self) -> list:
        """Each stage's start from line stretch without the canopies' delays [s], where the
        triggers alone give it (``trigger_time``, or ``trigger_after`` of a stage whose
        start they give); ``None`` where it waits on an altitude."""
        starts = []
        for k, stage in enumerate(self.stages):
            if stage.trigger_time is not None:
                starts.append(stage.trigger_time)
            elif stage.trigger_after is not None and starts[k - 1] is not None:
                starts.append(starts[k - 1] + stage.trigger_after)
            else:
                starts.append(None)
        return starts

    def _check_skipped(self) -> None:
        """Check and store :attr:`skipped_stages`: per canopy, increasing stage numbers
        before the last stage, and before the last the canopy reaches (``opened_stages``)."""
        sec, skipped, k = self.SECTION, self.skipped_stages, len(self.stages)
        ok = isinstance(skipped, tuple | list) and len(skipped) > 0 and all(
            isinstance(row, tuple | list)
            and all(not isinstance(s, bool) and isinstance(s, int | float) and s == int(s)
                    and 1 <= s < k for s in row)
            and all(b > a for a, b in zip(row, row[1:], strict=False)) for row in skipped)
        if not ok:
            raise ParameterError(sec, "skipped_stages", skipped,
                                 "one list per canopy of increasing stage numbers in 1 ... "
                                 f"{k - 1} (the full-open stage {k} cannot be skipped)")
        skipped = tuple(tuple(int(s) for s in row) for row in skipped)
        for i, (row, m) in enumerate(zip(skipped, self.opened_stages or (), strict=False)):
            if row and row[-1] >= m:
                allowed = f"1 ... {m - 1}" if m > 1 else "none"
                raise ParameterError(sec, f"skipped_stages[{i}]", list(row),
                                     f"stages before the last that canopy {i + 1} reaches "
                                     f"(opened_stages[{i}] = {m}): {allowed}")
        object.__setattr__(self, "skipped_stages", skipped)

    def skip_targets(self, i: int) -> dict:
        """The stages canopy ``i`` (0-based) skips, each (0-based) mapped to the stage
        (0-based) whose drag area it fills to: the next one the canopy does not skip.
        Empty where the canopy skips none."""
        skipped = () if self.skipped_stages is None else [s - 1 for s in self.skipped_stages[i]]
        targets = {}
        for s in reversed(skipped):
            targets[s] = targets.get(s + 1, s + 1)
        return targets

    def check_canopies(self, n: int) -> None:
        """Refuse per-canopy lists that do not have ``n`` entries (ParameterError)."""
        lists = [("opened_stages", self.opened_stages), ("skipped_stages", self.skipped_stages)]
        lists += [(f"stages[{k}].delays", s.delays) for k, s in enumerate(self.stages)]
        for key, values in lists:
            if values is not None and len(values) != n:
                raise ParameterError(self.SECTION, key, values,
                                     f"one entry per canopy ({n}, system.parachute_count)")
