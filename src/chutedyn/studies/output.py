"""Writing study tables: CSV or Parquet, chosen by the file suffix, units in column names."""

from __future__ import annotations

import json
from pathlib import Path

from chutedyn import __version__
from chutedyn.base.errors import ChutedynError
from chutedyn.base.files import written
from chutedyn.model.config import scenario_to_toml
from chutedyn.model.params import Scenario

SUFFIXES = (".csv", ".parquet", ".pq")


def check_table_path(path) -> Path:
    """Return ``path`` as a Path; raise :class:`ChutedynError` on an unknown suffix."""
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise ChutedynError(f"{path}: unknown table format {path.suffix!r}; "
                            "use .csv or .parquet")
    return path


def write_table(df, path, scenario: Scenario, study: str, **meta) -> Path:
    """Write ``df`` as CSV or Parquet; Parquet keeps the scenario, study and version.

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
    path = check_table_path(path)
    if path.suffix.lower() == ".csv":
        with written(path) as tmp:
            df.to_csv(tmp, index=False)
        return path
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(df, preserve_index=False)
    info = {"study": study, "version": __version__, "scenario": scenario_to_toml(scenario),
            **meta}
    schema_meta = dict(table.schema.metadata or {})
    schema_meta[b"chutedyn"] = json.dumps(info).encode()
    with written(path) as tmp:
        pq.write_table(table.replace_schema_metadata(schema_meta), tmp)
    return path
