"""What the paper says of Figs. 11 and 12, checked against our dumbbell and multibody runs.

Amplitude, period and mean of each speed come from a damped-sinusoid fit
(:func:`chutedyn.linear.sinusoid.fit_damped_sinusoid`, the amplitude at the first sample) of the
finished series; agreement is the RMS
difference between the models on common times. Nothing here integrates physics.
"""

from __future__ import annotations

import numpy as np

from chutedyn.app.reproduce.report import Finding
from chutedyn.linear.sinusoid import fit_damped_sinusoid


def _fit(run, name, model):
    f = fit_damped_sinusoid(run.dumbbell.t, run.speed(name, model))
    return f.amplitude_at(run.dumbbell.t[0]), f.period, f.offset


def _rms(run, name, a, b):
    return float(np.sqrt(np.mean((run.speed(name, a) - run.speed(name, b)) ** 2)))


def sec4b_findings(runs) -> list[Finding]:
    """Findings for Figs. 11-12 from ``{case: Sec4bRun}`` (US units)."""
    out = []
    models = ("dumbbell", "multibody")
    # each series fitted once: Fig. 11's of cases a-c, and Fig. 12's capsule speed of case f
    # (that of case b is Fig. 11's)
    fitted = [(c, q) for c in "abc" for q in ("capsule_east", "parachute_east")]
    fitted.append(("f", "capsule_east"))
    fits = {(c, q, m): _fit(runs[c], q, m) for c, q in fitted for m in models}
    cap = {m: [fits[(c, "capsule_east", m)][0] for c in "abc"] for m in ("dumbbell", "multibody")}
    par = {m: [fits[(c, "parachute_east", m)][0] for c in "abc"]
           for m in ("dumbbell", "multibody")}
    out.append(Finding(
        11, "Decreasing C_Nα (cases a, b, c) increases the amplitude of the capsule's eastward "
            "speed oscillation and decreases that of the parachute's.",
        "amplitude of the capsule's eastward speed a, b, c: dumbbell "
        + ", ".join(f"{a:.2f}" for a in cap["dumbbell"]) + ", multibody "
        + ", ".join(f"{a:.2f}" for a in cap["multibody"]) + " ft/s; the parachute's: dumbbell "
        + ", ".join(f"{a:.2f}" for a in par["dumbbell"]) + ", multibody "
        + ", ".join(f"{a:.3g}" for a in par["multibody"]) + " ft/s",
        bool(all(np.all(np.diff(cap[m]) > 0) and np.all(np.diff(par[m]) < 0) for m in cap))))

    rows, apart, held = [], [], []
    close = True
    for c in "abc":
        for q in ("capsule_east", "parachute_east"):
            (ad, pd, od), (am, pm, om) = fits[(c, q, "dumbbell")], fits[(c, q, "multibody")]
            rows.append(f"{c} {q.split('_')[0]}: period {pm / pd - 1:+.1%}, amplitude "
                        f"{am / ad - 1:+.0%}, mean {om - od:+.2f} ft/s, RMS difference "
                        f"{_rms(runs[c], q, 'dumbbell', 'multibody'):.2f} ft/s "
                        f"(multibody vs nonlinear dumbbell "
                        f"{_rms(runs[c], q, 'nonlinear', 'multibody'):.2f} ft/s)")
            rms = _rms(runs[c], q, "dumbbell", "multibody")
            agree = abs(pm / pd - 1) < 0.02 and rms < 0.15 * ad
            close &= agree
            if agree:
                held.append(f"{c} {q.split('_')[0]}")
            else:
                apart.append(f"case {c} {q.split('_')[0]}: RMS difference {rms:.2f} ft/s "
                             f"= {rms / ad:.0%} of the amplitude (amplitude {am / ad - 1:+.0%},"
                             f" mean {om - od:+.2f} ft/s in the multibody model)")
    out.append(Finding(
        11, "The dumbbell's results are in very good agreement with the multibody "
            "simulations (CAPDYN and FAST; here chutedyn's multibody).",
        "multibody against the reduced dumbbell: " + "; ".join(rows) + ". Agreement (periods "
        "within 2 %, RMS difference below 15 % of the amplitude) holds for "
        + (", ".join(held) or "none") + ". "
        "Where C_Nα is neither 0 nor C_A (case b) the reduced dumbbell's mean "
        "eastward speed drifts from the trim glide because its normal force does not see "
        "B*'s change of velocity; the nonlinear dumbbell, which does, follows the "
        "multibody model closely",
        bool(close), "; ".join(apart)))

    f12 = {c: {m: fits[(c, "capsule_east", m)] for m in models} for c in "bf"}
    peak = {c: {m: float(np.max(runs[c].speed("capsule_east", m))) for m in f12[c]}
            for c in "bf"}
    down = {c: {m: float(np.mean(runs[c].speed("capsule_down", m))) for m in f12[c]}
            for c in "bf"}
    out.append(Finding(
        12, "Reducing C_A from 0.85 (case b) to 0.425 (case f) reduces the amplitude of the "
            "capsule's eastward speed somewhat, but its maximum is higher, and the descent "
            "is faster.",
        "; ".join(f"{m}: amplitude b {f12['b'][m][0]:.2f} vs f {f12['f'][m][0]:.2f} ft/s, "
                  f"maximum b {peak['b'][m]:.2f} vs f {peak['f'][m]:.2f} ft/s, mean downward "
                  f"speed b {down['b'][m]:.2f} vs f {down['f'][m]:.2f} ft/s"
                  for m in ("dumbbell", "multibody")),
        bool(all(f12["f"][m][0] < f12["b"][m][0] and peak["f"][m] > peak["b"][m]
                 and down["f"][m] > down["b"][m] for m in ("dumbbell", "multibody")))))
    return out
