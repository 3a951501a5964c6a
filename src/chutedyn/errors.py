"""Exceptions of chutedyn.

Every error that a user can cause is a :class:`ChutedynError`; the command-line
interface prints its message and exits with code 2, without a traceback. An input that is
allowed but probably not what was meant gives a :class:`ChutedynWarning` (Python's
:mod:`warnings`), which the command line prints once, on one line.
"""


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
