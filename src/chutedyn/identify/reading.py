"""Read a trajectory file (CSV or Parquet) into SI arrays in a local NED frame."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ChutedynError
from ..files import read_text
from ..units import ureg
from .columns import BodyColumns, ColumnMap, split_header
from .geodetic import geodetic_to_ned


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Capsule and cluster positions on a common time base, SI, local NED.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time [s], strictly increasing: the file's numbers, or seconds since the first
        sample for date-time text.
    capsule, canopy : ndarray, shape (n, 3)
        North, east, down positions [m] of the capsule P_L and of the cluster point P_C
        (the centroid of the canopies).
    capsule_velocity, canopy_velocity : ndarray, shape (n, 3), or None
        Velocities [m/s] where the file has them.
    canopy_count : int
        Number of canopies averaged into ``canopy``.
    missing : int
        Rows dropped because a needed value was empty.
    source : str
        File name.
    """

    t: np.ndarray
    capsule: np.ndarray
    canopy: np.ndarray
    capsule_velocity: np.ndarray | None
    canopy_velocity: np.ndarray | None
    canopy_count: int
    missing: int
    source: str

    def __post_init__(self):
        for name in ("t", "capsule", "canopy", "capsule_velocity", "canopy_velocity"):
            value = getattr(self, name)
            if value is not None:
                arr = np.array(value, dtype=float)
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)

    @property
    def has_velocity(self) -> bool:
        """Whether velocities were read."""
        return self.capsule_velocity is not None


def read_table(path):
    """A :class:`pandas.DataFrame` of a ``.csv`` or ``.parquet`` file."""
    import pandas as pd

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".parquet", ".pq"):
        raise ChutedynError(f"{path}: unknown file type {suffix!r}; use .csv or .parquet")
    if not path.is_file():
        raise ChutedynError(f"{path}: no such file")
    try:
        if suffix == ".csv":
            return pd.read_csv(io.StringIO(read_text(path)))
        return pd.read_parquet(path)
    except (OSError, ValueError) as exc:
        raise ChutedynError(f"{path}: cannot read it: {exc}") from None


def read_trajectory(path, columns: ColumnMap | None = None) -> Trajectory:
    """Read capsule and canopy positions (and velocities) from a CSV or Parquet file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file; its suffix (``.csv``, ``.parquet``) chooses the reader.
    columns : ColumnMap, optional
        Which columns to read; ``None`` detects the default names
        (:meth:`ColumnMap.detect`).

    Returns
    -------
    Trajectory
        Geodetic positions are converted to NED about the first capsule sample (WGS-84,
        :mod:`chutedyn.identify.geodetic`). Rows with an empty needed value are dropped
        (counted in ``missing``); the canopies' centroid is taken where all are present.

    Raises
    ------
    ChutedynError
        If the file cannot be read, a named column is missing or not numeric, or time is
        not strictly increasing.
    """
    df = read_table(path)
    if len(df) == 0:
        raise ChutedynError(f"{path}: the file has no rows")
    cmap = columns or ColumnMap.detect(df.columns)
    reader = _Columns(df, cmap, str(path))
    t = reader.time()
    bodies = (cmap.capsule, *cmap.canopies)
    pos = [reader.position(b) for b in bodies]
    vel = [reader.velocity(b) for b in bodies] if cmap.has_velocity else []
    ok = np.isfinite(t) & np.all([np.all(np.isfinite(p), axis=1) for p in pos + vel], axis=0)
    if not np.any(ok):
        raise ChutedynError(f"{path}: no row has all of the time, capsule and canopy values")
    t = t[ok]
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0)) + 1
        raise ChutedynError(f"{path}: time is not strictly increasing: sample {i} has "
                            f"t = {t[i]:.6g} s after t = {t[i - 1]:.6g} s; sort the file "
                            "and remove repeated samples")
    pos = [p[ok] for p in pos]
    if cmap.geodetic:
        origin = tuple(pos[0][0])
        pos = [geodetic_to_ned(p[:, 0], p[:, 1], p[:, 2], origin) for p in pos]
    vel = [v[ok] for v in vel]
    return Trajectory(
        t=t, capsule=pos[0], canopy=np.mean(pos[1:], axis=0),
        capsule_velocity=vel[0] if vel else None,
        canopy_velocity=np.mean(vel[1:], axis=0) if vel else None,
        canopy_count=len(cmap.canopies), missing=int(np.count_nonzero(~ok)), source=str(path))


class _Columns:
    """Look up mapped columns of a DataFrame and convert them to SI."""

    def __init__(self, df, cmap: ColumnMap, source: str):
        self.df, self.cmap, self.source = df, cmap, source
        self.by_name = {}
        for h in df.columns:
            self.by_name.setdefault(str(h), h)
            self.by_name.setdefault(split_header(h)[0], h)

    def _header(self, name):
        try:
            return self.by_name[name]
        except KeyError:
            shown = ", ".join(repr(str(h)) for h in list(self.df.columns)[:12])
            raise ChutedynError(f"{self.source}: no column {name!r}; the file has [{shown}"
                                f"{', ...' if len(self.df.columns) > 12 else ''}]") from None

    def _numbers(self, name, default_unit, si_unit):
        import pandas as pd

        header = self._header(name)
        values = pd.to_numeric(self.df[header], errors="coerce").to_numpy(dtype=float)
        bad = self.df[header].notna().to_numpy() & ~np.isfinite(values)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ChutedynError(f"{self.source}: column {str(header)!r} row {i + 1} holds "
                                f"{self.df[header].iloc[i]!r}, not a number")
        unit = split_header(header)[1] or default_unit
        try:
            return ureg.Quantity(values, unit).to(si_unit).magnitude
        except Exception as exc:  # pint: undefined unit or wrong dimension
            raise ChutedynError(f"{self.source}: column {str(header)!r}: unit {unit!r} is not "
                                f"a unit of {si_unit} ({exc.__class__.__name__})") from None

    def time(self):
        import pandas as pd

        header = self._header(self.cmap.time)
        col = self.df[header]
        if self.cmap.time_unit == "datetime" or not pd.api.types.is_numeric_dtype(col):
            stamps = pd.to_datetime(col, errors="coerce", utc=True, format="ISO8601")
            bad = col.notna().to_numpy() & stamps.isna().to_numpy()
            if np.any(bad):
                i = int(np.argmax(bad))
                raise ChutedynError(f"{self.source}: time column {str(header)!r} row {i + 1} "
                                    f"holds {col.iloc[i]!r}, neither a number nor a date-time")
            ns = stamps.to_numpy(dtype="datetime64[ns]").astype("int64")
            seconds = (ns - ns[stamps.notna().to_numpy()].min()) * 1e-9
            return np.where(stamps.isna().to_numpy(), np.nan, seconds)
        return self._numbers(self.cmap.time, self.cmap.time_unit, "s")

    def position(self, body: BodyColumns):
        if body.geodetic:
            lat, lon, alt = body.position
            return np.stack([self._numbers(lat, self.cmap.angle_unit, "deg"),
                             self._numbers(lon, self.cmap.angle_unit, "deg"),
                             self._numbers(alt, self.cmap.length_unit, "m")], axis=1)
        return np.stack([self._numbers(c, self.cmap.length_unit, "m") for c in body.position],
                        axis=1)

    def velocity(self, body: BodyColumns):
        return np.stack([self._numbers(c, self.cmap.velocity_unit, "m/s")
                         for c in body.velocity], axis=1)
