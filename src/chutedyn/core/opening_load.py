"""Pflanz's opening load: the closed form of a canopy's opening in a fill time.

Pflanz's method (as presented in Knacke, *Parachute Recovery Systems Design Manual*, NWC
TP 6575, 1991, Sec. 5): the canopy's drag area grows over the fill time ``t_f`` from
line stretch, where the system of mass ``m`` flies at ``v_s``; gravity is neglected, so
along the flight path ``m dv/dt = -(1/2) rho v^2 CdS(t)`` at a constant density
``rho``. Then ``d(1/v)/dt = rho CdS(t) / (2 m)`` integrates to

    1/v = 1/v_s + rho / (2 m) integral_0^t CdS dt'.

With the drag area's growth of this package's deployment stages
(:func:`chutedyn.simulation.multibody.physics.area_fraction`),
``CdS = CdS_1 (r + (1 - r) tau^j)`` for ``tau = t / t_f`` in ``[0, 1]``, ``r`` the drag area
at the start over the drag area ``CdS_1`` at the end and ``j >= 1``, the integral is
``CdS_1 t_f G(tau)`` with ``G = r tau + (1 - r) tau^(j + 1) / (j + 1)``, and the force
``F = (1/2) rho v^2 CdS`` over the drag at line-stretch speed of the full drag area is

    F / ((1/2) rho v_s^2 CdS_1) = (r + (1 - r) tau^j) / (1 + G(tau) / A)^2,

with the ballistic mass ratio ``A = 2 m / (rho CdS_1 v_s t_f)`` (the ballistic parameter of
Pflanz's method in Knacke's manual, written with the mass ``m = W / g``). The opening-load
factor ``X_1`` is the largest value over the fill: 1 for an infinitely heavy system
(``A -> inf``, the speed does not fall), smaller the more the speed falls before the canopy
is open. The
relation is derived here under Pflanz's assumptions (no gravity, a massless canopy, the
drag the force on the system), for this package's growth law; for ``r = 0`` it is
Pflanz's power law of the drag area in time. With ``t_f = n D_0 / v_s``
(:class:`chutedyn.model.params.DeploymentStage`), ``A = 2 m / (rho CdS_1 n D_0)`` does not
depend on the speed.
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.errors import ChutedynError

#: Points of the grid over ``tau`` in ``[0, 1]`` on which :func:`opening_load_factor`
#: brackets the largest force before its bounded refinement.
GRID = 401


def ballistic_mass_ratio(mass, density, drag_area, speed, fill_time):
    """Knacke's (Pflanz's) ballistic mass ratio ``A = 2 m / (rho CdS_1 v_s t_f)`` [-]
    (Knacke, NWC TP 6575, 1991, Sec. 5; written with the mass ``m = W / g``).

    Parameters
    ----------
    mass : array_like
        Mass the canopy decelerates, ``m`` [kg].
    density : array_like
        Air density ``rho`` [kg/m^3].
    drag_area : array_like
        Drag area at the end of the fill, ``CdS_1`` [m^2].
    speed : array_like
        Speed at the start of the fill (line stretch), ``v_s`` [m/s].
    fill_time : array_like
        Fill time ``t_f`` [s].
    """
    return 2.0 * np.asarray(mass) / (np.asarray(density) * np.asarray(drag_area)
                                     * np.asarray(speed) * np.asarray(fill_time))


def _check(mass_ratio, exponent, initial_fraction):
    """Refuse a ratio <= 0, an exponent < 1 or a start fraction outside ``[0, 1)``."""
    if not np.all(np.asarray(mass_ratio) > 0.0):
        raise ChutedynError(f"Pflanz's opening load: mass_ratio = {mass_ratio!r} is not "
                            "allowed: must be > 0 (finite or inf)")
    if not exponent >= 1.0:
        raise ChutedynError(f"Pflanz's opening load: exponent = {exponent!r} is not allowed: "
                            "must be >= 1")
    if not 0.0 <= initial_fraction < 1.0:
        raise ChutedynError(f"Pflanz's opening load: initial_fraction = {initial_fraction!r} "
                            "is not allowed: must be in [0, 1)")


def opening_force(tau, mass_ratio, exponent=1.0, initial_fraction=0.0):
    """Force over the fill, ``F / ((1/2) rho v_s^2 CdS_1)`` [-]: Pflanz's method (Knacke,
    NWC TP 6575, 1991, Sec. 5), derived here for this package's growth law (module
    docstring).

    Parameters
    ----------
    tau : array_like
        Time from the start of the fill over the fill time, ``t / t_f``, in ``[0, 1]``.
    mass_ratio : array_like
        Ballistic mass ratio ``A`` [-] (:func:`ballistic_mass_ratio`), > 0; broadcast
        against ``tau``.
    exponent : float
        ``j`` of the growth ``tau^j`` [-], >= 1.
    initial_fraction : float
        ``r``, the drag area at the start over that at the end [-], in ``[0, 1)``.

    Returns
    -------
    ndarray
        The force at ``tau``; the speed over ``v_s`` is its square root over the drag
        area's fraction ``r + (1 - r) tau^j``.
    """
    _check(mass_ratio, exponent, initial_fraction)
    tau = np.asarray(tau, dtype=float)
    j, r = float(exponent), float(initial_fraction)
    area = r + (1.0 - r) * tau**j
    swept = r * tau + (1.0 - r) * tau ** (j + 1.0) / (j + 1.0)
    return area / (1.0 + swept / np.asarray(mass_ratio, dtype=float)) ** 2


def opening_load_factor(mass_ratio, exponent=1.0, initial_fraction=0.0):
    """Pflanz's opening-load factor ``X_1`` (Knacke, NWC TP 6575, 1991, Sec. 5): the
    largest :func:`opening_force` over the fill, ``tau`` in ``[0, 1]`` [-].

    The largest value on a grid of :data:`GRID` points, refined by a bounded scalar
    maximisation between the grid point's neighbours.

    Parameters
    ----------
    mass_ratio : array_like
        Ballistic mass ratio ``A`` [-], > 0 (:func:`ballistic_mass_ratio`).
    exponent : float
        ``j`` of the growth [-], >= 1.
    initial_fraction : float
        ``r``, the drag area at the start over that at the end [-], in ``[0, 1)``.

    Returns
    -------
    X1, tau : ndarray
        The factor and the ``tau`` of the largest force, shaped as ``mass_ratio``.
    """
    from scipy.optimize import minimize_scalar  # here: 0.3 s to import, and a multibody
    # run or a Monte Carlo worker imports this module without a deployment to size

    _check(mass_ratio, exponent, initial_fraction)
    ratios = np.asarray(mass_ratio, dtype=float)
    grid = np.linspace(0.0, 1.0, GRID)
    factor, where = np.empty(ratios.shape), np.empty(ratios.shape)
    for idx, a in np.ndenumerate(ratios):
        values = opening_force(grid, a, exponent, initial_fraction)
        best = int(np.argmax(values))
        lo, hi = grid[max(best - 1, 0)], grid[min(best + 1, GRID - 1)]
        found = minimize_scalar(lambda s, a=a: -opening_force(s, a, exponent,
                                                              initial_fraction),
                                bounds=(lo, hi), method="bounded",
                                options={"xatol": 1e-12})
        if -found.fun > values[best]:
            factor[idx], where[idx] = -found.fun, found.x
        else:
            factor[idx], where[idx] = values[best], grid[best]
    return factor, where
