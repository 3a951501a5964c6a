"""``chutedyn config``: print a preset as a TOML file to start from, or check a file."""

from __future__ import annotations

from chutedyn.app.cli.common import add_scenario_options, scenario_from_args


def register(sub):
    p = sub.add_parser("config", help="print a scenario (a preset or a checked file) as TOML",
                       description="Print a scenario as TOML in the chosen units. With CONFIG "
                                   "the file is validated and printed back normalised.")
    add_scenario_options(p, fmt=False)
    p.set_defaults(func=run)


def run(args):
    from chutedyn.model.config import scenario_to_toml

    print(scenario_to_toml(scenario_from_args(args), units=args.units))
    return 0
