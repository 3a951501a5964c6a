"""How the accuracy of ``chutedyn identify`` degrades with noise and sampling rate.

Closed-form trajectories (Sec. IV.A) of cases a-c (undamped) and e (damped) are sampled
for 150 s at 10 Hz with +-0.03 s jitter, a 4 s gap and 0.3 % outliers of 20 m, with
white position noise of each listed standard deviation; five noise seeds each. For every
setting the table gives the median absolute error of the period and of L_L (against
Eqs. 34 and 41), the median standard error the method reports, and how many of the five
runs were refused (no oscillation found, or the swing below the noise). The tables of
``docs/identify.md`` are this script's output.

Run from the repository root: ``PYTHONPATH=src python benchmarks/identify_accuracy.py``.
"""

import time

import numpy as np

from chutedyn import InitialCondition, analyze, preset
from chutedyn.base.errors import ChutedynError
from chutedyn.base.units import ureg
from chutedyn.flight.identify import identify, read_trajectory, synthetic_flight_data
from chutedyn.linear.response import closed_form_response

SEEDS = range(5)
NOISES = (0.0, 0.1, 0.3, 1.0, 3.0)
RATES = (1.0, 2.0, 5.0, 10.0)
SWINGS = {"small": 0.02, "moderate": 0.0873}  # theta_dot0 [rad/s]
BASE = dict(jitter=0.6, azimuth=np.radians(30.0), gaps=((70.0, 74.0),), outliers=0.003,
            outlier_size=20.0)


def run(case, theta_dot0, noise, rate, tmp):
    la = analyze(preset(case))
    ts = closed_form_response(preset(case), np.arange(0.0, 150.0 + 1e-9, 0.01),
                              InitialCondition.sec4a().replace(
                                  theta_dot=ureg.Quantity(theta_dot0, "rad/s")))
    rows = []
    for seed in SEEDS:
        df = synthetic_flight_data(ts, rate=rate, noise=noise, seed=seed, **BASE)
        df.to_csv(tmp, index=False)
        try:
            r = identify(read_trajectory(tmp))
        except ChutedynError:
            rows.append(None)
            continue
        rows.append((abs(r.fit.period / float(la.period) - 1), r.fit.period_sigma / r.fit.period,
                     abs(r.pivot.L_L / float(la.L_L) - 1), r.pivot.L_L_sigma / float(la.L_L),
                     abs(r.fit.b - float(la.b)), r.fit.sigma("b")))
    ok = np.array([x for x in rows if x is not None])
    refused = sum(x is None for x in rows)
    if len(ok) == 0:
        return None, refused
    return np.median(ok, axis=0), refused


def table(title, header, settings, tmp):
    print(f"\n{title}\n")
    print(f"| {header} | period error | period σ | L_L error | L_L σ | b error [1/s] "
          "| b σ [1/s] | refused |")
    print("|---|---|---|---|---|---|---|---|")
    for label, args in settings:
        med, refused = run(*args, tmp)
        if med is None:
            print(f"| {label} | - | - | - | - | - | - | {refused}/5 |")
            continue
        p, ps, L, Ls, b, bs = med
        print(f"| {label} | {100 * p:.3f} % | {100 * ps:.3f} % | {100 * L:.2f} % | "
              f"{100 * Ls:.2f} % | {b:.1e} | {bs:.1e} | {refused}/5 |")


def main():
    start = time.perf_counter()
    tmp = "/tmp/chutedyn_identify_accuracy.csv"
    for case in "abce":
        for swing, td0 in SWINGS.items():
            table(f"Case {case}, {swing} swing (theta_dot0 = {td0} rad/s), 10 Hz",
                  "noise [m]", [(f"{n:g}", (case, td0, n, 10.0)) for n in NOISES], tmp)
    table("Case b, small swing, 0.3 m noise, by sampling rate", "rate [Hz]",
          [(f"{r:g}", ("b", 0.02, 0.3, r)) for r in RATES], tmp)
    print(f"\n({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
