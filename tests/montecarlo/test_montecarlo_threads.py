"""The engine on threads of this process: the serial results, auto's choice of threads by
their measured speed-up, the warnings filters, and Ctrl-C."""

import threading
import time
import warnings

import pandas as pd
import pytest

import chutedyn.montecarlo.engine as engine
from chutedyn.base.errors import ChutedynWarning
from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from chutedyn.montecarlo.runners import Runner
from chutedyn.montecarlo.spec import MonteCarloSpec, Study
from mc_helpers import write_config

N, SEED, CHUNK = 60, 5, 10


@pytest.fixture
def study(tmp_path):
    return load_study(write_config(tmp_path))


def _with(study, function):
    """``study`` with its runner's function replaced by ``function``."""
    r = study.spec.runner
    runner = Runner(r.name, function, r.inputs, r.outputs, r.settings, r.sections)
    return Study(study.scenario, MonteCarloSpec(runner, study.spec.inputs), study.texts)


def _sleeping(study, seconds=0.005):
    """A runner that spends ``seconds`` a sample with the GIL released (as compiled code
    that releases it does), and warns about each sample."""
    def run(scenario, inputs, seed):
        time.sleep(seconds)
        warnings.warn("about this sample", ChutedynWarning, stacklevel=2)
        return study.spec.runner.function(scenario, inputs, seed)
    return _with(study, run)


def _busy(study, seconds=0.003):
    """A runner that spends ``seconds`` a sample in Python, holding the GIL."""
    def run(scenario, inputs, seed):
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            pass
        return study.spec.runner.function(scenario, inputs, seed)
    return _with(study, run)


def _serial(study, tmp_path):
    run_montecarlo(study, tmp_path / "serial", N, SEED, chunk_size=7, scheduler="serial")
    return ResultStore(tmp_path / "serial").read()


def _chunk_threads():
    return [t for t in threading.enumerate() if t.name.startswith("chutedyn-chunk")]


def test_threads_give_the_serial_results(tmp_path, study):
    report = run_montecarlo(study, tmp_path / "t", N, SEED, chunk_size=CHUNK,
                            scheduler="threads", workers=3)
    assert (report.scheduler, report.workers, report.computed) == ("threads", 3, N)
    got = ResultStore(tmp_path / "t").read()
    assert got["sample"].tolist() == list(range(N))
    pd.testing.assert_frame_equal(got, _serial(study, tmp_path), check_exact=True)
    assert not _chunk_threads()


def test_auto_runs_on_threads_a_runner_that_releases_the_gil(tmp_path, study, monkeypatch,
                                                              recwarn):
    """Two threads run a runner that waits without the GIL about twice as fast as one:
    auto, with the threshold lowered for this short run, goes on on them (and starts no
    cluster, which would save nothing over them). The serial results; the warnings
    filters as they were, no sample's warning shown."""
    sleeping = _sleeping(study)
    monkeypatch.setattr(engine, "AUTO_THREADS_SECONDS", 0.05)
    filters = list(warnings.filters)
    report = run_montecarlo(sleeping, tmp_path / "a", N, SEED, chunk_size=CHUNK, workers=2)
    assert (report.scheduler, report.workers, report.computed) == ("auto (threads)", 2, N)
    assert warnings.filters == filters
    assert not [w for w in recwarn if issubclass(w.category, ChutedynWarning)]
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "a").read(),
                                  _serial(study, tmp_path), check_exact=True)
    assert not _chunk_threads()


def test_auto_stays_serial_for_a_runner_that_holds_the_gil(tmp_path, study, monkeypatch):
    """A runner in Python gains nothing from threads: auto measures that on its first
    threaded chunks and runs the rest serially."""
    monkeypatch.setattr(engine, "AUTO_THREADS_SECONDS", 0.0)
    monkeypatch.setattr(engine, "AUTO_THREADS_SPEEDUP", 1.5)
    report = run_montecarlo(_busy(study), tmp_path / "a", N, SEED, chunk_size=CHUNK,
                            workers=2)
    assert (report.scheduler, report.workers, report.computed) == ("auto (serial)", 1, N)
    pd.testing.assert_frame_equal(ResultStore(tmp_path / "a").read(),
                                  _serial(study, tmp_path), check_exact=True)


def test_auto_measures_threads_only_for_a_run_they_could_shorten(tmp_path, study,
                                                                monkeypatch):
    """Below AUTO_THREADS_SECONDS of work that threads could save, auto tries none."""
    tried = []
    monkeypatch.setattr(engine, "_on_threads", lambda *a: tried.append(a))
    report = run_montecarlo(_sleeping(study, 0.0), tmp_path / "a", N, SEED,
                            chunk_size=CHUNK, workers=2)
    assert report.scheduler == "auto (serial)" and not tried


def test_ctrl_c_on_threads_keeps_the_finished_chunks_and_leaves_no_thread(tmp_path, study):
    out = tmp_path / "r"
    sleeping = _sleeping(study)
    written = []

    def stop_after_two(start, stop):
        written.append(start)
        if len(written) == 2:
            raise KeyboardInterrupt

    filters = list(warnings.filters)
    with pytest.raises(KeyboardInterrupt, match="20 of 60 samples saved"):
        run_montecarlo(sleeping, out, N, SEED, chunk_size=CHUNK, scheduler="threads",
                       workers=2, on_chunk=stop_after_two)
    assert not _chunk_threads() and warnings.filters == filters
    assert len(ResultStore(out).done_ranges()) == 2
    report = run_montecarlo(sleeping, out, N, SEED, chunk_size=CHUNK, scheduler="threads",
                            workers=2)
    assert (report.done_before, report.computed) == (20, 40)
    pd.testing.assert_frame_equal(ResultStore(out).read(), _serial(study, tmp_path),
                                  check_exact=True)
