"""Shared fixtures."""

import pytest

from chutedyn.cli import main


@pytest.fixture
def cli(capsys):
    """Run the command line; return (exit code, stdout, stderr)."""

    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run
