"""Figures 11 and 12 of the paper's Sec. IV.B: the reduced dumbbell (black), the nonlinear
dumbbell (grey) and our multibody model (blue), each case's panels on one scale."""

from __future__ import annotations

from chutedyn.app.reproduce.sec4b import CASES_FIG11, CASES_FIG12, SPEEDS
from chutedyn.base.plotting import finish, legend_outside, new_figure, note_zoom, same_scale

_MODELS = ("Dumbbell model, Eqs. 13 and 29 (black solid); nonlinear dumbbell, Eqs. 13, 16 "
           "and 22 (grey dotted);\nchutedyn multibody in place of CAPDYN/FAST (blue dashed)")

CAPTIONS = {
    11: "Capsule and Parachute Speeds, Eastward. Capsule (left), Parachute (right).\n" + _MODELS,
    12: "Capsule Speeds, Eastward and Downward. Eastward (left), Downward (right).\n" + _MODELS,
}

STYLE = {"dumbbell": ("black", "-", "dumbbell (Eqs. 13, 29)"),
         "nonlinear": ("tab:gray", ":", "nonlinear dumbbell (Eqs. 13, 16, 22)"),
         "multibody": ("tab:blue", "--", "chutedyn multibody (in place of CAPDYN/FAST)")}

#: Smallest vertical span of a speed panel [ft/s].
MIN_SPAN = 0.5


def _grid(runs, cases, quantities, num, path):
    fig, axes = new_figure(len(cases), len(quantities), width=12.0, height_per_row=2.6)
    for i, case in enumerate(cases):
        run = runs[case]
        for j, q in enumerate(quantities):
            ax = axes[i * len(quantities) + j]
            for model, (colour, ls, label) in STYLE.items():
                ax.plot(run.dumbbell.t, run.speed(q, model), color=colour, ls=ls, lw=1.1,
                        label=label)
            ax.set_title(f"case {case}: {SPEEDS[q][2]}", fontsize=9)
            ax.set_ylabel("ft/s")
            ax.grid(alpha=0.3)
    for j in range(len(quantities)):  # the cases of one quantity share one scale
        column = axes[j::len(quantities)]
        same_scale(column, min_span=MIN_SPAN)
        for ax in column:
            note_zoom(ax, "ft/s")
    for ax in axes[-len(quantities):]:
        ax.set_xlabel("time t [s]")
    legend_outside(fig, axes[:1], ncol=3)
    return finish(fig, path, f"Figure {num}. {CAPTIONS[num]}")


def fig11(runs, path):
    """Eastward speeds of capsule and parachute, cases a, b, c."""
    return _grid(runs, CASES_FIG11, ("capsule_east", "parachute_east"), 11, path)


def fig12(runs, path):
    """Eastward and downward capsule speeds, cases b and f."""
    return _grid(runs, CASES_FIG12, ("capsule_east", "capsule_down"), 12, path)


FIGURES = {11: fig11, 12: fig12}
