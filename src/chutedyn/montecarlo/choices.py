"""The settings of a Monte Carlo run and of its summary that callers choose among, and
their defaults: the samples per chunk, the scheduler, the batch of a run until known, the
confidence level and the confidence intervals of the exceedance probabilities, and the rows
of the table of the worst samples.

:func:`chutedyn.montecarlo.run_montecarlo`,
:func:`chutedyn.montecarlo.stopping.run_until_known` and
:func:`chutedyn.montecarlo.summarize` read them from here, and so does the command line's
parser; the module imports nothing, so building the parser stays light.
"""

#: Samples per task and per part file of a run (``run_montecarlo``'s ``chunk_size``).
CHUNK_SIZE = 200

#: Where a run computes (``run_montecarlo``'s ``scheduler``): ``"auto"``, this process and,
#: for a run long enough, processes forked from it (elsewhere than Linux: threads where
#: they are faster, and a cluster of worker processes if the run pays for one);
#: ``"serial"``: this process only; ``"processes"``: this process and processes forked from
#: it; ``"threads"``: threads of this process; ``"local"``: a Dask cluster of worker
#: processes on this machine for every chunk; or a scheduler address.
SCHEDULER = "auto"
SCHEDULERS = ("auto", "serial", "processes", "threads", "local")

#: Seconds that ``W`` processes or threads must be able to save for ``"auto"`` to use them:
#: they save at most ``1 - 1 / W`` of the serial work left after the first chunk; below this
#: the run is over before they would matter.
AUTO_PARALLEL_SECONDS = 0.5

#: Samples that ``"auto"`` times, after the one that loads the compiled model, to know what
#: a sample costs (their chunk computes them again).
AUTO_PROBE_SAMPLES = 5

#: Speed-up over this process alone that ``W`` threads must reach for ``"auto"`` (where it
#: cannot fork) to run on them: a runner in Python holds the GIL and gains nothing (or
#: loses to the threads' contention).
AUTO_THREADS_SPEEDUP = 1.2

#: Seconds a local cluster must save for ``"auto"`` to start one: about what starting one
#: and loading the compiled model in its workers takes on a 2-core machine (1.4 s for the
#: cluster, 1 to 1.5 s for each worker's first sample). ``W`` processes save ``1 / S - 1 /
#: W`` of the serial work left over ``W`` threads with speed-up ``S``: for a runner in
#: Python (``S`` = 1) on 2 cores the cluster starts for more than 6 s of it, and never on
#: one.
AUTO_CLUSTER_SECONDS = 3.0

#: The two-sided confidence intervals of an exceedance probability: Clopper-Pearson (exact,
#: from the beta distribution; the default) and Wilson (score interval).
INTERVALS = ("clopper-pearson", "wilson")
DEFAULT_INTERVAL = "clopper-pearson"

#: The confidence level of the intervals (``summarize``'s ``confidence``).
CONFIDENCE = 0.95

#: Samples of the first batch and of each extension of ``run_until_known``, unless the
#: prediction asks for more.
BATCH = 1000

#: Rows of the summary's table of the worst samples (``summarize``'s ``worst``).
WORST = 10
