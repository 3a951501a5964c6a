"""WGS-84 geodetic coordinates to a local north-east-down frame, and back.

No geodesy library is installed with chutedyn, so the standard closed formulas are
used: geodetic to Earth-centred Earth-fixed (ECEF) coordinates, the rotation of an
ECEF difference into the local NED frame of a reference point, and, for the way back
(used to write synthetic GPS files), Bowring's method refined by Newton steps.
The NED frame is the tangent plane at the reference point: over the few kilometres
of a drop test its curvature error is below a millimetre horizontally per kilometre
and ``d^2 / (2 R)`` ~ 8 cm vertically at 1 km, far below GPS noise.

Angles in degrees at this interface (as GPS files give them), lengths in metres.
"""

from __future__ import annotations

import numpy as np

#: WGS-84 semi-major axis [m].
A = 6378137.0
#: WGS-84 flattening.
F = 1.0 / 298.257223563
#: First eccentricity squared.
E2 = F * (2.0 - F)


def geodetic_to_ecef(lat_deg, lon_deg, alt):
    """ECEF coordinates [m] of geodetic latitude, longitude [deg] and ellipsoidal height [m].

    Returns
    -------
    ndarray, shape (..., 3)
        ``(X, Y, Z)``.
    """
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    alt = np.asarray(alt, dtype=float)
    n = A / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)  # prime-vertical radius of curvature
    return np.stack([(n + alt) * np.cos(lat) * np.cos(lon),
                     (n + alt) * np.cos(lat) * np.sin(lon),
                     (n * (1.0 - E2) + alt) * np.sin(lat)], axis=-1)


def ecef_to_geodetic(xyz):
    """Geodetic latitude, longitude [deg] and height [m] of ECEF points ``(..., 3)`` [m]."""
    xyz = np.asarray(xyz, dtype=float)
    x, y, z = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    lon = np.arctan2(y, x)
    p = np.hypot(x, y)
    b = A * (1.0 - F)
    ep2 = (A * A - b * b) / (b * b)
    u = np.arctan2(z * A, p * b)  # Bowring's parametric latitude, then Newton refinement
    lat = np.arctan2(z + ep2 * b * np.sin(u) ** 3, p - E2 * A * np.cos(u) ** 3)
    for _ in range(3):
        n = A / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)
        alt = p / np.cos(lat) - n
        lat = np.arctan2(z, p * (1.0 - E2 * n / (n + alt)))
    n = A / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)
    alt = p / np.cos(lat) - n
    return np.degrees(lat), np.degrees(lon), alt


def _ned_rotation(lat_deg, lon_deg):
    """Rows are the north, east and down unit vectors at the point, in ECEF."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    return np.array([[-sl * co, -sl * so, cl],
                     [-so, co, 0.0],
                     [-cl * co, -cl * so, -sl]])


def geodetic_to_ned(lat_deg, lon_deg, alt, origin):
    """Local NED coordinates [m] of geodetic points relative to ``origin``.

    Parameters
    ----------
    lat_deg, lon_deg : array_like
        Geodetic latitude and longitude [deg] (WGS-84).
    alt : array_like
        Height above the ellipsoid [m] (a height above mean sea level gives the same
        NED coordinates to within the geoid's slope over the test area).
    origin : tuple of float
        ``(lat_deg, lon_deg, alt)`` of the frame's origin.

    Returns
    -------
    ndarray, shape (..., 3)
        ``(north, east, down)`` [m].
    """
    d = geodetic_to_ecef(lat_deg, lon_deg, alt) - geodetic_to_ecef(*origin)
    return d @ _ned_rotation(origin[0], origin[1]).T


def ned_to_geodetic(ned, origin):
    """Geodetic latitude, longitude [deg] and height [m] of NED points ``(..., 3)`` [m].

    The inverse of :func:`geodetic_to_ned` for the same ``origin``.
    """
    xyz = np.asarray(ned, dtype=float) @ _ned_rotation(origin[0], origin[1])
    return ecef_to_geodetic(xyz + geodetic_to_ecef(*origin))
