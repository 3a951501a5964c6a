"""Figures 4-10 of the paper's Sec. IV.A from closed-form responses (US units).

Each function takes ``{case: TimeSeries}`` from
:func:`chutedyn.linear.response.closed_form_response` and writes one PNG.
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.plotting import (
    CASE_COLOURS,
    POINT_LABEL,
    POINT_STYLE,
    coincide,
    finish,
    legend_outside,
    new_figure,
)
from chutedyn.linear.response import POINTS

#: Figure number -> caption, as printed in the paper.
CAPTIONS = {
    4: "Swing Angle, Closed-form Solution, from Eq. (33)",
    5: "Acceleration of Mass Center in N, from Eq. (12)",
    6: "Acceleration of Pivot Point in N, from Eq. (37)",
    7: "Acceleration in N of B*, Q, $P_C$, and $P_L$; Dot Product with $b_1$",
    8: "Acceleration in N of B*, Q, $P_C$, and $P_L$; Dot Product with $b_3$",
    9: "Magnitude of Acceleration in N of B*, Q, $P_C$, and $P_L$",
    10: "Trajectories in N of $P_L$, Q, and $P_C$",
}

ACC = "ft/s$^2$"


def _title(num: int) -> str:
    return f"Figure {num}. {CAPTIONS[num]}"


#: Line style of each point in Figs. 7-9: a wide pale Q under the others, B* dashed on top,
#: so that curves that coincide (B* and Q in cases a, d, e) both stay visible.
LINE_STYLE = {"Q": dict(lw=3.2, alpha=0.55, zorder=2),
              "PC": dict(lw=1.3, zorder=3),
              "PL": dict(lw=1.3, zorder=3),
              "Bstar": dict(lw=1.2, ls=(0, (4, 2)), zorder=4)}


def fig4(responses, path):
    """θ(t) of every case in one axes (Eq. 33)."""
    fig, (ax,) = new_figure(height_per_row=4.0)
    for case, r in responses.items():
        ax.plot(r.t, np.degrees(r["theta"]), color=CASE_COLOURS[case], label=f"case {case}")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("swing angle θ [deg]")
    ax.grid(alpha=0.3)
    legend_outside(fig, [ax], ncol=len(responses))
    return finish(fig, path, _title(4))


def _two_components(responses, point, num, path):
    fig, axes = new_figure(2, 1)
    for ax, comp in zip(axes, ("b1", "b3"), strict=True):
        for case, r in responses.items():
            ax.plot(r.t, r.value(f"a_{point}_{comp}", "us"), color=CASE_COLOURS[case],
                    label=f"case {case}")
        ax.set_ylabel(f"$^N a^{{{POINT_LABEL[point].strip('$')}}} \\cdot b_{comp[1]}$ [{ACC}]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    legend_outside(fig, axes[:1], ncol=len(responses))
    return finish(fig, path, _title(num))


def fig5(responses, path):
    """a_B*·b1 and a_B*·b3 of every case (Eq. 12)."""
    return _two_components(responses, "Bstar", 5, path)


def fig6(responses, path):
    """a_Q·b1 and a_Q·b3 of every case (Eq. 37)."""
    return _two_components(responses, "Q", 6, path)


def _points_per_case(responses, column, ylabel, num, path):
    fig, axes = new_figure(len(responses), 1, height_per_row=2.2)
    for ax, (case, r) in zip(axes, responses.items(), strict=True):
        values = {p: r.value(column.format(p), "us") for p in POINTS}
        for point in POINTS:
            colour, _ = POINT_STYLE[point]
            ax.plot(r.t, values[point], color=colour, label=POINT_LABEL[point],
                    **LINE_STYLE[point])
        names = list(POINTS)
        same = [f"{POINT_LABEL[p]} = {POINT_LABEL[q]}" for i, p in enumerate(names)
                for q in names[i + 1:] if coincide(values[p], values[q])]
        if same:
            # above the panel, off the data
            ax.set_title("curves coincide: " + ", ".join(same), loc="right", fontsize=8,
                         color="0.3", pad=2)
        ax.set_ylabel(f"case {case}\n{ylabel} [{ACC}]", fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    legend_outside(fig, axes[:1], ncol=len(POINTS),
                   title="B* dashed over Q (wide, pale) where they coincide", title_fontsize=8)
    return finish(fig, path, _title(num))


def fig7(responses, path):
    """a·b1 of B*, Q, P_C, P_L, one panel per case (Eqs. 7, 8, 12, 37)."""
    return _points_per_case(responses, "a_{}_b1", "$a \\cdot b_1$", 7, path)


def fig8(responses, path):
    """a·b3 of B*, Q, P_C, P_L, one panel per case (Eqs. 7, 8, 12, 37)."""
    return _points_per_case(responses, "a_{}_b3", "$a \\cdot b_3$", 8, path)


def fig9(responses, path):
    """|a| of B*, Q, P_C, P_L, one panel per case."""
    return _points_per_case(responses, "a_{}_mag", "$|a|$", 9, path)


def fig10(responses, path, marker_every_s: float = 2.0):
    """Trajectories in N of P_L, Q, P_C (altitude against eastward-positive n1); all cases
    on the same axes limits and scale."""
    n = len(responses)
    fig, axes = new_figure(1, n, width=3.0 * n, height_per_row=3.3, sharex=True, sharey=True)
    for ax, (case, r) in zip(axes, responses.items(), strict=True):
        step = max(1, int(round(marker_every_s / (r.t[1] - r.t[0]))))
        for point in ("PL", "Q", "PC"):
            colour, marker = POINT_STYLE[point]
            x, h = r.value(f"r_{point}_n1", "us"), -r.value(f"r_{point}_n3", "us")
            ax.plot(x, h, color=colour, lw=0.8)
            ax.plot(x[::step], h[::step], ls="none", marker=marker, ms=3.5, color=colour,
                    label=f"{POINT_LABEL[point]} (marker every {marker_every_s:g} s)")
        ax.set_title(f"case {case}", fontsize=10)
        ax.set_xlabel("$r \\cdot n_1$ [ft]")
        ax.set_aspect("equal", adjustable="box")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("altitude $-r \\cdot n_3$ [ft]")
    legend_outside(fig, axes[:1], ncol=3)
    return finish(fig, path, _title(10))


#: Figure number -> drawing function.
FIGURES = {4: fig4, 5: fig5, 6: fig6, 7: fig7, 8: fig8, 9: fig9, 10: fig10}
