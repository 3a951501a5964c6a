"""Writing study tables (CSV or Parquet, units in column names, the study in the metadata)
and the JSON-ready values of the studies' results."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from chutedyn import __version__
from chutedyn.base.results import write_table
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.model.config import scenario_to_toml
from chutedyn.model.params import Scenario

#: A column name with its unit: ``"name [unit]"``.
_LABELLED = re.compile(r"^(?P<name>.*) \[(?P<unit>[^\[\]]*)\]$")


def write_study_table(df, path, scenario: Scenario, study: str, **meta) -> Path:
    """Write a study's table ``df`` (:func:`chutedyn.base.results.write_table`); Parquet
    keeps the scenario, the study and the package's version.

    Parameters
    ----------
    df : pandas.DataFrame
        Columns named ``"name [unit]"``.
    path : str or Path
        ``.csv``, ``.parquet`` or ``.pq``.
    scenario : Scenario
        The base scenario (recorded as TOML in the Parquet metadata).
    study : str
        Name of the study.
    **meta
        Further JSON-serialisable metadata.
    """
    info = {"study": study, "version": __version__, "scenario": scenario_to_toml(scenario),
            **meta}
    return write_table(path, df, info)


def plain(value):
    """``value`` as JSON has it: a NumPy scalar as its Python number, a NaN as ``None``,
    a sequence or an array as a list of such values."""
    if isinstance(value, np.ndarray | list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def value_unit(value, kind: str, units: str = DEFAULT_UNITS) -> dict:
    """``{"value": ..., "unit": ...}`` of an SI ``value`` (a number, or an array as a
    list) of quantity kind ``kind`` in unit system ``units``; NaN as ``None``."""
    shown = np.asarray(from_si(np.asarray(value, dtype=float), kind, units))
    return {"value": plain(shown if shown.ndim else shown[()]), "unit": unit_label(kind, units)}


def records(table) -> list[dict]:
    """The rows of a study table as JSON-ready dicts: a column ``"name [unit]"`` gives
    ``name: {"value": float | None, "unit": unit}``, any other column its plain value.

    Parameters
    ----------
    table : pandas.DataFrame
        A study's table (``to_pandas``), whose quantities are already in their display
        units.
    """
    columns = []
    for label in table.columns:
        match = _LABELLED.match(str(label))
        columns.append((match["name"], match["unit"]) if match else (str(label), None))
    out = []
    for row in table.itertuples(index=False):
        entry = {}
        for (name, unit), v in zip(columns, row, strict=True):
            entry[name] = plain(v) if unit is None else {"value": plain(float(v)), "unit": unit}
        out.append(entry)
    return out
