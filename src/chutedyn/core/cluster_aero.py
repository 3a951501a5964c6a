"""The effective normal-force curve of a parachute cluster in its swing plane (Eqs. 17-19).

The paper treats the cluster as one effective parachute in the pendulum plane (Sec. II,
Fig. 2c: "C_N ... of the two parachutes in the plane that is parallel to the wind
direction"). A canopy flown out by ``psi`` from the cluster axis does not see the
cluster's angle of attack: each canopy sees its own, and the cluster's normal force is the
sum of theirs. This module computes that sum for a rigid cluster in a steady relative
wind, as a pure function of the canopies' own curve.

Geometry (one frame for the whole module): ``a`` the cluster axis, from the canopies'
centroid towards the capsule (the paper's b1); ``p`` the normal to it in the swing plane
(the paper's b3); ``s`` the normal to the swing plane (b2). The relative wind makes the
angle ``alpha`` with ``a`` in the swing plane, ``u = cos(alpha) a + sin(alpha) p``.
Canopy ``i`` sits at azimuth ``phi_i`` about the axis, measured in the plane normal to
``a`` from ``p`` towards ``s``; its riser direction (canopy to capsule) is

    c1_i = cos(psi) a - sin(psi) [cos(phi_i) p + sin(phi_i) s].

Its total angle of attack is ``alpha_i = arccos(u . c1_i)`` and, with ``n_i`` the unit
normal part of ``u`` (as in the multibody model, docs/multibody.md), its force per unit
dynamic pressure and area is ``f_i = -C_A(alpha_i) c1_i - C_N(alpha_i) n_i``
(Eqs. 17-18 per canopy). The cluster's coefficients are the averages over the ``n``
canopies, signed as the paper's for one parachute (Eq. 18: normal force ``-n q S C_N p``):

    C_N,cl = -<f_i . p>,   C_A,cl = -<f_i . a>,   C_Y,cl = -<f_i . s>.

Closed forms (the tests check them): one canopy on the axis gives its own curve; two
canopies *in* the swing plane (``phi = 0, pi``) see ``alpha +/- psi`` and give
``C_N,cl = cos(psi) [C_N(alpha+psi) + C_N(alpha-psi)]/2`` plus
``sin(psi) [C_A(alpha-psi) - C_A(alpha+psi)]/2``; two canopies *across* it
(``phi = +/- pi/2``) both see ``alpha_t = arccos(cos(alpha) cos(psi))`` and give
``C_N,cl = C_N(alpha_t) sin(alpha) / sin(alpha_t)`` (the calibration of
:func:`chutedyn.core.aero_models.canopy_model`); three or more average over azimuth.

The unsteady term (Eq. 19's ``C_N_alpha_dot alpha_dot``, applied by the multibody model to
each canopy with the rate at which its riser turns away from its wind) enters the
cluster's normal force through the factor :func:`rate_factor`: a rotation of the rigid
cluster that changes ``alpha`` at the rate ``alpha_dot`` turns canopy ``i``'s angle at
``(d alpha_i / d alpha) alpha_dot``, so the cluster sees ``C_N_alpha_dot D(alpha)`` with
``D = <(d alpha_i / d alpha)(n_i . p)>`` (1 for one canopy).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.core.aero_models import AeroModel
from chutedyn.core.signals import upward_crossing_indices

#: Smallest ``sin(alpha_i)`` for which a canopy's normal direction is defined (the
#: multibody model's own threshold): below it the canopy's normal force is left out.
NORMAL_EPS = 1e-12


def regular_azimuths(n: int, clocking: float = 0.0) -> np.ndarray:
    """Azimuths of ``n`` equally spaced canopies from the swing plane [rad] (Fig. 2b).

    ``clocking + 2 pi i / n`` for ``i = 0 .. n-1``: with ``clocking = 0`` canopy 1 lies in
    the swing plane (on the ``+p`` side, the paper's b3).

    Raises
    ------
    ChutedynError
        If ``n`` is not a whole number >= 1 or ``clocking`` is not finite.
    """
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ChutedynError(f"canopy count {n!r} is not allowed: must be a whole number >= 1")
    if not np.isfinite(clocking):
        raise ChutedynError(f"clocking {clocking!r} is not allowed: must be a finite angle")
    return clocking + 2.0 * np.pi * np.arange(int(n)) / int(n)


def _geometry(alpha, flyout, azimuth, spin=0.0):
    """Riser directions, winds and per-canopy angles on the grid ``alpha x canopies``.

    The wind of canopy ``i`` is ``u + spin x_i a`` (per unit airspeed), ``x_i = sin(psi)
    cos(phi_i)`` its offset in the swing plane per unit riser length (:func:`cluster_loads`).
    """
    alpha = np.asarray(alpha, dtype=float)[..., None]
    phi = np.asarray(azimuth, dtype=float)
    cp, sp = np.cos(flyout), np.sin(flyout)
    x = sp * np.cos(phi)
    c1 = np.stack([np.full(phi.shape, cp), -x, -sp * np.sin(phi)], axis=-1)
    axial = np.cos(alpha) + spin * x
    u = np.stack([axial, np.broadcast_to(np.sin(alpha), axial.shape),
                  np.zeros_like(axial)], axis=-1)
    ua = np.sum(u * c1, axis=-1)
    perp = u - ua[..., None] * c1
    speed2 = np.sum(u * u, axis=-1)
    sin_i = np.linalg.norm(perp, axis=-1)
    alpha_i = np.arctan2(sin_i, ua)
    ok = sin_i > NORMAL_EPS * np.sqrt(speed2)
    normal = np.where(ok[..., None], perp / np.where(ok, sin_i, 1.0)[..., None], 0.0)
    return c1, x, speed2, sin_i, alpha_i, normal, ok


def _check(flyout, azimuth):
    if not (np.isfinite(flyout) and 0.0 <= flyout < np.pi / 2):
        raise ChutedynError(f"flyout {flyout!r} is not allowed: must be an angle in [0, 90) deg")
    phi = np.asarray(azimuth, dtype=float)
    if phi.ndim != 1 or phi.size < 1 or not np.all(np.isfinite(phi)):
        raise ChutedynError("azimuth must be a list of at least one finite angle [rad]")


def canopy_angles(alpha, flyout: float, azimuth) -> np.ndarray:
    """Each canopy's total angle of attack ``alpha_i`` [rad] (Eq. 22 per canopy, module
    docstring).

    Parameters
    ----------
    alpha : array_like
        The cluster's angle of attack in the swing plane [rad], any shape.
    flyout : float
        ``psi`` [rad], in [0, pi/2).
    azimuth : array_like, shape (n,)
        The canopies' azimuths from the swing plane [rad] (:func:`regular_azimuths`).

    Returns
    -------
    ndarray, shape ``alpha.shape + (n,)``
    """
    _check(flyout, azimuth)
    return _geometry(alpha, flyout, azimuth)[4]


def cluster_loads(model: AeroModel, alpha, flyout: float, azimuth, spin: float = 0.0):
    """The cluster's force and moment coefficients, optionally while it turns.

    ``spin`` is a rotation of the rigid cluster about ``s`` through the canopies'
    centroid, made dimensionless as ``Omega = theta_dot l / V`` (``l`` the riser length,
    ``V`` the airspeed): canopy ``i``, at ``l x_i`` from the centroid in the swing plane
    (``x_i = sin(psi) cos(phi_i)``), then meets the air ``Omega x_i V`` faster along the
    axis, so its dynamic pressure and angle of attack change. (The translation of the
    centroid by the swing, the paper's induced angle ``L_C theta_dot / V`` of Eq. 23, is
    a change of ``alpha`` and is not part of ``spin``.)

    Parameters
    ----------
    model : AeroModel
        One canopy's ``C_N(alpha), C_A(alpha)`` (:mod:`chutedyn.core.aero_models`).
    alpha : array_like
        The cluster's angle of attack in the swing plane [rad], any shape.
    flyout : float
        ``psi`` [rad], in [0, pi/2).
    azimuth : array_like, shape (n,)
        The canopies' azimuths from the swing plane [rad].
    spin : float
        ``Omega`` (dimensionless); 0 for the steady cluster.

    Returns
    -------
    C_N, C_A, C_Y, C_m : ndarray, shape of ``alpha``
        Per canopy (averages over the cluster; Eqs. 17-18 multiply the forces by
        ``n q S``), signed as in the module docstring; ``C_m`` the moment about ``s``
        through the centroid, positive in the sense of ``theta`` (the paper's b2), per
        ``n q S l``.
    """
    _check(flyout, azimuth)
    c1, x, speed2, sin_i, alpha_i, normal, ok = _geometry(alpha, flyout, azimuth, spin)
    cn, ca = model(alpha_i)
    cn = np.where(ok, cn, 0.0)
    force = speed2[..., None] * (-ca[..., None] * c1 - cn[..., None] * normal)
    mean = force.mean(axis=-2)
    # moment about s of f_i at l x_i p: in the right-handed frame (a, s, p), x_i f_a
    moment = (x * force[..., 0]).mean(axis=-1)
    return -mean[..., 1], -mean[..., 0], -mean[..., 2], moment


def cluster_coefficients(model: AeroModel, alpha, flyout: float, azimuth):
    """The steady cluster's normal, axial and side force coefficients in the swing plane.

    :func:`cluster_loads` without spin, forces only: the cluster's ``C_N`` and ``C_A`` of
    Eqs. 17-18 as a function of its angle of attack (Fig. 1's curve for the cluster).

    Parameters
    ----------
    model : AeroModel
        One canopy's ``C_N(alpha), C_A(alpha)`` (:mod:`chutedyn.core.aero_models`).
    alpha : array_like
        The cluster's angle of attack in the swing plane [rad], any shape.
    flyout : float
        ``psi`` [rad], in [0, pi/2).
    azimuth : array_like, shape (n,)
        The canopies' azimuths from the swing plane [rad].

    Returns
    -------
    C_N, C_A, C_Y : ndarray, shape of ``alpha``
        Per canopy, signed as in the module docstring.
    """
    return cluster_loads(model, alpha, flyout, azimuth)[:3]


def rate_factor(alpha, flyout: float, azimuth) -> np.ndarray:
    """The factor ``D(alpha)`` by which the canopies' unsteady term reaches the cluster.

    ``D = <(d alpha_i / d alpha) (n_i . p)>`` (module docstring): a canopy unsteady
    derivative ``C_N_alpha_dot`` acts on the cluster as ``C_N_alpha_dot D`` (Eq. 19). One
    canopy on the axis has ``D = 1``; two across the swing plane
    ``D = cos(psi) sin^2(alpha) / sin^2(alpha_t)``.

    Returns
    -------
    ndarray, shape of ``alpha``
        Dimensionless.
    """
    _check(flyout, azimuth)
    alpha = np.asarray(alpha, dtype=float)
    c1, x, speed2, sin_i, alpha_i, normal, ok = _geometry(alpha, flyout, azimuth)
    # d(u . c1_i)/d alpha = -sin(alpha_i) d alpha_i / d alpha
    a = alpha[..., None]
    du_dot_c1 = -np.sin(a) * c1[..., 0] + np.cos(a) * c1[..., 1]
    dalpha_i = -du_dot_c1 / np.where(ok, sin_i, 1.0)
    return np.where(ok, dalpha_i * normal[..., 1], 0.0).mean(axis=-1)


def spin_derivatives(model: AeroModel, alpha: float, flyout: float, azimuth,
                     step: float = 1e-4) -> tuple[float, float]:
    """``(d C_N / d Omega, d C_m / d Omega)`` of :func:`cluster_loads` at ``Omega = 0``:
    the spread of the canopies' rate terms beside the paper's Eq. 25.

    Central differences with ``step``. Both vanish when no canopy is offset in the swing
    plane (one canopy; two across it); for three or more equally spaced canopies
    ``sum(x_i^2) = n sin^2(psi) / 2`` whatever the clocking, so a cluster of three always
    has them.

    Returns
    -------
    (float, float)
        Dimensionless (``Omega = theta_dot l / V``).
    """
    up = cluster_loads(model, alpha, flyout, azimuth, step)
    down = cluster_loads(model, alpha, flyout, azimuth, -step)
    return (float((up[0] - down[0]) / (2 * step)), float((up[3] - down[3]) / (2 * step)))


class ClusterTrim(NamedTuple):
    """A stable trim of the cluster's effective curve (:func:`cluster_trims`).

    Attributes
    ----------
    alpha : float
        Where ``C_N,cl = 0`` with a positive slope [rad].
    slope : float
        ``d C_N,cl / d alpha`` there, the cluster's ``C_N_alpha`` [1/rad].
    axial, side : float
        ``C_A,cl`` and ``C_Y,cl`` there.
    moment : float
        ``C_m`` there (:func:`cluster_loads`): a steady couple when the canopies' axial
        forces differ.
    rate : float
        :func:`rate_factor` there.
    spin_normal, spin_moment : float
        :func:`spin_derivatives` there.
    canopy_alpha : ndarray
        Each canopy's angle of attack there [rad].
    """

    alpha: float
    slope: float
    axial: float
    side: float
    moment: float
    rate: float
    spin_normal: float
    spin_moment: float
    canopy_alpha: np.ndarray


def cluster_trims(model: AeroModel, flyout: float, azimuth, *, limit: float = np.radians(60.0),
                  points: int = 721) -> list[ClusterTrim]:
    """The stable trims of the cluster's effective curve in ``[-limit, limit]`` [rad]: the
    cluster's ``alpha_0`` and ``C_N_alpha`` of Eq. 19.

    Zeros of :func:`cluster_coefficients`' ``C_N`` where it turns from ``<= 0`` to ``> 0``
    on a grid of ``points`` angles, refined by regula falsi (Illinois); the slope by
    central differences (step 1e-6 rad). A curve that is zero over a band (the shipped
    ``stable`` table below 8 deg) gives the band's upper edge.

    Returns
    -------
    list of ClusterTrim
        Sorted by ``alpha``; empty if the curve has no stable zero there.
    """
    grid = np.linspace(-limit, limit, points)
    cn = cluster_coefficients(model, grid, flyout, azimuth)[0]

    def f(a):
        return float(cluster_coefficients(model, a, flyout, azimuth)[0])

    out = []
    for k in upward_crossing_indices(cn):
        lo, hi, flo, fhi = grid[k], grid[k + 1], cn[k], cn[k + 1]
        root = lo if flo == 0 else None
        for _ in range(100 if root is None else 0):  # regula falsi, Illinois variant
            mid = hi - fhi * (hi - lo) / (fhi - flo)
            fm = f(mid)
            if fm == 0 or hi - lo < 1e-12:
                root = mid
                break
            if (fm > 0) == (fhi > 0):
                hi, fhi = mid, fm
                flo *= 0.5
            else:
                lo, flo = mid, fm
                fhi *= 0.5
        root = 0.5 * (lo + hi) if root is None else root
        h = 1e-6
        slope = (f(root + h) - f(root - h)) / (2 * h)
        _, ca, cy, cm = cluster_loads(model, root, flyout, azimuth)
        spin_n, spin_m = spin_derivatives(model, root, flyout, azimuth)
        out.append(ClusterTrim(float(root), float(slope), float(ca), float(cy), float(cm),
                               float(rate_factor(root, flyout, azimuth)), spin_n, spin_m,
                               canopy_angles(root, flyout, azimuth)))
    return out
