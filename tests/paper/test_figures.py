"""Figure regression: the figures of ``chutedyn reproduce`` against stored baselines.

Each figure of :mod:`chutedyn.app.reproduce.figures_sec4a` (Figs. 4-10) and
:mod:`chutedyn.app.reproduce.figures_sec4b` (Figs. 11-12) is drawn at :data:`DPI` under a fixed
style (matplotlib's ``default`` style, the Agg backend, DejaVu Sans, no antialiasing,
which keeps the PNGs small) and compared with
``tests/paper/baseline/figNN.png`` by :func:`matplotlib.testing.compare.compare_images` with an
RMS tolerance of :data:`TOL`. The same figure renders to the same pixels (RMS 0); one
curve of Fig. 4 scaled by 1.3, or drawn at 60 % of its time axis, differs by RMS 11-12,
so the tolerance leaves room only for rendering differences of other library versions.

Regenerate the baselines after an intended change of a figure with::

    CHUTEDYN_UPDATE_BASELINES=1 pytest tests/paper/test_figures.py

and look at the new PNGs before committing them.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")
import matplotlib.style  # noqa: E402
from matplotlib.testing.compare import compare_images  # noqa: E402

from chutedyn.app.reproduce.figures_sec4a import FIGURES  # noqa: E402
from chutedyn.app.reproduce.figures_sec4b import FIGURES as FIGURES_SEC4B  # noqa: E402
from chutedyn.app.reproduce.sec4a import sec4a_responses  # noqa: E402
from chutedyn.app.reproduce.sec4b import sec4b_runs  # noqa: E402

BASELINE = Path(__file__).parent / "baseline"
DPI = 45
TOL = 2.0
UPDATE = bool(os.environ.get("CHUTEDYN_UPDATE_BASELINES"))

pytestmark = pytest.mark.slow

STYLE = {"font.family": "DejaVu Sans", "savefig.dpi": DPI, "text.usetex": False,
         "lines.antialiased": False, "patch.antialiased": False, "text.antialiased": False,
         "svg.fonttype": "path"}


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """Every reproduce figure drawn into a temporary folder: ``{num: path}``."""
    out = tmp_path_factory.mktemp("figures")
    responses, runs = sec4a_responses(), sec4b_runs()
    paths = {}
    with matplotlib.style.context("default"), matplotlib.rc_context(STYLE):
        for num, draw in FIGURES.items():
            paths[num] = draw(responses, out / f"fig{num:02d}.png")
        for num, draw in FIGURES_SEC4B.items():
            paths[num] = draw(runs, out / f"fig{num:02d}.png")
    return paths


@pytest.mark.parametrize("num", sorted({**FIGURES, **FIGURES_SEC4B}))
def test_figure_matches_baseline(drawn, num):
    """Figure ``num`` looks like its baseline (RMS difference at most TOL)."""
    expected = BASELINE / f"fig{num:02d}.png"
    if UPDATE:
        BASELINE.mkdir(exist_ok=True)
        shutil.copyfile(drawn[num], expected)
        pytest.skip(f"baseline {expected.name} written")
    assert expected.exists(), f"no baseline {expected}; see this module's docstring"
    result = compare_images(str(expected), str(drawn[num]), tol=TOL, in_decorator=True)
    assert result is None, f"Figure {num} differs from its baseline: {result}"
