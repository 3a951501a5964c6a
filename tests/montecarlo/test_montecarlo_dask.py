"""The engine on a real Dask cluster of processes started here, and interrupted runs."""

import faulthandler
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager

import pandas as pd
import pytest

from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo
from mc_helpers import STARTED, DaskProcesses, env, kill_started, started, write_config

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
                   scheduler="serial")
    return ResultStore(tmp_path / "serial.parquet").read()


def _assert_complete_and_equal(df, reference):
    assert df["sample"].tolist() == list(range(N))  # every sample, once
    assert (df["status"] == "ok").all()
    pd.testing.assert_frame_equal(df, reference, check_exact=True)


def _assert_quiet(err):
    """Standard error of a successful or interrupted run: no traceback, no Dask ERROR."""
    assert "Traceback" not in err and "ERROR" not in err, err


def test_two_dask_workers_give_the_serial_results(tmp_path, serial, capfd):
    study = load_study(write_config(tmp_path))
    with DaskProcesses(2) as cluster:
        report = run_montecarlo(study, tmp_path / "dask.parquet", N, SEED, chunk_size=CHUNK,
                                scheduler=cluster.address)
    assert report.workers == 2 and report.computed == N
    _assert_complete_and_equal(ResultStore(tmp_path / "dask.parquet").read(), serial)
    _assert_quiet(capfd.readouterr().err)


def test_auto_hands_a_long_run_to_a_local_cluster_started_meanwhile(tmp_path, capfd,
                                                                   monkeypatch):
    """Where this process cannot fork, a run long enough (here: any, with the thresholds
    below every gain) computes its first chunks in this process, on two threads, while a
    local cluster of ``workers - 1`` starts, then goes on beside the cluster: the cluster
    takes chunks from the front, this process from the back. The serial results, every
    sample once, nothing on standard error."""
    import chutedyn.montecarlo.engine as engine

    monkeypatch.setattr(engine, "can_fork", lambda: False)  # where auto starts a cluster
    monkeypatch.setattr(engine, "AUTO_PARALLEL_SECONDS", 0.0)
    monkeypatch.setattr(engine, "AUTO_CLUSTER_SECONDS", float("-inf"))
    real_chunk, real_start = engine.evaluate_chunk, engine._ClusterStart
    here, started_with, up = [], [], []

    def local_chunk(study, seed, start, stop):  # pickled by value to the worker, too
        here.append((start, time.monotonic()))
        return real_chunk(study, seed, start, stop)

    class Start(real_start):
        def __init__(self, workers, dashboard):
            started_with.append(workers)
            super().__init__(workers, dashboard)

        def client(self):
            c = super().client()
            up.append(time.monotonic())
            return c

    n = 6 * N  # 12 s of the slowed runner: the cluster is up long before the end
    run_montecarlo(load_study(write_config(tmp_path, name="fast.toml")),
                   tmp_path / "serial.parquet", n, SEED, scheduler="serial")
    monkeypatch.setattr(engine, "evaluate_chunk", local_chunk)
    monkeypatch.setattr(engine, "_ClusterStart", Start)
    study = load_study(write_config(tmp_path, runner="mc_helpers:SLOW"))
    done = []
    report = run_montecarlo(study, tmp_path / "auto.parquet", n, SEED, chunk_size=CHUNK,
                            workers=2, on_chunk=lambda a, b: done.append((a, b)))
    assert report.scheduler == "auto (local)" and report.computed == n
    assert started_with == [1] and report.workers == 2  # one worker and this process
    assert (0, CHUNK) in done[:2]  # the first chunks, on this process's threads
    beside = [start for start, t in here if t > up[0]]
    assert beside and min(beside) > n // 2 - CHUNK  # from the back, once the cluster is up
    got = ResultStore(tmp_path / "auto.parquet").read()
    assert got["sample"].tolist() == list(range(n)) and (got["status"] == "ok").all()
    pd.testing.assert_frame_equal(got, ResultStore(tmp_path / "serial.parquet").read(),
                                  check_exact=True)
    _assert_quiet(capfd.readouterr().err)


@pytest.fixture
def signed_in(tmp_path, monkeypatch):
    """The folder where the workers running the slowed runner sign in (mc_helpers.STARTED)."""
    folder = tmp_path / "started"
    folder.mkdir()
    monkeypatch.setenv(STARTED, str(folder))
    return folder


@contextmanager
def _cluster(kind):
    """The scheduler of a local cluster (its nannies restart a killed worker) or of two
    ``dask worker`` processes without nanny (a killed one stays dead)."""
    if kind == "local":
        yield "local"
        return
    with DaskProcesses(2) as cluster:
        yield cluster.address


@pytest.mark.parametrize("moment", ["start", "mid-run"])
@pytest.mark.parametrize("rank", [0, 1], ids=["first worker to start", "second worker"])
@pytest.mark.parametrize("kind", ["local", "tcp"])
def test_any_worker_may_die_at_any_moment(tmp_path, serial, signed_in, capfd, kind, rank,
                                          moment):
    """Each worker in turn, the first one to start a chunk included, killed as it starts
    its first sample or once half the chunks are written: the run completes, identical."""
    study = load_study(write_config(tmp_path, runner="mc_helpers:SLOW"))
    killed, written = [], []

    def on_chunk(start, stop):
        written.append(start)
        if moment == "mid-run" and len(written) == N // CHUNK // 2:
            killed.append(kill_started(signed_in, rank))

    killer = threading.Thread(target=lambda: killed.append(kill_started(signed_in, rank)))
    with _cluster(kind) as scheduler:
        if moment == "start":
            killer.start()
        report = run_montecarlo(study, tmp_path / "killed.parquet", N, SEED, chunk_size=CHUNK,
                                scheduler=scheduler, workers=2, on_chunk=on_chunk)
    assert len(killed) == 1 and killed[0] in started(signed_in)
    assert report.computed == N and len(written) == N // CHUNK
    _assert_complete_and_equal(ResultStore(tmp_path / "killed.parquet").read(), serial)
    _assert_quiet(capfd.readouterr().err)


def test_the_first_worker_lost_after_another_joined(tmp_path, serial, signed_in, capfd):
    """A worker joins a running study and the first one freezes, then dies: no data of the
    run lived on it alone (each task carries the study)."""
    study = load_study(write_config(tmp_path, runner="mc_helpers:SLOW"))
    with DaskProcesses(1) as cluster:
        def on_chunk(start, stop):
            if len(cluster.workers) == 1:
                first = cluster.workers[0]
                first.send_signal(signal.SIGSTOP)  # it can serve nothing to the newcomer
                cluster.add_worker()
                first.kill()
                first.wait(timeout=10)

        report = run_montecarlo(study, tmp_path / "joined.parquet", N, SEED, chunk_size=CHUNK,
                                scheduler=cluster.address, on_chunk=on_chunk)
        assert cluster.workers[0].returncode == -signal.SIGKILL
    assert report.computed == N and len(started(signed_in)) == 2
    _assert_complete_and_equal(ResultStore(tmp_path / "joined.parquet").read(), serial)
    _assert_quiet(capfd.readouterr().err)


@pytest.mark.parametrize("pause", [0.0, 0.05], ids=["at once", "50 ms later"])
def test_a_worker_lost_as_the_local_cluster_starts(tmp_path, serial, capfd, monkeypatch,
                                                    pause):
    """A worker of the local cluster is killed right after it registers, while the engine
    is still starting the cluster (its client just connected): the nanny's replacement does
    its work, or the other worker does it all; the run completes, identical and quiet."""
    import distributed

    from chutedyn.montecarlo import cluster

    killed = []

    class KillingClient(distributed.Client):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.wait_for_workers(2, timeout=60)
            pid = next(iter(self.run(os.getpid).values()))
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)
            time.sleep(pause)

    monkeypatch.setattr(cluster, "Client", KillingClient)
    study = load_study(write_config(tmp_path, runner="mc_helpers:SLOW"))
    report = run_montecarlo(study, tmp_path / "lost.parquet", N, SEED, chunk_size=CHUNK,
                            scheduler="local", workers=2)
    assert len(killed) == 1
    assert report.computed == N
    _assert_complete_and_equal(ResultStore(tmp_path / "lost.parquet").read(), serial)
    _assert_quiet(capfd.readouterr().err)


def _command(config, out, scheduler="serial"):
    return [sys.executable, "-m", "chutedyn", "montecarlo", str(config), "--samples", str(N),
            "--seed", str(SEED), "--chunk-size", str(CHUNK), "--scheduler", scheduler,
            "--out", str(out), "--no-progress"]


def _parts(out):
    return len(list(out.glob("part-*.parquet"))) if out.exists() else 0


def _interrupted(cmd, out, parts=3):
    """Run ``cmd`` in a session of its own and, once ``out`` holds ``parts`` parts, send
    SIGINT to its whole process group, as Ctrl-C in a terminal does (the local cluster's
    worker processes get it too); returns (exit code, standard error)."""
    proc = subprocess.Popen(cmd, env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        while _parts(out) < parts and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return proc.returncode, err.decode()


@pytest.mark.parametrize("scheduler", ["serial", "local", "processes", "threads", "auto"])
def test_sigint_says_what_is_saved_and_the_same_command_completes_it(tmp_path, serial,
                                                                      scheduler):
    """Ctrl-C on every scheduler of this machine (``auto`` forks here, on Linux: the
    slowed runner's 200 samples are worth it)."""
    if scheduler == "processes" and not sys.platform.startswith("linux"):
        pytest.skip("forked worker processes run on Linux only")
    config = write_config(tmp_path, runner="mc_helpers:SLOW")
    out = tmp_path / "interrupted.parquet"
    cmd = _command(config, out, scheduler) + (["--workers", "2"] if scheduler != "serial"
                                              else [])
    code, err = _interrupted(cmd, out)
    assert code == 130, err
    [line] = err.splitlines()  # one line: no traceback of the client or of a worker
    saved, again = re.fullmatch(
        rf"chutedyn montecarlo: interrupted, (\d+) of {N} samples saved in "
        rf"{re.escape(str(out))}; to continue, run: (.+)", line).groups()
    assert shlex.split(again) == ["chutedyn", *cmd[3:]]  # the very command
    partial = ResultStore(out).read()  # a valid dataset on its own
    assert 0 < len(partial) == int(saved) < N
    assert partial["sample"].is_unique
    same = serial.set_index("sample").loc[partial["sample"]].reset_index()
    pd.testing.assert_frame_equal(partial, same, check_exact=True)
    rerun = subprocess.run(cmd, env=env(), capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(partial)} already done" in rerun.stdout
    _assert_quiet(rerun.stderr)
    _assert_complete_and_equal(ResultStore(out).read(), serial)


def test_local_cluster_workers_run_without_profiler_and_trim_threshold(tmp_path):
    """The engine's own local cluster applies cluster.LOCAL_WORKERS in its workers."""
    out = tmp_path / "probe.parquet"
    run_montecarlo(load_study(write_config(tmp_path, runner="mc_helpers:PROBE")), out, 2, 1,
                   scheduler="local", workers=1)
    df = ResultStore(out).read()
    assert (df["status"] == "ok").all()
    assert (df["profiler [-]"] == 0.0).all() and (df["trim_threshold_set [-]"] == 0.0).all()


def _listening(pids):
    """{(ip, port): whether it answers HTTP} of the TCP sockets that ``pids`` listen on."""
    import psutil

    found = {}
    for pid in pids:
        for c in psutil.Process(pid).net_connections(kind="tcp"):
            if c.status == psutil.CONN_LISTEN:
                with socket.create_connection(c.laddr, timeout=5) as s:
                    s.sendall(b"GET /health HTTP/1.0\r\n\r\n")
                    found[c.laddr.ip, c.laddr.port] = s.recv(5) == b"HTTP/"
    return found


@pytest.mark.parametrize("dashboard", [False, True])
def test_the_local_cluster_serves_http_only_with_a_dashboard(tmp_path, capfd, dashboard):
    """Every socket of the run (client, scheduler, nannies, workers) is on 127.0.0.1 and
    none answers HTTP, but the dashboard when asked for (its address on standard error)."""
    import psutil

    sockets = {}

    def on_chunk(start, stop):
        if start == 0:
            children = psutil.Process().children(recursive=True)
            sockets.update(_listening([os.getpid(), *(p.pid for p in children)]))

    run_montecarlo(load_study(write_config(tmp_path)), tmp_path / "r.parquet", 20, 1,
                   chunk_size=10, scheduler="local", workers=2, dashboard=dashboard,
                   on_chunk=on_chunk)
    err = capfd.readouterr().err
    assert len(sockets) >= 5 and {ip for ip, _ in sockets} == {"127.0.0.1"}
    http = [port for (_, port), answers in sockets.items() if answers]
    if dashboard:
        assert re.fullmatch(rf"dashboard: http://127\.0\.0\.1:{http[0]}/status.*\n", err), err
        assert len(http) == 1
    else:
        assert http == [] and err == ""


def test_a_dashboard_only_for_the_local_cluster(tmp_path, cli):
    code, _, err = cli("montecarlo", write_config(tmp_path), "--samples", 2, "--seed", 1,
                       "--out", tmp_path / "r", "--scheduler", "serial", "--dashboard")
    assert code == 2 and "a dashboard is opened only for the local cluster" in err
