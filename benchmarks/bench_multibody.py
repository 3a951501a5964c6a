"""Benchmark: a two-canopy multibody descent from 4,500 ft to the ground (preset a).

Times, in the same process and pinned to one core, (1) the compiled model (numba
right-hand side inside the compiled Dormand-Prince 5(4) integrator) after
compilation, and (2) the same physics interpreted -- the Python source of the very
same functions (:mod:`chutedyn.simulation.multibody.interpreted`) -- integrated by
``scipy.integrate.solve_ivp`` (RK45, the same 5(4) pair) at the same tolerances, and
prints both and their ratio. Targets: compiled <= 2 ms per run,
ratio >= 50.

Run: ``PYTHONPATH=src python benchmarks/bench_multibody.py [--rtol 1e-6] [--repeat 50]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from chutedyn import InitialCondition, ModelOptions, SolverOptions, preset, simulate
from chutedyn.simulation.multibody.interpreted import solve_ivp_run
from chutedyn.simulation.multibody.physics import integrate
from chutedyn.simulation.multibody.simulate import prepare


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-6)
    ap.add_argument("--repeat", type=int, default=50)
    ap.add_argument("--baseline-repeat", type=int, default=3)
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    scen = preset("a")
    init = InitialCondition.sec4b("a")
    solver = SolverOptions(rtol=args.rtol, atol=args.atol)
    trim, y0 = prepare(scen, ModelOptions(), init)
    M = trim.model.compiled
    t_end = 3 * init.altitude / trim.descent_rate + 120

    def compiled():
        return integrate(y0, M, 0.0, t_end, 0.1, args.rtol, args.atol, True, 0.01, 10**7)

    t0 = time.perf_counter()
    out = compiled()
    first = time.perf_counter() - t0
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        out = compiled()
        times.append(time.perf_counter() - t0)
    _, _, status, t_land, _, counts = out
    assert status == 1, "the compiled run did not reach the ground"
    t0 = time.perf_counter()
    simulate(scen, "multibody", initial=init, solver=solver)
    full = time.perf_counter() - t0

    base_times = []
    for _ in range(args.baseline_repeat):
        t0 = time.perf_counter()
        ref = solve_ivp_run(M, y0, rtol=args.rtol, atol=args.atol, t_end=t_end)
        base_times.append(time.perf_counter() - t0)
    assert ref.status == 1, "the baseline did not reach the ground"

    best, med = min(times), statistics.median(times)
    base = min(base_times)
    print(f"two-canopy descent, preset a, 4500 ft to ground, rtol={args.rtol:g} "
          f"atol={args.atol:g}, one core")
    print(f"  flown                      : {t_land:.4f} s (baseline {ref.t_events[0][0]:.4f} s)")
    print(f"  compiled DOPRI5 + numba rhs: {best * 1e3:.3f} ms best, {med * 1e3:.3f} ms median "
          f"of {args.repeat} ({counts[0]} steps, {counts[1]} rejected, {counts[2]} rhs calls)")
    print(f"  first call (load/compile)  : {first:.2f} s")
    print(f"  simulate(multibody) (trim, integration, landing): {full * 1e3:.1f} ms")
    print(f"  solve_ivp RK45 + NumPy rhs : {base * 1e3:.1f} ms best of {args.baseline_repeat} "
          f"({ref.nfev} rhs calls)")
    print(f"  ratio                      : {base / best:.0f}x")


if __name__ == "__main__":
    main()
