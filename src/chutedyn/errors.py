"""Exceptions of chutedyn.

Every error that a user can cause is a :class:`ChutedynError`; the command-line
interface prints its message and exits with code 2, without a traceback.
"""


class ChutedynError(Exception):
    """An error caused by input: a bad configuration, argument or data file."""


class ConfigError(ChutedynError):
    """A configuration file or value is invalid.

    The message names the file, the key, the value and what is allowed.
    """
