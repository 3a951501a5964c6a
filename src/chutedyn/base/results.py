"""The result protocol, immutable labelled time series (SI inside) and their writers.

:class:`Result` is what every public result offers (``to_dict(units)``,
``to_pandas(units)``); :func:`quantity_entry`, :func:`quantity_entries`, :func:`jsonable`
and :func:`table_row` are the pieces each result's ``to_dict`` and ``to_pandas`` are
made of, so that every quantity reads ``{"value", "unit"}`` and every column
``"name [unit]"``.

Every simulation and closed-form response of chutedyn returns a :class:`TimeSeries`:
named columns of equal length, each with a *kind* of quantity (see
:data:`chutedyn.base.units.SI_UNITS`) so that it converts to either unit system, a
description, and metadata (scenario, model, options). Column names in pandas, CSV
and Parquet carry their unit: ``"theta [rad]"``, ``"r_PL_n1 [ft]"``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Protocol, runtime_checkable

import numpy as np

from chutedyn.base.errors import flag
from chutedyn.base.files import check_table_path, written
from chutedyn.base.units import (
    DEFAULT_UNITS,
    SI_UNITS,
    display_unit,
    from_si,
    unit_label,
)


@runtime_checkable
class Result(Protocol):
    """What every public result of chutedyn offers: a frozen object (SI attributes) that
    converts to plain data and to a table in either unit system.

    ``to_dict(units)`` gives JSON-ready values, each quantity as ``{"value", "unit"}``;
    ``to_pandas(units)`` a :class:`pandas.DataFrame` whose columns name their unit
    (``"b [1/s]"``). ``units`` is ``"us"`` or ``"si"`` and defaults to
    :data:`chutedyn.base.units.DEFAULT_UNITS`. Results with dimensions (time series) also
    have ``to_xarray(units)``. The command line writes its JSON from ``to_dict`` only.
    """

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units``."""

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A table whose column names carry their units."""


def jsonable(obj):
    """``obj`` as :func:`json.dumps` writes it: mappings as dicts, sequences and arrays as
    lists, numpy scalars as Python numbers, NaN and infinities as ``None``, and any other
    object (a path, a complex number) as its text."""
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if obj is None or isinstance(obj, bool | int | str):
        return obj
    return str(obj)


def quantity_entry(value, kind: str, units: str = DEFAULT_UNITS, sigma=None) -> dict:
    """One quantity of a result's ``to_dict``: ``{"value": float | None, "unit": str}``.

    Parameters
    ----------
    value : float or array_like
        The SI value (an array gives a list); NaN or infinite is ``None``.
    kind : str
        Its kind of quantity (:data:`chutedyn.base.units.SI_UNITS`).
    units : {"us", "si"}
        The unit system of ``"value"`` and ``"unit"`` (:func:`chutedyn.base.units.from_si`,
        :func:`chutedyn.base.units.unit_label`).
    sigma : float, optional
        The value's standard error (SI), given as ``"sigma"`` in the same unit.
    """
    entry = {"value": jsonable(_number(from_si(value, kind, units))),
             "unit": unit_label(kind, units)}
    if sigma is not None:
        entry["sigma"] = jsonable(_number(from_si(sigma, kind, units)))
    return entry


def quantity_entries(values: Mapping, quantities: Mapping, units: str = DEFAULT_UNITS) -> dict:
    """:func:`quantity_entry` of each of ``values`` (``name -> (SI value, standard error or
    None)``), whose kind is ``quantities[name][0]`` (``name -> (kind, description)``)."""
    return {name: quantity_entry(v, quantities[name][0], units, s)
            for name, (v, s) in values.items()}


def _number(v):
    return float(v) if np.ndim(v) == 0 else np.asarray(v, dtype=float)


def table_row(entries: Mapping):
    """A one-row :class:`pandas.DataFrame` of a result's ``to_dict``.

    A quantity ``{"value", "unit"}`` is the column ``"name [unit]"`` (its ``"sigma"`` the
    column ``"name_sigma [unit]"``), a nested mapping's entries are prefixed with
    ``"name."``, a single value (text, number, ``None``) is the column ``name``; lists (the
    samples of a profile) are left to the result's own tables.
    """
    import pandas as pd

    return pd.DataFrame({k: [v] for k, v in _flat(entries, "").items()})


def _flat(entries: Mapping, prefix: str) -> dict:
    row = {}
    for name, v in entries.items():
        if isinstance(v, Mapping) and "unit" in v and "value" in v:
            if not isinstance(v["value"], list):
                row[f"{prefix}{name} [{v['unit']}]"] = v["value"]
                if "sigma" in v:
                    row[f"{prefix}{name}_sigma [{v['unit']}]"] = v["sigma"]
        elif isinstance(v, Mapping):
            row.update(_flat(v, f"{prefix}{name}."))
        elif not isinstance(v, list):
            row[f"{prefix}{name}"] = v
    return row


def readonly(a, dtype=float) -> np.ndarray:
    """A read-only copy of ``a`` as an array (the storage of every immutable result)."""
    arr = np.array(a, dtype=dtype)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class TimeSeries:
    """Named columns sampled at times ``t``; all values SI and read-only.

    Parameters
    ----------
    t : array_like
        Sample times [s], increasing.
    columns : mapping
        ``name -> (kind, values, description)``; ``values`` has the length of ``t``.
    meta : mapping, optional
        Free metadata (scenario name, model, solver options); JSON-serialisable values.
    """

    t: np.ndarray
    columns: Mapping[str, tuple[str, np.ndarray, str]]
    meta: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self):
        t = readonly(self.t)
        cols = {}
        for name, (kind, values, doc) in self.columns.items():
            v = readonly(values)
            if v.shape != t.shape:
                raise ValueError(f"column {name!r} has shape {v.shape}, t has {t.shape}")
            display_unit(kind, "si")  # raises KeyError on an unknown kind
            cols[name] = (kind, v, doc)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "columns", MappingProxyType(cols))
        object.__setattr__(self, "meta", MappingProxyType(dict(self.meta)))

    def __getitem__(self, name: str) -> np.ndarray:
        """Column ``name`` in SI."""
        try:
            return self.columns[name][1]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns are {list(self.columns)}") from None

    def __contains__(self, name) -> bool:
        return name in self.columns

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        span = f"t = {self.t[0]:g} .. {self.t[-1]:g} s" if len(self.t) else "no samples"
        names = ", ".join(f"{n} [{SI_UNITS[k] or '-'}]" for n, (k, _, _) in
                          list(self.columns.items())[:6])
        more = f", ... ({len(self.columns)} columns)" if len(self.columns) > 6 else ""
        return f"TimeSeries({len(self.t)} samples, {span}, SI: {names}{more})"

    @property
    def names(self) -> list[str]:
        """Column names, in order."""
        return list(self.columns)

    def kind(self, name: str) -> str:
        """Kind of quantity of column ``name``."""
        return self.columns[name][0]

    def unit(self, name: str, units: str = DEFAULT_UNITS) -> str:
        """Printable unit of column ``name`` in unit system ``units``."""
        return unit_label(self.kind(name), units)

    def value(self, name: str, units: str = DEFAULT_UNITS) -> np.ndarray:
        """Column ``name`` converted to unit system ``units`` (display units:
        docs/model.md, "Units"; angles in degrees in both systems, while ``self[name]``
        is SI, radians)."""
        return from_si(self[name], self.kind(name), units)

    def label(self, name: str, units: str = DEFAULT_UNITS) -> str:
        """``"name [unit]"``, the column label used in tables and files."""
        return f"{name} [{self.unit(name, units)}]"

    def with_columns(self, columns: Mapping[str, tuple[str, np.ndarray, str]]) -> TimeSeries:
        """A new result with ``columns`` added (or replaced)."""
        return TimeSeries(self.t, {**self.columns, **columns}, self.meta)

    def labelled(self, units: str = DEFAULT_UNITS) -> dict[str, np.ndarray]:
        """``{"t [s]": t, label: values in units, ...}``: the columns of tables and files."""
        data = {"t [s]": self.t}
        data.update({self.label(n, units): self.value(n, units) for n in self.columns})
        return data

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A :class:`pandas.DataFrame` with a ``"t [s]"`` column and unit-labelled columns
        (display units: docs/model.md, "Units"; angles in degrees in both systems)."""
        import pandas as pd

        df = pd.DataFrame(self.labelled(units))
        df.attrs.update({k: v for k, v in self.meta.items()})
        return df

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units``: ``"t"`` (``{"value": [...], "unit":
        "s"}``), ``"columns"`` (``name -> {"value": [...], "unit", "kind", "description"}``,
        NaN as ``None``; display units: docs/model.md, "Units") and ``"meta"``."""
        columns = {n: {**quantity_entry(v, kind, units), "kind": kind, "description": doc}
                   for n, (kind, v, doc) in self.columns.items()}
        return {"t": quantity_entry(self.t, "time", units), "columns": columns,
                "meta": jsonable(self.meta)}

    def to_xarray(self, units: str = DEFAULT_UNITS):
        """An :class:`xarray.Dataset` on dimension ``t``; units and descriptions as attrs."""
        import xarray as xr

        data = {n: ("t", self.value(n, units),
                    {"units": self.unit(n, units), "description": self.columns[n][2]})
                for n in self.columns}
        return xr.Dataset(data, coords={"t": ("t", self.t, {"units": "s"})},
                          attrs={k: str(v) for k, v in self.meta.items()})

    def write(self, path, units: str = DEFAULT_UNITS) -> Path:
        """Write CSV or Parquet, chosen by the suffix of ``path`` (:func:`write_table`);
        Parquet keeps :attr:`meta`."""
        return write_table(path, self.labelled(units),
                           {k: str(v) for k, v in self.meta.items()})


def write_table(path, table, meta: Mapping | None = None, *, name: str = "out") -> Path:
    """Write a table as CSV or Parquet, chosen by the suffix of ``path``: the one writer of
    every table of the package (time series, studies, limit cycles).

    Parameters
    ----------
    path : str or Path
        ``.csv``, ``.parquet`` or ``.pq`` (:func:`chutedyn.base.files.check_table_path`).
    table : mapping or pandas.DataFrame
        ``{"name [unit]": float values}`` (written without importing pandas), or a frame
        whose column names carry their units.
    meta : mapping, optional
        JSON-serialisable metadata, kept by Parquet under the schema key ``chutedyn``
        (CSV has no place for it).
    name : str
        The argument that named ``path``, for messages.

    Returns
    -------
    Path
        ``path``, written whole (:func:`chutedyn.base.files.written`).
    """
    path = check_table_path(path, name)
    with written(path, flag(name)) as tmp:
        if path.suffix.lower() == ".csv":
            if isinstance(table, Mapping):
                write_csv(tmp, table)
            else:
                table.to_csv(tmp, index=False)
        else:
            _write_parquet(tmp, table, meta or {})
    return path


#: The NumPy type of each numeric Arrow type :func:`arrow_array` builds.
_ARROW_NUMBERS = {"float64": np.float64, "int64": np.int64, "uint64": np.uint64}


def arrow_array(values, type_name: str):
    """An Arrow array of ``values`` of the type ``type_name`` (``"float64"``, ``"int64"``,
    ``"uint64"`` or ``"string"``), built over its buffers (no nulls; NaN stays a NaN
    value).

    ``pyarrow.array`` would import pandas to check what it is given (0.3-0.5 s of every
    process that writes a table: ``chutedyn simulate``, each Monte Carlo worker), so the
    arrays are put together from their buffers with :meth:`pyarrow.Array.from_buffers`.

    Raises
    ------
    ValueError
        For another type, or strings of 2 GiB or more in all.
    """
    import pyarrow as pa

    if type_name == "string":
        data = [str(v).encode() for v in values]
        offsets = np.zeros(len(data) + 1, dtype=np.int64)
        np.cumsum([len(b) for b in data], out=offsets[1:])
        if offsets[-1] >= 2**31:
            raise ValueError("arrow_array: strings of 2 GiB or more do not fit a string array")
        return pa.Array.from_buffers(pa.string(), len(data), [
            None, pa.py_buffer(offsets.astype(np.int32)), pa.py_buffer(b"".join(data))])
    if type_name not in _ARROW_NUMBERS:
        raise ValueError(f"arrow_array: type {type_name!r} is not one of "
                         f"{', '.join(sorted(_ARROW_NUMBERS))} or string")
    a = np.ascontiguousarray(values, dtype=_ARROW_NUMBERS[type_name])
    return pa.Array.from_buffers(pa.type_for_alias(type_name), a.size, [None, pa.py_buffer(a)])


def _write_parquet(path, table, meta: Mapping) -> None:
    import json

    import pyarrow as pa
    import pyarrow.parquet as pq

    if isinstance(table, Mapping):
        arrow = pa.Table.from_arrays([arrow_array(v, "float64") for v in table.values()],
                                     names=list(table))
    else:
        arrow = pa.Table.from_pandas(table, preserve_index=False)
    schema_meta = dict(arrow.schema.metadata or {})
    schema_meta[b"chutedyn"] = json.dumps(dict(meta)).encode()
    pq.write_table(arrow.replace_schema_metadata(schema_meta), path)


def write_csv(path, data: Mapping[str, np.ndarray]) -> None:
    """Write equal-length float columns ``{header: values}`` as CSV, without pandas.

    The text is what ``pandas.DataFrame(data).to_csv(path, index=False)`` writes
    (shortest round-trip numbers, NaN as an empty field, ``os.linesep`` line ends);
    importing pandas would add about 0.4 s to ``chutedyn simulate``.
    """
    import csv
    import io
    import os

    cells = [["" if x != x else repr(x) for x in np.asarray(v, dtype=float).tolist()]
             for v in data.values()]
    header = io.StringIO()
    csv.writer(header, lineterminator=os.linesep).writerow(data)  # quotes where needed
    with open(path, "w", newline="", encoding="utf-8") as f:
        f.write(header.getvalue())
        f.writelines(",".join(row) + os.linesep for row in zip(*cells, strict=True))
