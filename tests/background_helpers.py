"""Functions run in the second process of the :mod:`chutedyn.base.background` tests (sent by
name, so they live in a module the spawned interpreter imports)."""

from __future__ import annotations

import os
import signal
import time

from chutedyn.base.errors import ChutedynError
from chutedyn.base.files import written


def counts(n, *, progress):
    """Report ``step i`` for each of ``n`` steps; return the steps."""
    for i in range(n):
        progress(f"step {i}")
    return list(range(n))


def fails(*, progress):
    """Report once, then fail as a bug would."""
    progress("started")
    return {}["no such figure"]


def refuses(*, progress):
    """Refuse an input, as a check of the package does."""
    raise ChutedynError("t_end = -1 s is not allowed: must be positive")


def dies(*, progress):
    """End the process without a word."""
    os._exit(3)


def sigint_is_blocked(*, progress):
    """Whether SIGINT is blocked in this process."""
    return signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, [])


def writes_slowly(path, *, progress):
    """Start writing ``path`` (:func:`chutedyn.base.files.written`), say so, then take a
    minute to finish it."""
    with written(path) as tmp:
        tmp.write_text("half")
        progress(str(tmp))
        time.sleep(60.0)
