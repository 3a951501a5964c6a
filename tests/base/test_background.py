"""A function in a second process (:mod:`chutedyn.base.background`): its messages and result,
its errors as ChutedynError, a process that dies, Ctrl-C left to this process, an early exit
stopping it without a half-written file."""

from __future__ import annotations

import time

import pytest

import background_helpers as helpers
from chutedyn.base.background import Background
from chutedyn.base.errors import ChutedynError


def test_messages_in_order_then_the_result():
    seen = []
    with Background(helpers.counts, 3, what="counting", entry="test") as job:
        assert job.result(seen.append) == [0, 1, 2]
    assert seen == ["step 0", "step 1", "step 2"]


def test_relay_passes_what_has_come_without_waiting():
    seen = []
    with Background(helpers.counts, 2, what="counting", entry="test") as job:
        job.relay(seen.append)  # maybe nothing yet
        assert job.result(seen.append) == [0, 1]
        job.relay(seen.append)  # after the result: nothing more
    assert seen == ["step 0", "step 1"]


def test_an_exception_in_the_second_process_is_a_chutedyn_error_naming_it():
    seen = []
    t0 = time.monotonic()
    with Background(helpers.fails, what="Sec. IV.A (Figs. 4-10)", entry="test") as job:
        with pytest.raises(ChutedynError) as err:
            job.result(seen.append)
    message = str(err.value)
    assert message.startswith("Sec. IV.A (Figs. 4-10) failed in the second process: KeyError: ")
    assert "'no such figure'" in message
    assert "background_helpers.py line" in message and "in fails" in message
    assert seen == ["started"]
    assert time.monotonic() - t0 < 30  # answered, not hung
    assert not job._process.is_alive()


def test_a_chutedyn_error_keeps_its_message():
    with Background(helpers.refuses, what="Sec. IV.A", entry="test") as job:
        with pytest.raises(ChutedynError, match=r"^t_end = -1 s is not allowed: must be "
                                                r"positive$"):
            job.result()


def test_a_process_that_dies_is_reported_with_its_exit_code():
    with Background(helpers.dies, what="Sec. IV.A", entry="test") as job:
        with pytest.raises(ChutedynError, match=r"^Sec. IV.A: the second process ended "
                                                r"\(exit code 3\) before it finished$"):
            job.result()


def test_sigint_is_blocked_in_the_second_process_only():
    import signal

    with Background(helpers.sigint_is_blocked, what="mask", entry="test") as job:
        assert job.result() is True
    assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, [])


def test_leaving_early_stops_it_and_leaves_no_half_written_file(tmp_path):
    target = tmp_path / "fig04.png"
    seen = []
    with pytest.raises(KeyboardInterrupt):
        with Background(helpers.writes_slowly, target, what="writing", entry="test") as job:
            while not seen:
                job.relay(seen.append)
                time.sleep(0.02)
            raise KeyboardInterrupt
    assert not job._process.is_alive()
    assert job._process.exitcode == 128 + 15  # SIGTERM, through Python's exit
    assert list(tmp_path.iterdir()) == []  # neither the target nor its temporary file
