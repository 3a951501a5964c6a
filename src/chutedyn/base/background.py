"""A function run in a second process while this one goes on.

:class:`Background` starts a fresh interpreter (multiprocessing's ``spawn`` context: no
state or thread of this process is copied into it) that calls one module-level function
and sends back the messages it reports and its result. ``chutedyn reproduce`` computes and
draws Sec. IV.A (Figs. 4-10) there while this process computes Sec. IV.B, so that the
drawing and the numerics share the machine's cores.

- **Errors.** A :class:`~chutedyn.base.errors.ChutedynError` raised in the second process
  is raised here with its message; any other exception as a ``ChutedynError`` naming its
  type, message and the line that raised it; a process that ends without a result (killed,
  crashed) as a ``ChutedynError`` with its exit code. Nothing waits on a process that has
  gone.
- **Ctrl-C is this process's.** The second process starts with SIGINT blocked (the signal
  mask is inherited), so a terminal's Ctrl-C, sent to the whole process group, interrupts
  this process only. Leaving the ``with`` block before the result (an error, Ctrl-C) stops
  the second process and waits for it: its pipe is closed and it gets SIGTERM, which ends
  it through Python's exception handling, so a file it is writing with
  :func:`chutedyn.base.files.written` is removed, not left half-written; the files it
  finished stay. (An exit that a callback swallows ends it at its next message, which finds
  the pipe closed; one still running after :data:`STOP_S` is killed.)
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.resource_tracker
import os
import signal
import sys
import traceback
from contextlib import contextmanager
from pathlib import Path

from chutedyn.base.errors import ChutedynError
from chutedyn.base.spawning import refusal, unguarded_script

#: Seconds the second process has to end after SIGTERM before it is killed.
STOP_S = 10.0


@contextmanager
def sigint_blocked():
    """SIGINT blocked in this thread meanwhile: threads and processes started meanwhile
    keep it blocked; one that arrives meanwhile is delivered on exit.

    multiprocessing's resource tracker is started first: starting it unblocks SIGINT in the
    thread that starts it.
    """
    multiprocessing.resource_tracker.ensure_running()
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _stop(signum, frame):
    raise SystemExit(128 + signum)


def _unraisable(report):
    """In the second process: an exit that a callback swallowed is not printed (it then stops
    at its next message, which finds the pipe closed)."""
    if not isinstance(report.exc_value, SystemExit):
        sys.__unraisablehook__(report)


def _described(exc: BaseException) -> str:
    """``"TypeError: message (figures_sec4a.py line 52, in fig4)"``."""
    where = traceback.extract_tb(exc.__traceback__)
    text = f"{type(exc).__name__}: {exc}"
    if where:
        frame = where[-1]
        text += f" ({Path(frame.filename).name} line {frame.lineno}, in {frame.name})"
    return text


def _serve(conn, fn, args):
    """In the second process: ``fn(*args, progress=...)``, its messages and its end sent
    through ``conn``."""
    signal.signal(signal.SIGTERM, _stop)
    sys.unraisablehook = _unraisable
    try:
        reply = ("result", fn(*args, progress=lambda message: conn.send(("message", message))))
    except ChutedynError as exc:
        reply = ("refused", str(exc))
    except Exception as exc:  # noqa: BLE001 - any failure reaches the first process
        reply = ("failed", _described(exc))
    try:
        conn.send(reply)
    except BrokenPipeError:  # the first process has gone
        sys.exit(1)
    # done: its files are closed, so it ends at once, without the interpreter's teardown
    # (half a second of a process that has imported matplotlib, which the first waits for)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


class Background:
    """``fn(*args, progress=report)`` run in a second process (module docstring); use it as a
    context manager.

    Parameters
    ----------
    fn : callable
        A module-level function (sent by name); ``report(message)`` sends ``message``, a
        string, to :meth:`relay` or :meth:`result`. Its return value must pickle.
    *args
        Its positional arguments (they must pickle).
    what : str
        What it computes, for the error messages (``"Sec. IV.A (Figs. 4-10)"``).
    entry : str
        The public function that starts it (``"chutedyn.app.reproduce.reproduce"``),
        named in the refusal of a call from a script's unguarded top level.

    Raises
    ------
    ChutedynError
        Called from a script's top level outside ``if __name__ == "__main__":``, whose
        code the second process would run again (:mod:`chutedyn.base.spawning`).
    """

    def __init__(self, fn, *args, what: str, entry: str):
        script = unguarded_script()
        if script is not None:
            raise ChutedynError(refusal(f"{entry} (computing {what} in a second process)",
                                        script, entry))
        context = multiprocessing.get_context("spawn")
        self.what = what
        self._conn, child = context.Pipe(duplex=False)
        self._process = context.Process(target=_serve, args=(child, fn, args), daemon=True,
                                        name=f"chutedyn: {what}")
        self._done = False
        self._result = None
        with sigint_blocked():
            self._process.start()
        child.close()  # the pipe then reads as ended once the second process has ended

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _receive(self, report) -> None:
        """Wait for the next message and pass it to ``report``, or keep the result."""
        try:
            kind, value = self._conn.recv()
        except EOFError:
            self._process.join()
            self._done = True
            raise ChutedynError(f"{self.what}: the second process ended (exit code "
                                f"{self._process.exitcode}) before it finished") from None
        if kind == "message":
            report(value)
            return
        self._done = True
        if kind == "refused":
            raise ChutedynError(value)
        if kind == "failed":
            raise ChutedynError(f"{self.what} failed in the second process: {value}")
        self._result = value

    def relay(self, report) -> None:
        """Pass each message reported so far to ``report(message)``, without waiting.

        Parameters
        ----------
        report : callable
            Called with each message, a string, in the order reported.

        Raises
        ------
        ChutedynError
            As :meth:`result`, if the function has failed meanwhile.
        """
        while not self._done and self._conn.poll():
            self._receive(report)

    def result(self, report=lambda message: None):
        """Wait for the function's return value, passing the messages on the way to
        ``report``.

        Parameters
        ----------
        report : callable, optional
            Called with each message, a string, in the order reported.

        Returns
        -------
        object
            What the function returned.

        Raises
        ------
        ChutedynError
            If the function raised, or the second process ended without a result.
        """
        while not self._done:
            self._receive(report)
        return self._result

    def close(self) -> None:
        """Wait for the second process to end; if its result has not come, stop it first:
        close the pipe (its next message fails) and send SIGTERM, then SIGKILL if it has
        not ended within :data:`STOP_S`."""
        if not self._done:
            self._conn.close()
            if self._process.is_alive():
                self._process.terminate()
            self._process.join(STOP_S)
            if self._process.is_alive():
                self._process.kill()
        self._process.join()
        self._conn.close()
