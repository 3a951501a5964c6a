"""``chutedyn modes``: coupled modes of the nonlinear dumbbell beside the paper's Eq. 29."""

from __future__ import annotations

from chutedyn.app.cli.common import (
    add_scenario_options,
    dumps_json,
    format_quantity_table,
    scenario_from_args,
)
from chutedyn.app.cli.damping import print_comparison


def register(sub):
    p = sub.add_parser("modes", help="coupled modes of the dumbbell vs the paper's Eqs. 31-34",
                       description="Linearise the nonlinear planar dumbbell about its gliding "
                                   "trim; print every eigenvalue and the pendulum mode's b and "
                                   "omega_d beside the single-equation values of Eqs. 31, 32, "
                                   "34. Needs the scenario's [flight] section.")
    add_scenario_options(p)
    p.set_defaults(func=run)


def run(args):
    from chutedyn.stability.modes import modal_analysis

    scenario = scenario_from_args(args)
    result = modal_analysis(scenario).to_dict(args.units)
    if args.format == "json":
        print(dumps_json(result))
        return 0
    rows = []
    for key, note in (("b", "damping rate (paper: Eq. 31)"),
                      ("omega_d", "damped frequency (paper: Eq. 34)"),
                      ("omega_n", "|lambda| (paper: Eq. 32)"),
                      ("period", "2 pi / omega_d"), ("zeta", "b / omega_n"),
                      ("L_L", "capsule to pivot point (paper: Eq. 41)")):
        c, p = result["coupled"][key], result["paper"][key]
        rows.append((f"{key} coupled", c["value"], c["unit"], note))
        rows.append((f"{key} paper", p["value"], p["unit"], ""))
    print(f"scenario: {scenario.name or '-'}   pendulum mode")
    print(format_quantity_table(rows))
    print("\neigenvalues (lambda = real + i imag) [1/s]:")
    print(format_quantity_table([(m["mode"], m["real"], "", f"{m['imag']:+.6g} i")
                                 for m in result["eigenvalues"]]))
    print_comparison(scenario, "coupled")
    return 0
