"""The results store: a Parquet dataset folder, one part file per finished chunk.

Layout of ``results.parquet/`` (a folder that pandas, pyarrow, Dask and DuckDB read as
one table)::

    _chutedyn.json                       manifest: format, package version, seed, runner,
                                         digest, config texts, inputs, outputs, columns
    part-0000000000-0000000200.parquet   samples 0 .. 199
    part-0000000200-0000000400.parquet   ...

A part is written to a hidden temporary file and renamed into place (atomic on POSIX), so
an interrupted run (Ctrl-C, a killed process) leaves only complete parts: the folder is
always a valid partial result. Part names give the finished sample ranges; a resumed run
computes only the samples no part holds. Readers skip names starting with ``_`` or ``.``.
Each part also carries the manifest in its Parquet metadata.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from .. import __version__
from ..errors import ChutedynError

MANIFEST = "_chutedyn.json"
FORMAT = "chutedyn-montecarlo/1"
_PART = re.compile(r"^part-(\d{10})-(\d{10})\.parquet$")

#: Manifest entries that must match for a run to continue a store.
IDENTITY = ("format", "version", "seed", "runner", "digest")


def part_name(start: int, stop: int) -> str:
    """File name of the part holding samples ``start`` to ``stop - 1``."""
    return f"part-{start:010d}-{stop:010d}.parquet"


class ResultStore:
    """A results folder (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The folder.
    """

    def __init__(self, path):
        self.path = Path(path)

    @property
    def manifest_path(self) -> Path:
        return self.path / MANIFEST

    def manifest(self) -> dict:
        """The manifest; raises :class:`ChutedynError` if the folder is not a store."""
        try:
            return json.loads(self.manifest_path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ChutedynError(f"{self.path}: not a chutedyn Monte Carlo result "
                                f"(no {MANIFEST})") from None

    @classmethod
    def open(cls, path, manifest: dict) -> ResultStore:
        """Create a store, or reopen one written with the same identity (:data:`IDENTITY`).

        Stale temporary files of an interrupted write are removed.

        Raises
        ------
        ChutedynError
            If ``path`` is a file, a non-empty folder that is not a store, or a store of a
            different config, seed, runner or package version.
        """
        store = cls(path)
        manifest = {"format": FORMAT, "version": __version__, **manifest}
        p = store.path
        if p.exists() and not p.is_dir():
            raise ChutedynError(f"{p}: exists and is not a results folder")
        if store.manifest_path.exists():
            old = store.manifest()
            for k in IDENTITY:
                if old.get(k) != manifest.get(k):
                    raise ChutedynError(
                        f"{p}: holds results of a different run ({k} = {old.get(k)!r}, this "
                        f"run has {manifest.get(k)!r}); choose another --out or remove it")
            for tmp in p.glob(".part-*.tmp"):
                tmp.unlink()
            return store
        if p.exists() and any(p.iterdir()):
            raise ChutedynError(f"{p}: folder is not empty and is not a results folder")
        p.mkdir(parents=True, exist_ok=True)
        store._write_atomic(store.manifest_path, json.dumps(manifest, indent=2).encode())
        return store

    def _write_atomic(self, target: Path, data: bytes | None = None, table=None):
        tmp = target.with_name(f".{target.stem}.{os.getpid()}.tmp")
        if table is not None:
            import pyarrow.parquet as pq

            pq.write_table(table, tmp)
        else:
            tmp.write_bytes(data)
        os.replace(tmp, target)

    def done_ranges(self) -> list[tuple[int, int]]:
        """Sorted ``(start, stop)`` of the finished parts; raises if two overlap."""
        ranges = sorted((int(m[1]), int(m[2])) for f in self.path.iterdir()
                        if (m := _PART.match(f.name)))
        for (a0, a1), (b0, _) in zip(ranges, ranges[1:], strict=False):
            if b0 < a1:
                raise ChutedynError(f"{self.path}: parts {part_name(a0, a1)} and a part "
                                    f"from {b0} overlap")
        return ranges

    def done_count(self) -> int:
        return sum(b - a for a, b in self.done_ranges())

    def write_part(self, table, start: int, stop: int) -> Path:
        """Write samples ``start .. stop - 1`` atomically, the manifest in its metadata."""
        meta = dict(table.schema.metadata or {})
        meta[b"chutedyn"] = self.manifest_path.read_bytes()
        target = self.path / part_name(start, stop)
        self._write_atomic(target, table=table.replace_schema_metadata(meta))
        return target

    def read(self, columns=None):
        """All finished samples as a :class:`pandas.DataFrame` sorted by ``sample``."""
        import pyarrow.dataset as ds

        parts = [str(self.path / part_name(a, b)) for a, b in self.done_ranges()]
        if not parts:
            raise ChutedynError(f"{self.path}: no finished samples yet")
        table = ds.dataset(parts, format="parquet").to_table(columns=columns)
        df = table.to_pandas()
        return df.sort_values("sample", kind="stable").reset_index(drop=True)


def pending_chunks(done, samples: int, chunk_size: int) -> list[tuple[int, int]]:
    """Ranges of at most ``chunk_size`` covering ``[0, samples)`` minus the ``done`` ranges."""
    out, pos = [], 0
    for a, b in list(done) + [(samples, samples)]:
        gap_end = min(a, samples)
        for s in range(pos, gap_end, chunk_size):
            out.append((s, min(s + chunk_size, gap_end)))
        pos = max(pos, b)
        if pos >= samples:
            break
    return out
