"""Bar chart of a damping budget (:class:`chutedyn.stability.damping.DampingBudget`); draws its
rows,
computes nothing."""

from __future__ import annotations

from pathlib import Path

from chutedyn.base.plotting import finish, new_figure
from chutedyn.base.units import DEFAULT_UNITS


def plot_budget(budget, path, units: str = DEFAULT_UNITS) -> Path:
    """Write the budget's shares of b and of omega_d as horizontal bars (PNG).

    One bar per term (grey where the term is off), then their sum (black): the full
    model's b, and its omega_d minus the undamped pendulum's omega_n (Eq. 32), the start
    of the frequency shares.

    Parameters
    ----------
    budget : DampingBudget
    path : path
        PNG file to write.
    units : {"us", "si"}
        Unit system of the axes (the rates are 1/s and rad/s in both).

    Returns
    -------
    Path
    """
    rows = budget.rows(units)
    fig, (ax_b, ax_w) = new_figure(1, 2, width=12.0, height_per_row=5.0, sharex=False,
                                   sharey=True)
    start = rows[0]
    full = rows[-1]
    body = [r for r in rows[1:] if r["term"] not in ("sum", "full")]
    labels = [r["label"] for r in body] + ["sum of the shares"]
    ypos = list(range(len(labels)))
    panels = ((ax_b, "b", "damping rate b", 0.0),
              (ax_w, "omega", "frequency omega_d, from omega_n", start["omega"]["value"]))
    for ax, key, title, origin in panels:
        unit = start[key]["unit"]
        values = [r[key]["value"] or 0.0 for r in body]
        values.append((full[key]["value"] or 0.0) - (origin or 0.0))
        colours = ["lightgrey" if not r["active"] else
                   ("tab:green" if v >= 0 else "tab:red") for r, v in zip(body, values,
                                                                         strict=False)]
        colours.append("black")
        bars = ax.barh(ypos, values, color=colours, edgecolor="black", linewidth=0.5)
        ax.bar_label(bars, labels=[f"{v:+.3g}" if v else "0" for v in values], fontsize=8,
                     padding=3)
        ax.margins(x=0.25)
        ax.axvline(0.0, color="black", linewidth=0.8)
        ax.set_xlabel(f"share of {title} [{unit}]")
        ax.set_title(f"full model: {key} = {full[key]['value']:.4g} {unit}"
                     + (f"\n(undamped omega_n = {origin:.4g} {unit})" if origin else ""),
                     fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    ax_b.set_yticks(list(ypos), labels)
    ax_b.invert_yaxis()
    return finish(fig, path, f"Damping budget, {budget.scenario or 'scenario'} "
                             f"({budget.model} model); green: the term raises the value, red: "
                             "lowers it, grey: off")
