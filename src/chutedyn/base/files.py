"""Files at the edge: reading text, choosing output folders, writing files whole.

Every file a user names passes through here, so that a file that cannot be read, is not
UTF-8 text, or a place that cannot be written gives one :class:`~chutedyn.base.errors.ChutedynError`
naming the file (and the flag that named it) instead of an ``OSError`` or
``UnicodeDecodeError`` from deep inside a reader or a writer.

Outputs are written to a hidden temporary file beside the target and renamed into place
when complete (atomic on POSIX), so an interrupted or failed command never leaves a
half-written file under the name the user asked for.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tomllib
from pathlib import Path

from chutedyn.base.errors import ChutedynError, ConfigError, setting


def _where(path, flag: str | None) -> str:
    return f"{flag} {str(path)!r}" if flag else str(path)


def read_text(path, flag: str | None = None) -> str:
    """The text of the UTF-8 file ``path``, of at most :data:`~chutedyn.base.limits.MAX_TEXT_BYTES`.

    A pipe or a device (``/dev/stdin``, a FIFO, ``<(command)``) is read until its end, up to
    the same size; an endless one (``/dev/zero``) is refused once it passes the limit.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    flag : str, optional
        The option or key that named the file, for messages (``"--distributions"``).

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        If the file cannot be read, is larger than the limit, or is not UTF-8 text (naming
        the first offending byte and its line).
    """
    path = Path(path)
    data = _read_bounded(path, flag)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(
            f"{_where(path, flag)}: not UTF-8 text: byte 0x{data[exc.start]:02x} on line "
            f"{line} (offset {exc.start}); save the file as UTF-8") from None


#: Bytes read at a time from a file whose size is not known in advance (a pipe, a device).
_BLOCK = 2**20


def _read_bounded(path: Path, flag: str | None) -> bytes:
    """The bytes of ``path``, refused beyond :data:`~chutedyn.base.limits.MAX_TEXT_BYTES`."""
    from chutedyn.base.limits import MAX_TEXT_BYTES, size_text

    def too_large(what: str):
        return ConfigError(f"{_where(path, flag)}: {what} more than {size_text(MAX_TEXT_BYTES)}, "
                           "the most chutedyn reads from a text file (chutedyn.base.limits."
                           "MAX_TEXT_BYTES); name a smaller file")

    try:
        with open(path, "rb") as f:
            info = os.fstat(f.fileno())
            if stat.S_ISREG(info.st_mode):
                if info.st_size > MAX_TEXT_BYTES:
                    raise too_large(f"it holds {size_text(info.st_size)},")
                data = f.read(MAX_TEXT_BYTES + 1)
            else:  # a pipe or a device: its size is known only at its end
                blocks, size = [], 0
                while size <= MAX_TEXT_BYTES and (block := f.read(_BLOCK)):
                    blocks.append(block)
                    size += len(block)
                data = b"".join(blocks)
    except OSError as exc:
        raise ConfigError(f"{_where(path, flag)}: cannot read the file "
                          f"({exc.strerror or exc})") from None
    if len(data) > MAX_TEXT_BYTES:  # it grew while read, or it has no end
        raise too_large("it holds")
    return data


def read_toml(path, flag: str | None = None) -> tuple[dict, str]:
    """The parsed TOML document in the file ``path`` and its text.

    Raises
    ------
    ConfigError
        As :func:`read_text`, or if the text is not valid TOML (with the line and column
        :mod:`tomllib` reports).
    """
    text = read_text(path, flag)
    try:
        return tomllib.loads(text), text
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{_where(path, flag)}: not valid TOML: {exc}") from None


def output_folder(path, flag: str | None = None, *, create: bool = True) -> Path:
    """Create the output folder ``path`` (and its parents) if needed; return it.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    flag : str, optional
        The option that named it, for messages (``"--out"``).
    create : bool
        Create it now; with ``False`` only check that it could be created and written, so
        that a command refused later leaves no empty folder behind (its files are written
        through :func:`written`, which creates the folder).

    Raises
    ------
    ChutedynError
        If ``path`` exists and is not a folder, or cannot be created or written.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ChutedynError(f"{_where(path, flag)}: exists and is not a folder; name a "
                            "folder (it is created if missing)")
    if not create:
        _check_creatable(path, flag)
        return path
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ChutedynError(f"{_where(path, flag)}: cannot create the folder "
                            f"({exc.strerror or exc})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ChutedynError(f"{_where(path, flag)}: the folder is not writable")
    return path


def _check_creatable(path: Path, flag: str | None) -> None:
    """Refuse ``path`` unless it is a writable folder or could be created as one."""
    parent = path.absolute()
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if parent == path.absolute():
        if not os.access(path, os.W_OK | os.X_OK):
            raise ChutedynError(f"{_where(path, flag)}: the folder is not writable")
        return
    if not parent.is_dir():
        raise ChutedynError(f"{_where(path, flag)}: cannot create the folder ({parent} is not "
                            "a folder)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ChutedynError(f"{_where(path, flag)}: cannot create the folder ({parent} is not "
                            "writable)")


def output_file(path, flag: str | None = None, *, create: bool = True) -> Path:
    """Check that the file ``path`` can be written; its folder is created if missing (with
    ``create=False`` only checked, as :func:`output_folder`).

    Raises
    ------
    ChutedynError
        If ``path`` is a folder, or its folder cannot be created or written.
    """
    path = Path(path)
    if path.is_dir():
        raise ChutedynError(f"{_where(path, flag)}: is a folder; name a file")
    output_folder(path.parent, flag and f"{flag} folder", create=create)
    return path


@contextlib.contextmanager
def written(path, flag: str | None = None):
    """Write ``path`` whole: yield a temporary path beside it, renamed into place on success.

    The temporary name keeps the file's suffix (so writers that choose a format from it,
    such as matplotlib's ``savefig``, still do) and starts with ``.`` (readers of a folder
    skip it). On any error the temporary file is removed and the target is left as it was.

    Raises
    ------
    ChutedynError
        If the folder cannot be created or the file cannot be written.
    """
    path = output_file(path, flag)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise ChutedynError(f"{_where(path, flag)}: cannot write the file "
                            f"({exc.strerror or exc})") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def write_text(path, text: str, flag: str | None = None) -> Path:
    """Write ``text`` (UTF-8) to ``path`` whole (:func:`written`); return the path."""
    with written(path, flag) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


#: The suffixes of the tables chutedyn writes: CSV or Parquet.
TABLE_SUFFIXES = (".csv", ".parquet", ".pq")


def check_table_path(path, name: str = "out") -> Path:
    """``path`` as a Path, or a :class:`ChutedynError` naming the argument ``name`` (a flag
    on the command line) when its suffix is not one of :data:`TABLE_SUFFIXES`."""
    if str(path).endswith(("/", os.sep)):
        raise ChutedynError(f"{setting(name, path)}: names a folder; name a .csv or .parquet "
                            "file")
    path = Path(path)
    if path.suffix.lower() not in TABLE_SUFFIXES:
        raise ChutedynError(f"{setting(name, path)}: unknown table format {path.suffix!r}; "
                            "use .csv or .parquet")
    return path
