"""Shared plotting helpers (matplotlib, non-interactive). Plots never compute physics:
they draw columns of finished results."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from chutedyn.base.files import written  # noqa: E402

#: One colour per case of Table 3, used in every figure.
CASE_COLOURS = {"a": "tab:blue", "b": "tab:orange", "c": "tab:green", "d": "tab:red",
                "e": "tab:purple", "f": "tab:brown"}

#: Colour and marker of each point of the dumbbell line (the paper's Fig. 10 markers).
POINT_STYLE = {"Bstar": ("black", "o"), "Q": ("tab:red", "^"), "PC": ("tab:green", "o"),
               "PL": ("tab:blue", "s")}

#: Printable names of the points.
POINT_LABEL = {"Bstar": "B*", "Q": "Q", "PC": "$P_C$", "PL": "$P_L$"}

#: Resolution of the written PNGs [dpi] unless ``savefig.dpi`` is set to a number.
DPI = 110

#: An axis whose range leaves out zero and spans less than this fraction of its largest
#: magnitude is zoomed: :func:`note_zoom` says so on the axis.
ZOOM_FRACTION = 0.2


def new_figure(nrows=1, ncols=1, *, width=10.0, height_per_row=3.2, sharex=True, sharey=False):
    """A figure (constrained layout) and a flat list of its axes.

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    width : float
        Figure width [in].
    height_per_row : float
        Height of each row [in]; 0.8 in is added for the title.
    sharex, sharey : bool or str
        Passed to :func:`matplotlib.pyplot.subplots`.

    Returns
    -------
    tuple
        ``(figure, [axes, ...])``.
    """
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height_per_row * nrows + 0.8),
                             sharex=sharex, sharey=sharey, squeeze=False, layout="constrained")
    return fig, list(axes.ravel())


def legend_outside(fig, axes=None, *, loc="outside lower center", ncol=None, **kwargs):
    """One figure legend outside the axes, from the labelled artists of ``axes``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with constrained layout (:func:`new_figure`).
    axes : sequence of Axes, optional
        Where to collect the labelled artists (all axes of ``fig`` if omitted); a label
        seen twice is listed once.
    loc : str
        An ``"outside ..."`` location of :meth:`matplotlib.figure.Figure.legend`.
    ncol : int, optional
        Columns (all entries in one row, at most 4 per row, if omitted).
    **kwargs
        Passed to :meth:`matplotlib.figure.Figure.legend`.

    Returns
    -------
    matplotlib.legend.Legend or None
        None if nothing is labelled.
    """
    handles, labels = [], []
    for ax in fig.axes if axes is None else axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if not handles:
        return None
    kwargs.setdefault("fontsize", 8)
    return fig.legend(handles, labels, loc=loc, ncol=ncol or min(len(labels), 4), **kwargs)


def same_scale(axes, *, min_span: float = 0.0):
    """Put the vertical axes of ``axes`` on one scale.

    The same limits where the data ranges overlap enough (the union spans at most 1.5 times
    the widest range); otherwise the same span, centred on each axes' data, so that equal
    heights mean equal differences. The span is at least ``min_span``.

    Parameters
    ----------
    axes : sequence of Axes
        Axes with their data drawn.
    min_span : float
        Smallest vertical span, in data units.
    """
    lims = [ax.get_ylim() for ax in axes]
    lo, hi = min(a for a, _ in lims), max(b for _, b in lims)
    span = max(max(b - a for a, b in lims), min_span)
    if hi - lo <= 1.5 * span:
        mid = 0.5 * (lo + hi)
        half = 0.5 * max(hi - lo, span)
        for ax in axes:
            ax.set_ylim(mid - half, mid + half)
        return
    for ax, (a, b) in zip(axes, lims, strict=True):
        mid = 0.5 * (a + b)
        ax.set_ylim(mid - 0.5 * span, mid + 0.5 * span)


def note_zoom(ax, unit: str) -> bool:
    """Say on the vertical axis label that the axis is zoomed, if it is.

    Zoomed: the range leaves out zero and spans less than :data:`ZOOM_FRACTION` of its
    largest magnitude, so that a small ripple fills the height.

    Parameters
    ----------
    ax : Axes
        Axes with its limits set.
    unit : str
        Unit of the vertical axis, printed with the span.

    Returns
    -------
    bool
        True if the note was added.
    """
    lo, hi = ax.get_ylim()
    if lo <= 0.0 <= hi or (hi - lo) >= ZOOM_FRACTION * max(abs(lo), abs(hi)):
        return False
    ax.set_ylabel(f"{ax.get_ylabel()}\naxis zoomed: range {float(f'{hi - lo:.2g}'):g} {unit}")
    return True


def coincide(a, b, rtol: float = 1e-3) -> bool:
    """Whether two drawn curves lie on top of each other (within ``rtol`` of their range).

    Parameters
    ----------
    a, b : array_like
        Curves on the same abscissae.
    rtol : float
        Tolerance relative to the larger range of the two curves.

    Returns
    -------
    bool
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    if not ok.any():
        return False
    scale = max(np.ptp(a[ok]), np.ptp(b[ok]), np.max(np.abs(a[ok])) * 1e-6, 1e-300)
    return bool(np.max(np.abs(a[ok] - b[ok])) <= rtol * scale)


def save(fig, path) -> Path:
    """Save ``fig`` (format from the suffix) at :data:`DPI`, or the ``savefig.dpi`` in
    effect if it is a number, and close it.

    A figure with a layout engine (constrained layout, :func:`new_figure`) is laid out once
    at that resolution and then drawn once: ``savefig`` would draw it twice, the first
    time unrendered, only to lay it out (the same pixels, a fifth less time).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path
        Target file; written atomically.

    Returns
    -------
    Path
    """
    dpi = matplotlib.rcParams["savefig.dpi"]
    dpi = DPI if dpi == "figure" else dpi
    path = Path(path)
    try:
        layout = fig.get_layout_engine()
        if layout is not None:
            fig.set_dpi(dpi)
            layout.execute(fig)
            fig.set_layout_engine("none")
        with written(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def finish(fig, path, title: str) -> Path:
    """Title the figure, save it as PNG (:func:`save`) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path
        Target file.
    title : str
        Figure title.

    Returns
    -------
    Path
    """
    fig.suptitle(title, fontsize=12)
    return save(fig, path)
