"""Convergence of the multibody landing runner's integration tolerance.

Run from the repository root::

    PYTHONPATH=src python benchmarks/montecarlo_tolerance.py [--samples 200] [--seed 1]
        [--reference 1e-8] [--tolerances 1e-4 1e-5 1e-6 1e-7] [--repeats 3]

The first ``--samples`` samples of the shipped example (``src/chutedyn/data/
montecarlo_multibody.toml``, from 4,500 ft) are flown serially by the built-in runner's
model at each tolerance (rtol = atol) and at the reference. For each tolerance it prints
the cost per sample relative to the runner's own 1e-5 (each tolerance's best time of
``--repeats`` runs taken in turn, so that a machine whose speed drifts during the script
moves all of them alike), and the error of every landing
quantity relative to that quantity's spread across the samples (``|value - reference| /
std``): the worst quantity's median and 90th percentile, the worst gap of the 5/50/95 %
points, and the samples with some quantity off by more than 5 % of its spread. Samples
that stop at a tolerance and land at the reference (or the reverse) are listed.
"""

from __future__ import annotations

import argparse
import time
from importlib import resources

import numpy as np

from chutedyn.montecarlo import load_study
from chutedyn.montecarlo.multibody_landing import (
    MULTIBODY_LANDING,
    OPTIONS,
    SOLVER,
    multibody_runner,
)
from chutedyn.montecarlo.sampling import column, evaluate_chunk
from chutedyn.montecarlo.spec import MonteCarloSpec, Study

EXAMPLE = resources.files("chutedyn") / "data" / "montecarlo_multibody.toml"


def _run(study, tol, n, seed):
    """The first ``n`` samples at rtol = atol = ``tol`` and the time they took [s]."""
    runner = multibody_runner(f"tol-{tol:g}", OPTIONS, SOLVER.replace(rtol=tol, atol=tol))
    other = Study(study.scenario, MonteCarloSpec(runner, study.spec.inputs), study.texts)
    t = time.perf_counter()
    frame = evaluate_chunk(other, seed, 0, n).to_pandas()
    return frame, time.perf_counter() - t


def _row(got, ref, cost):
    """The table row of one tolerance against the reference."""
    landed = (got["status"] == "ok") & (ref["status"] == "ok")
    stops = sorted(set(got.index[(got["status"] == "ok") != (ref["status"] == "ok")]))
    worst = {"median": (0.0, ""), "p90": (0.0, ""), "points": (0.0, "")}
    sensitive = set()
    for name, q in MULTIBODY_LANDING.outputs.items():
        c = column(name, q.kind)
        g, r = got.loc[landed, c], ref.loc[landed, c]
        error = (g - r).abs() / r.std()
        gap = np.abs(np.percentile(g, [5, 50, 95]) - np.percentile(r, [5, 50, 95])) / r.std()
        for key, value in (("median", error.median()), ("p90", error.quantile(0.9)),
                           ("points", gap.max())):
            if value > worst[key][0]:
                worst[key] = (float(value), name)
        sensitive |= set(error.index[error > 0.05])
    cells = [f"{v:.1e} ({n})" for v, n in worst.values()]
    listed = ", ".join(f"#{i}" for i in sorted(sensitive)[:5])
    return (f"| {cost:.2f} | " + " | ".join(cells)
            + f" | {len(sensitive)} of {int(landed.sum())}" + (f" ({listed})" if listed else "")
            + " |", stops)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--reference", type=float, default=1e-8)
    ap.add_argument("--tolerances", type=float, nargs="+", default=[1e-7, 1e-6, 1e-5, 1e-4])
    ap.add_argument("--repeats", type=int, default=3, help="timed runs of each tolerance")
    args = ap.parse_args(argv)
    study = load_study(EXAMPLE)
    _run(study, 1e-5, 2, args.seed)  # compile and warm up
    frames, times = {}, {}
    for _ in range(max(1, args.repeats)):
        for tol in dict.fromkeys([args.reference, 1e-5, *args.tolerances]):
            frames[tol], t = _run(study, tol, args.samples, args.seed)
            times[tol] = min(t, times.get(tol, t))
    ref, t_ref = frames[args.reference], times[args.reference]
    t_base = times[1e-5]
    print(f"{args.samples} samples (seed {args.seed}), reference rtol = atol = "
          f"{args.reference:g} (cost {t_ref / t_base:.2f}; "
          f"{int((ref['status'] != 'ok').sum())} stop there)")
    print("| rtol = atol | cost | median error | 90th-percentile error | 5/50/95 % points "
          "| sensitive samples |")
    print("|---|---|---|---|---|---|")
    for tol in args.tolerances:
        row, stops = _row(frames[tol], ref, times[tol] / t_base)
        print(f"| {tol:g} {row}")
        if stops:
            print(f"    stops at one of the two only: {', '.join(f'#{i}' for i in stops)}")


if __name__ == "__main__":
    main()
