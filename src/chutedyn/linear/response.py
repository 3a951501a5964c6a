"""Closed-form small-angle response and the kinematics of B*, Q, P_C, P_L (paper Sec. IV.A).

θ(t), θ̇(t) and θ̈(t) come from the closed form of Eq. 29 (Eqs. 33-36, 44;
:func:`chutedyn.core.linear.closed_form`, valid in every regime). The aerodynamic forces
are those of the linear analysis: ``A_x = W_tot`` (Eq. 17 at the equilibrium dynamic
pressure) and ``A_z`` from Eq. 26. The acceleration of B* follows from Eq. 12, those of
Q, P_C and P_L from Eqs. 37, 7 and 8. The trajectory of B* integrates Eq. 13 from r(0),
v(0): B*'s acceleration is a known function of time, so it is a quadrature, to round-off
(:func:`chutedyn.core.quadrature.integrate_twice`); the points' positions and velocities
follow from Eqs. 5-6 and Table 1. The columns are the simulations'
(:mod:`chutedyn.model.outputs`, :func:`chutedyn.model.outputs.line_points`).
"""

from __future__ import annotations

import math

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import TimeSeries
from chutedyn.base.units import checked_quantity
from chutedyn.core import linear
from chutedyn.core.dynamics import acceleration_mass_centre_n
from chutedyn.core.quadrature import integrate_twice
from chutedyn.linear.analysis import analyze, swing_model
from chutedyn.model import outputs
from chutedyn.model.options import FT, InitialCondition
from chutedyn.model.params import Scenario

#: Points on the dumbbell line, in the order of the paper's figures, with descriptions.
POINTS = {name: outputs.POINTS[name] for name in ("Bstar", "Q", "PC", "PL")}


def point_offsets(scenario: Scenario) -> dict[str, float]:
    """Signed offset ``d`` of each point from B* along b1 [m] (Eqs. 3-4, 37)."""
    la = analyze(scenario)
    R_L, R_C, L_L = float(la.R_L), float(la.R_C), float(la.L_L)
    return {"Bstar": 0.0, "Q": R_L - L_L, "PC": -R_C, "PL": R_L}


#: Sec. IV.A's start of B* along n1 [m]: ``r(0) = -(10 n1 + 4270 n3) ft``, the rest of the
#: start being :meth:`InitialCondition.sec4a <chutedyn.model.options.InitialCondition.sec4a>`.
SEC4A_R0_N1 = -10 * FT


def closed_form_response(scenario: Scenario, t, initial: InitialCondition | None = None, *,
                         r0_n1=None) -> TimeSeries:
    """Swing angle, accelerations, velocities and trajectories of the dumbbell's points.

    Parameters
    ----------
    scenario : Scenario
        The system and its linear aerodynamics.
    t : array_like
        Increasing sample times [s], starting at 0.
    initial : InitialCondition, optional
        The start: the altitude of B*, the swing angle and rate, and the velocity of B*
        ``(v1, v3)`` (calm air; ``None``: the steady descent at the scenario's airspeed
        ``V_inf``, along n3). Default Sec. IV.A's, :meth:`InitialCondition.sec4a`:
        4270 ft, 0, 0.0873 rad/s and ``-20 n1 + 20 n3 ft/s``.
    r0_n1 : str or pint.Quantity, optional
        Position of B* along n1 at ``t = 0`` (a length: text such as ``"-10 ft"`` or a pint
        quantity); default Sec. IV.A's -10 ft (:data:`SEC4A_R0_N1`).

    Returns
    -------
    TimeSeries
        Columns ``theta``, ``theta_dot``, ``swing``, ``swing_rate``, ``theta_ddot``,
        ``A_x``, ``A_z``; for each point P in :data:`POINTS` the position ``r_P_n1``,
        ``r_P_n3`` (n3 down), velocity ``v_P_n1``, ``v_P_n3`` and acceleration ``a_P_n1``,
        ``a_P_n3`` in N, then ``v_P_b1``, ``v_P_b3``, ``v_P_mag``, ``a_P_b1``, ``a_P_b3``,
        ``a_P_mag`` (``h_PL`` for P_L), all SI.

    Raises
    ------
    ChutedynError
        If ``t`` is not increasing from 0, ``initial`` is not an :class:`InitialCondition`,
        ``r0_n1`` is not a length, or the start is the steady descent of a scenario
        without a [flight] section.
    """
    initial = InitialCondition.sec4a() if initial is None else initial
    if not isinstance(initial, InitialCondition):
        raise ChutedynError(f"initial = {initial!r} is not allowed: must be an "
                            "InitialCondition (e.g. InitialCondition.sec4a())")
    r1 = SEC4A_R0_N1 if r0_n1 is None else checked_quantity(
        r0_n1, "length", "r0_n1", finite=True, forms="text such as '-10 ft' or a pint quantity")
    theta0, theta_dot0 = initial.theta, initial.theta_dot
    r0, v0 = (r1, -initial.altitude), initial.velocity or _steady_descent(scenario)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or t[0] != 0 or np.any(np.diff(t) <= 0):
        raise ChutedynError("t must be increasing sample times starting at 0 s")
    model = swing_model(scenario)

    def acceleration(tt):
        th, _, _, A_x, A_z, _, _ = linear.swing_response(tt, theta0, theta_dot0, model)
        return acceleration_mass_centre_n(th, A_x, A_z, model.W_tot, model.m_tot)  # Eq. 13

    (xB, zB), (vxB, vzB) = integrate_twice(acceleration, t, r0, v0, _fastest_rate(model))

    th, thd, thdd, A_x, A_z, aB1, aB3 = linear.swing_response(t, theta0, theta_dot0, model)
    cols = outputs.swing_columns(th, thd, *outputs.planar_swing(th, thd), equation="Eq. 33")
    cols.update({
        "theta_ddot": ("angular_acceleration", thdd, "swing acceleration, Eq. 29"),
        "A_x": ("force", A_x, "axial force resultant, Eq. 17"),
        "A_z": ("force", A_z, "normal force resultant, Eq. 26"),
    })
    cols.update(outputs.line_points(th, thd, (xB, zB), (vxB, vzB), point_offsets(scenario),
                                    (aB1, aB3, thdd)))
    meta = {"scenario": scenario.name, "model": "closed form (Sec. IV.A)",
            "theta0 [rad]": theta0, "theta_dot0 [rad/s]": theta_dot0}
    return TimeSeries(t, cols, meta)


def _fastest_rate(model) -> float:
    """The fastest rate [1/s] of the closed-form swing (Eqs. 31-34): ``omega_n``, ``|b|``
    and ``sqrt(|omega_n^2 - b^2|)``, the scale of the trajectory's quadrature."""
    b2 = model.b * model.b
    return math.sqrt(max(abs(model.omega_n2), b2, abs(model.omega_n2 - b2)))


def _steady_descent(scenario: Scenario) -> tuple[float, float]:
    """``(v1, v3)`` [m/s] of B* in the steady descent of the linear model: ``V_inf`` along n3."""
    if scenario.flight is None:
        raise ChutedynError("initial.velocity = None (the steady descent) needs the scenario's "
                            "[flight] airspeed; give the velocity of B* or a [flight] section")
    return 0.0, float(scenario.flight.airspeed)
