"""Derived outputs of a multibody run and its landing record.

The columns follow the package's naming scheme (:mod:`chutedyn.model.outputs`): the capsule's
mass centre ``PL``, each canopy ``PC1`` ... ``PCN`` (with ``alpha_PCi``, the total angle
of attack, ``q_PCi``, the dynamic pressure, and ``T_i``, ``l_i``, the tension and length
of riser i), their centroid ``PC``, the pivot point ``Q`` on the capsule-centroid line
at ``L_L`` (Eq. 41) from the capsule, and the system's mass centre ``Bstar``, in N
(n3 down), 3-D. ``theta`` is the swing angle of the line from the centroid to the
capsule projected on the pendulum plane n1-n3 (Table 1: ``n1 . b1 = sin(theta)``,
``n3 . b1 = cos(theta)``), ``swing`` that line's angle from the vertical in 3-D. The
rigid capsule adds its attitude quaternion ``q0`` ... ``q3`` (body -> N), body rates
``omega_x`` ... and ``tilt``.
"""

from __future__ import annotations

import math

import numpy as np

from chutedyn.base.compiled import interpreted, kernel
from chutedyn.base.results import TimeSeries
from chutedyn.core.dynamics import mass_at_density, volume_fraction
from chutedyn.model.outputs import Landing, point_columns, swing_columns
from chutedyn.simulation.multibody.deployment import drag_area_fractions
from chutedyn.simulation.multibody.physics import (
    D_ALPHA,
    D_LENGTH,
    D_Q,
    D_TENSION,
    ND,
    P_MAIR,
    P_MDRY,
    P_ML,
    P_N,
    P_NSTAGE,
    P_RHOREF,
    P_RIGID,
    canopy_mass,
    evaluate,
    evaluate_at,
    rotation,
)

#: :func:`.physics.canopy_mass` interpreted, for arrays of densities: NumPy's arithmetic,
#: where the compiled function would need an array overload (0.4 s to compile cold).
_canopy_masses = interpreted(canopy_mass)


@kernel()
def _from_vertical(d):
    """Angle of the lines ``d`` (rows of 3) from the vertical, ``arccos(d3 / |d|)`` [rad];
    ``|d|``; ``d3 / |d|``."""
    norm = np.sqrt(np.sum(d * d, axis=1))
    u = d[:, 2] / norm
    return np.arccos(np.minimum(np.maximum(u, -1.0), 1.0)), norm, u


@kernel()
def line_angles(d, dd):
    """Swing angles and rates of the lines ``d`` (capsule minus centroid, rows of 3) with
    rates ``dd``.

    Returns
    -------
    theta, theta_dot, swing, swing_rate : ndarray
        In-plane angle ``atan2(d1, d3)`` [rad] and its rate [rad/s]; 3-D angle from the
        vertical ``arccos(d3 / |d|)`` [rad] and its rate [rad/s].
    """
    d1, d3 = d[:, 0], d[:, 2]
    theta = np.arctan2(d1, d3)
    theta_dot = (d3 * dd[:, 0] - d1 * dd[:, 2]) / (d1**2 + d3**2)
    swing, norm, u = _from_vertical(d)
    u_dot = dd[:, 2] / norm - d3 * np.sum(d * dd, axis=1) / norm**3
    sin_s = np.sqrt(np.maximum(1.0 - u**2, 0.0))
    moving = sin_s > 1e-12
    swing_rate = np.where(moving, -u_dot / np.where(moving, sin_s, 1.0), 0.0)
    return theta, theta_dot, swing, swing_rate


def tilt_angles(Y):
    """Capsule tilt: angle between body z and n3 from the quaternions ``Y[:, 6:10]`` [rad]."""
    q = Y[:, 6:10] / np.linalg.norm(Y[:, 6:10], axis=1)[:, None]
    r33 = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2)
    return np.arccos(np.clip(r33, -1.0, 1.0))


@kernel()
def canopy_means(Y, P, width):
    """Mean over the canopies of the model with parameters ``P`` (:mod:`.physics`) of
    their first ``width`` state columns at the rows of ``Y``."""
    n = int(P[P_N])
    base = 13 if P[P_RIGID] > 0.5 else 6
    c = np.zeros((Y.shape[0], width))
    for i in range(n):
        b = base + 6 * i
        c += Y[:, b:b + width] / n
    return c


@kernel()
def swing_rows(Y, P):
    """:func:`swing_angle` of the compiled model's parameters ``P``."""
    return _from_vertical(Y[:, 0:3] - canopy_means(Y, P, 3))[0]  # positions alone


@kernel()
def plane_rows(Y, P):
    """:func:`plane_angles` of the compiled model's parameters ``P``."""
    d = Y[:, 0:3] - canopy_means(Y, P, 3)
    return np.arctan2(d[:, 0], d[:, 2]), np.arctan2(d[:, 1], d[:, 2])


#: The interpreted twins (NumPy's arithmetic on whole columns, nothing to compile): what
#: a single run's outputs use; the Monte Carlo descent calls the compiled functions.
_line_angles = interpreted(line_angles)
_canopy_means = interpreted(canopy_means)
_swing_rows = interpreted(swing_rows)
_plane_rows = interpreted(plane_rows)


def centroid(model, Y):
    """Position and velocity of the canopies' centroid at the rows of ``Y`` [m, m/s]."""
    c = _canopy_means(Y, model.P, 6)
    return c[:, 0:3], c[:, 3:6]


def swing_angles(model, Y):
    """:func:`line_angles` of the centroid-capsule line at the rows of ``Y``.

    Returns
    -------
    theta, theta_dot, swing, swing_rate : ndarray
        [rad], [rad/s], [rad], [rad/s] (the series' columns of the same names).
    """
    rc, vc = centroid(model, Y)
    return _line_angles(Y[:, 0:3] - rc, Y[:, 3:6] - vc)


def swing_angle(model, Y):
    """``swing`` alone of :func:`swing_angles` at the rows of ``Y`` [rad] (a third of the
    cost of all four)."""
    return _swing_rows(Y, model.P)


def plane_angles(model, Y):
    """In-plane and out-of-plane swing angles of the centroid-capsule line ``d`` at the rows
    of ``Y``: ``atan2(d1, d3)`` in the n1-n3 plane (the pendulum plane of the start,
    ``theta``) and ``atan2(d2, d3)`` in the n2-n3 plane across it [rad]; for small swings
    the 3-D angle from the vertical is ``sqrt(in^2 + out^2)``."""
    return _plane_rows(Y, model.P)


def attitude_to_motion(y) -> tuple[float, float]:
    """Pitch and roll of a rigid capsule relative to its horizontal velocity [rad].

    The body z axis (down through the heat shield) is resolved in the vertical plane of
    the capsule's horizontal velocity ``u``: pitch is its angle from n3 toward ``u``
    (positive: the bottom leans into the motion), roll its angle from n3 toward
    ``n3 x u``, to the right of the motion. With no horizontal velocity, ``u`` is n1.

    Parameters
    ----------
    y : numpy.ndarray
        A state of the rigid-capsule model (quaternion at 6:10, velocity at 3:6).
    """
    R = np.empty((3, 3))
    rotation(np.asarray(y, dtype=float), R)
    z = R[:, 2]
    speed = math.hypot(y[3], y[4])
    u = np.array([y[3] / speed, y[4] / speed, 0.0]) if speed > 0 else np.array([1.0, 0.0, 0.0])
    right = np.array([-u[1], u[0], 0.0])  # n3 x u
    return math.atan2(z @ u, z[2]), math.atan2(z @ right, z[2])


def diagnostics(Y, M, t=None) -> np.ndarray:
    """Per-canopy diagnostics (``diag`` of :func:`.physics.evaluate`) at every row of ``Y``.

    One call of a compiled loop over the rows on the compiled model ``M``
    (:class:`.physics.Model`): a fraction of a microsecond a row, where a Python loop
    calling the compiled :func:`.physics.evaluate` row by row pays about 3 microseconds a
    call to enter compiled code (the interpreted twin takes 80). With the times ``t`` [s]
    of the rows, :func:`.physics.evaluate_at` (a model with a deployment schedule).

    Returns
    -------
    ndarray, shape (len(Y), N, ND)
    """
    Y = np.ascontiguousarray(Y, dtype=float)
    out = np.empty((Y.shape[0], int(M.P[P_N]), ND))
    if t is not None and M.P[P_NSTAGE] > 0:
        _diagnostics_rows_at(np.ascontiguousarray(t, dtype=float), Y, M, out)
    else:
        _diagnostics_rows(Y, M, out)
    return out


@kernel()
def _diagnostics_rows(Y, M, out):
    """Fill ``out[r]`` with the diagnostics of :func:`.physics.evaluate` at each row ``r``
    of ``Y`` (the derivative is computed and dropped)."""
    dy = np.empty(Y.shape[1])
    for r in range(Y.shape[0]):
        evaluate(Y[r], M, dy, out[r])


@kernel()
def _diagnostics_rows_at(t, Y, M, out):
    """:func:`_diagnostics_rows` of :func:`.physics.evaluate_at`, row ``r`` at time
    ``t[r]`` [s]."""
    dy = np.empty(Y.shape[1])
    for r in range(Y.shape[0]):
        evaluate_at(t[r], Y[r], M, dy, out[r])


def _point(point, what, r, v, altitude=False):
    """:func:`chutedyn.model.outputs.point_columns` of ``(n, 3)`` positions and velocities."""
    return point_columns(point, what, r.T, v.T, altitude=altitude)


def pivot_point(model, r_l, v_l, r_c, v_c):
    """Position and velocity of the pivot point Q [m, m/s]: on the line from the capsule
    ``r_l`` to the canopies' centroid ``r_c``, at ``L_L`` (Eq. 41) from the capsule."""
    d, dd = r_c - r_l, v_c - v_l
    norm = np.sqrt(np.add.reduce(d * d, axis=-1))[:, None]
    u = d / norm
    u_dot = (dd - u * np.add.reduce(u * dd, axis=-1)[:, None]) / norm
    return r_l + model.pivot_distance * u, v_l + model.pivot_distance * u_dot


def build_series(model, t, Y, meta) -> TimeSeries:
    """The :class:`TimeSeries` of a run: states and derived outputs (module docstring)."""
    diag = diagnostics(Y, model.compiled, t)
    fractions = drag_area_fractions(model.P, t) if model.deployed else None
    cols = _point("PL", "the capsule P_L", Y[:, 0:3], Y[:, 3:6], altitude=True)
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
        name, k = f"PC{i + 1}", i + 1
        cols.update(_point(name, f"canopy {k}", r, v))
        cols[f"alpha_{name}"] = ("angle", diag[:, i, D_ALPHA], f"canopy {k} total angle of attack")
        cols[f"T_{k}"] = ("force", diag[:, i, D_TENSION], f"riser {k} tension")
        cols[f"l_{k}"] = ("length", diag[:, i, D_LENGTH], f"riser {k} length")
        cols[f"q_{name}"] = ("pressure", diag[:, i, D_Q], f"canopy {k} dynamic pressure")
        rho = model.environment.density(-r[:, 2])
        if fractions is None:
            m = _canopy_masses(rho, model.P)
        else:  # the entrapped air of the canopy's drag area (.physics.evaluate_at)
            f = fractions[:, i]
            cols[f"CDS_frac_{k}"] = ("dimensionless", f, f"canopy {k} drag area, a fraction "
                                     "of the full")
            m = mass_at_density(model.P[P_MDRY], model.P[P_MAIR] * volume_fraction(f, 0.0)[0],
                                rho, model.P[P_RHOREF])
        mass += m
        mr += m[:, None] * r
        mv += m[:, None] * v
    rc, vc = centroid(model, Y)
    cols.update(_point("PC", "the canopy centroid P_C", rc, vc))
    cols.update(_point("Q", "the pivot point Q (Eq. 41)",
                       *pivot_point(model, Y[:, 0:3], Y[:, 3:6], rc, vc)))
    cols.update(_point("Bstar", "the system mass centre B*", mr / mass[:, None],
                       mv / mass[:, None]))
    cols.update(swing_columns(*swing_angles(model, Y)))
    return TimeSeries(t, cols, meta)


#: :func:`series_width` by number of canopies, capsule kind and deployment.
_WIDTHS: dict = {}


def series_width(model) -> int:
    """Number of columns of :func:`build_series` for ``model`` (and ``t``), for sizing a
    run's output before it is flown: counted on an empty series, once per number of
    canopies, capsule kind and deployment (its drag-area columns)."""
    key = (model.n, model.rigid, model.deployed)
    if key not in _WIDTHS:
        empty = np.empty((0, model.state_size))
        _WIDTHS[key] = 1 + len(build_series(model, np.empty(0), empty, {}).columns)
    return _WIDTHS[key]


#: Mean rate of turn of a cluster about the vertical above which a run warns [rad/s]:
#: 0.1 deg/s, the bound under which a cluster counts as not spinning (docs/multibody.md,
#: "Spin about the vertical"; a choice of this package, not a published number).
SPIN_WARNING_RATE = np.radians(0.1)


def cluster_azimuth(model, Y):
    """Azimuth of canopy 1 about the canopies' centroid in the horizontal plane n1-n2,
    ``atan2(y_1 - y_c, x_1 - x_c)`` unwrapped, at each row of ``Y`` [rad]: the turn of the
    cluster about the vertical. Raises ValueError for one canopy (no cluster)."""
    d = _canopy_offset(model, Y)
    return np.unwrap(np.arctan2(d[:, 1], d[:, 0]))


def _canopy_offset(model, Y):
    """Horizontal position of canopy 1 relative to the canopies' centroid at the rows of
    ``Y`` [m], ``(rows, 2)``; ValueError for one canopy (no cluster)."""
    if model.n < 2:
        raise ValueError("cluster_azimuth: a cluster needs two or more canopies")
    # the canopies' n1, n2 columns gathered once: (rows, N, 2), contiguous
    p = Y[:, [model.base(i) + k for i in range(model.n) for k in (0, 1)]]
    p = p.reshape(len(Y), model.n, 2)
    return p[:, 0] - p.mean(axis=1)


def spin_rate(model, t, Y) -> float:
    """Mean rate of turn of the cluster about the vertical over a run [rad/s]: the net
    turn of :func:`cluster_azimuth` from the first to the last row over the time between
    them (0 for one canopy or a single row). The net turn is the sum of the turns from
    row to row, each the angle between consecutive offsets of canopy 1 from the centroid
    in (-pi, pi], ``atan2(d_{k-1} x d_k, d_{k-1} . d_k)`` with ``d`` that offset: the
    unwrapped azimuth's change, without the azimuth of every row."""
    if model.n < 2 or len(t) < 2 or t[-1] <= t[0]:
        return 0.0
    d = _canopy_offset(model, Y)
    x, y = d[:, 0], d[:, 1]
    turn = np.add.reduce(np.arctan2(x[:-1] * y[1:] - y[:-1] * x[1:],
                                    x[:-1] * x[1:] + y[:-1] * y[1:]))
    return float(abs(turn) / (t[-1] - t[0]))


def landing_record(model, t, Y, peak_tension: float, steady_rate: float) -> Landing:
    """The landing record from the last row of a run that ended on the ground.

    Parameters
    ----------
    model : MultibodyModel
    t, Y : ndarray
        Output times [s] and states (SI) of the run.
    peak_tension : float
        Largest riser tension [N].
    steady_rate : float
        Descent rate of the run's starting trim at ground-level density [m/s] (the
        record's ``trim_descent_rate``; its ``vertical_speed`` is the touchdown's).
    """
    last = Y[-1:]
    angles = [a[0] for a in swing_angles(model, last)]
    tilt = float(tilt_angles(last)[0]) if model.rigid else float("nan")
    return Landing.at(t[-1], last[0, 3:6], angles, tilt=tilt, peak_tension=peak_tension,
                      trim_descent_rate=steady_rate)
