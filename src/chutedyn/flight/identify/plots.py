"""Figures of a reconstruction: swing angle and fit, acceleration along the line, plane.

Plots draw the fields of a finished :class:`~chutedyn.flight.identify.IdentifyResult`; they
compute no physics (unit conversion only).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from chutedyn.base.files import output_folder
from chutedyn.base.plotting import finish, legend_outside, new_figure
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.flight.identify.result import IdentifyResult
from chutedyn.flight.identify.smoothing import segments


def _u(kind, units):
    return unit_label(kind, units)


def plot_swing(result: IdentifyResult, path) -> Path:
    """Measured swing angle and the fitted damped sinusoid; swing across the plane."""
    fig, (ax, ax2) = new_figure(2, 1)
    ax.plot(result.t, np.degrees(result.theta), ".", ms=2, color="0.4", label="measured θ")
    for k, run in enumerate(segments(result.t)):  # no line across a data gap
        ax.plot(result.t[run], np.degrees(result.theta_fit[run]), color="tab:red",
                label=None if k else
                f"fit (Eq. 33): T = {result.fit.period:.4g} s, b = {result.fit.b:.3g} 1/s")
    ax.set_ylabel("θ in the pendulum plane [deg]")
    ax2.plot(result.t, np.degrees(result.phi), ".", ms=2, color="tab:blue")
    ax2.set_ylabel("φ across the plane [deg]")
    ax2.set_xlabel("time t [s]")
    for a in (ax, ax2):
        a.grid(alpha=0.3)
    legend_outside(fig, [ax], ncol=2)
    name = Path(result.source).name
    return finish(fig, path, f"Swing angle of the capsule-cluster line ({name})")


def plot_pivot(result: IdentifyResult, path, units: str = DEFAULT_UNITS) -> Path:
    """RMS acceleration about the mean against position along the line, with L_L marked."""
    lu, au = _u("length", units), _u("acceleration", units)
    fig, (ax,) = new_figure(height_per_row=4.2)
    # the two curves run together away from the minimum: the first wide and pale beneath
    for search, colour, what, width in ((result.pivot, "tab:red", "across the line", 4.0),
                                        (result.pivot_total, "tab:blue", "total", 1.3)):
        s = from_si(search.s, "length", units)
        ax.plot(s, from_si(search.rms, "acceleration", units), color=colour, lw=width,
                alpha=0.5 if width > 2 else 1.0,
                label=f"{what}, noise removed{' (wide, beneath)' if width > 2 else ''}")
        ax.plot(s, from_si(search.rms_raw, "acceleration", units), ":", color=colour,
                label=f"{what}, as measured")
    p = result.pivot
    L_L, sig = (float(from_si(v, "length", units)) for v in (p.L_L, p.L_L_sigma))
    ax.axvspan(L_L - 2 * sig, L_L + 2 * sig, color="tab:red", alpha=0.15, label="$L_L$ ± 2σ")
    ax.axvline(L_L, color="tab:red", lw=1, label=f"measured $L_L$ = {L_L:.4g} ± {sig:.2g} {lu}")
    if result.model is not None:
        eq41 = float(from_si(result.model.L_L_eq41, "length", units))
        ax.axvline(eq41, color="k", ls="--", lw=1, label=f"Eq. 41: {eq41:.4g} {lu}")
    for pos, name in ((0.0, "capsule $P_L$"), (p.L, "cluster $P_C$")):
        ax.axvline(float(from_si(pos, "length", units)), color="0.5", lw=0.8)
        ax.annotate(name, (float(from_si(pos, "length", units)), 0), textcoords="offset points",
                    xytext=(3, 3), fontsize=8, color="0.3")
    ax.set_xlabel(f"position along the line from the capsule [{lu}]")
    ax.set_ylabel(f"RMS acceleration about the mean [{au}]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    legend_outside(fig, [ax], ncol=3)
    return finish(fig, path,
                  "Acceleration along the capsule-cluster line (pivot point, Sec. III.G)")


def plot_plane(result: IdentifyResult, path) -> Path:
    """Swing in the pendulum plane against swing across it (a line for planar motion)."""
    fig, (ax,) = new_figure(height_per_row=5.0, width=6.0)
    ax.plot(np.degrees(result.theta), np.degrees(result.phi), ".", ms=2, color="0.4")
    ax.set_xlabel(f"θ in the plane, azimuth {np.degrees(result.azimuth):.1f} deg from north "
                  "[deg]")
    ax.set_ylabel("φ across the plane [deg]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.set_title(f"{100 * result.in_plane_fraction:.1f} % of the horizontal swing in the plane",
                 fontsize=9)
    return finish(fig, path, "Pendulum plane")


def write_plots(result: IdentifyResult, out_dir, units: str = DEFAULT_UNITS) -> list[Path]:
    """Write ``swing.png``, ``pivot.png`` and ``plane.png`` into ``out_dir``."""
    out = output_folder(out_dir)
    return [plot_swing(result, out / "swing.png"),
            plot_pivot(result, out / "pivot.png", units),
            plot_plane(result, out / "plane.png")]
