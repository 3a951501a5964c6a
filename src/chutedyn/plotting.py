"""Shared plotting helpers (matplotlib, non-interactive). Plots never compute physics:
they draw columns of finished results."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .files import written  # noqa: E402

#: One colour per case of Table 3, used in every figure.
CASE_COLOURS = {"a": "tab:blue", "b": "tab:orange", "c": "tab:green", "d": "tab:red",
                "e": "tab:purple", "f": "tab:brown"}

#: Colour and marker of each point of the dumbbell line (the paper's Fig. 10 markers).
POINT_STYLE = {"Bstar": ("black", "o"), "Q": ("tab:red", "^"), "PC": ("tab:green", "o"),
               "PL": ("tab:blue", "s")}

#: Printable names of the points.
POINT_LABEL = {"Bstar": "B*", "Q": "Q", "PC": "$P_C$", "PL": "$P_L$"}


def new_figure(nrows=1, ncols=1, *, width=10.0, height_per_row=3.2, sharex=True):
    """A figure and a flat list of axes."""
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height_per_row * nrows + 0.8),
                             sharex=sharex, squeeze=False)
    return fig, list(axes.ravel())


def finish(fig, path, title: str) -> Path:
    """Title the figure, lay it out, save it as PNG and close it."""
    fig.suptitle(title, fontsize=12)
    fig.tight_layout()
    path = Path(path)
    try:
        with written(path) as tmp:
            fig.savefig(tmp, dpi=110)
    finally:
        plt.close(fig)
    return path
