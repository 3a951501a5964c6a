"""The Monte Carlo engine: chunks of samples, serially, in parallel here or on Dask, stored.

:func:`run_montecarlo` splits the samples no finished part holds into chunks of
``chunk_size`` consecutive indices and evaluates each chunk
(:func:`chutedyn.montecarlo.sampling.evaluate_chunk`):

- ``scheduler="serial"``: in this process, one chunk after the other;
- ``scheduler="threads"``: in ``workers`` threads of this process (default: the number of
  CPUs), this one among them. A runner whose samples run in compiled code that releases
  the GIL (the multibody runners: :mod:`chutedyn.simulation.multibody.touchdown`) computes
  on every thread at once but for its Python, with nothing to start; a runner in Python
  computes one thread at a time;
- ``scheduler="local"``: on a :class:`distributed.LocalCluster` of ``workers``
  single-threaded worker processes on this machine (:mod:`chutedyn.montecarlo.cluster`: no
  HTTP server, workers deaf to Ctrl-C);
- ``scheduler="processes"`` (Linux): in this process and ``workers - 1`` processes forked
  from it (default: one a CPU), which inherit its imports and its loaded compiled model
  and so start in milliseconds; a worker that dies leaves its chunks to this process;
- ``scheduler="auto"`` (the default): one sample in this process loads the compiled model
  (a process pays that once, not per sample) and the next
  :data:`~chutedyn.montecarlo.choices.AUTO_PROBE_SAMPLES` measure what a sample costs
  (their chunk computes them again). If ``workers`` (``W``, default one a CPU) could save
  less than :data:`~chutedyn.montecarlo.choices.AUTO_PARALLEL_SECONDS` of the run, ``1 -
  1 / W`` of its time here, it runs here, serially. Otherwise, on Linux, as
  ``processes``. Elsewhere ``W`` chunks run on ``W`` threads (as ``threads``), which
  measures their speed-up ``S``; if a local cluster of ``W`` processes would save at least
  :data:`~chutedyn.montecarlo.choices.AUTO_CLUSTER_SECONDS` over the threads, ``1 / S - 1
  / W`` of the chunks' serial time (and Dask is installed), a local cluster of ``W - 1``
  starts in a thread while this process goes on with the next chunks, and once it is up
  the cluster takes the chunks left from the front while this process goes on from the
  back; otherwise the rest run on the threads if they were at least
  :data:`~chutedyn.montecarlo.choices.AUTO_THREADS_SPEEDUP` times as fast, and here,
  serially, if not;
- ``scheduler="tcp://HOST:PORT"``: on an existing Dask cluster.

At most ``2 x threads`` chunks are in flight on a cluster or a pool, and each finished
chunk is written at once as its own part (:mod:`chutedyn.montecarlo.store`), so memory
stays bounded whatever the number of samples. On Dask, a worker that dies costs a retry of
the chunks it held: the scheduler reruns them elsewhere, and since a chunk's key names its
sample range and the client writes each range once, no sample is lost or duplicated; each
task carries the study, so no worker holds data that the others need. Ctrl-C stops the run
with every finished chunk on disk; the same command continues it, after checking every
part it finds.
"""

from __future__ import annotations

import importlib.util
import multiprocessing
import os
import sys
import threading
import time
import warnings
from collections import deque
from concurrent.futures import (
    FIRST_COMPLETED,
    BrokenExecutor,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
)
from concurrent.futures import wait as wait_pool
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass
from functools import partial

from chutedyn import __version__
from chutedyn.base.background import sigint_blocked
from chutedyn.base.errors import ChutedynError, ChutedynWarning, named, setting
from chutedyn.base.extras import require
from chutedyn.base.limits import check_size
from chutedyn.base.progress import Progress, no_progress
from chutedyn.base.results import quantity_entry, table_row
from chutedyn.base.spawning import refusal, unguarded_script
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.montecarlo.choices import (
    AUTO_CLUSTER_SECONDS,
    AUTO_PARALLEL_SECONDS,
    AUTO_PROBE_SAMPLES,
    AUTO_THREADS_SPEEDUP,
    CHUNK_SIZE,
    SCHEDULER,
    SCHEDULERS,
)
from chutedyn.montecarlo.sampling import columns, evaluate_chunk, quiet, quiet_chunk
from chutedyn.montecarlo.spec import Study
from chutedyn.montecarlo.store import ResultStore, pending_chunks

#: The interpreter's thread switch interval [s] while chunks run on threads: a thread
#: back from compiled code that released the GIL waits for it until the thread running
#: Python lets it go, after at most this long (Python's default is 5 ms, five samples of
#: the multibody model).
SWITCH_INTERVAL = 2e-4

#: The smallest piece [samples] a chunk is halved into at the end of a run on processes or
#: threads (:func:`_beside_pool`): each piece is written as its own part.
LEAST_PIECE = 25

#: Each chunk is retried this many times if its task raises (a worker's death is handled
#: by the scheduler, up to ``distributed.scheduler.allowed-failures`` times).
RETRIES = 2


@dataclass(frozen=True)
class RunReport:
    """What :func:`run_montecarlo` did.

    Attributes
    ----------
    path : str
    samples : int
        Samples requested.
    done_before : int
        Samples already in the store when the run started.
    computed : int
        Samples computed by this run.
    chunks : int
        Parts computed and written by this run: its chunks, the last ones in pieces on
        processes or threads (:data:`LEAST_PIECE`).
    elapsed : float
        Wall time [s], cluster start-up included.
    compute_time : float
        Wall time from the first submitted chunk to the last written one [s].
    scheduler : str
    workers : int
        Workers that ran the chunks (1 for serial; the processes of ``processes`` and
        the threads of ``threads``, this process among them; with ``auto``'s cluster, its
        threads and this process).
    damaged : tuple of Damaged
        Damaged parts found in the store, set aside and computed again.
    """

    path: str
    samples: int
    done_before: int
    computed: int
    chunks: int
    elapsed: float
    compute_time: float
    scheduler: str
    workers: int
    damaged: tuple = ()

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready ``path``, sample and chunk counts, ``elapsed`` and ``compute_time``
        (``{"value", "unit"}``), ``scheduler``, ``workers`` and ``damaged`` (each part and
        its reason); ``units`` names the unit system, as for every result (times are in s
        in both)."""
        return {"path": self.path, "samples": self.samples, "done_before": self.done_before,
                "computed": self.computed, "chunks": self.chunks,
                "elapsed": quantity_entry(self.elapsed, "time", units),
                "compute_time": quantity_entry(self.compute_time, "time", units),
                "scheduler": self.scheduler, "workers": self.workers,
                "damaged": [{"part": str(d.path), "reason": d.reason} for d in self.damaged]}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A one-row :class:`pandas.DataFrame` of :meth:`to_dict` (``"elapsed [s]"``, ...;
        the damaged parts left out)."""
        return table_row(self.to_dict(units))


def manifest_for(study: Study, seed: int, samples: int) -> dict:
    """The store manifest of a run of ``samples`` samples of ``study`` with root ``seed``."""
    spec = study.spec
    return {
        "seed": seed,
        "samples": samples,
        "runner": spec.runner.name,
        "digest": study.digest(),
        "package": f"chutedyn {__version__}",
        "config": study.texts,
        "study": study.describe(),
        "outputs": {n: {"kind": q.kind, "doc": q.doc} for n, q in spec.runner.outputs.items()},
        "inputs": {n: {"kind": spec.kind(n)} for n in spec.varied},
        "columns": columns(study),
    }


def _check(samples, seed, chunk_size, workers, scheduler, dashboard):
    if not (isinstance(samples, int) and samples >= 1):
        raise ChutedynError(f"{setting('samples', repr(samples))}: must be a whole number >= 1")
    if not (isinstance(seed, int) and 0 <= seed < 2**128):
        raise ChutedynError(f"{setting('seed', repr(seed))}: must be a whole number >= 0 and "
                            "< 2**128")
    if not (isinstance(chunk_size, int) and chunk_size >= 1):
        raise ChutedynError(f"{setting('chunk_size', repr(chunk_size))}: must be a whole "
                            "number >= 1")
    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise ChutedynError(f"{setting('workers', repr(workers))}: must be a whole number >= 1")
    if not (isinstance(scheduler, str) and (scheduler in SCHEDULERS or "://" in scheduler)):
        raise ChutedynError(f"{setting('scheduler', repr(scheduler))}: use auto, serial, "
                            "processes, threads, local or an address such as "
                            "tcp://HOST:PORT")
    if scheduler == "processes" and not can_fork():
        raise ChutedynError(f"scheduler 'processes' forks worker processes, which this "
                            f"platform ({sys.platform}) does not allow safely; use threads, "
                            "local or serial")
    if scheduler not in ("serial", "auto", "threads", "processes"):
        require("montecarlo", "a Monte Carlo run on Dask (--scheduler serial runs without it)")
    if dashboard and scheduler not in ("local", "auto"):
        raise ChutedynError(f"scheduler {scheduler!r}: a dashboard is opened only for the local "
                            "cluster; a cluster started by hand serves its own")


def run_montecarlo(study: Study, out, samples: int, seed: int, *,
                   chunk_size: int = CHUNK_SIZE, scheduler: str = SCHEDULER,
                   workers: int | None = None,
                   dashboard: bool = False, progress: Progress = no_progress,
                   on_chunk=None) -> RunReport:
    """Run (or continue) ``samples`` samples of ``study`` into the store ``out``.

    The parts already in ``out`` are checked first (:meth:`ResultStore.scan`): a damaged
    one is reported on standard error, set aside (:meth:`ResultStore.set_aside`) and its
    samples are computed again.

    Parameters
    ----------
    study : Study
        Scenario, runner and input distributions.
    out : str or Path
        Results folder (:class:`~chutedyn.montecarlo.store.ResultStore`).
    samples : int
        Total number of samples wanted (those already in ``out`` count).
    seed : int
        Root seed (see :mod:`chutedyn.montecarlo.sampling`).
    chunk_size : int
        Samples per task and per part file.
    scheduler : str
        ``"auto"``, ``"serial"``, ``"processes"``, ``"threads"``, ``"local"`` or a Dask
        scheduler address (module docstring).
    workers : int, optional
        Processes of ``processes`` (this one among them), threads of ``threads``, worker
        processes of the local cluster, and each of them for ``auto`` (default: the
        number of CPUs).
    dashboard : bool
        Open the local cluster's dashboard on 127.0.0.1 (its address is printed on
        standard error).
    progress : Progress, optional
        ``progress(done, samples, "")`` as the run starts and after each part is written
        (:mod:`chutedyn.base.progress`; the command line draws it as a bar).
    on_chunk : callable, optional
        ``on_chunk(start, stop)`` after each part is written (monitoring, tests).

    Returns
    -------
    RunReport

    Raises
    ------
    ChutedynError
        On bad arguments, a store of another run or a damaged manifest.
    KeyboardInterrupt
        On Ctrl-C, after the cluster is shut down; finished parts stay on disk, and the
        message says how many samples the store holds.
    """
    _check(samples, seed, chunk_size, workers, scheduler, dashboard)
    # summarize holds every sample's row in memory
    check_size(setting("samples", samples), samples, 8 * (len(columns(study)) + 1))
    t0 = time.perf_counter()
    store, found = _open_store(study, out, seed, samples)
    saved = done_before = found.count
    parts = 0
    chunks = pending_chunks(found.ranges, samples, chunk_size)
    progress(min(done_before, samples), samples, "")

    def write(start, stop, table):
        nonlocal saved, parts
        store.write_part(table, start, stop)
        saved += stop - start
        parts += 1
        progress(min(saved, samples), samples, "")
        if on_chunk is not None:
            on_chunk(start, stop)

    try:
        t1, threads, scheduler = _compute(study, seed, chunks, scheduler, workers, dashboard,
                                          write)
    except KeyboardInterrupt:
        raise KeyboardInterrupt(f"{saved} of {samples} samples saved in {out}") from None
    t2 = time.perf_counter()
    computed = sum(b - a for a, b in chunks)
    return RunReport(str(out), samples, done_before, computed, parts, t2 - t0, t2 - t1,
                     scheduler, threads, tuple(found.damaged))


def _compute(study, seed, chunks, scheduler, workers, dashboard, write):
    """Evaluate ``chunks`` where ``scheduler`` says, writing each as it finishes; returns
    (start time of the computation, threads, the scheduler as the report names it)."""
    spawns = scheduler == "local" or (scheduler == "auto" and not can_fork())
    script = unguarded_script() if spawns and chunks else None
    if script is not None and scheduler == "local":
        raise ChutedynError(refusal("run_montecarlo(scheduler='local')", script,
                                    "run_montecarlo", "use scheduler='serial'"))
    if script is not None:
        warnings.warn("the chunks run in this process: " + refusal(
            "a local cluster", script, "run_montecarlo"), ChutedynWarning, stacklevel=3)
    if scheduler == "serial" or not chunks or script is not None:
        t1 = time.perf_counter()
        _serially(study, seed, chunks, write)
        return t1, 1, "auto (serial)" if scheduler == "auto" else scheduler
    if scheduler in ("threads", "processes"):
        t1 = time.perf_counter()
        count = workers or os.cpu_count() or 1
        if scheduler == "threads":
            _on_threads(study, seed, deque(chunks), write, count)
        elif count > 1:
            _on_processes(study, seed, deque(chunks), write, count)
        else:
            _serially(study, seed, deque(chunks), write)
        return t1, count, scheduler
    if scheduler == "auto":
        t1, threads, used = _run_auto(study, seed, chunks, workers, dashboard, write)
        return t1, threads, f"auto ({used})"
    t1, threads = _run_dask(study, seed, chunks, scheduler, workers, dashboard, write)
    return t1, threads, scheduler


def _open_store(study: Study, out, seed: int, samples: int):
    """The store ``out`` of this run and its scan, each damaged part set aside (and said on
    standard error) so that its samples are computed again."""
    store = ResultStore.open(out, manifest_for(study, seed, samples), named("out"))
    found = store.scan()
    for d in found.damaged:
        moved = store.set_aside(d.path)
        print(f"damaged part {d}; set aside as {moved.name}, its samples are computed again",
              file=sys.stderr)
    return store, found


def _run_dask(study, seed, chunks, scheduler, workers, dashboard, write):
    """Evaluate ``chunks`` on Dask; returns (start time of the computation, threads).

    Each task carries the study itself (a few kB pickled), so any worker may be lost at
    any moment: no task depends on data that only one worker holds.
    """
    from chutedyn.montecarlo.cluster import connect

    with connect(scheduler, workers, dashboard) as client:
        t1 = time.perf_counter()
        return t1, _on_cluster(client, study, seed, deque(chunks), write, here=False)


def _run_auto(study, seed, chunks, workers, dashboard, write):
    """``scheduler="auto"`` (module docstring): returns (start time of the computation,
    threads, what ran the chunks after the first ones: ``"serial"``, ``"processes"``,
    ``"threads"`` or ``"local"``)."""
    todo = deque(chunks)
    t1 = time.perf_counter()
    start, stop = todo[0]
    evaluate_chunk(study, seed, start, start + 1)  # loads the compiled model, once a process
    probe = min(AUTO_PROBE_SAMPLES, stop - start)
    t2 = time.perf_counter()
    evaluate_chunk(study, seed, start, start + probe)  # what a sample costs, loaded
    cost = (time.perf_counter() - t2) / probe
    processes = workers or os.cpu_count() or 1

    def work_left():
        return sum(b - a for a, b in todo) * cost

    if processes < 2 or work_left() * (1.0 - 1.0 / processes) < AUTO_PARALLEL_SECONDS:
        return t1, 1, _serially(study, seed, todo, write)
    if can_fork():
        _on_processes(study, seed, todo, write, processes)
        return t1, processes, "processes"
    batch = deque(todo.popleft() for _ in range(min(processes, len(todo))))
    speedup = _threads_speedup(study, seed, batch, write, processes, cost)
    if (work_left() * (1.0 / speedup - 1.0 / processes) >= AUTO_CLUSTER_SECONDS
            and importlib.util.find_spec("distributed") is not None):
        return t1, *_beside_cluster(study, seed, todo, processes, dashboard, write)
    if speedup >= AUTO_THREADS_SPEEDUP:
        _on_threads(study, seed, todo, write, processes)
        return t1, processes, "threads"
    return t1, 1, _serially(study, seed, todo, write)


def _threads_speedup(study, seed, batch, write, threads: int, cost: float) -> float:
    """Evaluate the chunks ``batch`` on ``threads`` threads (:func:`_on_threads`); returns
    their speed-up over ``cost`` [s] a sample in this process alone (at least 1)."""
    done = sum(b - a for a, b in batch)
    t = time.perf_counter()
    _on_threads(study, seed, batch, write, threads)
    return max(1.0, done * cost / (time.perf_counter() - t))


def _serially(study, seed, todo, write) -> str:
    """Evaluate and write the chunks ``todo`` one after the other in this process."""
    for start, stop in todo:
        write(start, stop, evaluate_chunk(study, seed, start, stop))
    return "serial"


def _beside_cluster(study, seed, todo, processes, dashboard, write):
    """The chunks ``todo`` in this process while a local cluster of ``processes - 1``
    starts, then on it and here (:func:`_on_cluster`); returns (threads, ``"local"``)."""
    starting = _ClusterStart(processes - 1, dashboard)  # this process is the last one
    try:
        while todo and not starting.ready.is_set():
            start, stop = todo.popleft()
            write(start, stop, evaluate_chunk(study, seed, start, stop))
        threads = (_on_cluster(starting.client(), study, seed, todo, write, here=True)
                   if todo else 1)
    finally:
        starting.close()
    return threads, "local"


def _on_threads(study, seed, todo: deque, write, threads: int) -> None:
    """Evaluate the chunks ``todo`` on ``threads`` threads of this process
    (:func:`_beside_pool`). The warnings filters are the process's: they are set once for
    all the threads (:func:`~chutedyn.montecarlo.sampling.quiet`), and the interpreter's
    switch interval is :data:`SWITCH_INTERVAL` meanwhile."""
    chunk = partial(quiet_chunk, study, seed)
    with (quiet(), _switch_interval(SWITCH_INTERVAL),
          ThreadPoolExecutor(max(1, threads - 1), "chutedyn-chunk") as pool):
        _beside_pool(pool, chunk, chunk, todo, write, threads - 1)


def can_fork() -> bool:
    """Whether ``scheduler="processes"`` can run here: worker processes forked from this
    one (Linux; on macOS forking a process that has loaded the system's frameworks is
    unsafe, and Windows has no fork)."""
    return sys.platform.startswith("linux")


#: The runs on forked processes under way in this process: token -> (study, seed). A forked
#: worker finds its run's study here, in the memory it was forked with, so that a task
#: carries only its token and sample range (a runner need not be picklable, and no task
#: pickles the study).
_FORKED: dict = {}


def _forked_chunk(token: str, start: int, stop: int):
    """In a forked worker: :func:`~chutedyn.montecarlo.sampling.evaluate_chunk` of the run
    ``token`` (:data:`_FORKED`)."""
    study, seed = _FORKED[token]
    return evaluate_chunk(study, seed, start, stop)


def _on_processes(study, seed, todo: deque, write, processes: int) -> None:
    """Evaluate the chunks ``todo`` in this process and ``processes - 1`` processes forked
    from it (:func:`_beside_pool`), which inherit its imports, the study and the loaded
    compiled model and so start in milliseconds. They are forked with SIGINT blocked, so
    Ctrl-C reaches this process only. If one dies (killed, out of memory), the chunks it had
    not delivered and those left run here, with a warning."""
    token = f"{os.getpid()}-{id(todo)}-{time.monotonic_ns()}"
    _FORKED[token] = (study, seed)
    try:
        with ProcessPoolExecutor(processes - 1,
                                 mp_context=multiprocessing.get_context("fork")) as pool:
            _beside_pool(pool, partial(_forked_chunk, token), partial(evaluate_chunk, study, seed),
                         todo, write, processes - 1, launch=sigint_blocked())
    except BrokenExecutor:
        warnings.warn(f"a worker process died; the {len(todo)} chunks left run in this "
                      "process", ChutedynWarning, stacklevel=4)
        _serially(study, seed, todo, write)
    finally:
        del _FORKED[token]


def _beside_pool(pool, there, here, todo: deque, write, helpers: int, *,
                 launch=None) -> None:
    """Evaluate the chunks ``todo`` on the executor ``pool`` and in this thread: up to two
    chunks a worker in flight on ``pool`` (``there(start, stop)``; the second waits in its
    queue, so that a worker never waits for this thread to hand it the next), taken from
    the front, and one at a time here (``here(start, stop)``), taken from the back (the
    last chunk left is always this thread's); each is written here as it finishes.
    Once fewer chunks are left than there are places for them (two a worker and one
    here), a worker gets its next chunk only when it has finished the one before (a
    queued chunk cannot be taken back), and each chunk taken is halved (down to
    :data:`LEAST_PIECE` samples), its other half left in ``todo``: the pieces shrink as
    the run ends, so that this thread and the workers finish together instead of one
    waiting up to a chunk's time.
    ``launch`` (a context manager) is entered around the first submissions, which start
    the pool's workers. On Ctrl-C the chunks not begun are cancelled and the pool's
    current ones finished (at most one chunk's time), so that no worker is left
    computing. If the pool breaks, the chunks it had not delivered go back to ``todo``
    before :class:`~concurrent.futures.BrokenExecutor` is raised."""
    inflight = {}
    places = 2 * helpers + 1

    def top_up():
        # at most two a worker (one at the end), and the last chunk left for this thread
        while len(todo) > 1 and len(inflight) < (2 if len(todo) >= places else 1) * helpers:
            start, stop = _taken(todo, places, front=True)
            inflight[pool.submit(there, start, stop)] = (start, stop)

    def collect(block: bool):
        if block:
            wait_pool(list(inflight), return_when=FIRST_COMPLETED)
        for f in [f for f in inflight if f.done()]:
            table = f.result()
            start, stop = inflight.pop(f)
            write(start, stop, table)
        top_up()

    try:
        with launch or nullcontext():
            top_up()
        while todo:
            start, stop = _taken(todo, places, front=False)
            write(start, stop, here(start, stop))
            collect(block=False)
        while inflight:
            collect(block=True)
    except BrokenExecutor:
        todo.extend(inflight.values())
        inflight.clear()
        raise
    finally:
        for f in inflight:
            f.cancel()


def _taken(todo: deque, places: int, *, front: bool) -> tuple[int, int]:
    """The next chunk of ``todo`` from its front or back; halved, the other half left in
    its place, once fewer than ``places`` chunks are left (:func:`_beside_pool`)."""
    start, stop = todo.popleft() if front else todo.pop()
    if len(todo) + 1 < places and stop - start >= 2 * LEAST_PIECE:
        mid = (start + stop) // 2
        if front:
            todo.appendleft((mid, stop))
            return start, mid
        todo.append((start, mid))
        return mid, stop
    return start, stop


@contextmanager
def _switch_interval(seconds: float):
    """The interpreter's thread switch interval (:func:`sys.setswitchinterval`) set to
    ``seconds`` meanwhile."""
    before = sys.getswitchinterval()
    sys.setswitchinterval(seconds)
    try:
        yield
    finally:
        sys.setswitchinterval(before)


def _on_cluster(client, study, seed, todo: deque, write, *, here: bool) -> int:
    """Evaluate the chunks ``todo`` on ``client``'s cluster, at most two a thread in flight,
    taken from the front, and (``here``) in this process at once, taken from the back;
    each is written as it finishes. Returns the threads that computed (the cluster's, and
    this process)."""
    from distributed import wait

    threads = max(1, sum(client.nthreads().values()))
    tag = study.digest()[:16]
    inflight = {}

    def submit():
        if todo:
            start, stop = todo.popleft()
            f = client.submit(evaluate_chunk, study, seed, start, stop, retries=RETRIES,
                              key=f"chutedyn-chunk-{tag}-{seed}-{start}-{stop}")
            inflight[f.key] = (f, start, stop)

    def collect(block: bool):
        if block:
            wait([f for f, _, _ in inflight.values()], return_when="FIRST_COMPLETED")
        for key in [k for k, (f, _, _) in inflight.items() if f.done()]:
            f, start, stop = inflight.pop(key)
            write(start, stop, f.result())
            f.release()
            submit()

    try:
        for _ in range(2 * threads):
            submit()
        while here and todo:
            start, stop = todo.pop()
            write(start, stop, evaluate_chunk(study, seed, start, stop))
            collect(block=False)
        while inflight:
            collect(block=True)
    finally:
        client.cancel([f for f, _, _ in inflight.values()])
    return threads + (1 if here else 0)


class _ClusterStart:
    """A local cluster (:func:`chutedyn.montecarlo.cluster.connect`) started in a thread,
    so that this process computes meanwhile; :meth:`close` shuts it down (after its start,
    if it is still starting)."""

    def __init__(self, workers, dashboard):
        from chutedyn.montecarlo.cluster import connect

        self.ready, self._box = threading.Event(), {}
        self._context = connect("local", workers, dashboard)
        self._thread = threading.Thread(target=self._start, daemon=True)
        self._thread.start()

    def _start(self):
        try:
            self._box["client"] = self._context.__enter__()
        except BaseException as exc:  # handed to the caller by client()
            self._box["error"] = exc
        finally:
            self.ready.set()

    def client(self):
        """The cluster's client once it is up; what its start raised, if it failed."""
        self._thread.join()
        if "error" in self._box:
            raise self._box["error"]
        return self._box["client"]

    def close(self):
        """Shut the cluster down (waiting for its start to finish first)."""
        self._thread.join()
        if "client" in self._box:
            self._context.__exit__(None, None, None)
