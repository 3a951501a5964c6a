"""Monte Carlo engine benchmark: per-sample cost, scheduling overhead, 100-node projection.

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_montecarlo.py [--config FILE] [--samples 4000]
        [--workers 2] [--chunk-size 200] [--cores-per-node 32] [--nodes 100]

``--config`` is a Monte Carlo config (default: the tests' linear-landing example); the
shipped multibody study, 10,000 two-canopy descents to the ground::

    PYTHONPATH=src python benchmarks/bench_montecarlo.py \
        --config src/chutedyn/data/montecarlo_multibody.toml --samples 10000

1. per-sample cost ``c``: one process evaluates chunks of the config serially
   (:func:`chutedyn.montecarlo.sampling.evaluate_chunk`: seeds, draws, runner, Arrow table);
   for a multibody runner flown from its trim, its split into the two compiled calls of
   :mod:`chutedyn.simulation.multibody.touchdown` (the integration with the touchdown's
   measures, and the trim with the start; timed around the calls the run makes) and the
   rest, Python;
2. a local-cluster run of ``--samples`` samples into a results folder: wall time, start-up,
   throughput;
3. the Dask scheduler's own cost per task ``s``: many no-op tasks through the same cluster;
   and each fresh worker's warm-up: unpickling the study (imports, before the
   computation starts) and its first sample's cost beyond ``c``, ``u`` (compiled code
   loaded), with numba's cache hits and misses in that worker (misses = compiled there);
   then the scheduling overhead per chunk ``o = (W * t_compute - N * c - W * u) / chunks``:
   what the W workers spent beyond the samples and their first samples (the client's and
   scheduler's share of the cores, the wait for the last chunk, the tasks' own cost);
4. projection for ``nodes x cores`` workers: each worker delivers ``K / (K c + o)`` samples/s
   for chunks of K, the scheduler at most ``K / s``; the cluster gets the smaller of
   ``nodes * cores * K / (K c + o)`` and ``K / s``, after the warm-up ``u``.

The local clusters are started with the engine's worker settings
(:data:`chutedyn.montecarlo.cluster.LOCAL_WORKERS`).

The store's bytes per sample give the disk a million samples take.
"""

from __future__ import annotations

import argparse
import logging
import os
import pickle
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))  # the example config of the tests

from chutedyn.montecarlo import ResultStore, load_study, run_montecarlo  # noqa: E402
from chutedyn.montecarlo.cluster import LOCAL_WORKERS  # noqa: E402
from chutedyn.montecarlo.sampling import evaluate_chunk  # noqa: E402
from mc_helpers import config_text  # noqa: E402


def _noop(i):
    return i


def cost_split(study, seed: int, samples: int):
    """Seconds per sample of ``samples`` samples, and of them in the compiled calls of a
    multibody descent from the trim (:mod:`chutedyn.simulation.multibody.touchdown`):
    ``fly_down`` (the integration and the touchdown's measures) and ``start_state`` (the
    trim and the start), timed around their calls in the same run; ``None`` if the runner
    makes neither call."""
    import chutedyn.simulation.multibody.touchdown as td

    spent = {"fly_down": 0.0, "start_state": 0.0}
    real = {name: getattr(td, name) for name in spent}

    def timed(name):
        def call(*args, **kwargs):
            t = time.perf_counter()
            try:
                return real[name](*args, **kwargs)
            finally:
                spent[name] += time.perf_counter() - t
        return call

    try:
        for name in spent:
            setattr(td, name, timed(name))
        t = time.perf_counter()
        evaluate_chunk(study, seed, 0, samples)
        total = time.perf_counter() - t
    finally:
        for name, function in real.items():
            setattr(td, name, function)
    if not spent["fly_down"]:
        return None
    return total / samples, spent["fly_down"] / samples, spent["start_state"] / samples


def scheduler_cost(address: str, tasks: int = 2000) -> float:
    """Seconds per no-op task through the scheduler (submission to result)."""
    from distributed import Client, wait

    with Client(address) as client:
        client.submit(_noop, -1).result()
        t = time.perf_counter()
        futures = client.map(_noop, range(tasks), pure=False)
        wait(futures)
        return (time.perf_counter() - t) / tasks


def fresh_worker(study_bytes: bytes) -> tuple[float, float, int, int]:
    """In a fresh worker: seconds to unpickle the study and to run its first sample, and
    the cache hits and misses of chutedyn's numba functions there."""
    from chutedyn.base.compiled import Kernel
    from chutedyn.montecarlo.sampling import evaluate

    t = time.perf_counter()
    study = pickle.loads(study_bytes)
    t_load = time.perf_counter() - t
    t = time.perf_counter()
    evaluate(study, 1, 0)
    t_first = time.perf_counter() - t
    hits = misses = 0
    for name, module in list(sys.modules.items()):
        if name.startswith("chutedyn"):
            for obj in vars(module).values():
                if isinstance(obj, Kernel) and obj._dispatcher is not None:
                    hits += sum(obj.stats.cache_hits.values())
                    misses += sum(obj.stats.cache_misses.values())
    return t_load, t_first, hits, misses


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", help="Monte Carlo config (default: the linear-landing example)")
    ap.add_argument("--samples", type=int, default=4000)
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--chunk-size", type=int, default=200)
    ap.add_argument("--serial-samples", type=int, default=400)
    ap.add_argument("--nodes", type=int, default=100)
    ap.add_argument("--cores-per-node", type=int, default=32)
    args = ap.parse_args(argv)

    import dask
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "mc.toml"
        cfg.write_text(config_text())
        study = load_study(args.config or cfg)
        evaluate_chunk(study, 1, 0, 10)  # warm-up (imports, caches)
        t = time.perf_counter()
        evaluate_chunk(study, 1, 0, args.serial_samples)
        c = (time.perf_counter() - t) / args.serial_samples
        print(f"per-sample cost (runner {study.spec.runner.name}, one process): "
              f"{c * 1e3:.3f} ms  ({1 / c:.0f} samples/s per core)")
        split = cost_split(study, 1, args.serial_samples)
        if split is not None:
            total, fly, start = split
            print(f"  split (a second run, {total * 1e3:.3f} ms a sample): compiled "
                  f"integration and touchdown measures {fly * 1e3:.3f} ms, compiled trim "
                  f"and start {start * 1e3:.3f} ms, the rest (Python: seeds and draws, "
                  f"scenario, model build, trim guesses, results) "
                  f"{(total - fly - start) * 1e3:.3f} ms")

        out = Path(tmp) / "results.parquet"
        report = run_montecarlo(study, out, args.samples, 1, chunk_size=args.chunk_size,
                                scheduler="local", workers=args.workers)
        W, N, chunks = report.workers, report.computed, report.chunks
        startup = report.elapsed - report.compute_time
        print(f"local cluster, {W} workers, {N} samples in {chunks} chunks of "
              f"{args.chunk_size}: {report.elapsed:.2f} s wall ({startup:.2f} s "
              f"start-up + {report.compute_time:.2f} s computing), "
              f"{N / report.compute_time:.0f} samples/s")
        size = sum(p.stat().st_size for p in out.glob("part-*.parquet"))
        per_sample = size / len(ResultStore(out).read(columns=["sample"]))
        print(f"store: {per_sample:.0f} bytes/sample -> 10^6 samples take "
              f"{per_sample * 1e6 / 2**20:.0f} MiB on disk; memory stays at about "
              f"2 x {W} chunks in flight")

        with dask.config.set(LOCAL_WORKERS), LocalCluster(
                n_workers=args.workers, threads_per_worker=1, processes=True,
                dashboard_address=None, silence_logs=logging.ERROR) as cluster:
            with Client(cluster.scheduler_address) as client:
                fresh = client.run(fresh_worker, pickle.dumps(study))
            s = scheduler_cost(cluster.scheduler_address)
        print(f"scheduler cost per task (no-op round trip): {s * 1e3:.2f} ms")
        for address, (t_load, t_first, hits, misses) in sorted(fresh.items()):
            print(f"fresh worker {address}: study unpickled (imports) in {t_load:.2f} s, "
                  f"first sample {t_first:.2f} s, numba cache {hits} hits / {misses} misses")
        # the study reaches the workers before the computation starts (scatter); the first
        # sample's extra cost (compiled code loaded from the cache) falls within it
        load = sum(f[0] for f in fresh.values()) / len(fresh)
        first = max(0.0, sum(f[1] for f in fresh.values()) / len(fresh) - c)
        warm = load + first
        overhead = max(0.0, (W * report.compute_time - N * c - W * first) / chunks)
        print(f"worker warm-up (once per worker): {warm:.2f} s ({load:.2f} s study + {first:.2f}"
              f" s first sample beyond c); scheduling overhead per chunk (worker time beyond "
              f"the samples and the warm-up): {overhead * 1e3:.1f} ms = "
              f"{overhead / args.chunk_size * 1e6:.0f} us/sample "
              f"({100 * overhead / (args.chunk_size * c + overhead):.1f}% of a chunk)")

    K = args.chunk_size
    workers = args.nodes * args.cores_per_node
    per_worker = K / (K * c + overhead)
    limit = K / s
    rate = min(workers * per_worker, limit)
    print(f"projection, {args.nodes} nodes x {args.cores_per_node} cores = {workers} workers, "
          f"chunks of {K}: {workers * per_worker:.0f} samples/s from the workers, scheduler "
          f"limit {limit:.0f} samples/s -> {rate:.0f} samples/s "
          f"({'scheduler' if limit < workers * per_worker else 'worker'}-bound); "
          f"10^6 samples in {warm + 1e6 / rate:.0f} s; "
          f"10^6 samples here ({W} workers): {(warm + 1e6 / (W * per_worker)) / 60:.1f} min")


if __name__ == "__main__":
    main()
