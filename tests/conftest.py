"""Shared fixtures."""

import pytest

from chutedyn.app.cli import main


@pytest.fixture
def cli(capsys):
    """Run the command line; return (exit code, stdout, stderr)."""

    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


def pytest_collection_modifyitems(config, items):
    """With pytest-xdist's ``--dist loadgroup`` (pyproject.toml), the tests of a module that
    use a module- or session-scoped fixture go to one worker, so that the fixture is
    computed once (a module may name its own group); every other test goes to whichever
    worker is free."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None or item.get_closest_marker("xdist_group"):
            continue
        scopes = {d.scope for name in info.names_closure
                  for d in info.name2fixturedefs.get(name, ())}
        if scopes & {"module", "session"}:
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))
