"""Progress of a long computation: one protocol for every function that reports it.

A function that takes a while accepts ``progress``, a :class:`Progress`, and calls it as
``progress(done, total, message)`` as its work advances: ``done`` of ``total`` steps are
finished, and ``message`` says in a few words what the step just finished or now begun is
(``"settling from 10 deg: cycle"``). ``total`` is the number of steps as far as the
function knows it then; a function whose steps are not all known in advance may raise it
later. The default, :func:`no_progress`, reports nothing; :class:`TqdmProgress` draws the
counts as a tqdm bar; the command line prints the messages, or draws a bar, on standard
error.

A report to standard output, for example::

    limit_cycles(scenario, progress=lambda done, total, message: print(done, total, message))
"""

from __future__ import annotations

from typing import Protocol


class Progress(Protocol):
    """What a function that reports progress calls: ``progress(done, total, message)``."""

    def __call__(self, done: int, total: int, message: str = "") -> None:
        """Report that ``done`` of ``total`` steps are finished.

        Parameters
        ----------
        done : int
            Steps finished, ``0 <= done <= total``.
        total : int
            Steps in all, as far as known.
        message : str
            What the step just finished or now begun is, in a few words (may be empty).
        """


def no_progress(done: int, total: int, message: str = "") -> None:
    """The :class:`Progress` that reports nothing (the default of every function that takes
    one).

    Parameters
    ----------
    done : int
        Steps finished.
    total : int
        Steps in all.
    message : str
        What the step is.
    """


class TqdmProgress:
    """A :class:`Progress` drawn as a tqdm bar: its count ``done`` of ``total``, the message
    after it.

    The bar is made at the first report, starting at that report's ``done`` (work done
    before, as when a run continues, does not count in the rate and the time left). Use it
    as a context manager, or call :meth:`close`, to close the bar.

    Parameters
    ----------
    **options
        Keyword arguments of :class:`tqdm.tqdm` (``desc``, ``unit``, ``disable``, ``file``,
        ...), except ``total`` and ``initial``.

    Attributes
    ----------
    done, total : int
        The last report's counts (0 before the first), kept when the bar is disabled.
    """

    def __init__(self, **options):
        self.options = options
        self.done = self.total = 0
        self._bar = None

    def __call__(self, done: int, total: int, message: str = "") -> None:
        """Move the bar to ``done`` of ``total`` and show ``message`` after it.

        Parameters
        ----------
        done : int
            Steps finished.
        total : int
            Steps in all, as far as known.
        message : str
            What the step is (shown after the bar when not empty).
        """
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(total=total, initial=done, **self.options)
        bar = self._bar
        if total != bar.total:
            bar.total = total
        if message:
            bar.set_postfix_str(message, refresh=False)
        if done > bar.n:
            bar.update(done - bar.n)
        self.done, self.total = done, total

    def close(self) -> None:
        """Close the bar (once it is drawn; nothing happens before the first report)."""
        if self._bar is not None:
            self._bar.close()

    def __enter__(self) -> TqdmProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
