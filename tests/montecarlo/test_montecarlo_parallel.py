"""The engine on processes forked from this one and on threads of it: the serial results,
auto's choice, the warnings filters, a worker that dies, and Ctrl-C."""

import multiprocessing
import os
import threading
import time
import warnings

import pandas as pd
import pytest

import chutedyn.montecarlo.engine as engine
from chutedyn.base.errors import ChutedynError, ChutedynWarning
from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from chutedyn.montecarlo.linear_landing import LINEAR_LANDING, landing
from chutedyn.montecarlo.runners import Runner
from chutedyn.montecarlo.spec import MonteCarloSpec, Study
from mc_helpers import write_config

N, SEED, CHUNK = 60, 5, 10

#: This process: a forked worker has another pid, and the same value of this.
PARENT = os.getpid()


def _sleep_and_warn(scenario, inputs, seed):
    """The linear landing after 5 ms without the GIL, with a warning about the sample."""
    time.sleep(0.005)
    warnings.warn("about this sample", ChutedynWarning, stacklevel=2)
    return landing(scenario, inputs, seed)


def _die_in_a_worker(scenario, inputs, seed):
    """The linear landing here; in a forked worker, the worker's death."""
    if os.getpid() != PARENT:
        os._exit(1)
    return landing(scenario, inputs, seed)


#: Module-level runners: a forked worker receives its tasks pickled, by reference.
SLEEPING = Runner("sleeping", _sleep_and_warn, LINEAR_LANDING.inputs, LINEAR_LANDING.outputs)
DYING = Runner("dying", _die_in_a_worker, LINEAR_LANDING.inputs, LINEAR_LANDING.outputs)


@pytest.fixture
def study(tmp_path):
    return load_study(write_config(tmp_path))


def _with(study, function):
    """``study`` with its runner's function replaced by ``function`` (or the runner by a
    :class:`Runner`)."""
    r = study.spec.runner
    runner = (function if isinstance(function, Runner) else
              Runner(r.name, function, r.inputs, r.outputs, r.settings, r.sections))
    return Study(study.scenario, MonteCarloSpec(runner, study.spec.inputs), study.texts)


def _sleeping(study, seconds=0.005):
    """A runner that spends ``seconds`` a sample with the GIL released (as compiled code
    that releases it does), and warns about each sample."""
    def run(scenario, inputs, seed):
        time.sleep(seconds)
        warnings.warn("about this sample", ChutedynWarning, stacklevel=2)
        return study.spec.runner.function(scenario, inputs, seed)
    return _with(study, run)


def _busy(study, work=200_000):
    """A runner that holds the GIL through a fixed amount of work a sample (a few ms):
    a sum in one call, which no other thread can interleave with (a wait on the clock
    could, and would let two threads' samples overlap)."""
    def run(scenario, inputs, seed):
        sum(range(work))
        return study.spec.runner.function(scenario, inputs, seed)
    return _with(study, run)


def _measured_speedup(monkeypatch, speedup: float):
    """auto's threaded round computes its chunks as it does, and measures ``speedup``:
    the choice it makes is tested, not the timing of a machine that other tests share
    (the speed-ups themselves are the benchmarks')."""
    real = engine._threads_speedup

    def pinned(*args):
        real(*args)
        return speedup

    monkeypatch.setattr(engine, "_threads_speedup", pinned)


def _serial(study, tmp_path):
    run_montecarlo(study, tmp_path / "serial", N, SEED, chunk_size=7, scheduler="serial")
    return ResultStore(tmp_path / "serial").read()


def _chunk_threads():
    return [t for t in threading.enumerate() if t.name.startswith("chutedyn-chunk")]


@pytest.fixture
def forking(monkeypatch):
    """Where auto forks (Linux): the tests of the processes run there only."""
    if not engine.can_fork():
        pytest.skip("forked worker processes run on Linux only")


@pytest.fixture
def no_fork(monkeypatch):
    """auto as where it cannot fork: threads, and a cluster where one pays."""
    monkeypatch.setattr(engine, "can_fork", lambda: False)


def test_processes_give_the_serial_results(tmp_path, study, forking, recwarn):
    filters = list(warnings.filters)
    report = run_montecarlo(_with(study, SLEEPING), tmp_path / "p", N, SEED,
                            chunk_size=CHUNK, scheduler="processes", workers=3)
    assert (report.scheduler, report.workers, report.computed) == ("processes", 3, N)
    got = ResultStore(tmp_path / "p").read()
    assert got["sample"].tolist() == list(range(N))
    pd.testing.assert_frame_equal(got, _serial(study, tmp_path), check_exact=True)
    assert not multiprocessing.active_children()
    assert warnings.filters == filters
    assert not [w for w in recwarn if issubclass(w.category, ChutedynWarning)]


def test_processes_run_a_runner_that_cannot_be_pickled(tmp_path, study, forking):
    """A forked worker finds the study in the memory it was forked with, and a task
    carries only its sample range: a runner built from a local function, which pickle
    cannot send, runs in the worker too."""
    pids = tmp_path / "pids"
    pids.mkdir()

    def signed(scenario, inputs, seed):
        (pids / str(os.getpid())).touch()
        time.sleep(0.002)
        return landing(scenario, inputs, seed)

    report = run_montecarlo(_with(study, signed), tmp_path / "c", N, SEED, chunk_size=CHUNK,
                            scheduler="processes", workers=2)
    assert report.computed == N
    assert len(list(pids.iterdir())) == 2  # this process and the forked one
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "c").read(),
                                  _serial(study, tmp_path), check_exact=True)
    assert not engine._FORKED  # the run's entry is gone


def test_auto_forks_for_a_run_worth_it(tmp_path, study, forking, monkeypatch):
    """With the threshold lowered for this short run, auto forks a second process (its
    compiled model, imports and study already loaded) and computes beside it."""
    monkeypatch.setattr(engine, "AUTO_PARALLEL_SECONDS", 0.05)
    report = run_montecarlo(_with(study, SLEEPING), tmp_path / "a", N, SEED,
                            chunk_size=CHUNK, workers=2)
    assert (report.scheduler, report.workers, report.computed) == ("auto (processes)", 2, N)
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "a").read(),
                                  _serial(study, tmp_path), check_exact=True)
    assert not multiprocessing.active_children()


def test_a_worker_that_dies_leaves_its_chunks_to_this_process(tmp_path, study, forking):
    """Every forked worker dies at its first sample: the run still completes, every sample
    once and equal to the serial run's, with a warning."""
    with pytest.warns(ChutedynWarning, match="a worker process died; the .* chunks left run"):
        report = run_montecarlo(_with(study, DYING), tmp_path / "d", N, SEED,
                                chunk_size=CHUNK, scheduler="processes", workers=2)
    assert report.computed == N
    got = ResultStore(tmp_path / "d").read()
    assert got["sample"].tolist() == list(range(N))
    pd.testing.assert_frame_equal(got, _serial(study, tmp_path), check_exact=True)
    assert not multiprocessing.active_children()


def test_processes_are_refused_where_this_process_cannot_fork(tmp_path, study, no_fork):
    with pytest.raises(ChutedynError, match="scheduler 'processes' forks worker processes"):
        run_montecarlo(study, tmp_path / "x", N, SEED, scheduler="processes")


def test_threads_give_the_serial_results(tmp_path, study):
    report = run_montecarlo(study, tmp_path / "t", N, SEED, chunk_size=CHUNK,
                            scheduler="threads", workers=3)
    assert (report.scheduler, report.workers, report.computed) == ("threads", 3, N)
    got = ResultStore(tmp_path / "t").read()
    assert got["sample"].tolist() == list(range(N))
    pd.testing.assert_frame_equal(got, _serial(study, tmp_path), check_exact=True)
    assert not _chunk_threads()


def test_auto_runs_on_threads_a_runner_that_releases_the_gil(tmp_path, study, monkeypatch,
                                                              recwarn, no_fork):
    """Two threads run a runner that waits without the GIL about twice as fast as one:
    where it cannot fork, auto, with the threshold lowered for this short run, goes on on
    them (and starts no cluster, which would save nothing over them). The serial results;
    the warnings filters as they were, no sample's warning shown."""
    sleeping = _sleeping(study)
    monkeypatch.setattr(engine, "AUTO_PARALLEL_SECONDS", 0.05)
    _measured_speedup(monkeypatch, 2.0)
    filters = list(warnings.filters)
    report = run_montecarlo(sleeping, tmp_path / "a", N, SEED, chunk_size=CHUNK, workers=2)
    assert (report.scheduler, report.workers, report.computed) == ("auto (threads)", 2, N)
    assert warnings.filters == filters
    assert not [w for w in recwarn if issubclass(w.category, ChutedynWarning)]
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "a").read(),
                                  _serial(study, tmp_path), check_exact=True)
    assert not _chunk_threads()


def test_auto_stays_serial_for_a_runner_that_holds_the_gil(tmp_path, study, monkeypatch,
                                                           no_fork):
    """A runner in Python gains nothing from threads: where it cannot fork and the first
    threaded chunks measure that, auto runs the rest serially."""
    monkeypatch.setattr(engine, "AUTO_PARALLEL_SECONDS", 0.0)
    monkeypatch.setattr(engine, "AUTO_THREADS_SPEEDUP", 1.5)
    _measured_speedup(monkeypatch, 1.0)
    report = run_montecarlo(_busy(study), tmp_path / "a", N, SEED, chunk_size=CHUNK,
                            workers=2)
    assert (report.scheduler, report.workers, report.computed) == ("auto (serial)", 1, N)
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "a").read(),
                                  _serial(study, tmp_path), check_exact=True)


def test_auto_goes_parallel_only_for_a_run_it_could_shorten(tmp_path, study, monkeypatch):
    """Below AUTO_PARALLEL_SECONDS of work that W workers could save, auto tries neither
    processes nor threads."""
    tried = []
    monkeypatch.setattr(engine, "_on_threads", lambda *a: tried.append(a))
    monkeypatch.setattr(engine, "_on_processes", lambda *a: tried.append(a))
    report = run_montecarlo(_sleeping(study, 0.0), tmp_path / "a", N, SEED,
                            chunk_size=CHUNK, workers=2)
    assert report.scheduler == "auto (serial)" and not tried


@pytest.mark.parametrize("scheduler", ["processes", "threads"])
def test_ctrl_c_keeps_the_finished_chunks_and_leaves_nothing_computing(tmp_path, study,
                                                                      scheduler):
    """Ctrl-C on processes and on threads: the finished parts stay, no worker process or
    chunk thread is left, the warnings filters are as they were, and the same run
    continued gives the serial results."""
    if scheduler == "processes" and not engine.can_fork():
        pytest.skip("forked worker processes run on Linux only")
    out = tmp_path / "r"
    sleeping = _with(study, SLEEPING)
    written = []

    def stop_after_two(start, stop):
        written.append(start)
        if len(written) == 2:
            raise KeyboardInterrupt

    filters = list(warnings.filters)
    with pytest.raises(KeyboardInterrupt, match="20 of 60 samples saved"):
        run_montecarlo(sleeping, out, N, SEED, chunk_size=CHUNK, scheduler=scheduler,
                       workers=2, on_chunk=stop_after_two)
    assert not multiprocessing.active_children() and not _chunk_threads()
    assert warnings.filters == filters
    assert len(ResultStore(out).done_ranges()) == 2
    report = run_montecarlo(sleeping, out, N, SEED, chunk_size=CHUNK, scheduler=scheduler,
                            workers=2)
    assert (report.done_before, report.computed) == (20, 40)
    pd.testing.assert_frame_equal(ResultStore(out).read(), _serial(study, tmp_path),
                                  check_exact=True)


@pytest.mark.parametrize("helpers", [1, 3])
def test_the_last_chunks_are_halved_so_that_the_workers_finish_together(helpers):
    """The pool's and this thread's chunks cover every sample once; once fewer chunks are
    left than places for them, each taken is halved, down to ``LEAST_PIECE`` samples."""
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    size, chunks = 200, 12
    todo = deque((a, a + size) for a in range(0, size * chunks, size))
    written = []
    with ThreadPoolExecutor(helpers) as pool:
        engine._beside_pool(pool, lambda a, b: (a, b), lambda a, b: (a, b), todo,
                            lambda a, b, table: written.append(table), helpers)
    pieces = sorted(written)
    assert [p[0] for p in pieces] == [0] + [p[1] for p in pieces[:-1]]  # no gap, no overlap
    assert pieces[-1][1] == size * chunks
    sizes = [b - a for a, b in written]
    assert min(sizes) >= engine.LEAST_PIECE and len(written) > chunks
