"""Figures of :func:`~chutedyn.flight.comparison.compare`: chutedyn beside the flight tests.

They draw the fields of a finished :class:`~chutedyn.flight.comparison.FlightTestComparison`
and compute no physics (unit conversion only). Observed numbers read only where another
text quotes them are drawn hollow and labelled "second-hand".
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from chutedyn.base.files import output_folder
from chutedyn.base.plotting import finish, legend_outside, new_figure, plt
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.flight.comparison.comparison import OBSERVED, FlightTestComparison

#: Colour and marker of each model's runs.
MODEL_STYLE = {"dumbbell": ("tab:blue", "s"), "reduced": ("tab:cyan", "v"),
               "multibody": ("tab:red", "D")}

#: Colour of observed numbers, and of predicted amplitudes (limit cycles).
OBSERVED_COLOUR, PREDICTED_COLOUR = "black", "tab:purple"

#: Colours of the period curves, in order (the compared scenario's is drawn thicker).
CURVE_COLOURS = ("tab:blue", "tab:green", "tab:brown", "tab:orange", "tab:purple")


def _u(kind, units):
    return unit_label(kind, units)


def _hand(second_hand: bool) -> str:
    return ", second-hand" if second_hand else ""


def plot_period(comparison: FlightTestComparison, path, units: str = DEFAULT_UNITS) -> Path:
    """The linear period over the riser length, the observed and the simulated periods."""
    lu = _u("length", units)
    fig, (ax,) = new_figure(height_per_row=4.6, width=9.0)
    n = len(comparison.curves)
    T = _observed_period(comparison)
    for k, curve in enumerate(comparison.curves):
        own = k == n - 1
        colour = CURVE_COLOURS[k % len(CURVE_COLOURS)]
        L = from_si(curve.riser_length, "length", units)
        ax.plot(L, curve.period, color=colour, lw=2.4 if own else 1.2,
                label=f"{curve.label}: linear period (Eq. 34)")
        L0 = float(from_si(curve.scenario_riser_length, "length", units))
        ax.plot([L0], [curve.scenario_period], "o", color=colour, ms=6)
        if math.isfinite(curve.riser_length_for_observed):
            Lo = float(from_si(curve.riser_length_for_observed, "length", units))
            ax.plot([Lo], [T], "o", mfc="white", color=colour, ms=6)
            if own:
                ax.annotate(f"L = {Lo:.0f} {lu} gives the observed period", (Lo, T),
                            textcoords="offset points", xytext=(-12, -22), fontsize=8,
                            ha="right",
                            arrowprops={"arrowstyle": "-", "color": "0.5", "lw": 0.8})
    if math.isfinite(T):
        row = comparison.observations[OBSERVED["period"]]
        ax.axhline(T, color=OBSERVED_COLOUR, ls="--", lw=1.2,
                   label=f"observed, two Mains: {row.published}{_hand(row.second_hand)}; "
                         f"the test's riser length is not given")
    own = comparison.curves[-1]
    L0 = float(from_si(own.scenario_riser_length, "length", units))
    for run in comparison.runs:
        colour, marker = MODEL_STYLE.get(run.model, ("0.3", "o"))
        ax.plot([L0], [run.statistics.period], marker, color=colour, ms=8, mec="black",
                label=f"{run.model}, {own.label}, swinging at "
                      f"{math.degrees(run.statistics.amplitude):.3g} deg")
    ax.set_xlabel(f"riser length L, parachutes' point $P_C$ to capsule $P_L$ [{lu}]")
    ax.set_ylabel("swing period [s]")
    ax.grid(alpha=0.3)
    ax.set_title("filled dots: each scenario's own L (Table 2: 235 ft); hollow: where its "
                 "curve meets the observed period", fontsize=9)
    legend_outside(fig, [ax], ncol=2)
    return finish(fig, path, "Swing period against the riser length")


def _observed_period(comparison: FlightTestComparison) -> float:
    try:
        return comparison.observations[OBSERVED["period"]].value
    except KeyError:
        return math.nan


def plot_vertical_velocity(comparison: FlightTestComparison, path,
                           units: str = DEFAULT_UNITS) -> Path:
    """Swing angle and the capsule's vertical velocity of each run, with their means."""
    vu = _u("velocity", units)
    fig, (ax, ax2) = new_figure(2, 1, height_per_row=3.0)
    for run in comparison.runs:
        colour, _ = MODEL_STYLE.get(run.model, ("0.3", "o"))
        s, t = run.statistics, run.series.t
        ax.plot(t, np.degrees(run.series["theta"]), color=colour, lw=1.0, label=run.model)
        ax2.plot(t, from_si(run.series["v_PL_n3"], "velocity", units), color=colour, lw=1.0)
        mean = float(from_si(s.mean_descent_rate, "velocity", units))
        still = float(from_si(run.no_swing_descent_rate, "velocity", units))
        ax2.hlines(mean, s.t_start, s.t_end, color=colour, ls="--", lw=1.4,
                   label=f"{run.model}: mean over {s.periods} whole periods {mean:.4g} {vu}")
        ax2.hlines(still, s.t_start, s.t_end, color=colour, ls=":", lw=1.4,
                   label=f"{run.model}: no swing, same altitudes {still:.4g} {vu}")
        for a in (ax, ax2):
            a.axvline(s.t_start, color=colour, lw=0.6, alpha=0.6)
            a.axvline(s.t_end, color=colour, lw=0.6, alpha=0.6)
    ax.set_ylabel("swing angle θ [deg]")
    ax2.set_ylabel(f"capsule descent rate $v_{{P_L}} \\cdot n_3$ [{vu}]")
    ax2.set_xlabel("time t [s]; thin vertical lines: the whole swing periods measured")
    for a in (ax, ax2):
        a.grid(alpha=0.3)
    ax.set_title(f"{comparison.scenario_name}: released at rest from "
                 f"{math.degrees(comparison.start_amplitude):.3g} deg; the descent rate "
                 f"peaks twice in each swing", fontsize=9)
    legend_outside(fig, [ax, ax2], ncol=2)
    return finish(fig, path, "Vertical velocity during the swing")


def plot_descent_rate(comparison: FlightTestComparison, path, units: str = DEFAULT_UNITS) -> Path:
    """Change of the mean descent rate during the swing, and the v_z frequency ratio."""
    vu = _u("velocity", units)
    fig, (ax, ax2) = new_figure(1, 2, height_per_row=4.2, width=10.0, sharex=False)
    labels, values, hollow, notes = [], [], [], []
    for group, swing, mean in comparison.observed_descent_rate_changes():
        labels.append(f"observed\n{group}")
        values.append(float(from_si(swing.value - mean.value, "velocity", units)))
        hollow.append(swing.second_hand or mean.second_hand)
        notes.append(f"{100 * (swing.value - mean.value) / mean.value:+.3g} %")
    for run in comparison.runs:
        labels.append(f"{run.model}\n{math.degrees(run.statistics.amplitude):.3g} deg")
        values.append(float(from_si(run.descent_rate_change, "velocity", units)))
        hollow.append(False)
        notes.append(f"{100 * run.relative_descent_rate_change:+.3g} %")
    colours = [OBSERVED_COLOUR] * (len(labels) - len(comparison.runs)) + [
        MODEL_STYLE.get(r.model, ("0.3", "o"))[0] for r in comparison.runs]
    x = np.arange(len(labels))
    for xi, v, h, c, note in zip(x, values, hollow, colours, notes, strict=True):
        ax.bar(xi, v, color="white" if h else c, edgecolor=c, hatch="//" if h else None,
               width=0.6)
        ax.annotate(note, (xi, v), textcoords="offset points", ha="center", fontsize=8,
                    xytext=(0, 4 if v >= 0 else -12))
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel(f"mean descent rate during the swing\nless the rate without it [{vu}]")
    ax.set_title("observed: less the test's average (hatched: second-hand)\nchutedyn: less "
                 "a run without a swing through the same air", fontsize=9)
    ax.margins(y=0.2)
    ax.grid(alpha=0.3, axis="y")

    names, ratios, hollow2, colours2 = [], [], [], []
    try:
        row = comparison.observations[OBSERVED["vz_ratio"]]
        names.append("observed")
        ratios.append(row.value)
        hollow2.append(row.second_hand)
        colours2.append(OBSERVED_COLOUR)
    except KeyError:
        pass
    for run in comparison.runs:
        names.append(run.model)
        ratios.append(run.statistics.vz_frequency_ratio)
        hollow2.append(False)
        colours2.append(MODEL_STYLE.get(run.model, ("0.3", "o"))[0])
    x2 = np.arange(len(names))
    for xi, v, h, c in zip(x2, ratios, hollow2, colours2, strict=True):
        ax2.plot([xi], [v], "o", ms=10, color=c, mfc="white" if h else c)
        ax2.annotate(f"{v:.4g}", (xi, v), textcoords="offset points", xytext=(10, -3),
                     fontsize=8)
    for run, xi in zip(comparison.runs, x2[-len(comparison.runs):] if comparison.runs else [],
                       strict=True):
        s = run.statistics
        a2, a1 = (float(from_si(v, "velocity", units)) for v in (s.vz_amplitude_2f,
                                                                  s.vz_amplitude_1f))
        ax2.annotate(f"amplitude at 2f {a2:.3g} {vu}\nat f {a1:.2g} {vu}", (xi, 1.0),
                     textcoords="offset points", xytext=(0, 6), ha="center", fontsize=7)
    ax2.set_xticks(x2, names, fontsize=8)
    ax2.set_xlim(-0.6, len(names) - 0.4)
    ax2.set_ylim(0.0, 3.0)
    ax2.set_ylabel("frequency of the $v_z$ oscillation\nover the swing frequency")
    ax2.set_title("observed: twice the swing frequency (hollow: second-hand)", fontsize=9)
    ax2.grid(alpha=0.3, axis="y")
    return finish(fig, path, "Descent rate during the swing")


def plot_amplitude(comparison: FlightTestComparison, path) -> Path:
    """Swing amplitudes against their periods, and single-canopy oscillation ranges.

    Observed amplitudes are black (hollow: second-hand), simulated ones in the model's
    colour with a bar from the first to the last whole period, predicted ones
    (``origin="predicted"``, a limit cycle's) purple diamonds.
    """
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10.0, 5.6), sharey=True,
                                  layout="constrained", gridspec_kw={"width_ratios": [3, 1.2]})
    singles = []
    for e in comparison.amplitudes:
        if e.origin == "observed" and e.canopies == 1:
            singles.append(e)
            continue
        if not math.isfinite(e.period):
            continue
        if e.origin == "observed":
            ax.plot([e.period], [math.degrees(e.amplitude)], "*", ms=16, color=OBSERVED_COLOUR,
                    mfc="white" if e.second_hand else OBSERVED_COLOUR,
                    label=f"{e.label}{_hand(e.second_hand)}")
        elif e.origin == "simulated":
            model = e.label.split(",")[0]
            colour, marker = MODEL_STYLE.get(model, ("0.3", "o"))
            lo, hi = math.degrees(e.low), math.degrees(e.high)
            ax.errorbar([e.period], [math.degrees(e.amplitude)],
                        yerr=[[math.degrees(e.amplitude) - lo], [hi - math.degrees(e.amplitude)]],
                        fmt=marker, color=colour, ms=8, capsize=4,
                        label=f"{e.label} (bar: first to last whole period)")
        else:
            ax.plot([e.period], [math.degrees(e.amplitude)], "D", ms=9, color=PREDICTED_COLOUR,
                    label=e.label)
    ax.set_xlabel("swing period [s]")
    ax.set_ylabel("swing amplitude [deg]")
    ax.grid(alpha=0.3)
    ax.set_title(f"{comparison.scenario_name}: runs released at "
                 f"{math.degrees(comparison.start_amplitude):.3g} deg", fontsize=9)
    ax.margins(x=0.3)
    for k, e in enumerate(singles):
        ax2.plot([k, k], [math.degrees(e.low), math.degrees(e.high)], lw=8, color="0.6",
                 solid_capstyle="butt",
                 alpha=0.5 if e.second_hand else 1.0)
    names = [e.label.replace("single ", "").replace(" canopy", "").replace(" (solid cloth)", "")
             for e in singles]
    ax2.set_xticks(range(len(singles)), names, rotation=30, ha="right", fontsize=8)
    ax2.set_xlim(-0.7, max(len(singles), 1) - 0.3)
    hand = any(e.second_hand for e in singles)
    ax2.set_title(f"one canopy, not a cluster:\naverage oscillation{_hand(hand)}", fontsize=9)
    ax2.grid(alpha=0.3, axis="y")
    ax.set_ylim(bottom=0)
    legend_outside(fig, [ax], ncol=1)
    return finish(fig, path, "Swing amplitude")


#: File names of :func:`write_figures`, in order.
FIGURES = ("flight_period.png", "flight_vertical_velocity.png", "flight_descent_rate.png",
           "flight_amplitude.png")


def write_figures(comparison: FlightTestComparison, out_dir, units: str = DEFAULT_UNITS,
                  flag: str | None = None) -> list[Path]:
    """Write the four figures (:data:`FIGURES`) into ``out_dir`` (created if missing).

    Parameters
    ----------
    comparison : FlightTestComparison
    out_dir : path
        The folder.
    units : {"us", "si"}
        Units of lengths and speeds (angles in deg).
    flag : str, optional
        The command-line flag that named the folder, for error messages.

    Returns
    -------
    list of Path
    """
    out = output_folder(out_dir, flag)
    paths = [plot_period(comparison, out / FIGURES[0], units)]
    if comparison.runs:
        paths += [plot_vertical_velocity(comparison, out / FIGURES[1], units),
                  plot_descent_rate(comparison, out / FIGURES[2], units)]
    paths.append(plot_amplitude(comparison, out / FIGURES[3]))
    return paths
