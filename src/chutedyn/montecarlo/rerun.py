"""One sample of a finished study computed again, alone, from its results folder.

A sample depends only on the study and its own seed (:mod:`.sampling`), so the study that
the results store records (the texts of its files, :func:`~chutedyn.montecarlo.spec.
recorded_study`) and the sample's index give it again, bit for bit, in any process: the
way to look into a sample that exceeds a limit (its full time history with ``chutedyn
simulate`` at the drawn inputs, or a plot of it) without rerunning the study.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import jsonable
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.montecarlo.sampling import column, evaluate
from chutedyn.montecarlo.spec import recorded_study
from chutedyn.montecarlo.store import ResultStore, part_table


@dataclass(frozen=True, eq=False)
class Rerun:
    """A sample computed again and the one the store holds.

    Attributes
    ----------
    row : dict
        The sample computed again: ``sample``, ``seed``, each varied input and each output
        (SI, the store's ``"name [unit]"`` column names) and ``status``.
    stored : dict or None
        The store's row of that sample; ``None`` if the store does not hold it (never
        computed, or in a damaged part).
    kinds : dict
        ``name -> kind`` of the varied inputs and the outputs, in column order.
    """

    row: dict
    stored: dict | None
    kinds: dict

    @property
    def identical(self) -> bool | None:
        """Every value of :attr:`row` equal to the stored one, bit for bit (NaN equal to
        NaN); ``None`` without a stored row."""
        if self.stored is None:
            return None
        return all(_same(v, self.stored.get(k)) for k, v in self.row.items())

    def values(self, units: str = DEFAULT_UNITS) -> dict:
        """``"name [unit]" -> value`` of every varied input and output in ``units``.

        Parameters
        ----------
        units : {"us", "si"}
            Unit system (display units: docs/model.md, "Units").
        """
        return {f"{name} [{unit_label(kind, units)}]":
                float(from_si(self.row[column(name, kind)], kind, units))
                for name, kind in self.kinds.items()}

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready: ``sample``, ``seed``, ``status``, ``identical`` (to the stored
        sample) and ``values`` (:meth:`values`).

        Parameters
        ----------
        units : {"us", "si"}
            Unit system.
        """
        return jsonable({"sample": self.row["sample"], "seed": self.row["seed"],
                         "status": self.row["status"], "identical": self.identical,
                         "values": self.values(units)})

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """The sample as a one-row DataFrame: ``sample``, ``seed``, the values in
        ``units`` (:meth:`values`), ``status``.

        Parameters
        ----------
        units : {"us", "si"}
            Unit system.
        """
        import pandas as pd

        return pd.DataFrame([{"sample": self.row["sample"], "seed": self.row["seed"],
                              **self.values(units), "status": self.row["status"]}])

    def table(self):
        """The sample as a one-row :class:`pyarrow.Table` of the store's part schema (SI):
        the row a part of the store holds for it."""
        return part_table(list(self.row), [self.row])


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


def rerun_sample(path, sample: int, folder=None) -> Rerun:
    """Compute sample ``sample`` of the study in the results store ``path`` again.

    Parameters
    ----------
    path : str or pathlib.Path
        A results store.
    sample : int
        The sample's index (0 to the number of samples asked for, minus 1).
    folder : str or pathlib.Path, optional
        Where files the study names by a relative path are read (a wind-profile CSV);
        default the folder that holds the store.

    Raises
    ------
    ChutedynError
        If ``path`` is not a store, holds the runs of a sensitivity design
        (:mod:`.sensitivity`, whose rows are not drawn samples), ``sample`` is not one of
        its samples, or the recorded files no longer make the study
        (:func:`~chutedyn.montecarlo.spec.recorded_study`).
    """
    store = ResultStore(path)
    manifest = store.manifest()
    if "design" in manifest:
        raise ChutedynError(f"{path}: holds the runs of a sensitivity design "
                            f"({manifest['design'].get('method')}), whose rows are design "
                            "points, not drawn samples; rerun takes a Monte Carlo results "
                            "folder")
    n = int(manifest["samples"])
    if isinstance(sample, bool) or not isinstance(sample, int) or not 0 <= sample < n:
        raise ChutedynError(f"sample = {sample!r} is not allowed: must be a whole number from "
                            f"0 to {n - 1} (the study asked for {n} samples)")
    study = recorded_study(manifest, Path(path).resolve().parent if folder is None else folder)
    row = evaluate(study, int(manifest["seed"]), sample)
    found = store.read()
    match = found[found["sample"] == sample]
    stored = None if match.empty else {c: match[c].iloc[0] for c in match.columns}
    kinds = {**{n: q["kind"] for n, q in manifest["inputs"].items()},
             **{n: q["kind"] for n, q in manifest["outputs"].items()}}
    return Rerun(row, stored, kinds)
