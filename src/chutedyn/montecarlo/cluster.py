"""The engine's Dask client: of its own local cluster, or of an existing scheduler.

The local cluster (:func:`connect` with ``"local"``) is the engine's own machinery:

- **No HTTP server** unless a dashboard is asked for. Dask starts one in the scheduler and
  in every worker whatever ``dashboard_address`` says (dask/distributed#7207); here it
  serves no routes, listens on 127.0.0.1 only, on a port of the system's choosing, and is
  closed as soon as its process is up (the scheduler's at once, a worker's by a worker
  plugin that each worker is made with, before it joins the scheduler, so a worker that the
  nanny restarts closes its own too).
- **A worker lost while the cluster starts** is replaced by its nanny, or done without,
  like one lost later: nothing at start-up is sent to the workers, so nothing waits on one
  that died. With a dashboard, the
  scheduler's serves Dask's pages on 127.0.0.1 (port 8787, or a free one).
- **Ctrl-C reaches this process only.** The cluster's threads are started with SIGINT
  blocked, and so are the worker processes they start (the signal mask is inherited):
  a terminal's Ctrl-C, sent to the whole process group, interrupts the client, which then
  shuts the cluster down; no worker prints a traceback. A Ctrl-C while the cluster starts
  takes effect once it is up.
- **No log messages**: what Dask logs there (a lost worker, a key gathered from a worker
  that died, a heartbeat that failed as the cluster shut down) is handled by the engine.
- The workers' settings of :data:`LOCAL_WORKERS`.
"""

from __future__ import annotations

import importlib.util
import logging
import sys
import warnings
from contextlib import contextmanager

import dask
from distributed import Client, LocalCluster, WorkerPlugin

from chutedyn.base.background import sigint_blocked
from chutedyn.base.errors import ChutedynError

#: Dask settings of the workers of the engine's own local cluster: no statistical
#: profiler (it samples the worker's threads every 10 ms for a dashboard the engine does
#: not start), and glibc's own memory trimming instead of the ``MALLOC_TRIM_THRESHOLD_``
#: that Dask's nanny sets (it fixes glibc's mmap threshold at 128 KiB, so the integrator's
#: output arrays, about 1 MB from 4,500 ft, are mapped and faulted in anew every sample).
#: Measured on the multibody example from 4,500 ft: a worker's chunk took 7 % longer than
#: the same samples serially with Dask's defaults, 2.6 % with these.
LOCAL_WORKERS = {
    "distributed.worker.profile.enabled": False,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
}

#: Dask settings of the local cluster without a dashboard: its HTTP servers serve nothing.
NO_HTTP_ROUTES = {"distributed.scheduler.http.routes": [],
                  "distributed.worker.http.routes": []}

#: Where the dashboard of the local cluster listens, if asked for.
DASHBOARD = "127.0.0.1:8787"


@contextmanager
def connect(scheduler: str, workers: int | None = None, dashboard: bool = False):
    """A :class:`distributed.Client` for ``scheduler``, closed (with a local cluster) on exit.

    Parameters
    ----------
    scheduler : str
        ``"local"`` or a scheduler address ``tcp://HOST:PORT``.
    workers : int, optional
        Worker processes of the local cluster (default: the number of CPUs).
    dashboard : bool
        Open the local cluster's dashboard on 127.0.0.1 and print its address on standard
        error (a scheduler started elsewhere serves its own).

    Raises
    ------
    ChutedynError
        On an unknown scheduler, or one that cannot be reached.
    """
    if scheduler == "local":
        with _local(workers, dashboard) as client:
            yield client
        return
    if "://" not in scheduler:
        raise ChutedynError(f"scheduler {scheduler!r}: use serial, local or an address "
                            "such as tcp://HOST:PORT")
    try:
        client = Client(scheduler, timeout="30s")
    except OSError as exc:
        raise ChutedynError(f"cannot reach the Dask scheduler {scheduler}: {exc}") from None
    with client:
        yield client


@contextmanager
def _local(workers, dashboard):
    """A client of a new local cluster (see the module docstring); both closed on exit."""
    cluster = client = None
    try:
        with (dask.config.set({**LOCAL_WORKERS, **({} if dashboard else NO_HTTP_ROUTES)}),
              warnings.catch_warnings(), sigint_blocked()):
            warnings.filterwarnings("ignore", "Port .* is already in use")
            # the plugin is given to each worker as it is made (a nanny's replacement
            # too), not sent to the running workers: a worker lost while the cluster
            # starts is replaced, or done without, like one lost later
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True,
                dashboard_address=DASHBOARD if dashboard else "127.0.0.1:0",
                scheduler_kwargs={"dashboard": dashboard}, silence_logs=logging.CRITICAL,
                plugins=(_CloseHTTP(),))
            client = Client(cluster)
        if dashboard:
            _announce(client.dashboard_link)
        else:
            client.run_on_scheduler(_close_scheduler_http)
        yield client
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _announce(link):
    hint = ("" if importlib.util.find_spec("bokeh") else
            " (its live plots need bokeh: pip install bokeh; /info lists the workers)")
    print(f"dashboard: {link}{hint}", file=sys.stderr)


def _close_scheduler_http(dask_scheduler):
    dask_scheduler.http_server.stop()


class _CloseHTTP(WorkerPlugin):
    """Closes a worker's HTTP server as the worker starts (before it joins the scheduler)."""

    name = "chutedyn-close-http"
    idempotent = True

    def setup(self, worker):
        worker.http_server.stop()
