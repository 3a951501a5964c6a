"""Figures of a run of any model (swing angle, capsule speeds, riser tensions), of a
deployment (drag areas, riser tensions, swing) and of opening loads against the mass
ratio."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from chutedyn.base.results import TimeSeries
from chutedyn.base.units import DEFAULT_UNITS


def plot_run(series: TimeSeries, path, units: str = DEFAULT_UNITS, title: str = "") -> Path:
    """Write a PNG with the swing angle, capsule speeds and (if present) riser tensions.

    Columns used when present (:mod:`chutedyn.model.outputs`): ``theta``, ``v_PL_n1``,
    ``v_PL_n3`` and the riser tensions ``T_1`` ....
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chutedyn.base.plotting import coincide, note_zoom, save

    tension = [n for n in series.names if n.startswith("T_")]
    rows = 3 if tension else 2
    fig, ax = plt.subplots(rows, 1, figsize=(8, 2.6 * rows + 0.6), sharex=True,
                           layout="constrained")
    t = series.t
    if "theta" in series:
        ax[0].plot(t, np.degrees(series["theta"]))
        ax[0].set_ylabel("theta [deg]")
    for name, sign, label in (("v_PL_n1", -1.0, "-v1 (eastward)"),
                              ("v_PL_n3", 1.0, "v3 (downward)")):
        if name in series:
            ax[1].plot(t, sign * series.value(name, units), label=label)
    ax[1].set_ylabel(f"capsule speed [{series.unit('v_PL_n1', units)}]" if "v_PL_n1" in series
                     else "capsule speed")
    ax[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    drawn = []
    for i, name in enumerate(tension):  # later risers dashed, narrower: coinciding ones show
        y = series.value(name, units)
        same = [n for n, v in drawn if coincide(v, y)]
        ax[2].plot(t, y, lw=max(3.0 - 1.2 * i, 1.0), ls="-" if i == 0 else (0, (4, 2 + i)),
                   label=name + (f" (coincides with {same[0]})" if same else ""))
        drawn.append((name, y))
    if tension:
        unit = series.unit(tension[0], units)
        ax[2].set_ylabel(f"riser tension [{unit}]")
        note_zoom(ax[2], unit)
        ax[2].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax[-1].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    return save(fig, path)


def plot_deployment(series: TimeSeries, path, units: str = DEFAULT_UNITS,
                    title: str = "", stage_starts=(), window: float | None = None) -> Path:
    """Write a PNG of a deployment: each canopy's drag area (a fraction of the full), each
    riser's tension and the swing angle, against time.

    Columns used (:mod:`chutedyn.simulation.multibody.outputs`): ``CDS_frac_1`` ...,
    ``T_1`` ... and ``theta``, ``swing``. ``stage_starts``: ``(stage, t [s])`` pairs, each
    drawn as a dotted line across the panels and numbered at the top (the first canopy's
    start of each stage: :func:`stage_starts`). ``window`` [s]: if the run is longer, the
    panels are drawn twice, from 0 to ``window`` (the deployment) on the left and the whole
    run on the right.
    """
    from chutedyn.base.plotting import finish, new_figure

    t = series.t
    split = window is not None and window < t[-1]
    fig, ax = new_figure(3, 2 if split else 1, width=12.0 if split else 8.0,
                         height_per_row=2.4, sharex="col", sharey="row" if split else False)
    columns = [ax[0::2], ax[1::2]] if split else [ax]
    for col in columns:
        _deployment_panels(series, col, units, stage_starts, labels=col is columns[0])
    if split:
        columns[0][0].set_xlim(0.0, window)
        columns[0][0].set_title("the deployment", fontsize=10)
        columns[1][0].set_title("the whole run", fontsize=10)
        for a in columns[1]:
            a.set_ylabel("")  # the row's, shared
    for a in columns[-1]:
        a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return finish(fig, path, title or "deployment")


def _deployment_panels(series, ax, units, stage_starts, labels):
    """:func:`plot_deployment`'s three panels on the axes ``ax``."""
    fractions = [n for n in series.names if n.startswith("CDS_frac_")]
    tension = [n for n in series.names if n.startswith("T_")]
    t = series.t
    for i, (f, T) in enumerate(zip(fractions, tension, strict=True)):
        style = {"lw": max(2.4 - 0.8 * i, 1.0), "ls": "-" if i == 0 else (0, (4, 2 + i))}
        ax[0].plot(t, series[f], label=f"canopy {i + 1}", **style)
        ax[1].plot(t, series.value(T, units), label=f"riser {i + 1}", **style)
    ax[0].set_ylabel("drag area / full [-]")
    ax[1].set_ylabel(f"riser tension [{series.unit(tension[0], units)}]" if tension
                     else "riser tension")
    ax[2].plot(t, np.degrees(series["theta"]), label="theta (in plane)")
    ax[2].plot(t, np.degrees(series["swing"]), ls="--", label="swing (3-D)")
    ax[2].set_ylabel("swing angle [deg]")
    ax[-1].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        for _, start in stage_starts:
            a.axvline(start, color="0.45", lw=0.8, ls=":")
    for stage, start in stage_starts if labels else ():
        ax[0].annotate(f"stage {stage}", (start, 1.0), xycoords=("data", "axes fraction"),
                       xytext=(2, -2), textcoords="offset points", ha="left", va="top",
                       fontsize=7, color="0.3")


def stage_starts(start) -> list[tuple[int, float]]:
    """``(stage, t [s])`` of each stage's first start over the canopies, from a run's
    :attr:`~chutedyn.simulation.multibody.deployment.DeploymentLoads.start` (``(N, K)``,
    ``inf`` where a canopy does not reach the stage). Stages no canopy reaches are left
    out, and of stages that start together only the last, the one flown from there (a
    run from stage ``K`` starts the stages before it at ``t = 0`` too)."""
    first = np.min(np.asarray(start, dtype=float), axis=0)
    kept = [(k + 1, float(t)) for k, t in enumerate(first) if np.isfinite(t)]
    return [pair for pair, after in zip(kept, kept[1:] + [None], strict=True)
            if after is None or after[1] != pair[1]]


def plot_opening_loads(ratios, curves, flown, path, title: str = "") -> Path:
    """Write a PNG of opening-load factors ``X_1`` [-] against the ballistic mass ratio
    ``A`` [-] (log scale): closed-form curves as lines, flown runs as markers.

    Parameters
    ----------
    ratios : array_like
        The curves' mass ratios [-].
    curves : dict of str to array_like
        Each curve's label and its ``X_1`` at ``ratios``.
    flown : dict of str to (array_like, array_like)
        Each set of runs' label and its mass ratios and ``X_1``.
    path : path
        Target file.
    title : str
        Figure title.
    """
    from chutedyn.base.plotting import finish, new_figure

    fig, (ax,) = new_figure(1, 1, width=7.0, height_per_row=4.2)
    lines = [ax.semilogx(ratios, x, lw=1.6, label=label)[0] for label, x in curves.items()]
    for (label, (a, x)), line in zip(flown.items(), lines, strict=False):
        ax.semilogx(a, x, ls="none", marker="o", mfc="none", color=line.get_color(),
                    label=label)
    ax.set_xlabel("ballistic mass ratio A = 2 m / (rho CdS v_s t_f) [-]")
    ax.set_ylabel("opening-load factor X1 [-]")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return finish(fig, path, title or "opening-load factor")
