"""Wall time of ``chutedyn simulate`` from the shell: cold (compiling) and warm.

Each run is a fresh ``python -m chutedyn simulate --case a --model multibody ...`` in a
subprocess. *Cold*: ``NUMBA_CACHE_DIR`` and ``XDG_CACHE_HOME`` (where pint caches its
parsed unit definitions) point at an empty temporary folder, so numba compiles every
function the run needs and pint parses its definition files -- the first run after an
install or an edit of the compiled modules. *Warm*: the same folders again, so both load
from their caches. Targets: cold <= 10 s, warm <= 1.5 s.

Usage::

    PYTHONPATH=src python benchmarks/bench_cli_startup.py [--repeat 5] [--case a]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: Output variants of the command: (label, arguments after --out).
VARIANTS = (
    ("csv", ["{tmp}/a.csv"]),
    ("parquet", ["{tmp}/a.parquet"]),
    ("csv + plot", ["{tmp}/a.csv", "--plot", "{tmp}/a.png"]),
)


def run_once(case: str, out_args, cache: Path, tmp: Path) -> float:
    """Wall time [s] of one ``chutedyn simulate`` with its caches in ``cache``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache / "numba"),
               XDG_CACHE_HOME=str(cache / "xdg"))
    cmd = [sys.executable, "-m", "chutedyn", "simulate", "--case", case, "--model",
           "multibody", "--out", *(a.format(tmp=tmp) for a in out_args)]
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(argv=None) -> int:
    """Measure and print cold and warm wall times of each variant."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="warm runs per variant")
    parser.add_argument("--case", default="a", help="preset case (default a)")
    args = parser.parse_args(argv)
    print(f"chutedyn simulate --case {args.case} --model multibody --out ...  "
          f"(python {sys.version.split()[0]}, {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f})")
    print(f"{'output':<12} {'cold [s]':>9} {'warm best [s]':>14} {'warm median [s]':>16}")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        for label, out_args in VARIANTS:
            cache = Path(tempfile.mkdtemp(dir=tmp))
            cold = run_once(args.case, out_args, cache, tmp)
            warm = [run_once(args.case, out_args, cache, tmp) for _ in range(args.repeat)]
            print(f"{label:<12} {cold:>9.2f} {min(warm):>14.2f} {statistics.median(warm):>16.2f}")
    print("targets: cold <= 10 s, warm <= 1.5 s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
