"""Exceptions of chutedyn.

Every error that a user can cause is a :class:`ChutedynError`; the command-line
interface prints its message and exits with code 2, without a traceback. A refusal names
the argument at fault as the caller spelled it (:func:`spelled`): the flag on the command
line, the argument's name from Python. An input that is allowed but probably not what was
meant gives a :class:`ChutedynWarning` (Python's :mod:`warnings`), which the command line
prints once, on one line.
"""

import contextlib
import contextvars


class ChutedynError(Exception):
    """An error caused by input: a bad configuration, argument or data file."""


class ConfigError(ChutedynError):
    """A configuration file or value is invalid.

    The message names the file, the key, the value and what is allowed.
    """


class ChutedynWarning(UserWarning):
    """An allowed input that is probably not what was meant (a plausibility warning).

    The message names the key, its value and why it is suspicious.
    """


#: How the caller spells the arguments that a refusal names: ``{"dt_out": "--dt-out"}``
#: while a command runs (:func:`spelled`), nothing from Python (the argument's own name).
_SPELLING: contextvars.ContextVar[dict | None] = contextvars.ContextVar("chutedyn_spelling",
                                                                        default=None)


@contextlib.contextmanager
def spelled(**flags: str):
    """Within the block, :func:`named` and :func:`setting` give each argument as ``flags``
    spell it: the command line maps the library's arguments to the flags that set them
    (``spelled(dt_out="--dt-out")``), so that a refusal names what the user typed."""
    token = _SPELLING.set({**(_SPELLING.get() or {}), **flags})
    try:
        yield
    finally:
        _SPELLING.reset(token)


def flag(name: str) -> str | None:
    """The flag that set the argument ``name`` within :func:`spelled`, else None."""
    return (_SPELLING.get() or {}).get(name)


def named(name: str) -> str:
    """The argument ``name`` as the caller spells it: its flag within :func:`spelled`, else
    ``name`` itself."""
    return flag(name) or name


def setting(name: str, value) -> str:
    """The argument ``name`` set to ``value`` as the caller wrote it: ``"--dt-out 1e-09 s"``
    on the command line (within :func:`spelled`), ``"dt_out = 1e-09 s"`` from Python."""
    spelled_as = flag(name)
    return f"{spelled_as} {value}" if spelled_as else f"{name} = {value}"
