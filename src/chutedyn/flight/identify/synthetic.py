"""Synthetic flight-test files from simulated trajectories: sampling, noise, gaps, outliers.

Used to validate :func:`chutedyn.flight.identify.identify` against a model whose pivot point is
known (Eq. 41), to build the shipped "drop test" (``benchmarks/make_drop_test.py``) and
to estimate beforehand the accuracy a planned test will reach.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import TimeSeries
from chutedyn.flight.identify.geodetic import ned_to_geodetic


def synthetic_flight_data(ts: TimeSeries, *, capsule: str = "PL", canopy: str = "PC",
                          rate: float = 10.0, jitter: float = 0.0, azimuth: float = 0.0,
                          canopies: int = 1, spread: float = 0.0, noise: float = 0.0,
                          velocity_noise: float = 0.0, gaps=(),
                          dropout: float = 0.0, outliers: float = 0.0,
                          outlier_size: float = 20.0, origin=None, velocity: bool = False,
                          seed: int = 0):
    """Sample a simulated planar trajectory as a measured NED (or GPS) file would hold it.

    Parameters
    ----------
    ts : TimeSeries
        A densely sampled simulation with columns ``r_<capsule>_n1``, ``r_<capsule>_n3``,
        ``r_<canopy>_n1``, ``r_<canopy>_n3`` (horizontal along n1 and down, [m]), e.g.
        :func:`chutedyn.linear.response.closed_form_response` (points ``"PL"``, ``"PC"``).
    capsule, canopy : str
        Point names of the capsule and of the cluster in ``ts``.
    rate : float
        Mean sampling rate [Hz].
    jitter : float
        Sampling-time jitter, uniform within +-jitter/2 of a sample step (0 <= jitter < 1).
    azimuth : float
        Direction of the paper's n1 in the file's frame, from north towards east [rad].
    canopies : int
        Number of canopies written; they sit at offsets across the pendulum plane, spread
        evenly over ``[-spread, spread]`` [m], so that their centroid is the cluster point.
    spread : float
        Half the span of the canopies' offsets across the plane [m] (with ``canopies > 1``).
    noise : float
        Standard deviation of white position noise per axis and body [m].
    velocity_noise : float
        Standard deviation of white velocity noise per axis and body [m/s].
    gaps : sequence of (start, end)
        Time intervals [s] without samples.
    dropout : float
        Fraction of the remaining rows whose first canopy's values are empty.
    outliers : float
        Fraction of samples of each body displaced by ``outlier_size`` [m] in a random
        direction.
    outlier_size : float
        How far an outlier is displaced [m].
    origin : (lat, lon, alt), optional
        Write WGS-84 latitude, longitude [deg] and altitude [m] about this origin
        instead of north, east, down.
    velocity : bool
        Also write north, east, down velocities.
    seed : int
        Seed of every random choice.

    Returns
    -------
    pandas.DataFrame
        Columns named as :meth:`chutedyn.flight.identify.ColumnMap.detect` expects, with units:
        ``t [s]``, ``capsule_n [m]`` ... (or ``capsule_lat [deg]`` ...), ``canopy1_n [m]`` ...
    """
    import pandas as pd

    if not 0 <= jitter < 1:
        raise ChutedynError(f"jitter = {jitter!r} is not allowed: must be in [0, 1)")
    rng = np.random.default_rng(seed)
    t = _sample_times(ts.t, 1.0 / rate, jitter, gaps, rng)
    axes = (np.array([np.cos(azimuth), np.sin(azimuth), 0.0]),  # n1, n2, n3 in the file
            np.array([-np.sin(azimuth), np.cos(azimuth), 0.0]), np.array([0.0, 0.0, 1.0]))
    data = {"t [s]": t}
    for name, (point, offset) in _bodies(capsule, canopy, canopies, spread).items():
        spline = CubicSpline(ts.t, np.column_stack([ts[f"r_{point}_n1"], ts[f"r_{point}_n3"]]))
        pos = _in_frame(spline(t), axes) + offset * axes[1]
        pos += noise * rng.standard_normal(pos.shape)
        data.update(_position_columns(name, _with_outliers(pos, outliers, outlier_size, rng),
                                      origin))
        if velocity:
            vel = _in_frame(spline(t, 1), axes)
            vel += velocity_noise * rng.standard_normal(vel.shape)
            data.update(_ned_columns(f"{name}_v", vel, "m/s"))
    df = pd.DataFrame(data)
    if dropout > 0:
        first = "canopy1" if canopies > 1 else "canopy"
        rows = rng.random(len(df)) < dropout
        df.loc[rows, [c for c in df.columns if c.startswith(first + "_")]] = np.nan
    return df


def _bodies(capsule: str, canopy: str, canopies: int, spread: float) -> dict:
    """``file name -> (point of the series, offset across the plane [m])`` of each body."""
    offsets = np.linspace(-spread, spread, canopies) if canopies > 1 else np.zeros(1)
    bodies = {"capsule": (capsule, 0.0)}
    bodies.update({(f"canopy{i + 1}" if canopies > 1 else "canopy"): (canopy, off)
                   for i, off in enumerate(offsets)})
    return bodies


def _sample_times(t_sim, step: float, jitter: float, gaps, rng) -> np.ndarray:
    """Sample times every ``step`` [s] over the simulation, jittered, without the gaps."""
    t = np.arange(t_sim[0], t_sim[-1] - step, step)
    t = t + jitter * step * rng.uniform(-0.5, 0.5, len(t)) + 0.5 * jitter * step
    for a, b in gaps:
        t = t[(t < a) | (t >= b)]
    return t


def _with_outliers(pos, fraction: float, size: float, rng) -> np.ndarray:
    """``pos`` with a ``fraction`` of its rows displaced by ``size`` [m] in random
    directions."""
    hit = rng.random(len(pos)) < fraction
    jump = rng.standard_normal((int(hit.sum()), 3))
    pos[hit] += size * jump / np.linalg.norm(jump, axis=1, keepdims=True)
    return pos


def _in_frame(xz, axes) -> np.ndarray:
    """Components ``(n1, n3)`` of the pendulum plane, shape ``(m, 2)``, as north, east, down
    vectors, shape ``(m, 3)``, with ``axes`` the file-frame directions of n1, n2, n3."""
    return np.outer(xz[:, 0], axes[0]) + np.outer(xz[:, 1], axes[2])


def _position_columns(name: str, pos, origin) -> dict:
    """The columns of a body's positions ``pos`` (north, east, down [m]): NED, or WGS-84
    about ``origin``."""
    if origin is None:
        return _ned_columns(f"{name}_", pos, "m")
    lat, lon, alt = ned_to_geodetic(pos, origin)
    return {f"{name}_lat [deg]": lat, f"{name}_lon [deg]": lon, f"{name}_alt [m]": alt}


def _ned_columns(prefix: str, vectors, unit: str) -> dict:
    """``{"<prefix>n [unit]": ..., "<prefix>e ...", "<prefix>d ..."}`` of ``(m, 3)`` vectors."""
    return {f"{prefix}{k} [{unit}]": v for k, v in zip(("n", "e", "d"), vectors.T, strict=True)}
