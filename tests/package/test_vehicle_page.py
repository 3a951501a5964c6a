"""What docs/model-your-own-vehicle.md prints, computed again.

The page's TOML blocks make ``vehicle.toml`` (all but the last) and ``dispersion.toml`` (the
last); its ``chutedyn simulate`` and ``chutedyn montecarlo summarize`` console blocks are run
again (the Monte Carlo study first, as the page says) and must print the block's lines
(``wrote`` lines of the simulation left out, as on the page); the reading of the descent
(its peaks and decay, the linear models beside it) is computed from the run and the models.
"""

from __future__ import annotations

import math
import re
import shlex
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

pytestmark = pytest.mark.slow

PAGE = Path(__file__).resolve().parents[2] / "docs" / "model-your-own-vehicle.md"
TEXT = PAGE.read_text(encoding="utf-8")


def _console(command: str) -> tuple[list[str], list[str]]:
    """``(argv, printed lines)`` of the console block that starts with ``$ command``."""
    for block in re.findall(r"```console\n(.*?)```", TEXT, flags=re.S):
        lines = block.splitlines()
        if lines[0].startswith(f"$ {command}"):
            n = 1
            while lines[n - 1].endswith("\\"):
                n += 1
            argv = shlex.split(" ".join(ln.rstrip("\\") for ln in lines[:n])[2:])
            return argv[1:], lines[n:]
    raise AssertionError(f"no console block starts with $ {command}")


NUMBER = re.compile(r"[-+]?\d+(?:\.(\d+))?(?:[eE][-+]?\d+)?")


def assert_same_table(printed: list[str], shown: list[str]) -> None:
    """The printed lines are the shown ones, their numbers equal to within one unit in the
    last digit shown (a run on another processor may round the fifth digit the other way);
    every word and column exactly."""
    assert len(printed) == len(shown), (printed, shown)
    for got, want in zip(printed, shown, strict=True):
        assert NUMBER.sub("#", got).rstrip() == NUMBER.sub("#", want).rstrip(), (got, want)
        for g, w in zip(NUMBER.finditer(got), NUMBER.finditer(want), strict=True):
            digits = len(w.group(1) or "")
            exponent = int(w.group(0).lower().split("e")[1]) if "e" in w.group(0).lower() else 0
            unit = 10.0 ** (exponent - digits)
            assert abs(float(g.group(0)) - float(w.group(0))) <= unit * 1.0001, (got, want)


def test_the_table_check_allows_the_last_digit_and_nothing_more():
    assert_same_table(["x  8.7126  9.5"], ["x  8.7125  9.5"])
    for wrong in (["x  8.7128  9.5"], ["y  8.7125  9.5"], ["x  8.7125  9.7"], ["x  8.7125"]):
        with pytest.raises(AssertionError):
            assert_same_table(wrong, ["x  8.7125  9.5"])


@pytest.fixture
def files(tmp_path, monkeypatch):
    blocks = re.findall(r"```toml\n(.*?)```", TEXT, flags=re.S)
    (tmp_path / "vehicle.toml").write_text("".join(blocks[:-1]))
    (tmp_path / "dispersion.toml").write_text(blocks[-1])
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_simulation_block(cli, files):
    argv, shown = _console("chutedyn simulate vehicle.toml")
    code, out, err = cli(*argv)
    assert code == 0, err
    printed = [ln.rstrip() for ln in out.splitlines() if not ln.startswith("wrote ")]
    assert printed == [ln.rstrip() for ln in shown]
    # the reading: peaks every 12.3 s decaying at about 0.037 1/s, from 1.68 deg at 2.6 s
    # to 0.008 deg at 150 s
    run = pd.read_csv(files / "descent.csv")
    t, th = run["t [s]"].to_numpy(), run["theta [deg]"].to_numpy()
    k = np.nonzero((th[1:-1] > th[:-2]) & (th[1:-1] >= th[2:]) & (th[1:-1] > 0))[0] + 1
    assert np.mean(np.diff(t[k])) == pytest.approx(12.3, abs=0.05)
    assert -np.polyfit(t[k], np.log(th[k]), 1)[0] == pytest.approx(0.037, abs=5e-4)
    assert (t[k[0]], th[k[0]]) == (pytest.approx(2.6), pytest.approx(1.68, abs=5e-3))
    assert (t[k[-1]], th[k[-1]]) == (pytest.approx(150.0, abs=0.5),
                                     pytest.approx(0.008, abs=5e-4))


def test_the_models_beside_the_descent(files):
    """The linearised multibody model 12.36 s and 0.031 1/s, the cluster's geometry
    +0.015 1/s of b and -0.11 rad/s of the frequency; the paper's equation 9.98 s and
    0.016 1/s; the coupled dumbbell 10.13 s and 0.016 1/s."""
    import chutedyn
    from chutedyn.stability.damping import damping_budget

    sc = chutedyn.load_scenario(files / "vehicle.toml")
    b = damping_budget(sc, "multibody")
    assert b.b == pytest.approx(0.031, abs=5e-4)
    assert 2 * math.pi / b.full.imag == pytest.approx(12.36, abs=5e-3)
    cluster = b.term("cluster")
    assert cluster.b == pytest.approx(0.015, abs=5e-4)
    assert cluster.omega == pytest.approx(-0.11, abs=5e-3)
    paper = chutedyn.analyze(sc)
    assert (float(paper.period), float(paper.b)) == (pytest.approx(9.98, abs=5e-3),
                                                    pytest.approx(0.016, abs=5e-4))
    lam = chutedyn.modal_analysis(sc).pendulum.eigenvalue
    assert (2 * math.pi / lam.imag, -lam.real) == (pytest.approx(10.13, abs=5e-3),
                                                   pytest.approx(0.016, abs=5e-4))


def test_the_monte_carlo_block(cli, files):
    code, _, err = cli("montecarlo", "vehicle.toml", "--distributions", "dispersion.toml",
                       "--samples", "400", "--seed", "1", "--out", "landing.parquet",
                       "--scheduler", "serial", "-q")
    assert code == 0, err
    argv, shown = _console("chutedyn montecarlo summarize landing.parquet")
    code, out, err = cli(*argv)
    assert code == 0, err
    assert_same_table(out.splitlines(), shown)
