"""Read a trajectory file (CSV or Parquet) into SI arrays in a local NED frame."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.files import read_text
from chutedyn.base.units import QuantityError, unit
from chutedyn.flight.identify.columns import BodyColumns, ColumnMap, split_header
from chutedyn.flight.identify.geodetic import geodetic_to_ned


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
        :mod:`chutedyn.flight.identify.geodetic`). Rows with an empty needed value are dropped
        (counted in ``missing``); the canopies' centroid is taken where all are present.

    Raises
    ------
    ChutedynError
        If the file cannot be read, has no rows, or a mapped column is missing, matched
        by more than one header, empty, or holds a value that is not a finite number (or
        date-time, for time), or time is not strictly increasing. A bad value is named
        as the file has it, at its line (CSV, the header is line 1) or row (Parquet, the
        first row is 1).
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
    reader.check_increasing(t, ok)
    t = t[ok]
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


#: SI unit of each unit field of a :class:`ColumnMap` (degrees for angles).
_MAP_UNITS = {"time_unit": "s", "length_unit": "m", "velocity_unit": "m/s", "angle_unit": "deg"}


def _to_si(values, name: str, si_unit: str):
    """``values`` in unit ``name`` converted to ``si_unit``, or ChutedynError naming it."""
    try:
        return (unit(name) * values).to(si_unit).magnitude
    except QuantityError as exc:
        raise ChutedynError(f"unit {name!r}: {exc}") from None
    except Exception as exc:  # pint: wrong dimension
        raise ChutedynError(f"unit {name!r} is not a unit of {si_unit} "
                            f"({exc.__class__.__name__})") from None


def _csv_rows(path):
    """``(line, fields)`` of each row of a CSV file as pandas reads it: the header first,
    blank lines skipped, ``line`` the file's line number where the row starts."""
    import csv

    with open(path, encoding="utf-8-sig", errors="replace", newline="") as f:
        rows = csv.reader(f)
        end = 0
        for fields in rows:
            if len(fields) > 1 or "".join(fields).strip():
                yield end + 1, fields
            end = rows.line_num


class _Columns:
    """Look up mapped columns of a DataFrame and convert them to SI."""

    def __init__(self, df, cmap: ColumnMap, source: str):
        self.df, self.cmap, self.source = df, cmap, source
        self.csv = Path(source).suffix.lower() == ".csv"
        for key, si_unit in _MAP_UNITS.items():
            unit = getattr(cmap, key)
            if not (key == "time_unit" and unit == "datetime"):
                try:
                    _to_si(1.0, unit, si_unit)
                except ChutedynError as exc:
                    raise ChutedynError(f"{source}: the column map's {key}: {exc}") from None
        # the headers as the file has them (pandas renames a repeated one "name.1")
        written = next(_csv_rows(source))[1] if self.csv else df.columns
        self.written = dict(zip(df.columns, written, strict=False))
        self.by_name = {}
        for h, w in self.written.items():
            for name in {str(w), split_header(w)[0]}:
                self.by_name.setdefault(name, []).append(h)

    def _header(self, name):
        matches = self.by_name.get(name, [])
        if len(matches) > 1:
            shown = ", ".join(f"{self.df.columns.get_loc(h) + 1}: {str(self.written[h])!r}"
                              for h in matches)
            raise ChutedynError(f"{self.source}: column {name!r} is ambiguous: {len(matches)} "
                                f"columns match it ({shown}); rename or remove all but one")
        if not matches:
            shown = ", ".join(repr(str(h)) for h in list(self.df.columns)[:12])
            raise ChutedynError(f"{self.source}: no column {name!r}; the file has [{shown}"
                                f"{', ...' if len(self.df.columns) > 12 else ''}]")
        return matches[0]

    def _cell(self, header, i: int) -> tuple[str, str]:
        """Where data row ``i`` is (``"line 7"``: CSV, the header is line 1; ``"row 6"``:
        Parquet, the first row is 1) and the column's value there as the file has it."""
        if self.csv:
            line, fields = next(r for k, r in enumerate(_csv_rows(self.source)) if k == i + 1)
            k = self.df.columns.get_loc(header)
            return f"line {line}", repr(fields[k] if k < len(fields) else "")
        value = self.df[header].iloc[i]
        return f"row {i + 1}", repr(getattr(value, "item", lambda: value)())

    def _refuse_bad(self, header, bad, what: str):
        """Raise naming the first row of the mask ``bad``, if any."""
        if np.any(bad):
            where, value = self._cell(header, int(np.argmax(bad)))
            raise ChutedynError(f"{self.source}: column {str(header)!r} {where} holds {value}, "
                                f"{what}")

    def _refuse_empty(self, header, present):
        if not np.any(present):
            raise ChutedynError(f"{self.source}: column {str(header)!r} is empty: no row holds "
                                "a value")

    def _numbers(self, name, default_unit, si_unit):
        import pandas as pd

        header = self._header(name)
        col = self.df[header]
        values = (np.full(len(col), np.nan) if pd.api.types.is_bool_dtype(col)
                  else pd.to_numeric(col, errors="coerce").to_numpy(dtype=float))
        self._refuse_bad(header, col.notna().to_numpy() & ~np.isfinite(values),
                         "not a finite number")
        self._refuse_empty(header, np.isfinite(values))
        unit = split_header(header)[1] or default_unit
        try:
            return _to_si(values, unit, si_unit)
        except ChutedynError as exc:
            raise ChutedynError(f"{self.source}: column {str(header)!r}: {exc}") from None

    def _is_datetime(self, col) -> bool:
        """Whether the time column holds date-times: by the map's ``time_unit``, its type,
        or text whose first value is not a number."""
        import pandas as pd

        if self.cmap.time_unit == "datetime" or pd.api.types.is_datetime64_any_dtype(col):
            return True
        if pd.api.types.is_numeric_dtype(col):
            return False
        return bool(pd.to_numeric(col.dropna().iloc[:1], errors="coerce").isna().all())

    def time(self):
        import pandas as pd

        header = self._header(self.cmap.time)
        col = self.df[header]
        if not self._is_datetime(col):
            return self._numbers(self.cmap.time, self.cmap.time_unit, "s")
        # numbers under time_unit = "datetime" are read as text (not as epochs): refused
        text = col.astype("string") if pd.api.types.is_numeric_dtype(col) else col
        stamps = pd.to_datetime(text, errors="coerce", utc=True, format="ISO8601")
        self._refuse_bad(header, col.notna().to_numpy() & stamps.isna().to_numpy(),
                         "not a date-time (ISO 8601)" if self.cmap.time_unit == "datetime"
                         else "neither a number nor a date-time")
        valid = stamps.notna().to_numpy()
        self._refuse_empty(header, valid)
        ns = stamps.to_numpy(dtype="datetime64[ns]").astype("int64")
        return np.where(valid, (ns - ns[valid].min()) * 1e-9, np.nan)

    def check_increasing(self, t, ok):
        """Refuse a time that does not increase from one kept row (mask ``ok``) to the
        next, naming both rows and their values as the file has them."""
        rows = np.flatnonzero(ok)
        back = np.diff(t[rows]) <= 0
        if np.any(back):
            k = int(np.argmax(back))
            header = self._header(self.cmap.time)
            (where, value), (before, previous) = (self._cell(header, rows[j])
                                                  for j in (k + 1, k))
            raise ChutedynError(f"{self.source}: time is not strictly increasing: column "
                                f"{str(header)!r} {where} holds {value}, after {previous} on "
                                f"{before}; sort the file and remove repeated samples")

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
