"""Monte Carlo runs of growing size from the shell: throughput and memory against the size.

Each size is one ``python -m chutedyn montecarlo CONFIG --samples N --seed 1 --out DIR
--scheduler SCHEDULER`` in a subprocess, as a user runs it; ``--scheduler`` is ``local``
by default, so that every size runs on the same local Dask cluster (``auto`` would run a
small run on threads and a large one on the cluster).
Meanwhile the resident memory of that process and of all its children (the scheduler's
threads live in the first, the workers are its children) is sampled every
``--interval`` seconds, and so is the number of samples on disk (the part files'
names give their ranges). It prints, per size: the wall time, the throughput over the
whole run and in its steady part (from 10 % of the samples on disk to the end), and the
memory when 10 %, 50 % and 90 % of the samples were on disk and the largest seen: flat
memory means the three stay close whatever ``N``.

Usage (from the repository root)::

    PYTHONPATH=src python benchmarks/bench_montecarlo_scale.py \\
        --config src/chutedyn/data/montecarlo_multibody.toml --samples 10000 1000000
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import psutil

PART = re.compile(r"part-(\d+)-(\d+)\.parquet$")


def on_disk(folder: Path) -> int:
    """Samples in the finished part files of the results folder ``folder``."""
    try:
        names = os.listdir(folder)
    except FileNotFoundError:
        return 0
    return sum(int(m[2]) - int(m[1]) for m in map(PART.match, names) if m)


def tree_rss(proc: psutil.Process) -> int:
    """Resident memory of ``proc`` and all its descendants [bytes] (0 once it is gone)."""
    total = 0
    try:
        members = [proc, *proc.children(recursive=True)]
    except psutil.NoSuchProcess:
        return 0
    for p in members:
        try:
            total += p.memory_info().rss
        except psutil.NoSuchProcess:
            pass
    return total


def run(config: str, samples: int, folder: Path, interval: float, scheduler: str):
    """One run; returns (wall [s], [(t [s], samples on disk, rss [bytes])])."""
    cmd = [sys.executable, "-m", "chutedyn", "montecarlo", config, "--samples", str(samples),
           "--seed", "1", "--out", str(folder), "--scheduler", scheduler]
    trace = []
    t0 = time.perf_counter()
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    proc = psutil.Process(child.pid)
    done = threading.Event()

    def sample():
        while not done.wait(interval):
            trace.append((time.perf_counter() - t0, on_disk(folder), tree_rss(proc)))

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    rc = child.wait()
    wall = time.perf_counter() - t0
    done.set()
    sampler.join()
    if rc != 0:
        raise SystemExit(f"chutedyn montecarlo --samples {samples} failed with exit code {rc}")
    return wall, trace


def at_fraction(trace, samples: int, fraction: float):
    """The first trace row with at least ``fraction`` of the samples on disk."""
    return next((r for r in trace if r[1] >= fraction * samples), trace[-1])


def main(argv=None) -> int:
    """Run each size and print its throughput and memory."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", required=True, help="a Monte Carlo config file")
    parser.add_argument("--samples", type=int, nargs="+", default=[10_000, 1_000_000])
    parser.add_argument("--interval", type=float, default=0.5, help="sampling period [s]")
    parser.add_argument("--scheduler", default="local", help="the runs' --scheduler")
    args = parser.parse_args(argv)
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'samples':>9} {'wall [s]':>9} {'samples/s':>10} {'steady samples/s':>17} "
          f"{'MiB at 10%':>11} {'at 50%':>7} {'at 90%':>7} {'largest':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.samples:
            wall, trace = run(args.config, n, Path(tmp) / f"run-{n}.parquet", args.interval,
                              args.scheduler)
            first = at_fraction(trace, n, 0.1)
            steady = (n - first[1]) / (wall - first[0]) if wall > first[0] else float("nan")
            mib = [at_fraction(trace, n, f)[2] / 2**20 for f in (0.1, 0.5, 0.9)]
            largest = max(r[2] for r in trace) / 2**20 if trace else float("nan")
            print(f"{n:>9} {wall:>9.1f} {n / wall:>10.0f} {steady:>17.0f} {mib[0]:>11.0f} "
                  f"{mib[1]:>7.0f} {mib[2]:>7.0f} {largest:>8.0f}", flush=True)
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
