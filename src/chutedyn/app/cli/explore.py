"""``chutedyn explore``: the pendulum of one scenario in the browser
(:mod:`chutedyn.app.explorer`)."""

from __future__ import annotations

from chutedyn.app.cli.common import add_scenario_options, scenario_from_args


def register(sub):
    p = sub.add_parser(
        "explore", help="the scenario in the browser: analysis, plots, animation, runs",
        description="Start a local web page (Panel) with the scenario's inputs, its linear "
                    "analysis beside the coupled mode and Table 3, the closed-form response "
                    "with an animated sketch, multibody runs on demand and downloads. "
                    "Bound to 127.0.0.1 unless --host is given. Needs chutedyn[explore].")
    add_scenario_options(p, fmt=False)
    p.add_argument("--port", type=int, default=5006,
                   help="port to serve on (default: 5006; 0: a free one)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default: 127.0.0.1, this machine only; 0.0.0.0: "
                        "every interface, for a team)")
    p.add_argument("--no-browser", action="store_true", help="do not open the browser")
    p.add_argument("--allow-websocket-origin", action="append", metavar="HOST[:PORT]",
                   help="a further origin allowed to connect, as Panel's option of that name "
                        "(the public name behind a reverse proxy); repeatable")
    p.set_defaults(func=run)


def run(args):
    from chutedyn.base.extras import require

    require("explore", "chutedyn explore")
    if not (args.config or args.case):
        args.case = "b"
    scenario = scenario_from_args(args)
    from chutedyn.app.explorer import serve

    try:
        serve(scenario, args.case, units=args.units, port=args.port, host=args.host,
              show=not args.no_browser,
              allow_websocket_origin=args.allow_websocket_origin or ())
    except KeyboardInterrupt:
        raise KeyboardInterrupt("stopped") from None
    return 0
