"""A cheap landing model from the paper's linear analysis: the built-in Monte Carlo runner.

The swing follows the closed form of Eq. 29 (Eqs. 33-36, 44; every regime), and the pivot
point Q moves in a straight line at constant speed (Sec. III.G): ``V_inf`` along the
glide path ``gamma = -alpha_0`` (Sec. II), with ``V_inf = sqrt(2 q_inf / rho)`` from the
equilibrium dynamic pressure ``W_tot = n_p q_inf S_ref C_A`` (Eq. 17) and the sample's air
density. The capsule P_L hangs at ``L_L b1`` from Q (Eq. 41), so relative to the air it moves
with ``v^Q - L_L theta_dot b3`` (Eqs. 5-6 about Q); a steady wind adds its velocity. The riser
tension is ``T = W_L cos(theta) - m_L a^{P_L} . b1`` (the capsule's equation, Eqs. 9-10),
with ``a^{P_L}`` from Eqs. 8 and 12 (A_x = W_tot, A_z from Eq. 26).

Geometry: :mod:`.landing_frame` (the swing plane's n1 axis at azimuth ``swing_azimuth``,
the wind blowing *from* ``wind_direction``, both clockwise from north). Touchdown is the
first time the capsule has descended ``height`` (on a grid of :data:`POINTS_PER_PERIOD`
per period, refined by :data:`REFINE_POINTS` and interpolated). The dumbbell's capsule
is a particle on the riser line, so its tilt is the swing angle itself.

The model is deterministic; it does not use the sample's seed.
"""

from __future__ import annotations

import math

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.limits import check_size
from chutedyn.core import aerodynamics, kinematics, linear
from chutedyn.linear.analysis import analyze, swing_model
from chutedyn.montecarlo.landing_frame import SHARED_INPUTS, plane_axes, wind_velocity
from chutedyn.montecarlo.runners import Quantity, Runner

INPUTS = {
    "air_density": Quantity("density", "air density rho; V_inf = sqrt(2 q_inf/rho) (Eq. 17)",
                            "positive"),
    "height": Quantity("length", "height of the capsule above the ground at t = 0", "positive"),
    **SHARED_INPUTS,
}

OUTPUTS = {
    "time_to_ground": Quantity("time", "time from t = 0 to touchdown"),
    "horizontal_speed": Quantity("velocity", "capsule speed over the ground at touchdown"),
    "vertical_speed": Quantity("velocity", "capsule descent speed at touchdown (down > 0)"),
    "swing_angle": Quantity("angle", "swing angle from the vertical |theta| at touchdown "
                                     "(= capsule tilt)"),
    "swing_rate": Quantity("angular_rate", "rate of that angle, sign(theta) theta_dot, at "
                                           "touchdown"),
    "max_swing_final": Quantity("angle", "largest |theta| during the final window"),
    "peak_riser_tension": Quantity("force", "largest riser tension T during the descent"),
    "landing_east": Quantity("length", "touchdown point east of the start"),
    "landing_north": Quantity("length", "touchdown point north of the start"),
}

#: Samples per period (or per e-folding time) of the swing on the evaluation grid.
POINTS_PER_PERIOD = 100

#: Float64 arrays the evaluation grid holds (time, swing and its rates, forces, B*'s
#: acceleration, tension), for sizing it before it is built.
GRID_ARRAYS = 8

#: Samples of the final window.
WINDOW_POINTS = 101


#: Samples of the grid step that brackets touchdown (linear interpolation between them).
REFINE_POINTS = 65


def _first_crossing(f):
    """Index of the first ``f >= 0`` after a negative value, or None."""
    after = np.flatnonzero(f >= 0.0)
    return int(after[0]) if after.size and after[0] > 0 else None


def pivoting(scenario):
    """The linear analysis of ``scenario`` if it swings about a pivot point.

    Raises
    ------
    ChutedynError
        If the case is statically divergent (omega_n^2 <= 0, Eq. 32): Eq. 41 has no pivot
        point and the swing of Eq. 29 is not a pendulum's.
    """
    la = analyze(scenario)
    if not float(la.omega_n2) > 0:
        raise ChutedynError("statically divergent (omega_n^2 <= 0): no pivot point, Eq. 41")
    return la


def landing(scenario, inputs: dict, seed: int) -> dict:
    """Landing conditions of one descent (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        One case (no array fields).
    inputs : dict
        SI values of every name in :data:`INPUTS`, within what each allows (checked by
        the :class:`~.runners.Runner`).
    seed : int
        Unused: the model is deterministic.

    Returns
    -------
    dict
        SI values of every name in :data:`OUTPUTS`.

    Raises
    ------
    ChutedynError
        If the case is statically divergent (Eq. 41 has no pivot point) or the capsule
        does not descend.
    """
    la = pivoting(scenario)
    sysp, aero = scenario.system, scenario.aero
    model = swing_model(scenario, la)
    b, w2 = model.b, model.omega_n2
    L_L, R_L, m_L = float(la.L_L), float(la.R_L), float(la.m_L)
    V = float(aerodynamics.airspeed(model.q_inf, inputs["air_density"]))
    a0 = aero.trim_angle
    vQ1, vQ3 = -V * math.sin(a0), V * math.cos(a0)  # gamma = -alpha_0
    th0, thd0, h = inputs["initial_swing_angle"], inputs["initial_swing_rate"], inputs["height"]

    def descended(t, th):
        return vQ3 * t + L_L * (np.cos(th) - math.cos(th0)) - h

    t_max = (h + 2.0 * L_L) / vQ3  # cos(theta) - cos(theta_0) >= -2
    t_char = 2.0 * math.pi / math.sqrt(w2 + b * b)
    n = max(2 * POINTS_PER_PERIOD, math.ceil(POINTS_PER_PERIOD * t_max / t_char))
    check_size(f"a descent of {t_max:.4g} s from height {h:.6g} m", n, 8 * GRID_ARRAYS)
    t = np.linspace(0.0, t_max, n + 1)
    th = linear.closed_form(t, th0, thd0, w2, b)[0]
    k = _first_crossing(descended(t, th))
    if k is None:
        raise ChutedynError(f"the capsule does not descend {h:.6g} m")
    fine = np.linspace(t[k - 1], t[k], REFINE_POINTS)
    f = descended(fine, linear.closed_form(fine, th0, thd0, w2, b)[0])
    j = _first_crossing(f)
    t_land = fine[j - 1] + (fine[j] - fine[j - 1]) * f[j - 1] / (f[j - 1] - f[j])

    # the final window ends at touchdown; the descent is the coarse grid, then the window
    window = np.linspace(max(0.0, t_land - inputs["final_window"]), t_land, WINDOW_POINTS)
    samples = np.concatenate([t[t < window[0]], window])
    th, thd, thdd, _, _, aB1, aB3 = linear.swing_response(samples, th0, thd0, model)
    th_w = th[-WINDOW_POINTS:]
    aL1, _ = kinematics.point_acceleration_b(aB1, aB3, R_L, thd, thdd)  # Eq. 8
    tension = sysp.capsule_weight * np.cos(th) - m_L * aL1

    thL, thdL = th[-1], thd[-1]
    vb = kinematics.point_velocity_b(*kinematics.n_to_b(thL, vQ1, vQ3), L_L, thdL)
    v1, v3 = kinematics.b_to_n(thL, *vb)  # velocity of P_L relative to the air (n1, n3)
    x1 = vQ1 * t_land + L_L * (math.sin(thL) - math.sin(th0))
    e1, _ = plane_axes(inputs["swing_azimuth"])
    wind = wind_velocity(inputs["wind_speed"], inputs["wind_direction"])
    ground_v = v1 * e1 + wind
    where = x1 * e1 + wind * t_land

    return {
        "time_to_ground": float(t_land),
        "horizontal_speed": float(np.hypot(*ground_v)),
        "vertical_speed": float(v3),
        "swing_angle": abs(float(thL)),
        "swing_rate": math.copysign(1.0, thL) * float(thdL),
        "max_swing_final": float(np.max(np.abs(th_w))),
        "peak_riser_tension": float(np.max(tension)),
        "landing_east": float(where[0]),
        "landing_north": float(where[1]),
    }


#: The built-in runner.
LINEAR_LANDING = Runner("linear-landing", landing, INPUTS, OUTPUTS,
                        settings={"aero": "linear"}, check=pivoting)  # Eq. 29: Eq. 19's slope
