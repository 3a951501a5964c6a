"""The engine on a real Dask cluster of processes started here, and interrupted runs."""

import faulthandler
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from mc_helpers import DaskProcesses, env, write_config

pytestmark = pytest.mark.slow

N, SEED, CHUNK = 200, 2026, 10

#: No test here may take longer [s]: a hang dumps every thread's traceback and exits.
HARD_LIMIT = 240


@pytest.fixture(autouse=True)
def bounded_in_time():
    faulthandler.dump_traceback_later(HARD_LIMIT, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


@pytest.fixture
def serial(tmp_path):
    """The uninterrupted serial run of the fast runner: the reference."""
    study = load_study(write_config(tmp_path, name="fast.toml"))
    run_montecarlo(study, tmp_path / "serial.parquet", N, SEED, chunk_size=33,
                   scheduler="serial", progress=False)
    return ResultStore(tmp_path / "serial.parquet").read()


def _assert_complete_and_equal(df, reference):
    assert df["sample"].tolist() == list(range(N))  # every sample, once
    assert (df["status"] == "ok").all()
    pd.testing.assert_frame_equal(df, reference, check_exact=True)


def test_two_dask_workers_give_the_serial_results(tmp_path, serial):
    study = load_study(write_config(tmp_path))
    with DaskProcesses(2) as cluster:
        report = run_montecarlo(study, tmp_path / "dask.parquet", N, SEED, chunk_size=CHUNK,
                                scheduler=cluster.address, progress=False)
    assert report.workers == 2 and report.computed == N
    _assert_complete_and_equal(ResultStore(tmp_path / "dask.parquet").read(), serial)


def test_a_worker_killed_halfway_costs_only_a_retry(tmp_path, serial):
    study = load_study(write_config(tmp_path, runner="mc_helpers:SLOW"))
    written = []
    with DaskProcesses(2) as cluster:
        def on_chunk(start, stop):
            written.append(start)
            if len(written) == N // CHUNK // 2:
                cluster.kill_worker(0)

        report = run_montecarlo(study, tmp_path / "killed.parquet", N, SEED, chunk_size=CHUNK,
                                scheduler=cluster.address, progress=False, on_chunk=on_chunk)
        assert cluster.workers[0].poll() is not None  # it really died
    assert report.computed == N and len(written) == N // CHUNK
    _assert_complete_and_equal(ResultStore(tmp_path / "killed.parquet").read(), serial)


def _command(config, out, scheduler="serial"):
    return [sys.executable, "-m", "chutedyn", "montecarlo", str(config), "--samples", str(N),
            "--seed", str(SEED), "--chunk-size", str(CHUNK), "--scheduler", scheduler,
            "--out", str(out), "--no-progress"]


def _parts(out):
    return len(list(out.glob("part-*.parquet"))) if out.exists() else 0


@pytest.mark.parametrize("scheduler", ["serial", "local"])
def test_sigint_leaves_a_valid_partial_file_and_the_rerun_completes_it(tmp_path, serial,
                                                                        scheduler):
    config = write_config(tmp_path, runner="mc_helpers:SLOW")
    out = tmp_path / "interrupted.parquet"
    cmd = _command(config, out, scheduler)
    if scheduler == "local":
        cmd += ["--workers", "2"]
    # a session of its own: SIGINT goes to the whole process group, as Ctrl-C in a terminal
    # does (the local cluster's worker processes get it too)
    proc = subprocess.Popen(cmd, env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        while _parts(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err.decode()
    partial = ResultStore(out).read()  # a valid dataset on its own
    assert 0 < len(partial) < N
    assert partial["sample"].is_unique
    same = serial.set_index("sample").loc[partial["sample"]].reset_index()
    pd.testing.assert_frame_equal(partial, same, check_exact=True)
    # the rerun continues serially: the scheduler does not change the results
    again = subprocess.run(_command(config, out, "serial"), env=env(), capture_output=True,
                           timeout=120)
    assert again.returncode == 0, again.stderr.decode()
    assert f"{len(partial)} already done" in again.stdout.decode()
    _assert_complete_and_equal(ResultStore(out).read(), serial)


def test_local_cluster_workers_run_without_profiler_and_trim_threshold(tmp_path):
    """The engine's own local cluster applies cluster.LOCAL_WORKERS in its workers."""
    out = tmp_path / "probe.parquet"
    run_montecarlo(load_study(write_config(tmp_path, runner="mc_helpers:PROBE")), out, 2, 1,
                   scheduler="local", workers=1, progress=False)
    df = ResultStore(out).read()
    assert (df["status"] == "ok").all()
    assert (df["profiler [-]"] == 0.0).all() and (df["trim_threshold_set [-]"] == 0.0).all()
