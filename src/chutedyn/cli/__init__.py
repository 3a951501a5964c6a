"""The ``chutedyn`` command line.

Each subcommand lives in its own module of this package, which defines
``register(subparsers)``; the module list is :data:`COMMANDS`. No physics lives here:
the commands parse arguments, call the library and print or write its results.
Errors caused by input (:class:`~chutedyn.errors.ChutedynError`) print one message
on standard error and exit with code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import ChutedynError

#: Subcommand modules of this package, in help order.
COMMANDS = ("analyze", "config", "derive", "modes", "simulate", "reproduce", "study",
            "montecarlo", "identify")


class _Version(argparse.Action):
    """``--version``: the version is looked up only when asked for."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__

        print(f"chutedyn {__version__}")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors exit with code 2 and one line."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every subcommand registered."""
    parser = _Parser(prog="chutedyn", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action=_Version, help="show the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``chutedyn`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args) or 0
    except ChutedynError as exc:
        print(f"chutedyn {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"chutedyn {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
