"""Figures of the studies: they draw finished results, never compute physics."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from chutedyn.base.plotting import coincide, finish, legend_outside, new_figure
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.studies.clusters import BASE_AERO
from chutedyn.studies.pivot import CURVE_QUANTITIES, Conclusion, PivotStudy

#: Quantities drawn for each conclusion (descent rate where it changes and matters).
PANELS = {1: ("L_L", "period"), 2: ("L_L", "period", "descent_rate"),
          3: ("L_L", "period"), 4: ("L_L", "period", "descent_rate")}

#: Short file names of the conclusions' figures.
FILE_NAMES = {1: "pivot_1_normal_force_slope", 2: "pivot_2_axial_force_coefficient",
              3: "pivot_3_payload_mass", 4: "pivot_4_altitude"}


#: Vertical axes stop at this multiple of the Table 2 point's value.
CAP = 5.0


def _unit(kind, units):
    return unit_label(kind, units)


#: Dash patterns of the curves other than the scenario's, so that coinciding curves show.
DASHES = ((0, (6, 3)), (0, (2, 2)), (0, (8, 3, 2, 3)), (0, (1, 3)))


def plot_conclusion(c: Conclusion, path, units: str = DEFAULT_UNITS) -> Path:
    """L_L, period (and descent rate) along the conclusion's variable; Table 2 point marked."""
    panels = PANELS[c.number]
    fig, axes = new_figure(len(panels), 1, width=8.0, height_per_row=2.6)
    x = from_si(c.x, c.kind, units)
    bx = float(from_si(c.base_x, c.kind, units))
    for ax, name in zip(axes, panels, strict=True):
        kind = CURVE_QUANTITIES[name][0]
        ys = [from_si(cu.values[name], kind, units) for cu in c.curves]
        others = iter(DASHES)
        for cu, y in zip(c.curves, ys, strict=True):
            style = (dict(lw=3.0, color="black", alpha=0.6, zorder=2) if cu.base
                     else dict(lw=1.4, ls=next(others, "--"), zorder=3))
            ax.plot(x, y, label=f"{cu.label}: {cu.trend}", **style)
        by = float(from_si(c.base_values[name], kind, units))
        ax.plot([bx], [by], "r*", ms=12, label="Table 2 point", zorder=5)
        unit = _unit(kind, units)
        ax.set_ylabel(f"{name} [{unit}]")
        top = max(np.nanmax(y) for y in ys)
        if top > CAP * by:  # near static divergence L_L and the period grow without bound
            ax.set_ylim(0.0, CAP * by)
            ax.set_ylabel(f"{name} [{unit}]\naxis cut at {CAP:g}x Table 2 value", fontsize=9)
        if len(ys) > 1 and all(coincide(ys[0], y) for y in ys[1:]):
            ax.text(0.99, 0.95, f"all {len(ys)} curves coincide", transform=ax.transAxes,
                    ha="right", va="top", fontsize=8,
                    bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
        for e in c.edges:
            ex = float(from_si(e.value, c.kind, units))
            ax.axvline(ex, color="tab:red", lw=1.0, ls=":")
            ax.axvspan(min(x.min(), ex), ex, color="tab:red", alpha=0.08, label=e.label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(c.x_label(units))
    axes[0].set_title(f"holds for {c.holds_for}", fontsize=8)
    legend_outside(fig, axes, ncol=2)
    return finish(fig, path, textwrap.fill(f"Conclusion {c.number}: {c.statement}", 90))


def plot_pivot_study(study: PivotStudy, out_dir, units: str = DEFAULT_UNITS) -> list[Path]:
    """One PNG per conclusion in ``out_dir``."""
    out_dir = Path(out_dir)
    return [plot_conclusion(c, out_dir / f"{FILE_NAMES[c.number]}.png", units)
            for c in study.conclusions]


def _levels(values, n=10, symmetric=False):
    """Round contour levels (:class:`matplotlib.ticker.MaxNLocator`) over the 2nd-98th
    percentile of the finite values (symmetric: +/- the 80th percentile of their magnitude,
    so that a divergence does not wash out 0)."""
    from matplotlib.ticker import MaxNLocator

    v = np.asarray(values)[np.isfinite(values)]
    if v.size == 0:
        return None
    lo, hi = np.percentile(v, [2, 98])
    if symmetric:
        m = np.percentile(np.abs(v), 80)
        lo, hi = -m, m
    if hi <= lo:
        return None
    levels = MaxNLocator(nbins=n, symmetric=symmetric).tick_values(lo, hi)
    return levels[(levels >= lo - 1e-12 * abs(hi - lo)) | (levels == levels.min())]


#: Hatching and text of the places where a map's quantity is undefined.
UNDEFINED = {"static": ("xx", "statically divergent ($\\omega_n^2 \\leq 0$): no pendulum"),
             "no_oscillation": ("//", "no oscillation ($\\omega_d = 0$, $|\\zeta| \\geq 1$): "
                                      "period undefined")}


def _hatch(ax, x, y, mask, kind):
    """Hatch the cells of ``mask`` (``[ix, iy]``) and label them for the legend."""
    if not np.any(mask):
        return
    ax.contourf(x, y, mask.T.astype(float), levels=[0.5, 1.5], colors="none",
                hatches=[UNDEFINED[kind][0]])
    _legend_patch(ax, kind)


def _legend_patch(ax, kind):
    """An empty hatched patch carrying the legend entry of ``kind`` (:data:`UNDEFINED`)."""
    hatch, label = UNDEFINED[kind]
    ax.fill([], [], facecolor="white", edgecolor="0.3", hatch=hatch, label=label)


def _contour(ax, x, y, z, label, base, *, symmetric=False, cmap="viridis", overlay=None):
    levels = _levels(z, symmetric=symmetric)
    if levels is None:
        ax.text(0.5, 0.5, f"{label}: constant {np.nanmean(z):.4g}" if np.isfinite(z).any()
                else f"{label}: undefined", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlim(np.min(x), np.max(x))
        ax.set_ylim(np.min(y), np.max(y))
    else:
        cs = ax.contourf(x, y, z.T, levels=levels, cmap=cmap, extend="both")
        ax.figure.colorbar(cs, ax=ax, label=label, ticks=levels[::2])
        lines = ax.contour(x, y, z.T, levels=levels[::2], colors="k", linewidths=0.5)
        ax.clabel(lines, fontsize=6, fmt="%g")
        if overlay is not None:
            ax.contour(x, y, overlay.T, levels=levels[::2], colors="white", linewidths=0.9,
                       linestyles="--")
            ax.plot([], [], color="0.6", ls="--", lw=0.9,
                    label="coupled model (white dashed contours)")
    ax.plot(*base, "r*", ms=12, label="the scenario")


def plot_design_map(m, path, units: str = DEFAULT_UNITS) -> Path:
    """Four panels: L_L, period, damping ratio over x x y; b over C_N_alpha_dot x C_N_alpha.

    Coupled-model values, when present, are dashed white contours over the paper's. Where a
    quantity is undefined the panel is hatched and the legend says why.
    """
    fig, axes = new_figure(2, 2, width=12.0, height_per_row=4.4, sharex=False)
    x, y = m.x.display(units), m.y.display(units)
    base = (float(from_si(m.base[0], m.x.parameter.kind, units)),
            float(from_si(m.base[1], m.y.parameter.kind, units)))
    has_coupled = any(f.source == "coupled" for f in m.fields)
    static = ~np.isfinite(m.field("L_L").values)
    for ax, name, cmap, sym in zip(axes[:3], ("L_L", "period", "zeta"),
                                   ("viridis", "cividis", "RdBu"), (False, False, True),
                                   strict=True):
        f = m.field(name)
        overlay = m.field(name, "coupled").values if has_coupled and name != "L_L" else None
        label = f"{name} [{_unit(f.kind, units)}]"
        _contour(ax, x, y, from_si(f.values, f.kind, units), label, base, symmetric=sym,
                 cmap=cmap, overlay=None if overlay is None else from_si(overlay, f.kind, units))
        _hatch(ax, x, y, static, "static")
        _hatch(ax, x, y, ~np.isfinite(f.values) & ~static, "no_oscillation")
        ax.set_xlabel(m.x.label(units))
        ax.set_ylabel(m.y.label(units))
        ax.set_title(f"{name} (paper{' solid, coupled dashed' if overlay is not None else ''}"
                     f"; hold {m.hold} damping)", fontsize=9)
    ax = axes[3]
    _contour(ax, m.unsteady, m.slope, m.b, "b [1/s]", m.base_stability, symmetric=True,
             cmap="RdBu")
    ax.plot(m.boundary, m.slope, color="black", lw=2.2, label="b = 0 (paper, Eqs. 25, 31)")
    if m.b_coupled is not None and np.isfinite(m.b_coupled).any():
        ax.contour(m.unsteady, m.slope, m.b_coupled.T, levels=[0.0], colors="magenta",
                   linewidths=2.0, linestyles="--")
        ax.plot([], [], color="magenta", ls="--", label="b = 0 (coupled modes)")
    if m.slope.min() <= m.static_edge <= m.slope.max():
        ax.axhspan(m.slope.min(), m.static_edge, facecolor="white", edgecolor="0.3",
                   hatch=UNDEFINED["static"][0], lw=0.0)
        _legend_patch(ax, "static")
    ax.set_xlim(m.unsteady.min(), m.unsteady.max())
    ax.set_xlabel("C_N_alpha_dot [s/rad]")
    ax.set_ylabel("C_N_alpha [1/rad]")
    ax.set_title("stability: b > 0 right of the boundary (damped), b < 0 left (growing)",
                 fontsize=9)
    legend_outside(fig, axes, ncol=3)
    return finish(fig, path, "Design map (red star: the scenario)")


# --- the cluster study (chutedyn.studies.clusters) ---------------------------------------

#: Colour of each canopy count in the cluster figures.
CANOPY_COLOURS = {1: "black", 2: "tab:red", 3: "tab:blue", 4: "tab:green", 5: "tab:purple",
                  6: "tab:brown", 7: "tab:olive", 8: "tab:cyan"}

#: Where the cluster figures mark a run that diverged (the integration stopped) [deg].
DIVERGED = 60.0

#: File names of the cluster figures, in the order :func:`plot_cluster_study` writes them.
CLUSTER_FIGURES = ("clusters_curves", "clusters_swing", "clusters_unsteady",
                   "clusters_damping", "clusters_factors")


def _layout_style(case) -> dict:
    """Colour by canopy count; solid at clocking 0, dashed at the other symmetric clocking,
    dotted for a lumped canopy."""
    if case.lumped:
        ls = ":"
    elif case.canopies > 1 and abs(case.clocking) > 1e-12:
        ls = "--"
    else:
        ls = "-"
    return dict(color=CANOPY_COLOURS.get(case.canopies, "0.4"), ls=ls)


def _base_rows(study, **values):
    """Row indices at the study's base point for the factors not in ``values``; a factor
    given as ``None`` may take any value."""
    g = study.grid
    want = dict(aero=BASE_AERO, reach=1.0, unsteady=1.0, kick=float(g.base_kick),
                flyout=float(g.base_flyout))
    want.update(values)
    want = {k: v for k, v in want.items() if v is not None}
    flyout = want.pop("flyout", None)
    rows = study.select(**want)
    if flyout is None:
        return rows
    return [i for i in rows if not study.cases[i].is_cluster
            or abs(study.cases[i].flyout - flyout) < 1e-12]


def _layouts(study):
    """The layouts of the study (one base case each), in canopy order."""
    return study.grid.layouts()


def _deg(x):
    return np.degrees(np.asarray(x, dtype=float))


def plot_cluster_curves(study, path) -> Path:
    """The clusters' effective C_N(alpha) with their trims; two and three canopies at each
    flyout."""
    fig, axes = new_figure(1, 2, width=12.0, height_per_row=4.4, sharex=False, sharey=True)
    base = study.grid.base_flyout
    for cu in study.curves:
        c = cu.case
        if c.is_cluster and abs(c.flyout - base) > 1e-12:
            continue
        st = _layout_style(c)
        axes[0].plot(_deg(cu.alpha), cu.normal, lw=1.6, label=c.label, **st)
        at = np.interp(cu.trims, cu.alpha, cu.normal)
        axes[0].plot(_deg(cu.trims), at, "o", color=st["color"], ms=5)
    axes[0].set_title(f"{BASE_AERO} canopy, flyout {np.degrees(base):g} deg (dots: trims)",
                      fontsize=9)
    flyouts = sorted({cu.case.flyout for cu in study.curves if cu.case.is_cluster})
    shades = dict(zip(flyouts, np.linspace(0.35, 1.0, len(flyouts)), strict=True))
    for cu in study.curves:
        c = cu.case
        if c.is_cluster and c.canopies in (2, 3) and abs(c.clocking) < 1e-12:
            colour = matplotlib_colour(CANOPY_COLOURS[c.canopies], shades[c.flyout])
            axes[1].plot(_deg(cu.alpha), cu.normal, color=colour,
                         ls="-" if c.canopies == 2 else "--", lw=1.4,
                         label=f"{c.label}, flyout {np.degrees(c.flyout):g} deg")
    axes[1].set_title("two across (solid) and three (dashed) against the flyout", fontsize=9)
    for ax in axes:
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.axvline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("cluster angle of attack in the swing plane [deg]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("cluster C_N per canopy [-]")
    axes[0].legend(loc="upper left", fontsize=7)
    axes[1].legend(loc="upper left", fontsize=7)
    return finish(fig, path, "Effective normal-force curve of the cluster in its swing plane")


def matplotlib_colour(colour, shade: float):
    """``colour`` mixed with white: ``shade`` 1 is the colour, 0 white."""
    from matplotlib.colors import to_rgb

    rgb = np.array(to_rgb(colour))
    return tuple(1.0 - shade * (1.0 - rgb))


def plot_cluster_swing(study, path) -> Path:
    """Swing angle in the pendulum plane against time: each canopy count with zero total
    damping, and every layout quasi-steady."""
    counts = list(dict.fromkeys(c.canopies for c in _layouts(study)))
    groups = [[n] for n in counts if n != 1]
    if 1 in counts:  # one canopy beside the next count
        groups = [[1] + groups[0]] + groups[1:] if groups else [[1]]
    panels = [(f"{' and '.join(map(str, ns))} canop{'y' if ns == [1] else 'ies'}, zero total "
               "damping (lambda = 1)", 1.0, ns) for ns in groups]
    panels.append(("all, quasi-steady (lambda = 0)", 0.0, counts))
    ncols = 2
    nrows = -(-len(panels) // ncols)
    fig, axes = new_figure(nrows, ncols, width=12.0, height_per_row=3.0, sharex=True,
                           sharey=True)
    for ax, (title, lam, which) in zip(axes, panels, strict=False):
        for layout in _layouts(study):
            if layout.canopies not in which:
                continue
            for i in _base_rows(study, unsteady=lam):
                c, m = study.cases[i], study.measured[i]
                if c.label != layout.label:
                    continue
                h = study.histories.get(c.key())
                if h is None:
                    why = (f"stopped at {m.stopped_at:.0f} s" if np.isfinite(m.stopped_at)
                           else "no run")
                    ax.text(0.02, 0.95, f"{c.label}: diverged, {why}", transform=ax.transAxes,
                            va="top", fontsize=8, color=_layout_style(c)["color"])
                    continue
                ax.plot(h[0], _deg(h[1]), lw=1.1, label=c.label if lam else None,
                        **_layout_style(c))
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-ncols:]:
        ax.set_xlabel("t [s]")
    for ax in axes[::ncols]:
        ax.set_ylabel("theta [deg]")
    legend_outside(fig, axes, ncol=5)
    return finish(fig, path, f"Swing after a {np.degrees(study.grid.base_kick):.3g} deg/s "
                             f"kick, {BASE_AERO} canopies, flyout "
                             f"{np.degrees(study.grid.base_flyout):g} deg")


def plot_cluster_unsteady(study, path) -> Path:
    """Growth rate against the unsteady fraction (measured and predicted), and the
    amplitude at the end against it."""
    fig, axes = new_figure(1, 2, width=12.0, height_per_row=4.4, sharex=True)
    g = study.grid
    small = float(g.kicks[0])
    for layout in _layouts(study):
        st = _layout_style(layout)
        for ax, kick in ((axes[0], small), (axes[1], float(g.base_kick))):
            rows = [i for i in _base_rows(study, unsteady=None, kick=kick)
                    if study.cases[i].label == layout.label]
            rows.sort(key=lambda i: study.cases[i].unsteady)
            lam = np.array([study.cases[i].unsteady for i in rows])
            if ax is axes[0]:
                measured = [study.measured[i].growth_rate for i in rows]
                predicted = [study.predictions[i].growth_rate for i in rows]
                ax.plot(lam, predicted, lw=1.2, alpha=0.8, **st)
                ax.plot(lam, measured, "o", color=st["color"], mfc="none" if st["ls"] != "-"
                        else st["color"], ms=5, label=layout.label)
            else:
                late = _deg([study.measured[i].swing_late for i in rows])
                ax.plot(lam, late, marker="o", ms=4, lw=1.2, label=layout.label, **st)
                stopped = [j for j, i in enumerate(rows)
                           if np.isfinite(study.measured[i].stopped_at)]
                if stopped:
                    ax.plot(lam[stopped], np.full(len(stopped), DIVERGED), "x",
                            color=st["color"], ms=8)
    axes[0].axhline(0.0, color="0.4", lw=0.8)
    axes[0].set_ylabel("growth rate -b [1/s]")
    axes[0].set_title(f"kick {np.degrees(small):.3g} deg/s: fitted (markers), effective "
                      "parachute (lines)", fontsize=9)
    axes[1].set_yscale("log")
    axes[1].set_ylim(0.01, 90.0)
    axes[1].set_ylabel(f"largest swing in the last 20 s [deg]\n(x at {DIVERGED:g}: the run "
                       "diverged)")
    axes[1].set_title(f"kick {np.degrees(g.base_kick):.3g} deg/s", fontsize=9)
    for ax in axes:
        ax.set_xlabel("unsteady derivative, fraction lambda of the zero-total one [-]")
        ax.grid(alpha=0.3, which="both")
    legend_outside(fig, axes[1:], ncol=5)
    return finish(fig, path, "Growth of the swing against the canopies' unsteady derivative "
                             "(0 quasi-steady, 1 zero total damping)")


def plot_cluster_damping(study, path) -> Path:
    """The parts of each cluster's total damping, and predicted against fitted growth."""
    fig, axes = new_figure(1, 2, width=12.0, height_per_row=4.4, sharex=False)
    ax = axes[0]
    layouts = _layouts(study)
    rows = []
    for layout in layouts:
        found = [i for i in _base_rows(study, kick=float(study.grid.kicks[0]))
                 if study.cases[i].label == layout.label]
        rows.append(found[0] if found else None)
    x = np.arange(len(layouts))
    parts = (("unsteady", "canopies' unsteady term D C_N_alpha_dot", "tab:red"),
             ("induced", "induced C_N_alpha L_C / V", "tab:blue"),
             ("spread", "spread of the canopies in the swing plane", "tab:green"))
    for k, (name, label, colour) in enumerate(parts):
        v = [getattr(study.predictions[i], name) if i is not None else np.nan for i in rows]
        ax.bar(x + (k - 1) * 0.25, v, width=0.25, color=colour, label=label)
    total = [study.predictions[i].total if i is not None else np.nan for i in rows]
    ax.plot(x, total, "k_", ms=18, mew=2.5, label="total (C_N_alpha_dot)_tot of the cluster")
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xticks(x, [c.label for c in layouts], rotation=35, ha="right", fontsize=8)
    ax.set_ylabel("damping [s/rad]")
    ax.set_title("zero total damping for each canopy (lambda = 1): the cluster's own total",
                 fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    ax = axes[1]
    pm = np.array([[study.predictions[i].growth_rate, study.measured[i].growth_rate]
                   for i in range(len(study.cases))
                   if abs(study.cases[i].kick - study.grid.kicks[0]) < 1e-12])
    for i in range(len(study.cases)):
        if abs(study.cases[i].kick - study.grid.kicks[0]) > 1e-12:
            continue
        c = study.cases[i]
        ax.plot(study.predictions[i].growth_rate, study.measured[i].growth_rate, "o",
                ms=4, color=_layout_style(c)["color"],
                mfc="none" if c.lumped or c.canopies == 1 else _layout_style(c)["color"])
    ok = np.isfinite(pm).all(axis=1) if pm.size else np.array([], bool)
    if ok.any():
        lo, hi = np.min(pm[ok]), np.max(pm[ok])
        ax.plot([lo, hi], [lo, hi], color="0.4", lw=0.8, label="measured = predicted")
    for n, colour in CANOPY_COLOURS.items():
        if n in study.grid.canopies:
            ax.plot([], [], "o", color=colour, ms=4, label=f"{n} canopies")
    ax.set_xlabel("predicted growth rate [1/s] (effective parachute, coupled modes)")
    ax.set_ylabel("fitted growth rate [1/s] (multibody)")
    ax.set_title(f"every run at kick {np.degrees(study.grid.kicks[0]):.3g} deg/s "
                 "(open: lumped or single canopy)", fontsize=9)
    ax.grid(alpha=0.3)
    legend_outside(fig, axes, ncol=3)
    return finish(fig, path, "Where the damping of a cluster comes from")


def plot_cluster_factors(study, path) -> Path:
    """Amplitude at the end against the kick, the flyout, the contact range and the
    curve, at lambda = 1 and 0."""
    fig, axes = new_figure(2, 2, width=12.0, height_per_row=3.6, sharex=False, sharey=True)
    g = study.grid
    for layout in _layouts(study):
        st = _layout_style(layout)
        for ax, field_, scale, only_cluster in (
                (axes[0], "kick", np.degrees, False), (axes[1], "flyout", np.degrees, True),
                (axes[2], "reach", float, True)):
            if only_cluster and not layout.is_cluster:
                continue
            for lam, marker in ((1.0, "o"), (0.0, "s")):
                if field_ == "kick" and lam == 0.0:
                    continue
                rows = [i for i in _base_rows(study, unsteady=lam, **{field_: None})
                        if study.cases[i].label == layout.label]
                rows.sort(key=lambda i: getattr(study.cases[i], field_))
                xs = np.array([scale(getattr(study.cases[i], field_)) for i in rows])
                ys = _deg([study.measured[i].swing_late for i in rows])
                ax.plot(xs, ys, marker=marker, ms=4, lw=1.1, alpha=1.0 if lam else 0.5,
                        label=layout.label if lam else None, **st)
                gone = [np.isfinite(study.measured[i].stopped_at) for i in rows]
                if any(gone):
                    ax.plot(xs[gone], np.full(sum(gone), DIVERGED), "x", color=st["color"],
                            ms=7)
        rows = [i for i in _base_rows(study, aero=None)
                if study.cases[i].label == layout.label]
        # a run that stopped at DIVERGED; a case with no cluster equilibrium not at all
        rows = [i for i in rows if study.cases[i].aero in g.aero and (
            np.isfinite(study.measured[i].swing_late)
            or np.isfinite(study.measured[i].stopped_at))]
        xs = [g.aero.index(study.cases[i].aero) for i in rows]
        ys = _deg([study.measured[i].swing_late for i in rows])
        ys = np.where(np.isfinite(ys), ys, DIVERGED)
        axes[3].plot(np.array(xs) + 0.04 * layouts_index(study, layout), ys, "o", ms=5,
                     color=st["color"], mfc="none" if st["ls"] != "-" else st["color"])
    axes[0].set_xlabel("kick theta_dot_0 [deg/s] (lambda = 1)")
    axes[1].set_xlabel("flyout [deg] (circles lambda = 1, squares lambda = 0)")
    axes[2].set_xlabel("contact range / base [-] (circles lambda = 1, squares 0)")
    axes[3].set_xticks(range(len(g.aero)), g.aero)
    axes[3].set_xlabel("canopy curve (lambda = 1); layouts left to right in legend order")
    for ax in axes:
        ax.set_yscale("log")
        ax.set_ylim(0.01, 90.0)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel(f"largest swing, last 20 s [deg]\n(at {DIVERGED:g}: diverged)")
    axes[2].set_ylabel(f"largest swing, last 20 s [deg]\n(at {DIVERGED:g}: diverged)")
    legend_outside(fig, axes, ncol=5)
    return finish(fig, path, "Swing at the end against the disturbance, the flyout, the "
                             "contact range and the canopy curve")


def layouts_index(study, layout) -> int:
    """Position of ``layout`` among the study's layouts."""
    return [c.label for c in _layouts(study)].index(layout.label)


def plot_cluster_study(study, out_dir) -> list[Path]:
    """The five figures of the cluster study in ``out_dir`` (:data:`CLUSTER_FIGURES`)."""
    out_dir = Path(out_dir)
    plots = (plot_cluster_curves, plot_cluster_swing, plot_cluster_unsteady,
             plot_cluster_damping, plot_cluster_factors)
    return [plot(study, out_dir / f"{name}.png")
            for plot, name in zip(plots, CLUSTER_FIGURES, strict=True)]
def plot_apparent_mass_effect(effect, path, units: str = DEFAULT_UNITS) -> Path:
    """Period and damping rate of each scenario without and with the canopies' apparent
    mass (:class:`chutedyn.studies.apparent_mass.ApparentMassEffect`): the linearised dumbbell,
    the fit to a dumbbell run, and multibody runs where there are any."""
    fig, (ax_t, ax_b) = new_figure(2, 1, width=8.0, height_per_row=2.8)
    x = np.arange(len(effect.scenarios))
    rate = _unit("rate", units)
    styles = (  # column suffix, label, marker, filled, offset
        ("off", "linearised dumbbell, no apparent mass", "o", False, -0.15),
        ("on", "linearised dumbbell, with apparent mass", "o", True, -0.15),
        ("fit_on", "dumbbell run (fit), with apparent mass", "x", True, 0.0),
        ("multibody_off", "multibody run (fit), no apparent mass", "s", False, 0.15),
        ("multibody_on", "multibody run (fit), with apparent mass", "s", True, 0.15),
    )
    for ax, quantity, kind in ((ax_t, "period", "time"), (ax_b, "b", "rate")):
        for suffix, label, marker, filled, dx in styles:
            y = from_si(effect[f"{quantity}_{suffix}"], kind, units)
            if not np.any(np.isfinite(y)):
                continue
            colour = "tab:blue" if suffix.endswith("on") else "0.35"
            ax.plot(x + dx, y, ls="none", marker=marker, ms=7, color=colour,
                    mfc=colour if filled else "none", label=label)
        ax.grid(True, alpha=0.3)
    ax_b.axhline(0.0, color="0.4", lw=0.8, zorder=0)
    ax_t.set_ylabel(f"pendulum period [{_unit('time', units)}]")
    ax_b.set_ylabel(f"damping rate b [{rate}]\n(< 0: the swing grows)")
    ax_b.set_xticks(x, [f"case {s}" if len(s) == 1 else s for s in effect.scenarios])
    legend_outside(fig, ncol=2)
    return finish(fig, path, "Apparent mass of the canopies: pendulum period and damping")


def plot_normal_coefficient_sweep(sweep, path, units: str = DEFAULT_UNITS) -> Path:
    """Linearised period and damping rate against the normal apparent-mass coefficient
    (:class:`chutedyn.studies.apparent_mass.NormalCoefficientSweep`), each scenario's own
    coefficient marked."""
    from chutedyn.base.plotting import CASE_COLOURS

    fig, (ax_t, ax_b) = new_figure(1, 2, width=9.0, height_per_row=3.4, sharex=True)
    for i, name in enumerate(sweep.scenarios):
        colour = CASE_COLOURS.get(name, f"C{i}")
        label = f"case {name}" if len(name) == 1 else name
        for ax, values, kind in ((ax_t, sweep.period[i], "time"), (ax_b, sweep.b[i], "rate")):
            y = from_si(values, kind, units)
            ax.plot(sweep.k_n, y, color=colour, label=label)
            ax.plot(sweep.reference[i], np.interp(sweep.reference[i], sweep.k_n, y),
                    marker="o", color=colour)
    ax_b.axhline(0.0, color="0.4", lw=0.8, zorder=0)
    for ax in (ax_t, ax_b):
        ax.set_xlabel("normal coefficient $k_n$ [-]")
        ax.grid(True, alpha=0.3)
    ax_t.set_ylabel(f"pendulum period [{_unit('time', units)}]")
    ax_b.set_ylabel(f"damping rate b [{_unit('rate', units)}]  (< 0: grows)")
    held = np.unique(sweep.axial)
    axial = f"$k_a$ = {held[0]:.3g}" if held.size == 1 else "each case's own $k_a$"
    legend_outside(fig, ncol=6)
    return finish(fig, path, f"Linearised pendulum against $k_n$ ({axial}; dots: the "
                             "reference coefficients)")
