"""The columns every model writes, built in one place, and the landing record.

One naming scheme for the same quantity in every model (SI inside; files carry the unit,
``"v_PL_n1 [ft/s]"``):

- points: ``PL`` the capsule (P_L; the multibody capsule's mass centre), ``PC`` the
  canopy point (P_C; the multibody canopies' centroid), ``PC1`` ... ``PCN`` each
  multibody canopy, ``Q`` the pivot point (Eq. 41: at ``L_L`` from P_L towards P_C),
  ``Bstar`` the mass centre B*;
- ``r_<point>_<axis>``, ``v_<point>_<axis>``, ``a_<point>_<axis>``: position, velocity
  and acceleration in N, ``axis`` ``n1`` (the paper's west in Sec. IV.B), ``n2`` (north;
  3-D models only) or ``n3`` (down); the closed form adds the ``b1``, ``b3`` components
  and the magnitude ``mag`` (Table 1);
- ``h_PL``: the capsule's altitude, ``-r_PL_n3``;
- ``theta``, ``theta_dot``: the signed swing angle of the line from P_C to P_L in the
  pendulum plane n1-n3 (Table 1: ``n1 . b1 = sin(theta)``) and its rate; ``swing``,
  ``swing_rate``: that line's angle from the vertical (>= 0; 3-D in the multibody model)
  and its rate;
- ``alpha_PC``, ``q_PC``: angle of attack and dynamic pressure at P_C (dumbbells);
  ``alpha_PCi``, ``q_PCi``: at canopy i; ``T_i``, ``l_i``: tension and length of riser i
  (multibody); ``A_x``, ``A_z``: axial and normal force of all parachutes (dumbbells,
  closed form).

:func:`point_columns` builds a point's columns for every model; :func:`line_points` the
points of the planar dumbbell line (Eqs. 5-8) for the dumbbells and the closed form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.results import quantity_entry
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.core import kinematics

#: Point names and what they are.
POINTS = {
    "PL": "the capsule P_L",
    "PC": "the canopy point P_C",
    "Q": "the pivot point Q",
    "Bstar": "the mass centre B*",
}

#: The equations of the velocity and acceleration of each point of the dumbbell line.
LINE_EQUATIONS = {
    "PL": ("Eq. 6", "Eq. 8"),
    "PC": ("Eq. 5", "Eq. 7"),
    "Q": ("Eq. 5 with r^{B*Q} = (R_L - L_L) b1", "Eq. 37"),
    "Bstar": ("Eq. 13 integrated", "Eq. 12"),
}

#: Axis names of planar ``(n1, n3)`` and 3-D ``(n1, n2, n3)`` components.
AXES = {2: ("n1", "n3"), 3: ("n1", "n2", "n3")}

_QUANTITIES = (("r", "length", "position"), ("v", "velocity", "velocity"),
               ("a", "acceleration", "acceleration"))


def point_columns(point: str, what: str, r, v, a=None, *, equations=("", ""),
                  altitude: bool = False) -> dict:
    """The columns of ``point``: position, velocity (and acceleration) in N.

    Parameters
    ----------
    point : str
        Its name in the columns (module docstring).
    what : str
        Its description (``"the capsule P_L"``).
    r, v, a : sequence of array
        Components along ``(n1, n3)`` (planar models) or ``(n1, n2, n3)`` [m, m/s,
        m/s^2]; ``a`` is optional.
    equations : (str, str)
        The equations the velocity and the acceleration come from, for the descriptions.
    altitude : bool
        Also the altitude ``h_<point> = -r_<point>_n3``.

    Returns
    -------
    dict
        ``name -> (kind, values, description)`` (:class:`chutedyn.base.results.TimeSeries`).
    """
    cols = {}
    cites = {"r": "", "v": equations[0], "a": equations[1]}
    for prefix, kind, noun in _QUANTITIES:
        comps = {"r": r, "v": v, "a": a}[prefix]
        if comps is None:
            continue
        cite = f", {cites[prefix]}" if cites[prefix] else ""
        for axis, values in zip(AXES[len(comps)], comps, strict=True):
            down = " (down)" if axis == "n3" else ""
            cols[f"{prefix}_{point}_{axis}"] = (kind, values,
                                                f"{noun} of {what} along {axis}{down}{cite}")
    if altitude:
        cols[f"h_{point}"] = ("length", -r[-1], f"altitude of {what}")
    return cols


def line_points(theta, theta_dot, r_B, v_B, offsets: dict, accelerations=None) -> dict:
    """Columns of points fixed on the planar dumbbell line (Table 1, Eqs. 5-8).

    Parameters
    ----------
    theta, theta_dot : array
        Swing angle [rad] and rate [rad/s].
    r_B, v_B : pair of array
        Position [m] and velocity [m/s] of B* along n1, n3.
    offsets : dict
        ``point -> d``: the signed offset from B* along b1 [m] of each point
        (:data:`POINTS`; :mod:`chutedyn.core.kinematics`), in the order of the columns.
    accelerations : (array, array, array), optional
        ``(a_B*.b1, a_B*.b3, theta_ddot)`` [m/s^2, m/s^2, rad/s^2]: then also each
        point's acceleration (Eqs. 7-8, 37), and the b components and magnitudes of its
        velocity and acceleration (the closed form's, Sec. IV.A).

    Returns
    -------
    dict
        :func:`point_columns` of each point (``PL`` with its altitude), then the b
        components.
    """
    vB_b1, vB_b3 = kinematics.n_to_b(theta, *v_B)
    b1_n1, b1_n3 = kinematics.b1_in_n(theta)
    cols = {}
    for point, d in offsets.items():
        v_b = kinematics.point_velocity_b(vB_b1, vB_b3, d, theta_dot)  # Eqs. 5-6
        a_b = a_n = None
        if accelerations is not None:
            a_b = kinematics.point_acceleration_b(accelerations[0], accelerations[1], d,
                                                  theta_dot, accelerations[2])  # Eqs. 7-8, 37
            a_n = kinematics.b_to_n(theta, *a_b)
        cols.update(point_columns(point, POINTS[point],
                                  (r_B[0] + d * b1_n1, r_B[1] + d * b1_n3),
                                  kinematics.b_to_n(theta, *v_b), a_n,
                                  equations=LINE_EQUATIONS[point], altitude=point == "PL"))
        if a_b is not None:
            cols.update(_body_axes(point, v_b, a_b))
    return cols


def _body_axes(point: str, v_b, a_b) -> dict:
    """The b1, b3 components and magnitudes of a point's velocity and acceleration."""
    what = POINTS[point]
    cols = {}
    for prefix, kind, noun in _QUANTITIES[1:]:
        comps = v_b if prefix == "v" else a_b
        cols[f"{prefix}_{point}_b1"] = (kind, comps[0], f"{noun} of {what} along b1")
        cols[f"{prefix}_{point}_b3"] = (kind, comps[1], f"{noun} of {what} along b3")
        cols[f"{prefix}_{point}_mag"] = (kind, np.hypot(*comps), f"|{noun} of {what}|")
    return cols


def planar_swing(theta, theta_dot):
    """``swing = |theta|`` and its rate ``sign(theta) theta_dot`` of a planar model."""
    return np.abs(theta), np.sign(theta) * theta_dot


def swing_columns(theta, theta_dot, swing, swing_rate, equation: str = "Table 1") -> dict:
    """The columns ``theta``, ``theta_dot``, ``swing``, ``swing_rate`` (module docstring)."""
    return {
        "theta": ("angle", theta, f"swing angle in the pendulum plane, {equation}"),
        "theta_dot": ("angular_rate", theta_dot, "swing rate in the pendulum plane"),
        "swing": ("angle", swing, "angle of the P_C-P_L line from the vertical"),
        "swing_rate": ("angular_rate", swing_rate, "rate of that angle"),
    }


#: Landing record fields: name -> (kind, description).
LANDING_FIELDS = {
    "time": ("time", "time of ground contact"),
    "horizontal_speed": ("velocity", "capsule horizontal speed"),
    "vertical_speed": ("velocity", "capsule descent rate at touchdown (down > 0)"),
    "swing_angle": ("angle", "P_C-P_L line from vertical (3-D)"),
    "swing_rate": ("angular_rate", "rate of that angle"),
    "theta": ("angle", "swing angle in the pendulum plane"),
    "theta_dot": ("angular_rate", "its rate"),
    "tilt": ("angle", "capsule tilt from vertical (rigid capsule; NaN for a particle)"),
    "peak_tension": ("force", "largest riser tension of the run (NaN without risers)"),
    "trim_descent_rate": ("velocity", "descent rate of the start's steady trim at ground-level "
                          "density (not flown at touchdown: vertical_speed)"),
}


@dataclass(frozen=True)
class Landing:
    """Conditions at ground contact (SI); see :data:`LANDING_FIELDS`."""

    time: float
    horizontal_speed: float
    vertical_speed: float
    swing_angle: float
    swing_rate: float
    theta: float
    theta_dot: float
    tilt: float
    peak_tension: float
    trim_descent_rate: float

    @classmethod
    def at(cls, time, velocity, angles, *, tilt=float("nan"), peak_tension=float("nan"),
           trim_descent_rate) -> Landing:
        """The record of a capsule touching down at ``time`` [s].

        Parameters
        ----------
        time : float
            Time of touchdown [s].
        velocity : sequence of float
            The capsule's velocity ``(v1, v3)`` or ``(v1, v2, v3)`` in N [m/s].
        angles : (float, float, float, float)
            ``theta``, ``theta_dot``, ``swing``, ``swing_rate`` [rad, rad/s].
        tilt, peak_tension : float
            Capsule tilt [rad] and largest riser tension [N]; NaN where undefined.
        trim_descent_rate : float
            Descent rate of the run's starting trim (its steady descent), scaled to
            ground-level density [m/s]. The capsule's descent rate at touchdown is
            ``vertical_speed``, from ``velocity``: the two differ when the run leaves its
            trim (a swing, a cluster that turns to another steady state).
        """
        theta, theta_dot, swing, swing_rate = angles
        horizontal = np.hypot(velocity[0], velocity[1]) if len(velocity) == 3 else abs(
            velocity[0])
        return cls(time=float(time), horizontal_speed=float(horizontal),
                   vertical_speed=float(velocity[-1]), swing_angle=float(swing),
                   swing_rate=float(swing_rate), theta=float(theta),
                   theta_dot=float(theta_dot), tilt=float(tilt),
                   peak_tension=float(peak_tension),
                   trim_descent_rate=float(trim_descent_rate))

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """``{name: {"value", "unit"}}`` in unit system ``units`` (display units:
        docs/model.md, "Units"; angles in degrees in both).

        An undefined value (the tilt of a particle capsule) is ``None``.
        """
        return {name: quantity_entry(getattr(self, name), kind, units)
                for name, (kind, _doc) in LANDING_FIELDS.items()}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` with ``"name [unit]"`` columns (NaN for an
        undefined value)."""
        import pandas as pd

        return pd.DataFrame({f"{name} [{unit_label(kind, units)}]":
                             [float(from_si(getattr(self, name), kind, units))]
                             for name, (kind, _doc) in LANDING_FIELDS.items()})
