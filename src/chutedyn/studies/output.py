"""Writing study tables: CSV or Parquet, units in column names, the study in the metadata."""

from __future__ import annotations

from pathlib import Path

from chutedyn import __version__
from chutedyn.base.results import write_table
from chutedyn.model.config import scenario_to_toml
from chutedyn.model.params import Scenario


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
