"""Progress bars and messages go to standard error only when it is a terminal.

Each long command runs with standard error piped, as in a log or CI job: no bar, no
progress line. With a terminal (a pseudo-terminal here) the bar shows. The library reports
progress by one protocol, ``progress(done, total, message)`` (:mod:`chutedyn.base.progress`),
which the command line prints as lines or draws as a bar.
"""

from __future__ import annotations

import argparse
import fcntl
import io
import os
import pty
import struct
import subprocess
import sys
import termios

import pytest

import chutedyn
from chutedyn.app.cli.common import progress_printer
from chutedyn.base.progress import no_progress
from mc_helpers import env, write_config

#: What a tqdm bar or a progress line leaves on standard error.
BAR_MARKS = ("%|", "it/s", "sample/s", "point/s", "\r")


def test_the_library_reports_done_of_total(tmp_path):
    from chutedyn.flight.comparison import compare
    from chutedyn.montecarlo import load_study, run_montecarlo
    from chutedyn.studies.apparent_mass import apparent_mass_effect

    calls = []
    apparent_mass_effect([chutedyn.preset("a"), chutedyn.preset("b")], multibody=False,
                         progress=lambda *report: calls.append(report))
    assert calls == [(1, 2, "a"), (2, 2, "b")]
    calls.clear()
    compare(models=(), progress=lambda *report: calls.append(report))
    assert calls == [(0, 1, "linear periods over the riser length")]
    calls.clear()
    run_montecarlo(load_study(write_config(tmp_path)), tmp_path / "r.parquet", 12, 1,
                   chunk_size=5, scheduler="serial",
                   progress=lambda done, total, message: calls.append((done, total)))
    assert calls == [(0, 12), (5, 12), (10, 12), (12, 12)]


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_the_command_line_prints_the_messages_on_a_terminal_only(monkeypatch):
    monkeypatch.setattr(sys, "stderr", _Terminal())
    say = progress_printer(argparse.Namespace(quiet=False))
    say(0, 3, "stage 1/3: reading")
    say(1, 3)  # no message: no line
    assert sys.stderr.getvalue() == "  stage 1/3: reading\n"
    assert progress_printer(argparse.Namespace(quiet=True)) is no_progress
    monkeypatch.setattr(sys, "stderr", io.StringIO())  # not a terminal
    assert progress_printer(argparse.Namespace(quiet=False)) is no_progress


def _commands(tmp_path):
    config = write_config(tmp_path)
    return {
        "montecarlo": ["montecarlo", config, "--samples", "20", "--seed", "1", "--chunk-size",
                       "5", "--scheduler", "serial", "--out", tmp_path / "r.parquet"],
        "study-map": ["study", "map", "--case", "a", "--x", "aero.normal_force_slope=0.6:1:2",
                      "--y", "aero.axial_force_coefficient=0.7:0.9:2", "--unsteady=-1:1:2",
                      "--slope=0.5:1:2", "--out", tmp_path / "map"],
        "identify": ["identify", os.path.join(os.path.dirname(__file__), "..", "..", "src",
                                              "chutedyn", "data", "drop_test.csv")],
    }


def _run(argv, stderr):
    return subprocess.run([sys.executable, "-m", "chutedyn", *map(str, argv)], env=env(),
                          stdout=subprocess.PIPE, stderr=stderr, timeout=120)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["montecarlo", "study-map", "identify"])
def test_no_progress_when_standard_error_is_not_a_terminal(tmp_path, name):
    done = _run(_commands(tmp_path)[name], subprocess.PIPE)
    err = done.stderr.decode()
    assert done.returncode == 0, err
    assert not any(m in err for m in BAR_MARKS), err
    assert "stage 1" not in err, err  # identify's progress lines


@pytest.mark.slow
def test_the_montecarlo_bar_shows_on_a_terminal(tmp_path):
    main, tty = pty.openpty()
    # a terminal of 80 columns (a new one has none, and a bar of no width is not drawn)
    fcntl.ioctl(tty, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    try:
        done = _run(_commands(tmp_path)["montecarlo"], tty)
        os.close(tty)
        tty = None
        err = b""
        while True:
            try:
                chunk = os.read(main, 65536)
            except OSError:  # the terminal's other end is closed: all was read
                break
            if not chunk:
                break
            err += chunk
    finally:
        if tty is not None:
            os.close(tty)
        os.close(main)
    assert done.returncode == 0, err
    assert b"20.0/20.0" in err and b"sample/s" in err, err
