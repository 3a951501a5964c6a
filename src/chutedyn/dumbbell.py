"""Simulation of the planar dumbbell (paper Sec. III, IV.B): the model layer.

:func:`simulate_dumbbell` integrates the nonlinear dumbbell
(:func:`chutedyn.core.dumbbell_rhs.rhs`) or the paper's reduced variant
(:func:`chutedyn.core.dumbbell_rhs.rhs_reduced`, the black curves of Figs. 11-12) with
SciPy's ``solve_ivp`` and returns a :class:`~chutedyn.results.TimeSeries`.
:func:`dumbbell_parameters` turns a validated :class:`~chutedyn.params.Scenario` into the
right-hand sides' plain parameter tuple.

Flight condition (Sec. IV.B): the pivot point's steady speed V_inf is
``scenario.flight.airspeed``; the constant density follows from equilibrium,
``rho = 2 q_inf / V_inf^2`` with ``W_tot = n_p q_inf S_ref C_A``, so that steady trim is an
equilibrium; the unsteady derivative is ``C_N_alpha_dot = (C_N_alpha_dot)_tot -
C_N_alpha L_C / V_inf`` (Eq. 25) so that each case has the paper's total damping.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from .analysis import analyze
from .core import aerodynamics, dumbbell_rhs, kinematics, pivot
from .core.aero_models import canopy_model
from .core.dumbbell_rhs import DumbbellParams
from .errors import ChutedynError
from .params import Scenario
from .results import TimeSeries

#: Model variants of :func:`simulate_dumbbell`: name -> (right-hand side, forces function).
VARIANTS = {
    "nonlinear": (dumbbell_rhs.rhs, dumbbell_rhs.aerodynamics_state),
    "reduced": (dumbbell_rhs.rhs_reduced, dumbbell_rhs.reduced_aerodynamics_state),
}

#: Integration methods of ``solve_ivp`` offered (explicit high order, and stiff/non-stiff).
METHODS = ("DOP853", "LSODA")

#: Names of the state components, in order.
STATE_NAMES = ("x", "z", "vx", "vz", "theta", "theta_dot")


def dumbbell_parameters(scenario: Scenario, wind=(0.0, 0.0), aero: str = "linear"
                        ) -> DumbbellParams:
    """The right-hand sides' parameters of a scenario, SI.

    Parameters
    ----------
    scenario : Scenario
        A single (not swept) scenario with a [flight] section.
    aero : str
        Coefficient model: ``"linear"`` (Eq. 19), ``"cubic"`` (calibrated from [aero]:
        the same trim and slope), a shipped table (``"stable"``, ``"unstable"``) or a CSV
        file (:func:`chutedyn.core.aero_models.read_table`). A table sets its own trim:
        its first stable trim angle, and C_A and the slope C_N_alpha there, replace the
        scenario's ``alpha_0``, ``C_A`` and ``C_N_alpha``; the equilibrium density, L_L
        (Eq. 41) and the unsteady derivative (Eq. 25) follow from them.
    wind : pair of float
        Constant wind velocity along n1 and n3 [m/s].

    Returns
    -------
    DumbbellParams
        With ``rho = 2 q_inf / V_inf^2``, ``L_C = L - L_L`` (Eq. 41) and the unsteady
        derivative of Eq. 25.

    Raises
    ------
    ChutedynError
        If the scenario has no [flight] section, holds parameter arrays, is statically
        divergent (Eq. 41 has no pivot point) or ``wind`` is not a pair of finite numbers.
    """
    if not isinstance(scenario, Scenario):
        raise ChutedynError(f"scenario = {scenario!r} is not allowed: must be a "
                            "chutedyn.Scenario (e.g. chutedyn.preset('a'))")
    if scenario.flight is None:
        raise ChutedynError(f"scenario {scenario.name or '<unnamed>'!r} has no [flight] section: "
                            "the dumbbell needs flight.airspeed (V_inf, the steady speed of the "
                            "pivot point, Eq. 20), e.g. airspeed = \"34.19 ft/s\"")
    for section in (scenario.system, scenario.aero, scenario.flight):
        for name, value in vars(section).items():
            if np.ndim(value) != 0:
                raise ChutedynError(f"{section.SECTION}.{name} holds an array of "
                                    f"{np.size(value)} values: a simulation needs one scenario")
    wx, wz = _pair("wind", wind)
    model = None
    if aero != "linear":
        model, _ = canopy_model(aero, scenario.aero.trim_angle, scenario.aero.normal_force_slope,
                                scenario.aero.axial_force_coefficient, 0.0)
        if model.kind == "table":
            scenario = scenario.replace(aero=_table_trim(model, scenario.aero, aero))
    sy, ae = scenario.system, scenario.aero
    la = analyze(scenario)
    if not float(la.omega_n2) > 0:
        raise ChutedynError(f"aero.normal_force_slope = {ae.normal_force_slope!r} 1/rad makes the "
                            "system statically divergent (omega_n^2 <= 0, Eq. 32): Eq. 41 has no "
                            "pivot point, so the unsteady derivative of Eq. 25 is undefined; "
                            "allowed are slopes with omega_n^2 > 0")
    V = scenario.flight.airspeed
    L_C = float(la.L_C)
    return DumbbellParams(
        m_C=sy.parachute_mass, W_L=sy.capsule_weight, W_C=sy.parachute_dry_weight,
        g=sy.gravity, L=sy.riser_length, n_p=float(sy.parachute_count),
        S_ref=sy.reference_area, C_A=ae.axial_force_coefficient,
        C_N_alpha=ae.normal_force_slope,
        C_N_alpha_dot=aerodynamics.unsteady_derivative(ae.damping_total,
                                                       ae.normal_force_slope, L_C, V),
        alpha_0=ae.trim_angle, rho=aerodynamics.flight_density(float(la.q_inf), V), L_C=L_C,
        V_inf=V, wind_x=wx, wind_z=wz, aero=model)


def _table_trim(model, aero, name):
    """The [aero] section a coefficient table implies: its first stable trim angle, and
    C_A and the slope C_N_alpha there (central difference over 1e-4 rad); the total
    damping (C_N_alpha_dot)_tot is the scenario's (Eq. 25)."""
    trims = model.trims()
    if trims.size == 0:
        raise ChutedynError(f"aero = {name!r}: the table has no stable trim "
                            "(C_N = 0 with a positive slope)")
    a0, h = float(trims[0]), 1e-4
    cn, ca = model(np.array([a0 - h, a0, a0 + h]))
    return aero.replace(trim_angle=a0, axial_force_coefficient=float(ca[1]),
                        normal_force_slope=float((cn[2] - cn[0]) / (2 * h)))


def simulate_dumbbell(scenario: Scenario, *, t_end, theta0=0.0, theta_dot0=0.02,
                      r0=(0.0, -1371.6), v0=None, variant="nonlinear", wind=(0.0, 0.0),
                      rtol=1e-10, atol=1e-10, max_step=None, t_eval=None, method="DOP853",
                      density=None, aero="linear") -> TimeSeries:
    """Integrate the planar dumbbell from ``t = 0`` to ``t_end``.

    Parameters
    ----------
    scenario : Scenario
        System, aerodynamics and flight (V_inf) of one case.
    t_end : float
        Final time [s], > 0.
    theta0, theta_dot0 : float
        Initial swing angle [rad] and rate [rad/s] (Sec. IV.B: 0 and 0.02 rad/s).
    r0 : pair of float
        Initial position of B* along n1, n3 [m] (n3 down; default -4500 ft n3, Sec. IV.B).
    v0 : pair of float, optional
        Initial velocity of B* along n1, n3 [m/s]. ``None``: steady trim, speed V_inf
        relative to the air along the flight path gamma = -alpha_0, plus the wind
        (Sec. IV.B: -5.94 n1 + 33.67 n3 ft/s for C_A = 0.85).
    variant : {"nonlinear", "reduced"}
        The nonlinear dumbbell (Eqs. 13, 16-19, 22) or the paper's reduced one
        (Eqs. 13, 26, 29); see :mod:`chutedyn.core.dumbbell_rhs`.
    wind : pair of float
        Constant wind velocity along n1, n3 [m/s].
    rtol, atol : float
        Relative and absolute tolerances of ``solve_ivp`` (> 0).
    max_step : float, optional
        Largest step [s] (> 0); ``None``: unbounded.
    t_eval : array_like, optional
        Output times [s], increasing, within ``[0, t_end]``; ``None``: the solver's steps.
    method : {"DOP853", "LSODA"}
        ``solve_ivp`` method.
    density : None, "constant", "us1976" or callable, optional
        Air density at the canopy's altitude ``h = -z_C`` [m] (nonlinear variant only):
        ``None`` or ``"constant"``: the constant equilibrium density; ``"us1976"``: the US
        Standard Atmosphere 1976; a callable ``density(h)`` -> [kg/m^3], element-wise on
        arrays. With a varying density the entrapped air scales with it
        (:func:`chutedyn.core.dumbbell_rhs.local_parameters`).
    aero : str
        Coefficient model of the nonlinear variant (see :func:`dumbbell_parameters`).

    Returns
    -------
    TimeSeries
        Columns (SI): for each point P of ``Bstar``, ``PL``, ``PC``, ``Q`` (B*, P_L, P_C, Q)
        the position ``x_P``, ``z_P`` and velocity ``v_P_n1``, ``v_P_n3`` along n1, n3 (the
        names of :mod:`chutedyn.response`); ``theta``, ``theta_dot``, ``alpha`` at P_C,
        ``q``, ``A_x``, ``A_z``. ``meta`` holds the options.

    Raises
    ------
    ChutedynError
        On invalid input (naming the argument, its value and what is allowed), a solver
        failure, a non-finite state derivative, or (nonlinear variant) an angle of attack
        at P_C reaching +/-90 deg, past which the linear C_N of Eq. 19 is meaningless
        (giving the time and the cause).
    """
    if variant not in VARIANTS:
        raise ChutedynError(f"variant = {variant!r} is not allowed: must be one of "
                            f"{', '.join(map(repr, VARIANTS))}")
    if variant == "reduced" and aero != "linear":
        raise ChutedynError(f"aero = {aero!r} is not allowed with variant 'reduced': the "
                            "reduced dumbbell is linear by definition (Eqs. 26, 29)")
    p = dumbbell_parameters(scenario, wind, aero)
    density = _density(density)
    if method not in METHODS:
        raise ChutedynError(f"method = {method!r} is not allowed: must be one of "
                            f"{', '.join(map(repr, METHODS))}")
    if density is not None and variant != "nonlinear":
        raise ChutedynError(f"density = {density!r} is not allowed with variant 'reduced': "
                            "only the nonlinear dumbbell sees a varying density")
    t_end = _number("t_end", t_end, positive=True)
    rtol = _number("rtol", rtol, positive=True)
    atol = _number("atol", atol, positive=True)
    options = {} if max_step is None else {"max_step": _number("max_step", max_step,
                                                               positive=True)}
    if t_eval is not None:
        options["t_eval"] = _times(t_eval, t_end)
    velocity = dumbbell_rhs.trim_velocity(p) if v0 is None else _pair("v0", v0)
    y0 = np.array([*_pair("r0", r0), *velocity, _number("theta0", theta0),
                   _number("theta_dot0", theta_dot0)])
    fun, forces = VARIANTS[variant]
    args = (p, density) if variant == "nonlinear" else (p,)
    if variant == "nonlinear":
        if not dumbbell_rhs.canopy_air_velocity_b(y0, p)[0] > 0:
            raise ChutedynError(f"v0 = ({y0[2]:.6g}, {y0[3]:.6g}) m/s with theta0 = "
                                f"{math.degrees(y0[4]):.6g} deg is "
                                "not allowed: the canopy's air-relative velocity must have a "
                                "positive component along b1 (|alpha| < 90 deg, Eq. 22)")
        options["events"] = _backflow_event(p)
    sol = _integrate(fun, y0, t_end, args, method, rtol, atol, options)
    meta = {"scenario": scenario.name, "model": "dumbbell", "variant": variant,
            "method": method, "rtol": rtol, "atol": atol, "wind": f"{p.wind_x} {p.wind_z}",
            "density": "constant" if density is None else getattr(density, "__name__", "callable"),
            "aero": aero, "nfev": int(sol.nfev)}
    local = dumbbell_rhs.local_parameters(sol.y, p, density) if variant == "nonlinear" else p
    return TimeSeries(sol.t, _columns(sol.y, local, forces(sol.y, *args)), meta)


def _density(density):
    """The density function of ``simulate_dumbbell``'s ``density`` argument (or None)."""
    if density is None or density == "constant":
        return None
    if density == "us1976":
        from .core.atmosphere import us1976_density

        return us1976_density
    if callable(density):
        return density
    raise ChutedynError(f"density = {density!r} is not allowed: must be None, 'constant', "
                        "'us1976' or a callable of altitude [m]")


class _NonFinite(Exception):
    """Raised inside the integration when the state derivative is not finite."""

    def __init__(self, t, y, dy):
        super().__init__(t)
        self.t, self.y, self.dy = t, y, dy


def _backflow_event(p: DumbbellParams):
    """Terminal event ``v_rel . b1 = 0``: alpha at P_C reaches +/-90 deg (Eq. 22)."""
    def backflow(t, y):
        return dumbbell_rhs.canopy_air_velocity_b(y, p)[0]

    backflow.terminal, backflow.direction = True, -1
    return backflow


def _integrate(fun, y0, t_end, args, method, rtol, atol, options):
    """``solve_ivp`` of ``fun(t, y, *args)``; every failure becomes a :class:`ChutedynError`."""
    def guarded(t, y):
        dy = fun(t, y, *args)
        if not np.all(np.isfinite(dy)):
            raise _NonFinite(t, y, dy)
        return dy

    try:
        sol = solve_ivp(guarded, (0.0, t_end), y0, method=method, rtol=rtol, atol=atol,
                        **options)
    except _NonFinite as exc:
        bad = [f"d{n}/dt = {v}" for n, v in zip(STATE_NAMES, exc.dy, strict=True)
               if not math.isfinite(v)]
        state = ", ".join(f"{n} = {v:.6g}" for n, v in zip(STATE_NAMES, exc.y, strict=True))
        raise ChutedynError(f"dumbbell simulation stopped at t = {exc.t:.6g} s: non-finite "
                            f"state derivative ({', '.join(bad)}) at {state}") from None
    if sol.status < 0:
        t_fail = sol.t[-1] if len(sol.t) else 0.0
        raise ChutedynError(f"dumbbell simulation stopped at t = {t_fail:.6g} s: solver "
                            f"{method} failed: {sol.message}")
    if sol.status == 1:
        t_event, y_event = sol.t_events[0][0], sol.y_events[0][0]
        raise ChutedynError(f"dumbbell simulation stopped at t = {t_event:.6g} s: the angle of "
                            "attack at P_C reached +/-90 deg (theta = "
                            f"{y_event[4]:.4g} rad): the canopy's air-relative velocity turned "
                            "across the riser, where the model (C_N linear about trim, Eq. 19) "
                            "does not apply")
    return sol


def _columns(y, p: DumbbellParams, aero):
    """Output columns ``name -> (kind, values, description)`` of the states ``y`` (6, n)."""
    _, _, vx, vz, theta, theta_dot = y
    _, _, R_L, R_C = dumbbell_rhs.masses(p)
    L_L = p.L - p.L_C
    vB_b1, vB_b3 = kinematics.n_to_b(theta, vx, vz)
    b1_x, b1_z = kinematics.b1_in_n(theta)
    cols = {}
    points = {"Bstar": (0.0, "the mass centre B*", "Eq. 13 integrated"),
              "PL": (R_L, "the capsule P_L", "Eq. 6"),
              "PC": (-R_C, "the parachute P_C", "Eq. 5"),
              "Q": (pivot.pivot_offset(R_L, L_L), "the pivot point Q (L_L of Eq. 41)",
                    "Eqs. 5-6 with r^{B*Q} = (R_L - L_L) b1")}
    for key, (d, what, eq) in points.items():
        v_x, v_z = kinematics.b_to_n(theta, *kinematics.point_velocity_b(vB_b1, vB_b3, d,
                                                                         theta_dot))
        cols[f"x_{key}"] = ("length", y[0] + d * b1_x, f"position of {what} along n1")
        cols[f"z_{key}"] = ("length", y[1] + d * b1_z, f"position of {what} along n3 (down)")
        cols[f"v_{key}_n1"] = ("velocity", v_x, f"velocity of {what} along n1, {eq}")
        cols[f"v_{key}_n3"] = ("velocity", v_z, f"velocity of {what} along n3, {eq}")
    alpha, q, A_x, A_z = aero
    cols.update({
        "theta": ("angle", theta, "swing angle, Table 1"),
        "theta_dot": ("angular_rate", theta_dot, "swing rate"),
        "alpha": ("angle", alpha, "angle of attack at P_C (nonlinear: Eq. 22 exact; "
                                  "reduced: Eq. 24)"),
        "q": ("pressure", q, "dynamic pressure at P_C (reduced: q_inf)"),
        "A_x": ("force", A_x, "axial force of all parachutes along -b1, Eq. 17"),
        "A_z": ("force", A_z, "normal force of all parachutes along b3, Eqs. 18-19 "
                              "(reduced: Eq. 26)"),
    })
    return cols


def _number(name, value, positive=False) -> float:
    """``value`` as a finite float (> 0 if ``positive``), or a ChutedynError naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = math.nan
    if isinstance(value, bool) or not math.isfinite(x) or (positive and x <= 0):
        allowed = "a finite number > 0" if positive else "a finite number"
        raise ChutedynError(f"{name} = {value!r} is not allowed: must be {allowed}")
    return x


def _pair(name, value) -> tuple[float, float]:
    """``value`` as two finite floats (n1, n3 components), or a ChutedynError naming ``name``."""
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ChutedynError(f"{name} = {value!r} is not allowed: must be a pair of finite "
                            "numbers (n1, n3 components, SI)") from None
    return _number(f"{name}[0]", a), _number(f"{name}[1]", b)


def _times(t_eval, t_end) -> np.ndarray:
    """Validated output times: finite, increasing, within ``[0, t_end]``."""
    try:
        t = np.asarray(t_eval, dtype=float)
    except (TypeError, ValueError):
        t = np.array([math.nan])
    if (t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0)
            or t[0] < 0 or t[-1] > t_end):
        raise ChutedynError(f"t_eval = {t_eval!r} is not allowed: must be increasing finite "
                            f"times within [0, t_end = {t_end:g}] s")
    return t
