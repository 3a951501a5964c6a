"""``chutedyn analyze``: the linear analysis of one scenario (paper Sec. III)."""

from __future__ import annotations

from chutedyn.app.cli.common import (
    add_scenario_options,
    dumps_json,
    format_quantity_table,
    scenario_from_args,
)
from chutedyn.app.cli.damping import print_comparison


def register(sub):
    p = sub.add_parser("analyze", help="derived quantities, pivot point, frequencies, regime",
                       description="Linear analysis of the dumbbell: Eqs. 3-4, 17, 31-34, 41.")
    add_scenario_options(p)
    p.set_defaults(func=run)


def run(args):
    from chutedyn.linear.analysis import QUANTITIES, analyze

    scenario = scenario_from_args(args)
    result = analyze(scenario).to_dict(args.units)
    if args.format == "json":
        print(dumps_json(result))
        return 0
    rows = [(name, q["value"], q["unit"], QUANTITIES[name][1]) for name, q in result.items()
            if name != "regime"]
    print(f"scenario: {scenario.name or '-'}")
    print(format_quantity_table(rows))
    print(f"regime: {result['regime']}")
    print_comparison(scenario, "paper")
    return 0
