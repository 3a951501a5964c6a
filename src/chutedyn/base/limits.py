"""Limits on the size of a request, checked before any memory is taken for it.

A time history, a sweep grid or a design map holds every value it computes in memory.
A request that would need more than :data:`MAX_BYTES` is refused with a message that says
what it would store and what is allowed, instead of failing later with ``MemoryError``
(or swapping the machine to a halt). :data:`MAX_DURATION` bounds the simulated time,
which sets the integrator's work whatever the output spacing. :data:`MAX_TEXT_BYTES` bounds
every text file read (:func:`chutedyn.base.files.read_text`), so that an endless file such as
``/dev/zero`` is refused instead of filling the memory.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from chutedyn.base.errors import ChutedynError

if TYPE_CHECKING:
    import numpy as np

#: Largest output a single request may hold in memory [bytes] (4 GiB).
MAX_BYTES = 4 * 2**30

#: Longest simulated time span [s]: a day of flight, far beyond any descent under canopies
#: (the paper's 4,500 ft descent lasts about 130 s).
MAX_DURATION = 86_400.0

#: Largest text file chutedyn reads [bytes] (64 MiB): a scenario, wind profile, coefficient
#: table, distributions file, column map or CSV trajectory (a 64 MiB trajectory holds about
#: a million rows). A pipe or a device is read up to this size too.
MAX_TEXT_BYTES = 64 * 2**20

#: Memory of one point of a sweep or design map [bytes]: every quantity of the linear
#: analysis (:class:`chutedyn.linear.analysis.LinearAnalysis`) and its table, as float64, with room.
GRID_POINT_BYTES = 8 * 64


def size_text(nbytes: float) -> str:
    """``nbytes`` in the largest binary unit that keeps it >= 1 (``"80 GiB"``)."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if nbytes < 1024 or unit == "PiB":
            return f"{nbytes:.3g} {unit}"
        nbytes /= 1024
    raise AssertionError("unreachable")


def check_size(what: str, count: float, bytes_each: float, item: str = "samples") -> int:
    """Refuse a request of ``count`` items of ``bytes_each`` bytes beyond :data:`MAX_BYTES`.

    Parameters
    ----------
    what : str
        The request, as the user wrote it (``"--until 1e+09 s at --dt-out 0.1 s"``).
    count : float
        Items it would store (may be a float far beyond any integer an array can hold).
    bytes_each : float
        Memory of one item [bytes].
    item : str
        What an item is, plural (``"samples"``, ``"grid points"``).

    Returns
    -------
    int
        ``count`` as a whole number.

    Raises
    ------
    ChutedynError
        ``"<what> would store 1e+10 samples (80 GiB); at most 5.4e+08 (4 GiB)"``.
    """
    limit = MAX_BYTES // bytes_each
    if not count <= limit:
        raise ChutedynError(f"{what} would store {count:.3g} {item} "
                            f"({size_text(count * bytes_each)}); at most {limit:.3g} "
                            f"({size_text(MAX_BYTES)})")
    return int(count)


def check_duration(what: str, t_end: float) -> float:
    """Refuse a simulated time span ``t_end`` [s] that is not finite, > 0 and at most
    :data:`MAX_DURATION`; return it as a float.

    Raises
    ------
    ChutedynError
        Naming ``what`` (the flag or argument), the value and what is allowed.
    """
    if isinstance(t_end, bool) or not isinstance(t_end, int | float) or not (
            math.isfinite(t_end) and 0 < t_end <= MAX_DURATION):
        value = f"{t_end:g}" if isinstance(t_end, float) else repr(t_end)
        raise ChutedynError(f"{what} = {value} s is not allowed: must be a time > 0 s and "
                            f"at most {MAX_DURATION:g} s (a day of flight)")
    return float(t_end)


def check_output_grid(what: str, t_end: float, dt_out: float, columns: int) -> int:
    """Samples ``k dt_out`` in ``[0, t_end]`` of ``columns`` float64 columns, checked
    against :data:`MAX_BYTES`; returns the number of samples.

    Raises
    ------
    ChutedynError
        If ``dt_out`` is not a finite time > 0, or the samples would not fit.
    """
    if isinstance(dt_out, bool) or not isinstance(dt_out, int | float) or not (
            math.isfinite(dt_out) and dt_out > 0):
        raise ChutedynError(f"{what}: the output spacing {dt_out!r} s is not allowed: must "
                            "be a finite time > 0 s")
    return check_size(what, math.floor(t_end / dt_out) + 1, 8 * columns)


def sample_times(what: str, t_end: float, dt_out: float, columns: int) -> np.ndarray:
    """The output times ``k dt_out <= t_end`` [s], after :func:`check_duration` and
    :func:`check_output_grid`.

    Raises
    ------
    ChutedynError
        As :func:`check_duration` and :func:`check_output_grid`.
    """
    import numpy as np

    t_end = check_duration(what, t_end)
    check_output_grid(what, t_end, dt_out, columns)
    t = np.arange(0.0, t_end + dt_out / 2, dt_out)
    # the grid's points up to t_end (its last k dt_out may round a hair past it)
    t = t[t <= t_end * (1.0 + 1e-12)]
    t[-1] = min(t[-1], t_end)
    return t
