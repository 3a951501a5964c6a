"""Coupled modal analysis of the nonlinear planar dumbbell about its gliding trim.

The paper's Eq. 29 governs theta alone: it decouples rotation from translation by
assuming that the pivot point Q moves at the constant velocity V_inf (Eqs. 20-24).
Here the whole nonlinear dumbbell (:func:`chutedyn.core.dumbbell_rhs.rhs`: Eqs. 13,
16-19, 22) is linearised about its steady trim (theta = 0, theta_dot = 0, B* moving at
V_inf relative to the air along gamma = -alpha_0; an equilibrium because rho is set from
``W_tot = n_p q_inf S_ref C_A``) by a central-difference Jacobian, and the eigenvalues,
eigenvectors and participation factors of that Jacobian are reported.

The positions x, z of B* drop out: at constant density the right-hand side does not
depend on them, so the Jacobian has two zero columns, two zero eigenvalues with
eigenvectors e_x and e_z (neutral position modes). The other four eigenvalues are
those of the 4 x 4 block of (v_x, v_z, theta, theta_dot); its modes are

- the *pendulum* mode, the mode in which theta and theta_dot take the largest part
  (participation factor; the rule of :func:`chutedyn.core.jacobian.dominant_mode`), whose
  ``b = -Re(lambda)`` and ``omega_d = |Im(lambda)|`` are set beside the paper's Eqs. 31,
  32 and 34;
- two translational modes, real for the presets: a *speed* (descent-rate) subsidence,
  in which the axial force A_x restores the speed along the riser, and a *flight-path*
  mode of the horizontal velocity, restored by the normal force through the angle of
  attack (neutral when C_N_alpha = 0).

:func:`pendulum_mode` is the same linearisation and the same rule for the limit-cycle
analysis (:mod:`chutedyn.stability.limitcycle`), whose trim's small swing it gives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import quantity_entry as _q
from chutedyn.base.results import readonly
from chutedyn.base.units import DEFAULT_UNITS, display_unit, from_si, pretty_unit, unit_label
from chutedyn.core import dumbbell_rhs
from chutedyn.core.dumbbell_rhs import DumbbellParams
from chutedyn.core.jacobian import (
    OscillatoryMode,
    dominant_mode,
    jacobian,
    oscillatory_mode,
    participation_factors,
)
from chutedyn.linear.analysis import LinearAnalysis, analyze
from chutedyn.model.options import PAPER_OPTIONS, ModelOptions
from chutedyn.model.params import Scenario
from chutedyn.simulation.dumbbell import STATE_NAMES, dumbbell_parameters

#: Kind of quantity of each state component (:data:`chutedyn.simulation.dumbbell.STATE_NAMES`).
STATE_KINDS = ("length", "length", "velocity", "velocity", "angle", "angular_rate")

#: Indices of the dynamic states (v_x, v_z, theta, theta_dot) in the full state.
DYNAMIC = (2, 3, 4, 5)

#: Index of theta in the full state.
THETA = 4

#: Indices of theta and theta_dot in the dynamic states: the states of the pendulum mode
#: (:func:`chutedyn.core.jacobian.dominant_mode`).
SWING = (2, 3)


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode of the linearised dumbbell.

    Attributes
    ----------
    name : str
        ``"pendulum"``, ``"speed"``, ``"flight path"``, ``"position x"`` or ``"position z"``.
    eigenvalue : complex
        [1/s]; one of a complex-conjugate pair is listed with its ``Im >= 0`` member.
    eigenvector : ndarray of complex, shape (6,)
        Components along :data:`~chutedyn.simulation.dumbbell.STATE_NAMES`, SI, scaled so that the
        component of the state :attr:`reference` is 1. The position components
        of the dynamic modes are the velocity components divided by the eigenvalue (0 for
        a zero eigenvalue: a neutral velocity mode is then part of a Jordan chain).
    participation : ndarray, shape (6,)
        Participation factor of each state (sums to 1).
    reference : int
        Index of the state whose eigenvector component is 1: theta for the pendulum,
        the state with the largest participation for the other modes.
    """

    name: str
    eigenvalue: complex
    eigenvector: np.ndarray
    participation: np.ndarray
    reference: int

    @property
    def b(self) -> float:
        """Decay rate ``-Re(lambda)`` [1/s] (negative: growth)."""
        return -self.eigenvalue.real

    @property
    def omega_d(self) -> float:
        """Damped frequency ``|Im(lambda)|`` [rad/s] (0 for a real mode)."""
        return abs(self.eigenvalue.imag)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """``{"name", "eigenvalue", "b", "omega_d", "participation", "eigenvector"}``.

        Eigenvector components are per unit of the reference state, in ``units``.
        """
        ref = self.reference
        ref_unit = display_unit(STATE_KINDS[ref], units)
        vector = {}
        for name, kind, c in zip(STATE_NAMES, STATE_KINDS, self.eigenvector, strict=True):
            factor = float(from_si(1.0, kind, units) / from_si(1.0, STATE_KINDS[ref], units))
            unit = display_unit(kind, units)
            vector[name] = {"real": c.real * factor, "imag": c.imag * factor,
                            "unit": _ratio_unit(unit, ref_unit)}
        return {"name": self.name, "eigenvalue": _complex(self.eigenvalue),
                "b": _q(self.b, "rate", units), "omega_d": _q(self.omega_d, "frequency", units),
                "participation": dict(zip(STATE_NAMES, map(float, self.participation),
                                          strict=True)),
                "reference_state": STATE_NAMES[ref], "eigenvector": vector}

    def row(self, units: str = DEFAULT_UNITS) -> dict:
        """The mode as one table row: ``mode``, the eigenvalue's ``real`` and ``imag``
        parts, ``b``, ``omega_d``, ``period`` (``2 pi / omega_d``) and the participation of
        each state, each column named with its unit in ``units``."""
        period = 2 * math.pi / self.omega_d if self.omega_d > 0 else math.inf
        row = {"mode": self.name, "real [1/s]": self.eigenvalue.real,
               "imag [1/s]": self.eigenvalue.imag}
        for name, value, kind in (("b", self.b, "rate"), ("omega_d", self.omega_d, "frequency"),
                                  ("period", period, "time")):
            row[f"{name} [{unit_label(kind, units)}]"] = _q(value, kind, units)["value"]
        row.update({f"participation {name} [-]": float(p)
                    for name, p in zip(STATE_NAMES, self.participation, strict=True)})
        row["reference_state"] = STATE_NAMES[self.reference]
        return row

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` of :meth:`row` (the eigenvector is in
        :meth:`to_dict`)."""
        import pandas as pd

        return pd.DataFrame([self.row(units)])


@dataclass(frozen=True, eq=False)
class ModalAnalysis:
    """Result of :func:`modal_analysis`; arrays SI and read-only.

    Attributes
    ----------
    scenario : str
        Scenario name.
    trim : ndarray, shape (6,)
        Trim state (x = z = 0) [m, m, m/s, m/s, rad, rad/s].
    trim_residual : float
        Largest ``|a_x|, |a_z|`` [m/s^2] or ``|theta_ddot|`` [rad/s^2] at trim (~0).
    jacobian : ndarray, shape (6, 6)
        Central-difference Jacobian of the nonlinear right-hand side at trim.
    modes : tuple of Mode
        Pendulum first, then the translational modes, then the position modes.
    paper : LinearAnalysis
        The single-equation values (Eqs. 31, 32, 34, 41).
    """

    scenario: str
    trim: np.ndarray
    trim_residual: float
    jacobian: np.ndarray
    modes: tuple
    paper: LinearAnalysis

    @property
    def pendulum(self) -> Mode:
        """The pendulum mode."""
        return self.modes[0]

    @property
    def pivot_distance(self) -> float:
        """Distance from P_L to the point of the line that moves sideways least [m].

        In the pendulum mode (theta = 1) the point at offset ``d`` from B* along b1 has the
        horizontal velocity ``v_x + d lambda`` (Eqs. 5-6 at theta = 0); it vanishes for
        ``d = -v_x / lambda``. The real part of that offset gives the coupled model's
        counterpart of L_L (Eq. 41): ``R_L + Re(v_x / lambda)``.
        """
        pend = self.pendulum
        return float(self.paper.R_L) + (pend.eigenvector[2] / pend.eigenvalue).real

    @property
    def eigenvalues(self) -> np.ndarray:
        """All six eigenvalues [1/s], conjugate pairs both listed, in mode order."""
        out = []
        for m in self.modes:
            out.append(m.eigenvalue)
            if m.eigenvalue.imag != 0:
                out.append(m.eigenvalue.conjugate())
        return np.array(out)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready summary in unit system ``units``.

        Keys: ``scenario``, ``coupled`` and ``paper`` (each ``b``, ``omega_d``, ``omega_n``,
        ``period``, ``zeta``, ``L_L`` as ``{"value", "unit"}``), ``difference`` (coupled
        minus paper; omega_d also in percent), ``trim``, ``eigenvalues`` (list of ``{"real", "imag",
        "unit", "mode"}``) and ``modes`` (:meth:`Mode.to_dict`).
        """
        pend = self.pendulum
        pa = self.paper
        coupled = _summary(pend.b, pend.omega_d, abs(pend.eigenvalue), units)
        coupled["L_L"] = _q(self.pivot_distance, "length", units)
        paper = _summary(float(pa.b), float(pa.omega_d), float(pa.omega_n), units)
        paper["L_L"] = _q(float(pa.L_L), "length", units)
        eigen = []
        for m in self.modes:
            pair = [m.eigenvalue] + ([m.eigenvalue.conjugate()] if m.eigenvalue.imag else [])
            eigen += [{**_complex(lam), "mode": m.name} for lam in pair]
        return {
            "scenario": self.scenario,
            "coupled": coupled,
            "paper": paper,
            "difference": {
                "b": _q(pend.b - float(pa.b), "rate", units),
                "omega_d": _q(pend.omega_d - float(pa.omega_d), "frequency", units),
                "omega_d_percent": 100.0 * (pend.omega_d / float(pa.omega_d) - 1.0)
                if float(pa.omega_d) > 0 else None,
            },
            "trim": {"vx": _q(self.trim[2], "velocity", units),
                     "vz": _q(self.trim[3], "velocity", units),
                     "residual": self.trim_residual},
            "eigenvalues": eigen,
            "modes": [m.to_dict(units) for m in self.modes],
        }

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A :class:`pandas.DataFrame`, one row per mode (:meth:`Mode.row`), in the order of
        :attr:`modes`; ``attrs`` hold the scenario's name."""
        import pandas as pd

        df = pd.DataFrame([m.row(units) for m in self.modes])
        df.attrs["scenario"] = self.scenario
        return df


def modal_analysis(scenario: Scenario, options: ModelOptions = PAPER_OPTIONS) -> ModalAnalysis:
    """Linearise the nonlinear dumbbell of ``scenario`` about trim and find its modes.

    Parameters
    ----------
    scenario : Scenario
        One case with a [flight] section (see
        :func:`chutedyn.simulation.dumbbell.dumbbell_parameters`).
    options : ModelOptions
        The model linearised (:func:`check_dumbbell_options`): ``aero`` (a table sets its
        own trim), ``apparent_mass`` (the scenario's [apparent_mass] section,
        docs/apparent-mass.md; the trim is the same, since it acts only on accelerations)
        and ``unsteady_form`` (both forms are Eq. 19 about the trim). Default
        :data:`~chutedyn.model.options.PAPER_OPTIONS`, the paper's linear curve (Eq. 19).
        ``paper`` stays the paper's single-equation values of [aero], without apparent mass.

    Returns
    -------
    ModalAnalysis

    Raises
    ------
    ChutedynError
        As :func:`~chutedyn.simulation.dumbbell.dumbbell_parameters`, or on options the
        linearisation does not have (:func:`check_dumbbell_options`).
    """
    p = trim_parameters(scenario, options, "modal_analysis")
    y, J = linearisation(p)
    paper = analyze(scenario)
    residual = float(np.max(np.abs(dumbbell_rhs.rhs(0.0, y, p)[2:])))
    block = J[np.ix_(DYNAMIC, DYNAMIC)]
    lam, vec = np.linalg.eig(block)
    part = participation_factors(vec)
    k_pend = dominant_mode(lam, part, SWING)
    pairs = [k for k in range(4) if lam[k].imag >= 0]
    others = sorted((k for k in pairs if k != k_pend), key=lambda k: -lam[k].real)
    modes = [_mode("pendulum", lam[k_pend], vec[:, k_pend], part[:, k_pend], THETA)]
    for k in others:
        name = "speed" if part[1, k] >= part[0, k] else "flight path"
        modes.append(_mode(name, lam[k], vec[:, k], part[:, k],
                           DYNAMIC[int(np.argmax(part[:, k]))]))
    for i, name in enumerate(("position x", "position z")):
        e = np.zeros(6, dtype=complex)
        e[i] = 1.0
        modes.append(Mode(name, 0j, readonly(e, None), readonly(e.real, None), i))
    return ModalAnalysis(scenario.name, readonly(y, None), residual, J, tuple(modes), paper)


def check_dumbbell_options(options: ModelOptions, what: str) -> ModelOptions:
    """Refuse the model options a linearisation or a periodic orbit of the dumbbell about its
    steady trim does not have; return ``options``.

    The trim is at constant density in calm air, of the particle capsule: ``density`` must
    be ``None`` or ``"constant"`` (the scenario's [environment] is not flown), ``wind``
    ``None`` and ``capsule`` ``"particle"``.

    Raises
    ------
    ChutedynError
        Naming ``what`` and the option.
    """
    if not isinstance(options, ModelOptions):
        raise ChutedynError(f"{what}: options = {options!r} is not allowed: must be a "
                            "chutedyn.ModelOptions")
    if options.capsule != "particle":
        raise ChutedynError(f"{what}: ModelOptions.capsule = {options.capsule!r} is not "
                            "allowed: must be 'particle' (the dumbbell's capsule)")
    if options.density not in (None, "constant"):
        raise ChutedynError(f"{what}: ModelOptions.density = {options.density!r} is not "
                            "allowed: must be 'constant' or None (the steady trim is at "
                            "constant density)")
    if options.wind is not None:
        raise ChutedynError(f"{what}: ModelOptions.wind = {options.wind!r} is not allowed: "
                            "must be None (the steady trim is in calm air)")
    return options


def trim_parameters(scenario: Scenario, options: ModelOptions, what: str) -> DumbbellParams:
    """The dumbbell parameters of ``scenario`` with the model choices of ``options``
    (:func:`check_dumbbell_options`; ``what`` names the caller in an error)."""
    check_dumbbell_options(options, what)
    return dumbbell_parameters(scenario, aero=options.aero, apparent_mass=options.apparent_mass,
                               lag=options.unsteady_form == "lag")


def state_scale(p: DumbbellParams) -> np.ndarray:
    """Typical size of each state component (:data:`STATE_NAMES`) for the difference steps:
    the riser length L [m], V_inf [m/s], 1 rad and V_inf / L [rad/s]."""
    return np.array([p.L, p.L, p.V_inf, p.V_inf, 1.0, p.V_inf / p.L])


def linearisation(p: DumbbellParams) -> tuple[np.ndarray, np.ndarray]:
    """The steady trim of ``p`` (x = z = 0) and the central-difference Jacobian (read-only,
    shape (6, 6)) of the nonlinear right-hand side there (:func:`chutedyn.core.jacobian.
    jacobian`, steps :func:`state_scale`)."""
    y = dumbbell_rhs.trim_state(p)
    J = jacobian(lambda s: dumbbell_rhs.rhs(0.0, s, p), y, state_scale(p))
    J.setflags(write=False)
    return y, J


def pendulum_mode(p: DumbbellParams) -> OscillatoryMode | None:
    """The trim's pendulum mode of the dumbbell ``p``: the mode of the dynamic block of
    :func:`linearisation` in which theta and theta_dot take the largest part
    (:func:`chutedyn.core.jacobian.oscillatory_mode`, the rule of :func:`modal_analysis`);
    its vector has the components of (v_x, v_z, theta, theta_dot). ``None`` when that mode
    is not oscillatory."""
    _, J = linearisation(p)
    return oscillatory_mode(J[np.ix_(DYNAMIC, DYNAMIC)], SWING)


def _mode(name, lam, v4, p4, reference) -> Mode:
    """A dynamic mode from an eigenpair of the 4 x 4 block, extended to the full state."""
    v = np.zeros(6, dtype=complex)
    v[list(DYNAMIC)] = v4
    v[:2] = v4[:2] / lam if lam != 0 else 0.0
    part = np.zeros(6)
    part[list(DYNAMIC)] = p4
    return Mode(name, complex(lam), readonly(v / v[reference], None), readonly(part, None),
                reference)


def _ratio_unit(unit, ref_unit) -> str:
    """Printable unit of ``unit`` per ``ref_unit`` (``"-"`` if they are the same)."""
    if unit == ref_unit:
        return "-"
    num, den = pretty_unit(unit), pretty_unit(ref_unit)
    return f"{f'({num})' if '/' in num else num}/{f'({den})' if '/' in den else den}"


def _summary(b, omega_d, omega_n, units):
    period = 2 * math.pi / omega_d if omega_d > 0 else math.inf
    zeta = b / omega_n if omega_n > 0 else math.nan
    return {"b": _q(b, "rate", units), "omega_d": _q(omega_d, "frequency", units),
            "omega_n": _q(omega_n, "frequency", units), "period": _q(period, "time", units),
            "zeta": _q(zeta, "dimensionless", units)}


def _complex(lam) -> dict:
    return {"real": float(lam.real), "imag": float(lam.imag), "unit": "1/s"}
