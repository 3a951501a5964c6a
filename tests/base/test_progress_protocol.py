"""The progress protocol's pieces: the null progress and the tqdm bar."""

from __future__ import annotations

import io

from chutedyn.base.progress import TqdmProgress, no_progress


def test_no_progress_accepts_a_report_and_does_nothing():
    assert no_progress(3, 7, "settling") is None
    assert no_progress(0, 0) is None


def test_the_bar_counts_the_reports_and_shows_the_message():
    out = io.StringIO()
    with TqdmProgress(file=out, unit="run", mininterval=0, ascii=True) as bar:
        assert out.getvalue() == ""  # no bar before the first report
        bar(0, 4)
        bar(1, 4, "2 across")
        bar(3, 5, "3 at 60 deg")  # two steps at once; the total raised
        assert (bar.done, bar.total) == (3, 5)
    text = out.getvalue()
    assert "3/5" in text and "3 at 60 deg" in text and "run/s" in text


def test_work_done_before_the_first_report_is_the_bars_start():
    out = io.StringIO()
    with TqdmProgress(file=out, mininterval=0, ascii=True) as bar:
        bar(40, 100)  # a run continued: 40 of 100 already done
        bar(60, 100)
    text = out.getvalue()
    assert "40/100" in text and "60/100" in text
    assert " 0/100" not in text  # the bar never stood at 0


def test_a_disabled_bar_draws_nothing_and_keeps_the_counts():
    out = io.StringIO()
    with TqdmProgress(file=out, disable=True) as bar:
        bar(2, 9, "x")
    assert out.getvalue() == "" and (bar.done, bar.total) == (2, 9)
