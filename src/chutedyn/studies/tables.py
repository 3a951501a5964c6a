"""Writing study tables (CSV or Parquet, units in column names, the study in the metadata)
and the records of a study table."""

from __future__ import annotations

import re
from pathlib import Path

from chutedyn import __version__
from chutedyn.base.results import jsonable, write_table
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


def records(table) -> list[dict]:
    """The rows of a study table as JSON-ready dicts: a column ``"name [unit]"`` gives
    ``name: {"value": float | None, "unit": unit}``, any other column its jsonable value.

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
            entry[name] = (jsonable(v) if unit is None
                           else {"value": jsonable(float(v)), "unit": unit})
        out.append(entry)
    return out
