"""The ``chutedyn`` command line.

Each subcommand lives in its own module of this package, which defines
``register(subparsers)``; the module list is :data:`COMMANDS`. No physics lives here:
the commands parse arguments, call the library and print or write its results.
Errors caused by input (:class:`~chutedyn.errors.ChutedynError`) print one message
on standard error and exit with code 2, without a traceback; Ctrl-C prints one line (the
command's own, if its :class:`KeyboardInterrupt` carries one) and exits with code 130.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import sys
import threading

from ..errors import ChutedynError

#: Subcommand modules of this package, in help order.
COMMANDS = ("analyze", "config", "derive", "modes", "simulate", "reproduce", "study",
            "montecarlo", "identify", "examples")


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
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(argv)
    args.argv = argv
    try:
        return args.func(args) or 0
    except ChutedynError as exc:
        print(f"chutedyn {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(f"chutedyn {args.command}: {str(exc) or 'interrupted'}", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of standard output went away (``chutedyn ... | head``): quiet exit,
        # with the rest of the output sent nowhere rather than to a closed pipe
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1


def run() -> None:
    """Console-script entry: :func:`main`, then exit with its code.

    Once the command has finished, its output is flushed and the exit handlers
    (:mod:`atexit`) have run, the process ends without tearing the interpreter down:
    freeing the million-odd objects that numba's and pint's registries hold takes about
    0.2 s, a seventh of a warm ``chutedyn simulate`` (``benchmarks/bench_cli_startup.py``),
    and the operating system reclaims the memory at once. If other threads are still
    alive, or a stream cannot be flushed, the interpreter exits as usual.
    """
    code = main()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):
        sys.exit(code)
    if threading.active_count() > 1:
        sys.exit(code)
    atexit._run_exitfuncs()
    os._exit(code)


if __name__ == "__main__":  # pragma: no cover
    run()
