"""What the paper says each figure of Sec. IV.A shows, checked against our responses.

Each finding quotes the paper's statement, gives the number we measure on the finished
responses (US units) and says whether our figure shows it. Nothing here integrates or
evaluates physics: the measurements are maxima, ratios and line fits of result columns.
"""

from __future__ import annotations

import numpy as np

from chutedyn.app.reproduce.report import Finding


def _amp(r, col):
    return float(np.max(np.abs(r.value(col, "us"))))


def _peaks(y):
    """Values of the local maxima of ``y``."""
    i = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
    return y[i]


def _line_deviation(x, h):
    """Largest distance [same unit] of the points ``(x, h)`` from their least-squares line."""
    p = np.column_stack([x - x.mean(), h - h.mean()])
    _, _, vt = np.linalg.svd(p, full_matrices=False)
    return float(np.max(np.abs(p @ vt[1])))


def _swing(r, point):
    """Largest distance [ft] of a point's path from its running mean over one period.

    The running mean (window: the mean spacing of θ's peaks) removes the slow drift of the
    path whatever its shape, leaving the oscillation at the pendulum period.
    """
    th = r["theta"]
    i = np.flatnonzero((th[1:-1] > th[:-2]) & (th[1:-1] >= th[2:])) + 1
    n = int(round(np.mean(np.diff(r.t[i])) / (r.t[1] - r.t[0])))
    kernel = np.full(n, 1.0 / n)
    res = []
    for axis in ("n1", "n3"):
        y = r.value(f"r_{point}_{axis}", "us")
        res.append(y[n // 2: n // 2 + len(y) - n + 1] - np.convolve(y, kernel, mode="valid"))
    return float(np.max(np.hypot(*res)))


def _fig4(r, undamped) -> Finding:
    th = {c: np.degrees(r[c]["theta"]) for c in r}
    growth_d = _peaks(th["d"])[-1] / _peaks(th["d"])[0]
    growth_e = _peaks(th["e"])[-1] / _peaks(th["e"])[0]
    amp_abc = [float(np.max(np.abs(th[c]))) for c in undamped]
    return Finding(
        4, "Oscillations in cases a, b and c are undamped; case d grows and case e decays "
           "exponentially; smaller C_Nα gives a larger amplitude of θ.",
        f"peak |θ| a, b, c = {', '.join(f'{a:.2f}' for a in amp_abc)} deg (constant peaks); "
        f"last/first peak ratio: d {growth_d:.2f}, e {growth_e:.2f}",
        bool(growth_d > 1 and growth_e < 1 and np.all(np.diff(amp_abc) > 0)
             and all(np.ptp(_peaks(th[c])) < 1e-3 * np.max(th[c]) for c in undamped)))


def _fig5(r, undamped) -> Finding:
    a_b3 = [_amp(r[c], "a_Bstar_b3") for c in undamped]
    return Finding(
        5, "In cases a, b and c the amplitude of a_B*·b3 grows significantly as C_Nα "
           "decreases.",
        f"max |a_B*·b3| a, b, c = {', '.join(f'{a:.4g}' for a in a_b3)} ft/s^2",
        bool(np.all(np.diff(a_b3) > 0)))


def _fig6(r, undamped) -> Finding:
    aq3 = [_amp(r[c], "a_Q_b3") for c in undamped]
    ref3 = [_amp(r[c], "a_PL_b3") for c in undamped]
    same = [float(np.max(np.hypot(r[c]["a_Q_b1"] - r[c]["a_Bstar_b1"],
                                  r[c]["a_Q_b3"] - r[c]["a_Bstar_b3"]))) for c in "ade"]
    return Finding(
        6, "In cases a, b and c a_Q·b3 is essentially zero; in cases a, d and e a_Q = a_B* "
           "(Q coincides with B* because C_A = C_Nα).",
        f"max |a_Q·b3| a, b, c = {', '.join(f'{a:.3g}' for a in aq3)} ft/s^2, i.e. "
        f"{', '.join(f'{100 * a / b:.2f} %' for a, b in zip(aq3, ref3, strict=True))} of "
        f"max |a_PL·b3|; max |a_Q − a_B*| in a, d, e = {max(same):.2g} ft/s^2",
        bool(max(a / b for a, b in zip(aq3, ref3, strict=True)) < 0.01 and max(same) < 1e-9))


def _fig7(r) -> Finding:
    aq1 = {c: _amp(r[c], "a_Q_b1") for c in r}
    b3max = {c: max(_amp(r[c], f"a_{p}_b3") for p in ("Bstar", "PC", "PL")) for c in r}
    return Finding(
        7, "In each case a_Q·b1 is small, especially compared with the b3 accelerations of "
           "B*, P_C and P_L in Fig. 8.",
        "max |a_Q·b1| / max b3 acceleration of B*, P_C, P_L: "
        + ", ".join(f"{c} {aq1[c]:.3g}/{b3max[c]:.3g} ft/s^2" for c in r),
        bool(all(aq1[c] < 0.25 * b3max[c] for c in r)))


def _fig8(r, undamped, L_L) -> Finding:
    pl3 = [_amp(r[c], "a_PL_b3") for c in undamped]
    de = {c: (_amp(r[c], "a_Q_b3"), max(_amp(r[c], f"a_{p}_b3") for p in ("PC", "PL")))
          for c in "de"}
    return Finding(
        8, "In cases d and e a_Q·b3 has a small amplitude even when θ grows or decays; in "
           "cases a, b and c the amplitude of a_PL·b3 increases with L_L.",
        "max |a_Q·b3| vs the larger of max |a_PC·b3|, |a_PL·b3|: "
        + ", ".join(f"{c} {q:.3g} vs {p:.3g} ft/s^2 ({100 * q / p:.0f} %)"
                    for c, (q, p) in de.items())
        + "; max |a_PL·b3| a, b, c = " + ", ".join(f"{a:.3g}" for a in pl3)
        + " ft/s^2 at L_L = " + ", ".join(f"{L_L[c]:.2f}" for c in undamped) + " ft",
        bool(all(q < 0.15 * p for q, p in de.values()) and np.all(np.diff(pl3) > 0)))


def _fig9(r, undamped, L_L, L) -> Finding:
    mag_q = {c: _amp(r[c], "a_Q_mag") for c in r}
    mag_pl = {c: _amp(r[c], "a_PL_mag") for c in r}
    mag_pc = {c: _amp(r[c], "a_PC_mag") for c in r}
    return Finding(
        9, "|a_Q| is small compared with the other points' accelerations, damped or not; in "
           "cases a, b and c the capsule's acceleration magnitude increases with L_L.",
        "max |a_Q| vs max |a_PL| and max |a_PC|: "
        + ", ".join(f"{c} {mag_q[c]:.3g} vs {mag_pl[c]:.3g} and {mag_pc[c]:.3g}" for c in r)
        + " ft/s^2 (in case c, L_L > L puts Q only "
        + f"{L_L['c'] - L:.1f} ft beyond P_C, so "
          "P_C moves almost as Q does); max |a_PL| a, b, c = "
        + ", ".join(f"{mag_pl[c]:.3g}" for c in undamped) + " ft/s^2",
        bool(all(mag_q[c] < 0.25 * mag_pl[c] for c in r)
             and np.all(np.diff([mag_pl[c] for c in undamped]) > 0)))


def _fig10(r) -> Finding:
    swing = {c: {p: _swing(r[c], p) for p in ("Q", "PL")} for c in r}
    line = {c: _line_deviation(r[c].value("r_Q_n1", "us"), r[c].value("r_Q_n3", "us"))
            for c in r}
    return Finding(
        10, "The trajectory of the pivot point Q is nearly a straight line in each case.",
        "swing of the path about its running mean over one period, Q vs P_L: "
        + ", ".join(f"{c} {swing[c]['Q']:.2g} vs {swing[c]['PL']:.3g} ft "
                    f"({100 * swing[c]['Q'] / swing[c]['PL']:.0f} %)" for c in r)
        + ". Over the whole span Q's path also bends slowly (largest distance from one "
          "straight line: " + ", ".join(f"{c} {line[c]:.3g} ft" for c in r) + "), because "
          "with A_x = W_tot held constant (Eq. 17 at q∞) the mean of W_tot(1 − cos θ) and of "
          "the normal force decelerates B* over many periods",
        bool(all(swing[c]["Q"] < 0.2 * swing[c]["PL"] for c in r)))


def findings(responses, L_L, L) -> list[Finding]:
    """Findings for Figs. 4-10.

    Parameters
    ----------
    responses : dict
        ``{case: TimeSeries}`` for cases a-e (closed-form responses).
    L_L : dict
        ``{case: L_L [ft]}`` from Eq. 41.
    L : float
        Riser length P_C to P_L [ft].
    """
    r = responses
    undamped = [c for c in "abc" if c in r]
    return [_fig4(r, undamped), _fig5(r, undamped), _fig6(r, undamped), _fig7(r),
            _fig8(r, undamped, L_L), _fig9(r, undamped, L_L, L), _fig10(r)]
