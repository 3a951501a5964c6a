"""Study (validation 7): two vs three canopies with the unstable C_N(alpha) curve.

The flight tests (paper Sec. I) saw pendulum motion under two main parachutes and not
under three. This study flies preset a's capsule under two and under three canopies
of the shipped ``unstable`` table (trim 20 deg, slope 0.5 /rad; Fig. 1's solid curve),
each canopy with the preset's per-canopy area, dry weight and entrapped-air mass, the
same flyout for both clusters, constant density, the Sec. IV.B kick
``theta_dot_0 = 0.02 rad/s`` from each cluster's own trim, and reports the largest
swing angle (capsule-centroid line from vertical) in the first 20 s and in 80-100 s.

Two damping conventions for the unsteady term (Eq. 25):

- ``"zero-total"``: ``(C_N_alpha_dot)_tot = 0`` as in the paper's cases a-c, i.e.
  ``C_N_alpha_dot = -C_N_alpha L_C / V_inf`` cancels the damping induced by ``theta_dot``;
- ``"quasi-steady"``: ``C_N_alpha_dot = 0``, only the induced damping.

Run ``python -m chutedyn.multibody.study docs/multibody_study.png`` to print the table
and write the figure used in docs/multibody.md.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from ..core import aerodynamics, pivot
from ..options import InitialCondition, ModelOptions
from ..presets import preset
from ..simulation import simulate

#: The unstable table's trim angle [rad] and slope there [1/rad] (data/unstable.csv).
TABLE_TRIM, TABLE_SLOPE = math.radians(20.0), 0.5


def cluster_scenario(n: int, flyout: float, damping: str):
    """Preset a with ``n`` canopies (per-canopy values kept), ``flyout`` [rad], the table's
    trim and slope in [aero], and the unsteady term of convention ``damping``."""
    base = preset("a")
    s = base.system
    sysp = s.replace(parachute_count=n, parachute_mass=s.parachute_mass * n / 2,
                     parachute_dry_weight=s.parachute_dry_weight * n / 2)
    w_tot = sysp.capsule_weight + sysp.parachute_dry_weight
    c_a = base.aero.axial_force_coefficient
    if damping == "zero-total":
        total = 0.0
    elif damping == "quasi-steady":
        l_l = pivot.pivot_distance(sysp.parachute_mass, sysp.gravity, sysp.parachute_dry_weight,
                                   w_tot, c_a, TABLE_SLOPE, sysp.riser_length)
        total = aerodynamics.total_damping(0.0, TABLE_SLOPE, sysp.riser_length - l_l,
                                           base.flight.airspeed)
    else:
        raise ValueError(f"damping convention {damping!r}")
    aero = base.aero.replace(trim_angle=TABLE_TRIM, normal_force_slope=TABLE_SLOPE,
                             damping_total=total)
    return base.replace(system=sysp, aero=aero,
                        cluster=base.cluster.replace(flyout_angle=flyout),
                        name=f"{n} canopies, psi={math.degrees(flyout):g} deg, {damping}")


def run_case(n: int, flyout: float, damping: str, t_end: float = 100.0):
    """One run; returns ``(series, row)`` with the row's swing maxima in degrees."""
    res = simulate(cluster_scenario(n, flyout, damping), "multibody",
                   initial=InitialCondition(altitude=1371.6, theta_dot=0.02), until=t_end,
                   options=ModelOptions(aero="unstable"))
    s = res.series
    swing = np.degrees(s["swing"])
    row = {"canopies": n, "flyout_deg": math.degrees(flyout), "damping": damping,
           "trim_glide_deg": res.meta["trim_glide_deg"],
           "swing_0_20_deg": float(swing[s.t <= 20].max()),
           "swing_80_100_deg": float(swing[s.t >= t_end - 20].max())}
    return s, row


def study(flyouts_deg=(5.0, 10.0, 15.0), dampings=("zero-total", "quasi-steady")):
    """All rows of the study (list of dicts) and the series of the 10 deg runs."""
    rows, series = [], {}
    for damping in dampings:
        for psi in flyouts_deg:
            for n in (2, 3):
                s, row = run_case(n, math.radians(psi), damping)
                rows.append(row)
                if psi == 10.0:
                    series[(n, damping)] = s
    return rows, series


def main(argv=None):
    """Run the two- vs three-canopy study; print its table and write its figure."""
    argv = sys.argv[1:] if argv is None else argv
    rows, series = study()
    print("| canopies | flyout [deg] | unsteady term | trim glide [deg] | max swing 0-20 s [deg] "
          "| max swing 80-100 s [deg] |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['canopies']} | {r['flyout_deg']:g} | {r['damping']} | "
              f"{r['trim_glide_deg']:.2f} | {r['swing_0_20_deg']:.2f} | "
              f"{r['swing_80_100_deg']:.2f} |")
    if argv:
        from .plot import plot_cluster_study

        plot_cluster_study(series, argv[0])


if __name__ == "__main__":
    main()
