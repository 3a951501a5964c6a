"""Air density and wind as functions of altitude, tabulated for the compiled core.

The multibody model reads the environment from one table on a uniform altitude grid
(:class:`EnvironmentTable`): density and the three wind components in N, linearly
interpolated by :func:`environment_at` (compiled with numba, callable from Python).
Three density models fill it:

- the US Standard Atmosphere 1976 from the ``ambiance`` library (geometric altitude);
- a constant density (the paper's Sec. IV.B runs, ``rho = 2 q_inf / V_inf^2``);
- a table against altitude, e.g. a sounding's ``rho = p / (R T)`` (:func:`sounding_density`).

Altitude ``h`` is height above the ground point O, ``h = -r . n3`` (n3 points down).
SI units: m, kg/m^3, m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from chutedyn.base.compiled import kernel
from chutedyn.base.errors import ChutedynError

#: Density of the US Standard Atmosphere 1976 at sea level (h = 0) [kg/m^3].
SEA_LEVEL_DENSITY = 1.225

#: Spacing of the environment table's altitude grid [m] (:func:`make_environment`).
TABLE_STEP = 5.0

#: Altitude range of the US Standard Atmosphere 1976 in ``ambiance`` [m].
US1976_RANGE = (-5004.0, 81020.0)

#: Specific gas constant of dry air [J/(kg K)] (US Standard Atmosphere 1976:
#: R* / M_0 = 8314.32 / 28.9644).
DRY_AIR_GAS_CONSTANT = 287.053


def sounding_density(pressure, temperature):
    """Density of dry air ``rho = p / (R T)`` [kg/m^3], the ideal-gas law with
    :data:`DRY_AIR_GAS_CONSTANT`, the US Standard Atmosphere 1976's (humidity neglected:
    water vapour at 20 g/kg lowers the density by about 1 %).

    Parameters
    ----------
    pressure : array_like
        Static pressure [Pa].
    temperature : array_like
        Absolute temperature [K].
    """
    return np.asarray(pressure, dtype=float) / (
        DRY_AIR_GAS_CONSTANT * np.asarray(temperature, dtype=float))


def us1976_density(h):
    """Density of the US Standard Atmosphere 1976 at geometric altitude ``h`` [kg/m^3].

    Parameters
    ----------
    h : array_like
        Geometric altitude [m], within :data:`US1976_RANGE`.

    Raises
    ------
    ChutedynError
        If an altitude is outside the model's range.
    """
    from ambiance import Atmosphere

    h = np.asarray(h, dtype=float)
    if np.any(h < US1976_RANGE[0]) or np.any(h > US1976_RANGE[1]):
        raise ChutedynError(f"altitude outside the US Standard Atmosphere 1976 range "
                            f"{US1976_RANGE[0]:g} m to {US1976_RANGE[1]:g} m")
    return Atmosphere(h).density.reshape(h.shape)


def us1976_altitude(rho: float) -> float:
    """Geometric altitude [m] at which the US Standard Atmosphere 1976 has density ``rho``
    [kg/m^3] (the inverse of :func:`us1976_density` within :data:`US1976_RANGE`).

    Raises
    ------
    ChutedynError
        If ``rho`` is outside the densities of that range.
    """
    from ambiance import Atmosphere

    hi, lo = (float(us1976_density(h)) for h in US1976_RANGE)
    if not lo <= rho <= hi:
        raise ChutedynError(f"air density {rho:.6g} kg/m^3 is outside the US Standard "
                            f"Atmosphere 1976's {lo:.4g} .. {hi:.4g} kg/m^3")
    return float(Atmosphere.from_density(rho).h[0])


@lru_cache(maxsize=16)
def table_grid(h0: float, dh: float, n: int) -> np.ndarray:
    """The altitudes ``h0 + dh k``, ``k = 0 .. n - 1``, of an environment table, read-only
    (cached: a Monte Carlo run builds one table per sample on one grid)."""
    grid = h0 + dh * np.arange(n)
    grid.setflags(write=False)
    return grid


@lru_cache(maxsize=16)
def _us1976_on_grid(h0: float, dh: float, n: int) -> np.ndarray:
    """:func:`us1976_density` on :func:`_grid`, read-only.

    Cached: tabulating the 1976 model costs about a millisecond, more than a trim, and a
    Monte Carlo run builds one model per sample on the same grid.
    """
    rho = us1976_density(table_grid(h0, dh, n))
    rho.setflags(write=False)
    return rho


@dataclass(frozen=True, eq=False)
class EnvironmentTable:
    """Density and wind on a uniform altitude grid (the compiled core's environment).

    Attributes
    ----------
    h0 : float
        Lowest altitude of the grid [m].
    dh : float
        Grid spacing [m].
    values : ndarray, shape (n, 4)
        Columns: density [kg/m^3] and wind velocity components along n1, n2, n3 [m/s]
        (the velocity of the air in N). Beyond the grid the end rows hold.
    steady_wind : bool
        The wind is the same at every altitude (calm or a constant vector).
    """

    h0: float
    dh: float
    values: np.ndarray
    steady_wind: bool = False

    def at(self, h):
        """``(rho, w1, w2, w3)`` at altitude ``h`` [m] (scalar), by linear interpolation."""
        return np.array(environment_at.py_func(float(h), self.h0, self.dh, self.values))

    def density(self, h) -> np.ndarray:
        """Density [kg/m^3] at altitudes ``h`` [m] (array), the rule of :func:`environment_at`."""
        grid = table_grid(self.h0, self.dh, self.values.shape[0])
        return np.interp(np.asarray(h, dtype=float), grid, self.values[:, 0])


#: Bottom of the environment table's default grid [m] (:func:`make_environment`).
TABLE_BOTTOM = -200.0


def us1976_grid() -> tuple[float, float, int]:
    """``(h0, dh, n)``: the default grid of :func:`make_environment` (:data:`TABLE_BOTTOM`,
    :data:`TABLE_STEP`) up to the top of the US Standard Atmosphere 1976 in ambiance
    (:data:`US1976_RANGE`), the grid on which the model layer ships its density
    (:func:`chutedyn.model.us1976_table.us1976_table`)."""
    return TABLE_BOTTOM, TABLE_STEP, int((US1976_RANGE[1] - TABLE_BOTTOM) // TABLE_STEP) + 1


def make_environment(density: str, *, rho=None, wind=None, h_max=12000.0, dh=TABLE_STEP,
                     h_min=TABLE_BOTTOM, us1976=None) -> EnvironmentTable:
    """Tabulate the density model and the wind on a uniform grid.

    Parameters
    ----------
    density : {"constant", "us1976"} or (h, rho) arrays
        The density model, or a table of densities ``rho`` [kg/m^3] at increasing
        altitudes ``h`` [m], linearly interpolated (end values held outside).
    rho : float, optional
        The density of ``"constant"`` [kg/m^3].
    wind : None, sequence of 3 floats, or (h, w) arrays
        ``None`` for calm air; a constant wind velocity ``(w1, w2, w3)`` in N [m/s]; or a
        table ``(h, w)`` with altitudes ``h`` [m] (increasing) and ``w`` of shape
        ``(len(h), 3)`` [m/s], linearly interpolated (end values held outside).
    h_max, dh, h_min : float
        Grid top, spacing and bottom [m]. The default spacing keeps the interpolation
        error of the 1976 density below 3e-7 relative.
    us1976 : (float, float, ndarray), optional
        ``(h0, dh, rho)``: the 1976 density :func:`us1976_density` already tabulated at
        the altitudes ``h0 + dh k`` (the model layer's shipped table, which spares a run
        ambiance's import and the tabulation). Used for ``"us1976"`` where its grid is
        this table's and reaches ``h_max``; otherwise the model is tabulated here.

    Returns
    -------
    EnvironmentTable
    """
    # the points h_min + dh k up to the first at or above h_max (np.arange's count)
    grid = (float(h_min), float(dh), math.ceil((h_max + dh - h_min) / dh))
    h = table_grid(*grid)
    if isinstance(density, tuple):
        rho_h = _table_on_grid(h, density, 1, "density")[:, 0]
        if not np.all(rho_h > 0):
            raise ChutedynError("a density table must hold densities > 0")
    elif density == "constant":
        if rho is None or not np.isfinite(rho) or rho <= 0:
            raise ChutedynError(f"constant density needs a finite density > 0, not {rho!r}")
        rho_h = np.full(h.shape, float(rho))
    elif density == "us1976":
        given = us1976 is not None and us1976[:2] == grid[:2] and us1976[2].size >= grid[2]
        rho_h = us1976[2][:grid[2]] if given else _us1976_on_grid(*grid)
    else:
        raise ChutedynError(f"density model {density!r} is not known; use 'constant', "
                            f"'us1976' or a table (h, rho)")
    values = np.empty((h.size, 4))
    values[:, 0] = rho_h
    w = wind_on_grid(h, wind)
    values[:, 1:] = w
    values.setflags(write=False)
    return EnvironmentTable(float(h[0]), float(dh), values,
                            steady_wind=wind is None or w.ndim == 1)


def wind_on_grid(h, wind):
    """Wind velocity ``(n, 3)`` [m/s] at altitudes ``h`` (the wind of Sec. II, Fig. 2a).

    ``wind`` is a :func:`make_environment` spec: None, a constant vector or a table. A
    constant wind comes back as that vector, shape ``(3,)``, which broadcasts to every
    altitude.
    """
    if wind is None:
        return np.zeros((h.size, 3))
    if isinstance(wind, tuple) and len(wind) == 2 and np.ndim(wind[1]) == 2:
        return _table_on_grid(h, wind, 3, "wind")
    w = np.asarray(wind, dtype=float)
    if w.shape != (3,) or not all(map(math.isfinite, w.tolist())):
        raise ChutedynError(f"a constant wind is three finite components, not {wind!r}")
    return w


def _table_on_grid(h, table, width: int, what: str) -> np.ndarray:
    """The columns ``(n, width)`` of the table ``(h_t, values)`` interpolated at altitudes
    ``h`` [m] (end values held), after checking its shape and numbers."""
    ht, v = (np.asarray(a, dtype=float) for a in table)
    v = v.reshape(-1, width) if v.ndim == 1 and width == 1 else v
    if ht.ndim != 1 or v.shape != (ht.size, width) or ht.size < 2 or np.any(np.diff(ht) <= 0):
        raise ChutedynError(f"a {what} table needs increasing altitudes and {width} "
                            f"value{'s' if width > 1 else ''} per altitude")
    if not (np.all(np.isfinite(ht)) and np.all(np.isfinite(v))):
        raise ChutedynError(f"a {what} table must hold finite numbers")
    return np.column_stack([np.interp(h, ht, v[:, k]) for k in range(width)])


@kernel()
def environment_at(h, h0, dh, values):
    """Interpolate the environment table at altitude ``h``.

    Returns
    -------
    (float, float, float, float)
        ``(rho, w1, w2, w3)``; outside the grid the end rows hold.
    """
    n = values.shape[0]
    s = (h - h0) / dh
    if s <= 0.0:
        return values[0, 0], values[0, 1], values[0, 2], values[0, 3]
    k = int(s)
    if k >= n - 1:
        return values[n - 1, 0], values[n - 1, 1], values[n - 1, 2], values[n - 1, 3]
    f = s - k
    a = values[k]
    b = values[k + 1]
    return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]),
            a[3] + f * (b[3] - a[3]))


@kernel()
def density_slope_at(h, h0, dh, values):
    """Slope ``d rho / d h`` [kg/m^4] of :func:`environment_at`'s interpolated density at
    altitude ``h`` [m]: the slope of the table's segment there (a node takes the segment
    above it); 0 outside the grid, where the end rows hold."""
    n = values.shape[0]
    s = (h - h0) / dh
    if s < 0.0:
        return 0.0
    k = int(s)
    if k >= n - 1:
        return 0.0
    return (values[k + 1, 0] - values[k, 0]) / dh
