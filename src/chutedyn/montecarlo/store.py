"""The results store: a Parquet dataset folder, one part file per finished chunk.

Layout of ``results.parquet/`` (a folder that pandas, pyarrow, Dask and DuckDB read as
one table)::

    _chutedyn.json                       manifest: format, package version, seed, runner,
                                         digest, samples asked for, config texts, inputs,
                                         outputs, columns
    part-0000000000-0000000200.parquet   samples 0 .. 199
    part-0000000200-0000000400.parquet   ...

A part is written to a hidden temporary file and renamed into place (atomic on POSIX), so
an interrupted run (Ctrl-C, a killed process) leaves only complete parts: the folder is
always a valid partial result. Readers skip names starting with ``_`` or ``.``. Each part
carries the manifest in its Parquet metadata and a checksum of each data page.

A part's name is only a claim: :meth:`ResultStore.scan` reads every part and accepts it
only if it reads whole (checksums included), comes from the folder's run (format, version,
seed, runner, digest), has the manifest's columns and holds exactly the sample ids its
name says, none of them in an earlier part. Every other part is *damaged* (with the
reason); a resumed run sets it aside as ``.damaged-NAME`` (:meth:`ResultStore.set_aside`)
and computes its samples again; a summary counts them as missing.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from chutedyn import __version__
from chutedyn.base.errors import ChutedynError
from chutedyn.base.files import output_folder, read_text
from chutedyn.base.results import arrow_array

MANIFEST = "_chutedyn.json"
FORMAT = "chutedyn-montecarlo/1"
_PART = re.compile(r"^part-(\d{10})-(\d{10})\.parquet$")

#: Prefix of a damaged part set aside (readers skip names starting with ``.``).
DAMAGED = ".damaged-"

#: Manifest entries that must match for a run to continue a store, or a part to belong to it.
IDENTITY = ("format", "version", "seed", "runner", "digest")

#: Type of each manifest entry the package reads; ``samples`` may be absent (0).
_MANIFEST_TYPES = {"format": str, "version": str, "seed": int, "runner": str, "digest": str,
                   "package": str, "outputs": dict, "columns": list, "samples": int}

#: Arrow type of the results columns that are not float64.
_TYPES = {"sample": "int64", "seed": "uint64", "status": "string"}


def part_name(start: int, stop: int) -> str:
    """File name of the part holding samples ``start`` to ``stop - 1``."""
    return f"part-{start:010d}-{stop:010d}.parquet"


def column_type(column: str) -> str:
    """Arrow type of a part's ``column``: ``sample`` int64, ``seed`` uint64, ``status``
    string, the others float64."""
    return _TYPES.get(column, "float64")


def part_schema(columns):
    """Arrow schema of a part (:func:`column_type` of each of its ``columns``)."""
    import pyarrow as pa

    return pa.schema([(c, column_type(c)) for c in columns])


def part_table(columns, rows):
    """The part of ``rows`` (dicts of every one of ``columns``) as a
    :class:`pyarrow.Table` of :func:`part_schema` (built over buffers without pandas:
    :func:`chutedyn.base.results.arrow_array`)."""
    import pyarrow as pa

    return pa.Table.from_arrays([arrow_array([r[c] for r in rows], column_type(c))
                                 for c in columns], schema=part_schema(columns))


class Damaged(NamedTuple):
    """A part file that cannot be trusted, and why."""

    path: Path
    reason: str

    def __str__(self):
        return f"{self.path}: {self.reason}"


class _Unsound(Exception):
    """Why a part is damaged (internal to :meth:`ResultStore.scan`)."""


@dataclass(frozen=True)
class Scan:
    """What :meth:`ResultStore.scan` found in a results folder.

    Attributes
    ----------
    path : Path
        The folder.
    samples : int
        Samples the folder is meant to hold: the number the last run asked for, or more if
        a part's name goes further.
    ranges : list of (int, int)
        Sorted ``(start, stop)`` of the sound parts.
    damaged : list of Damaged
        The other parts, with the reason.
    tables : list of pyarrow.Table
        The sound parts' data in the order of ``ranges`` (empty unless scanned with
        ``keep=True``).
    """

    path: Path
    samples: int
    ranges: list
    damaged: list
    tables: list

    @property
    def count(self) -> int:
        """Samples in the sound parts."""
        return sum(b - a for a, b in self.ranges)

    @property
    def missing(self) -> int:
        """Samples of ``0 .. samples - 1`` that no sound part holds."""
        return self.samples - self.count

    def frame(self):
        """The sound parts' samples as a :class:`pandas.DataFrame` sorted by ``sample``."""
        import pyarrow as pa

        if not self.tables:
            damaged = "".join(f"; {d}" for d in self.damaged[:3])
            more = f"; and {len(self.damaged) - 3} more" if len(self.damaged) > 3 else ""
            raise ChutedynError(f"{self.path}: no finished samples yet{damaged}{more}")
        df = pa.concat_tables(self.tables).to_pandas()
        return df.sort_values("sample", kind="stable").reset_index(drop=True)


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
        """The manifest, checked.

        Raises
        ------
        ChutedynError
            If the folder is not a store, or its manifest is unreadable, not JSON, or lacks
            an entry (the message names the file and what is wrong).
        """
        p = self.manifest_path
        if not p.exists():
            raise ChutedynError(f"{self.path}: not a chutedyn Monte Carlo result "
                                f"(no {MANIFEST})")
        text = read_text(p)
        try:
            manifest = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ChutedynError(f"{p}: damaged manifest: not valid JSON ({exc})") from None
        _check_manifest(p, manifest)
        return manifest

    @classmethod
    def open(cls, path, manifest: dict, flag: str | None = None) -> ResultStore:
        """Create a store, or reopen one written with the same identity (:data:`IDENTITY`).

        Stale temporary files of an interrupted write are removed; a reopened store records
        the ``samples`` of ``manifest`` (the number the run asks for).

        Parameters
        ----------
        path : str or Path
            The folder.
        manifest : dict
            The run's manifest (:func:`chutedyn.montecarlo.engine.manifest_for`).
        flag : str, optional
            The option or argument that named the folder, for messages (``"--out"``).

        Raises
        ------
        ChutedynError
            If ``path`` is a file, a non-empty folder that is not a store, a store whose
            manifest is damaged, a store of a different config, seed, runner or package
            version, or a place where no folder can be created or written.
        """
        store = cls(path)
        manifest = {"format": FORMAT, "version": __version__, **manifest}
        p = store.path
        where = f"{flag} {str(p)!r}" if flag else str(p)
        if p.exists() and not p.is_dir():
            raise ChutedynError(f"{where}: exists and is not a results folder")
        if store.manifest_path.exists():
            old = store.manifest()
            for k in IDENTITY:
                if old.get(k) != manifest.get(k):
                    raise ChutedynError(
                        f"{p}: holds results of a different run ({k} = {old.get(k)!r}, this "
                        f"run has {manifest.get(k)!r}); choose another --out or remove it")
            for tmp in p.glob(".part-*.tmp"):
                tmp.unlink()
            if old.get("samples") != manifest.get("samples"):
                store._write_manifest({**old, "samples": manifest.get("samples")})
            return store
        if p.exists() and any(p.iterdir()):
            raise ChutedynError(f"{where}: folder is not empty and is not a results folder")
        created = not p.exists()
        output_folder(p, flag)
        try:
            store._write_manifest(manifest)
        except OSError as exc:
            if created:
                with contextlib.suppress(OSError):
                    p.rmdir()
            raise ChutedynError(f"{where}: cannot write the results folder "
                                f"({exc.strerror or exc})") from None
        return store

    def _write_manifest(self, manifest: dict):
        self._write_atomic(self.manifest_path, json.dumps(manifest, indent=2).encode())

    def _write_atomic(self, target: Path, data: bytes | None = None, table=None):
        tmp = target.with_name(f".{target.stem}.{os.getpid()}.tmp")
        try:
            if table is not None:
                import pyarrow.parquet as pq

                pq.write_table(table, tmp, write_page_checksum=True)
            else:
                tmp.write_bytes(data)
            os.replace(tmp, target)
        except OSError:
            with contextlib.suppress(OSError):
                tmp.unlink()
            raise

    def scan(self, keep: bool = False) -> Scan:
        """Check every part (see the module docstring); nothing is changed on disk.

        Parameters
        ----------
        keep : bool
            Keep the sound parts' data in :attr:`Scan.tables`.

        Returns
        -------
        Scan

        Raises
        ------
        ChutedynError
            If the folder is not a store or its manifest is damaged.
        """
        manifest = self.manifest()
        parts = sorted((int(m[1]), -int(m[2]), f) for f in self.path.iterdir()
                       if (m := _PART.match(f.name)))
        ranges, tables, damaged = [], [], []
        for start, neg_stop, f in parts:  # the longest first of parts starting together
            try:
                if ranges and start < ranges[-1][1]:
                    raise _Unsound(f"overlaps {part_name(*ranges[-1])}: its samples are "
                                   "already there")
                table = _read_part(f, manifest, start, -neg_stop)
            except _Unsound as exc:
                damaged.append(Damaged(f, str(exc)))
                continue
            ranges.append((start, -neg_stop))
            if keep:
                tables.append(table.replace_schema_metadata(None))
        samples = max([manifest.get("samples", 0)] + [-s for _, s, _ in parts])
        return Scan(self.path, samples, ranges, damaged, tables)

    def set_aside(self, part: Path) -> Path:
        """Rename the damaged ``part`` to ``.damaged-NAME`` (``.damaged-2-NAME`` ... if taken),
        which readers skip; returns the new path."""
        target, n = part.with_name(DAMAGED + part.name), 1
        while target.exists():
            n += 1
            target = part.with_name(f"{DAMAGED}{n}-{part.name}")
        try:
            os.rename(part, target)
        except OSError as exc:
            raise ChutedynError(f"{part}: damaged, and cannot be set aside ({exc})") from None
        return target

    def done_ranges(self) -> list[tuple[int, int]]:
        """Sorted ``(start, stop)`` of the sound parts (:meth:`scan`)."""
        return self.scan().ranges

    def done_count(self) -> int:
        """Samples in the sound parts."""
        return self.scan().count

    def write_part(self, table, start: int, stop: int) -> Path:
        """Write samples ``start .. stop - 1`` atomically, the manifest in its metadata."""
        meta = dict(table.schema.metadata or {})
        meta[b"chutedyn"] = self.manifest_path.read_bytes()
        target = self.path / part_name(start, stop)
        try:
            self._write_atomic(target, table=table.replace_schema_metadata(meta))
        except OSError as exc:
            raise ChutedynError(f"{target}: cannot write the part ({exc.strerror or exc})"
                                ) from None
        return target

    def read(self, columns=None):
        """The sound parts' samples as a :class:`pandas.DataFrame` sorted by ``sample``.

        Parameters
        ----------
        columns : list of str, optional
            Only these columns.
        """
        df = self.scan(keep=True).frame()
        return df if columns is None else df[list(columns)]


def _check_manifest(path: Path, manifest):
    """Raise :class:`ChutedynError` naming ``path`` unless ``manifest`` has the entries read."""
    if not isinstance(manifest, dict):
        raise ChutedynError(f"{path}: damaged manifest: a JSON object is expected")
    for key, kind in _MANIFEST_TYPES.items():
        if not isinstance(manifest.get(key, 0 if key == "samples" else None), kind):
            what = "missing" if key not in manifest else f"not a JSON {kind.__name__}"
            raise ChutedynError(f"{path}: damaged manifest: entry {key!r} is {what}")
    if manifest["format"] != FORMAT:
        raise ChutedynError(f"{path}: format {manifest['format']!r} is not {FORMAT!r}")
    from chutedyn.base.units import SI_UNITS

    for name, q in manifest["outputs"].items():
        if not (isinstance(q, dict) and q.get("kind") in SI_UNITS):
            raise ChutedynError(f"{path}: damaged manifest: output {name!r} has no known kind")


def _read_part(path: Path, manifest: dict, start: int, stop: int):
    """The whole table of the part ``path``; raises :class:`_Unsound` saying what is wrong."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        table = pq.ParquetFile(path, page_checksum_verification=True).read()
    except (OSError, pa.ArrowException) as exc:
        raise _Unsound(f"unreadable ({exc})") from None
    try:
        theirs = json.loads((table.schema.metadata or {})[b"chutedyn"])
    except (KeyError, ValueError):
        theirs = None
    if not isinstance(theirs, dict):
        raise _Unsound("carries no readable chutedyn manifest")
    for k in IDENTITY:
        if theirs.get(k) != manifest[k]:
            raise _Unsound(f"from another run ({k} = {theirs.get(k)!r}, this folder's run has "
                           f"{manifest[k]!r})")
    if not table.schema.equals(part_schema(manifest["columns"])):
        raise _Unsound("its columns are not the manifest's")
    ids = np.sort(table.column("sample").to_numpy())
    if not np.array_equal(ids, np.arange(start, stop)):
        held = f"samples {ids[0]}..{ids[-1]} in {ids.size} rows" if ids.size else "no rows"
        raise _Unsound(f"holds {held}, its name says {start}..{stop - 1}")
    return table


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
