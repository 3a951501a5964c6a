"""Derived outputs of a multibody run and the landing record.

Column names (SI inside; TimeSeries writes units into file headers): ``L`` is the
capsule's mass centre, ``C1 .. CN`` the canopies (``alpha``: total angle of attack,
``T``: riser tension, ``l``: riser length, ``q``: dynamic pressure), ``C`` their
centroid, ``B`` the
system's mass centre B*; ``r1, r2, r3`` and ``v1, v2, v3`` are components in N (n3
down), ``h`` altitude. ``theta`` is the swing angle of the line from the centroid to
the capsule projected on the pendulum plane n1-n3 (Table 1: ``n1 . b1 = sin(theta)``,
``n3 . b1 = cos(theta)``), ``swing`` that line's angle from the vertical in 3-D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results import TimeSeries
from ..units import display_unit, from_si, pretty_unit
from .physics import D_ALPHA, D_LENGTH, D_Q, D_TENSION, ND, P_ML, P_N, canopy_mass, evaluate


def _vec(prefix, body, r, doc):
    return {f"{prefix}{k + 1}_{body}": ("length" if prefix == "r" else "velocity", r[:, k],
                                        f"{doc}, n{k + 1} component")
            for k in range(3)}


def _from_vertical(d):
    """Angle of the lines ``d`` from the vertical, ``arccos(d3 / |d|)`` [rad]; ``|d|``;
    ``d3 / |d|``."""
    norm = np.sqrt(np.add.reduce(d * d, axis=-1))  # np.linalg.norm's sum, without its checks
    u = d[..., 2] / norm
    return np.arccos(np.minimum(np.maximum(u, -1.0), 1.0)), norm, u


def line_angles(d, dd):
    """Swing angles and rates of the line ``d`` (capsule minus centroid) with rate ``dd``.

    Returns
    -------
    theta, theta_dot, swing, swing_rate : ndarray
        In-plane angle ``atan2(d1, d3)`` [rad] and its rate [rad/s]; 3-D angle from the
        vertical ``arccos(d3 / |d|)`` [rad] and its rate [rad/s].
    """
    d1, d3 = d[..., 0], d[..., 2]
    theta = np.arctan2(d1, d3)
    theta_dot = (d3 * dd[..., 0] - d1 * dd[..., 2]) / (d1**2 + d3**2)
    swing, norm, u = _from_vertical(d)
    u_dot = dd[..., 2] / norm - d3 * np.add.reduce(d * dd, axis=-1) / norm**3
    sin_s = np.sqrt(np.maximum(1.0 - u**2, 0.0))
    moving = sin_s > 1e-12
    swing_rate = np.where(moving, -u_dot / np.where(moving, sin_s, 1.0), 0.0)
    return theta, theta_dot, swing, swing_rate


def tilt_angles(Y):
    """Capsule tilt: angle between body z and n3 from the quaternions ``Y[:, 6:10]`` [rad]."""
    q = Y[:, 6:10] / np.linalg.norm(Y[:, 6:10], axis=1)[:, None]
    r33 = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2)
    return np.arccos(np.clip(r33, -1.0, 1.0))


def _canopy_mean(model, Y, width: int):
    """Mean over the canopies of their first ``width`` state columns at the rows of ``Y``."""
    c = np.zeros((len(Y), width))
    for i in range(model.n):
        b = model.base(i)
        c += Y[:, b:b + width] / model.n
    return c


def centroid(model, Y):
    """Position and velocity of the canopies' centroid at the rows of ``Y`` [m, m/s]."""
    c = _canopy_mean(model, Y, 6)
    return c[:, 0:3], c[:, 3:6]


def swing_angles(model, Y):
    """:func:`line_angles` of the centroid-capsule line at the rows of ``Y``.

    Returns
    -------
    theta, theta_dot, swing, swing_rate : ndarray
        [rad], [rad/s], [rad], [rad/s] (the series' columns of the same names).
    """
    rc, vc = centroid(model, Y)
    return line_angles(Y[:, 0:3] - rc, Y[:, 3:6] - vc)


def swing_angle(model, Y):
    """``swing`` alone of :func:`swing_angles` at the rows of ``Y`` [rad] (a third of the
    cost of all four)."""
    return _from_vertical(Y[:, 0:3] - _canopy_mean(model, Y, 3))[0]  # positions alone


def diagnostics(Y, M) -> np.ndarray:
    """Per-canopy diagnostics (``diag`` of :func:`.physics.evaluate`) at every row of ``Y``.

    Calls the compiled :func:`.physics.evaluate` on the compiled model ``M``
    (:class:`.physics.Model`), with the argument types the integrator compiled it for
    (about 3 microseconds a row; the interpreted twin takes 80).

    Returns
    -------
    ndarray, shape (len(Y), N, ND)
    """
    Y = np.ascontiguousarray(Y, dtype=float)
    n = int(M.P[P_N])
    out = np.empty((Y.shape[0], n, ND))
    dy = np.empty(Y.shape[1])
    for r in range(Y.shape[0]):
        evaluate(Y[r], M, dy, out[r])
    return out


def build_series(model, t, Y, meta) -> TimeSeries:
    """The :class:`TimeSeries` of a run: states and derived outputs (module docstring)."""
    diag = diagnostics(Y, model.compiled)
    cols = {}
    cols.update(_vec("r", "L", Y[:, 0:3], "capsule mass centre position"))
    cols.update(_vec("v", "L", Y[:, 3:6], "capsule mass centre velocity"))
    cols["h_L"] = ("length", -Y[:, 2], "capsule altitude")
    if model.rigid:
        for k in range(4):
            cols[f"q{k}"] = ("dimensionless", Y[:, 6 + k], f"attitude quaternion q{k} (body->N)")
        for k, ax in enumerate("xyz"):
            cols[f"omega_{ax}"] = ("angular_rate", Y[:, 10 + k], f"capsule body rate about {ax}")
        cols["tilt"] = ("angle", tilt_angles(Y), "capsule tilt: body z from vertical")
    mass = np.full(len(t), model.P[P_ML])
    mr = model.P[P_ML] * Y[:, 0:3]
    mv = model.P[P_ML] * Y[:, 3:6]
    for i in range(model.n):
        b = model.base(i)
        r, v = Y[:, b:b + 3], Y[:, b + 3:b + 6]
        name = f"C{i + 1}"
        cols.update(_vec("r", name, r, f"canopy {i + 1} position"))
        cols.update(_vec("v", name, v, f"canopy {i + 1} velocity"))
        cols[f"alpha_{name}"] = ("angle", diag[:, i, D_ALPHA],
                                 f"canopy {i + 1} total angle of attack")
        cols[f"T_{name}"] = ("force", diag[:, i, D_TENSION], f"riser {i + 1} tension")
        cols[f"l_{name}"] = ("length", diag[:, i, D_LENGTH], f"riser {i + 1} length")
        cols[f"q_{name}"] = ("pressure", diag[:, i, D_Q], f"canopy {i + 1} dynamic pressure")
        # interpreted on the array: compiling an array overload would cost 0.4 s cold
        m = canopy_mass.py_func(model.environment.density(-r[:, 2]), model.P)
        mass += m
        mr += m[:, None] * r
        mv += m[:, None] * v
    rc, vc = centroid(model, Y)
    cols.update(_vec("r", "C", rc, "canopy centroid position"))
    cols.update(_vec("v", "C", vc, "canopy centroid velocity"))
    cols.update(_vec("r", "B", mr / mass[:, None], "system mass centre B* position"))
    cols.update(_vec("v", "B", mv / mass[:, None], "system mass centre B* velocity"))
    theta, theta_dot, swing, swing_rate = swing_angles(model, Y)
    cols["theta"] = ("angle", theta, "swing angle in the pendulum plane (Table 1)")
    cols["theta_dot"] = ("angular_rate", theta_dot, "swing rate in the pendulum plane")
    cols["swing"] = ("angle", swing, "angle of the centroid-capsule line from vertical")
    cols["swing_rate"] = ("angular_rate", swing_rate, "rate of that angle")
    return TimeSeries(t, cols, meta)


#: Landing record fields: name -> (kind, description).
LANDING_FIELDS = {
    "time": ("time", "time of ground contact"),
    "horizontal_speed": ("velocity", "capsule horizontal speed"),
    "vertical_speed": ("velocity", "capsule vertical (downward) speed"),
    "swing_angle": ("angle", "centroid-capsule line from vertical (3-D)"),
    "swing_rate": ("angular_rate", "rate of that angle"),
    "theta": ("angle", "swing angle in the pendulum plane"),
    "theta_dot": ("angular_rate", "its rate"),
    "tilt": ("angle", "capsule tilt from vertical (rigid capsule; NaN for a particle)"),
    "peak_tension": ("force", "largest riser tension of the run"),
    "steady_descent_rate": ("velocity", "steady descent rate at ground-level density"),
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
    steady_descent_rate: float

    @classmethod
    def from_states(cls, model, t, Y, peak_tension: float, steady_rate: float) -> Landing:
        """The landing record from the last row of a run that ended on the ground.

        Parameters
        ----------
        model : MultibodyModel
        t, Y : ndarray
            Output times [s] and states (SI) of the run.
        peak_tension : float
            Largest riser tension [N].
        steady_rate : float
            Steady descent rate at ground-level density [m/s].
        """
        last = Y[-1:]
        theta, theta_dot, swing, swing_rate = swing_angles(model, last)
        tilt = float(tilt_angles(last)[0]) if model.rigid else float("nan")
        return cls(time=float(t[-1]), horizontal_speed=float(np.hypot(last[0, 3], last[0, 4])),
                   vertical_speed=float(last[0, 5]), swing_angle=float(swing[0]),
                   swing_rate=float(swing_rate[0]), theta=float(theta[0]),
                   theta_dot=float(theta_dot[0]), tilt=tilt,
                   peak_tension=float(peak_tension), steady_descent_rate=float(steady_rate))

    def to_dict(self, units: str = "us") -> dict:
        """``{name: {"value", "unit"}}`` in unit system ``units`` (angles in deg).

        An undefined value (the tilt of a particle capsule) is ``None``.
        """
        out = {}
        for name, (kind, _doc) in LANDING_FIELDS.items():
            v = getattr(self, name)
            if kind in ("angle", "angular_rate"):
                value, unit = float(np.degrees(v)), "deg" if kind == "angle" else "deg/s"
            else:
                value = float(from_si(v, kind, units))
                unit = pretty_unit(display_unit(kind, units))
            out[name] = {"value": value if np.isfinite(value) else None, "unit": unit}
        return out
