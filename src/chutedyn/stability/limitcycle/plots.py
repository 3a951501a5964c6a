"""The bifurcation diagram: swing amplitude against each parameter (plots only, no physics)."""

from __future__ import annotations

import math

import numpy as np

from chutedyn.base.plotting import finish, legend_outside, new_figure
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.stability.limitcycle.family import PARAMETERS

_OUTCOME_STYLE = {
    "cycle": dict(marker="x", color="black", s=36, label="simulation: settled on a cycle"),
    "trim": dict(marker="o", facecolors="none", edgecolors="black", s=30,
                 label="simulation: settled on the trim"),
    "unsettled": dict(marker="+", color="grey", s=40,
                      label="simulation: not settled (its last amplitude)"),
    "escapes": dict(marker="^", color="tab:red", s=36,
                    label="simulation: escapes (alpha reaches 90 deg)"),
}


def _runs(cycles):
    """Consecutive runs of equal stability along a family: ``[(stable, [cycles])]``, each
    run sharing its end point with the next so that the line stays connected."""
    runs = []
    for c in cycles:
        if runs and runs[-1][0] == c.stable:
            runs[-1][1].append(c)
        else:
            if runs:
                runs[-1][1].append(c)
            runs.append((c.stable, [c]))
    return runs


def plot_diagrams(diagrams, cycles, path, units: str = DEFAULT_UNITS, title: str = ""):
    """One panel per :class:`~chutedyn.stability.limitcycle.diagram.Diagram`: each family's swing
    amplitude [deg] against the parameter, solid where the cycles are stable and dashed
    where not, the cycles at the scenario (``cycles``, a
    :class:`~chutedyn.stability.limitcycle.LimitCycles`) marked, and the simulation points.

    Returns
    -------
    pathlib.Path
        The PNG written.
    """
    n = len(diagrams)
    ncols = 2 if n > 1 else 1
    nrows = math.ceil(n / ncols)
    fig, axes = new_figure(nrows, ncols, width=11.0 if ncols == 2 else 7.5,
                           height_per_row=3.6, sharex=False, sharey=True)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown"]
    for ax, d in zip(axes, diagrams, strict=False):
        kind, symbol, _ = PARAMETERS[d.parameter]
        unit = unit_label(kind, units) if kind != "dimensionless" else "-"

        def x(v, kind=kind):
            return from_si(np.asarray(v, dtype=float), kind, units)

        for k, (label, fam) in enumerate(d.branches.items()):
            colour = colours[k % len(colours)]
            first = {True: True, False: True}
            for stable, run in _runs(fam):
                xs = x([c.parameter for c in run])
                ys = np.degrees([c.swing_amplitude for c in run])
                name = f"{label}: {'stable' if stable else 'unstable'}"
                ax.plot(xs, ys, "-" if stable else "--", color=colour, lw=1.8 if stable else 1.2,
                        label=name if first[stable] else None)
                first[stable] = False
        ax.axvline(x(d.value), color="grey", lw=0.8, ls=":", label="the scenario")
        for c in cycles.cycles:
            ax.plot(x(d.value), math.degrees(c.swing_amplitude), "o" if c.stable else "s",
                    color="black" if c.stable else "white", mec="black", ms=6, zorder=5,
                    label=("cycle at the scenario: stable" if c.stable else
                           "cycle at the scenario: unstable"))
        top = max([math.degrees(c.swing_amplitude) for f in d.branches.values() for c in f]
                  + [math.degrees(s.swing_amplitude) for s in d.simulations] + [5.0]) * 1.08
        for outcome, style in _OUTCOME_STYLE.items():
            pts = [s for s in d.simulations if s.outcome == outcome]
            if pts:
                ys = {"trim": [0.0] * len(pts),
                      "escapes": [top] * len(pts)}.get(
                    outcome, [math.degrees(s.swing_amplitude) for s in pts])
                ax.scatter(x([s.value for s in pts]), ys, zorder=6, **style)
        ax.set_xlabel(f"{symbol} [{unit}]")
        ax.set_ylabel("swing amplitude [deg]")
        ax.set_ylim(-0.03 * top, top * 1.05)
        ax.grid(True, alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    legend_outside(fig, axes[:n], ncol=2)
    return finish(fig, path, title or "Limit cycles of the nonlinear dumbbell")


def plot_multibody_checks(checks, path, title: str = ""):
    """The multibody swing started on each stable cycle: theta [deg] against time, one panel
    per cycle, each layout flown a line, the cycle's range as dotted lines.

    Parameters
    ----------
    checks : sequence of CycleCheck
        The runs, cycle by cycle (:attr:`~chutedyn.stability.limitcycle.LimitCycles.checks`,
        :func:`~chutedyn.stability.limitcycle.multibody_checks`); a layout not flown draws
        no line.
    path : path
        The PNG to write.
    title : str
        Figure title.

    Returns
    -------
    pathlib.Path
    """
    cycles = list({id(c.cycle): c.cycle for c in checks}.values())
    fig, axes = new_figure(max(1, len(cycles)), 1, width=9.0, height_per_row=3.0,
                           sharex=False)
    styles = {"lumped": dict(color="tab:blue", lw=1.2, label="multibody, one lumped canopy"),
              "cluster": dict(color="tab:orange", lw=1.2,
                              label="multibody, the scenario's cluster")}
    for ax, cycle in zip(axes, cycles, strict=False):
        for chk in (c for c in checks if c.cycle is cycle and c.flown):
            ax.plot(chk.t, np.degrees(chk.theta), **styles[chk.layout])
        for sign in (-1.0, 1.0):
            ax.axhline(math.degrees(cycle.swing_centre + sign * cycle.swing_amplitude),
                       color="black", ls=":", lw=1.0,
                       label="the dumbbell's cycle: swing range")
        ax.set_ylabel("theta [deg]")
        ax.set_xlabel("t [s]")
        ax.set_title(f"started on the {math.degrees(cycle.swing_amplitude):.2f} deg cycle "
                     f"(period {cycle.period:.3f} s)", fontsize=9)
        ax.grid(True, alpha=0.3)
    legend_outside(fig, axes)
    return finish(fig, path, title or "The multibody model started on the predicted cycle")
