"""``chutedyn simulate``: fly a scenario with the nonlinear dumbbell or the multibody model
(:func:`chutedyn.simulate`)."""

from __future__ import annotations

from chutedyn.app.cli.common import (
    add_scenario_options,
    dumps_json,
    format_quantity_table,
    given,
    positive_float,
    print_written,
    scenario_from_args,
    showing_defaults,
)
from chutedyn.base.errors import ChutedynError, spelled
from chutedyn.base.files import check_table_path, output_file
from chutedyn.model.aero_tables import DEFAULT_AERO
from chutedyn.model.choices import (
    CAPSULES,
    DEFAULT_CAPSULE,
    DEFAULT_DT_OUT,
    DEFAULT_UNTIL,
    DENSITY_MODELS,
    MODELS,
    SOLVER_DEFAULTS,
    STARTS,
)
from chutedyn.model.starts import SEC4B_START

#: The options' settings that the flags set, as a refusal names them (values in SI).
FLAGS = {"InitialCondition.altitude": "--altitude [m]", "InitialCondition.theta": "--theta0 [rad]",
         "InitialCondition.theta_dot": "--theta-dot0 [rad/s]",
         "ModelOptions.wind": "--wind-n1/--wind-n2 [m/s]", "ModelOptions.aero": "--aero",
         "ModelOptions.density": "--density"}

#: Defaults of the start when CONFIG is given: Sec. IV.B's values, the API's
#: (:data:`chutedyn.model.starts.SEC4B_START`); the velocity is the trim's.
START_DEFAULTS = {"altitude": SEC4B_START["altitude"], "theta0": SEC4B_START["theta"],
                  "theta_dot0": SEC4B_START["theta_dot"]}


def _tolerance(name: str):
    """The help's default of tolerance ``name``: each model's (:data:`SOLVER_DEFAULTS`)."""
    def show() -> str:
        by_value = {}
        for model, defaults in SOLVER_DEFAULTS.items():
            by_value.setdefault(defaults[name], []).append(model)
        return "the model's: " + ", ".join(
            f"{v:g}".replace("e-0", "e-") + f" {' and '.join(models)}"
            for v, models in by_value.items())

    return show


def _dt_out() -> str:
    return f"{DEFAULT_DT_OUT:g}"


def register(sub):
    p = sub.add_parser(
        "simulate", help="time history of a descent (dumbbell, reduced or multibody model)",
        description="Simulate a descent. With --case the start is the paper's Sec. IV.B "
                    f"(B* at {SEC4B_START['altitude']}, theta_0 = {SEC4B_START['theta']}, "
                    f"theta_dot_0 = {SEC4B_START['theta_dot']}, v_B*(0) as "
                    "printed); with CONFIG the same altitude and swing and the trim velocity, "
                    "unless --altitude/--theta0/--theta-dot0 say otherwise.",
        formatter_class=showing_defaults(rtol=_tolerance("rtol"), atol=_tolerance("atol"),
                                         dt_out=_dt_out))
    add_scenario_options(p)
    p.add_argument("--model", choices=MODELS, required=True,
                   help="dumbbell: the nonlinear dumbbell; reduced: the paper's reduced dumbbell "
                        "(Eq. 29); multibody: the multibody model (required)")
    p.add_argument("--capsule", choices=CAPSULES, default=DEFAULT_CAPSULE,
                   help="multibody capsule: 3-DOF particle or 6-DOF rigid body (default: "
                        f"{DEFAULT_CAPSULE})")
    p.add_argument("--until", default=DEFAULT_UNTIL, metavar="ground|SECONDS",
                   help="stop where the capsule reaches the ground, or after SECONDS [s] "
                        f"(default: {DEFAULT_UNTIL})")
    p.add_argument("--out", required=True, metavar="FILE",
                   help="time history to write: FILE.csv or FILE.parquet, columns in "
                        "--units with the unit in each name (required)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="also write a figure of the run (default: none)")
    p.add_argument("--aero", default=DEFAULT_AERO, metavar="MODEL",
                   help="canopy C_N, C_A model: linear, cubic, stable, unstable, or a CSV "
                        f"table (default: {DEFAULT_AERO}, bounded; linear for the paper's "
                        "Eq. 19)")
    p.add_argument("--apparent-mass", action="store_true",
                   help="give each canopy the apparent mass of CONFIG's [apparent_mass] "
                        "section (the presets carry reference values; dumbbell and multibody "
                        "models, docs/apparent-mass.md) (default: off, the paper's model)")
    p.add_argument("--density", choices=DENSITY_MODELS,
                   help="constant rho = 2 q_inf / V_inf^2 (as in Sec. IV.B) or the US Standard "
                        "Atmosphere 1976 (default: CONFIG's environment.density, else constant)")
    p.add_argument("--altitude",
                   help=f"B* altitude at t = 0, a length with its unit, e.g. '4500 ft' "
                        f"(default {START_DEFAULTS['altitude']})")
    p.add_argument("--theta0",
                   help="swing angle at t = 0, with its unit, e.g. '5 deg' "
                        f"(default {START_DEFAULTS['theta0']})")
    p.add_argument("--theta-dot0", help="swing rate at t = 0, with its unit, e.g. '1 deg/s' "
                        f"(default {START_DEFAULTS['theta_dot0']})")
    p.add_argument("--wind-n1", metavar="SPEED",
                   help="constant wind along n1 (the paper's west), e.g. '10 ft/s'; with "
                        "--wind-n2 it replaces CONFIG's [environment] wind (default: that "
                        "wind, else calm)")
    p.add_argument("--wind-n2", metavar="SPEED",
                   help="constant wind along n2 (north), e.g. '5 ft/s' (default: as --wind-n1)")
    p.add_argument("--rtol", type=positive_float,
                   help="relative tolerance of the integrator [-]")
    p.add_argument("--atol", type=positive_float,
                   help="absolute tolerance of the integrator [SI units of the state]")
    p.add_argument("--dt-out", type=positive_float, help="output spacing [s]")
    p.add_argument("--from", dest="start", choices=STARTS, default=STARTS[0],
                   help="the multibody model's start: the open cluster's trim, or its "
                        "configuration at line stretch, risers taut and unloaded; a "
                        "[deployment] section's stages start at t = 0; 'stage': the steady "
                        "descent reefed at the stage before the section's first_stage, "
                        "at that stage's start (docs/deployment.md; "
                        f"default: {STARTS[0]})")
    p.add_argument("--speed0", metavar="SPEED",
                   help="descent speed of B* through the air at t = 0, with its unit, e.g. "
                        "'150 ft/s' (default: the trim's)")
    p.set_defaults(func=run)


def _until(text: str):
    if text == "ground":
        return "ground"
    from chutedyn.base.limits import check_duration

    try:
        value = float(text)
    except ValueError:
        raise ChutedynError(f"--until {text!r}: use 'ground' or a number of seconds") from None
    return check_duration("--until", value)


def _wind(args):
    """The constant wind ``(w1, w2, 0)`` of ``--wind-n1/--wind-n2`` (a pint quantity), or None."""
    if args.wind_n1 is None and args.wind_n2 is None:
        return None
    from chutedyn.base.units import parse_quantity, ureg

    w = []
    for flag, text in (("--wind-n1", args.wind_n1), ("--wind-n2", args.wind_n2)):
        try:
            w.append(parse_quantity(text, "velocity") if text is not None else 0.0)
        except ValueError as exc:
            raise ChutedynError(f"{flag} {text!r}: {exc}") from None
    return ureg.Quantity((w[0], w[1], 0.0), "m/s")


def _start(args):
    from chutedyn.base.units import parse_quantity
    from chutedyn.model.options import InitialCondition

    given = {"altitude": args.altitude, "theta0": args.theta0, "theta_dot0": args.theta_dot0}
    kinds = {"altitude": "length", "theta0": "angle", "theta_dot0": "angular_rate"}
    values = {}
    for key, raw in given.items():
        text = raw if raw is not None else START_DEFAULTS[key]
        try:
            values[key] = parse_quantity(text, kinds[key])
        except ValueError as exc:
            raise ChutedynError(f"--{key.replace('_', '-')} {text!r}: {exc}") from None
    velocity = None
    if args.speed0 is not None:
        try:
            velocity = (0.0, parse_quantity(args.speed0, "velocity"))
        except ValueError as exc:
            raise ChutedynError(f"--speed0 {args.speed0!r}: {exc}") from None
    elif args.case and all(v is None for v in given.values()):
        return InitialCondition.sec4b(args.case)
    elif args.case:
        velocity = InitialCondition.sec4b(args.case).velocity
    return InitialCondition.si(values["altitude"], values["theta0"], values["theta_dot0"], velocity)


#: A deployment figure's left column spans this many times the time from line stretch to
#: the end of the last fill (its settling after the last stage: a drawing choice).
DEPLOYMENT_WINDOW = 3.0


def _plot(result, path, units: str, title: str) -> None:
    """The run's figure: a deployment's (drag areas, riser tensions and swing, the stages
    marked; the first :data:`DEPLOYMENT_WINDOW` times the last fill's end beside the whole
    run) for a run with a [deployment] section, else the run's (swing, speeds,
    tensions)."""
    import numpy as np

    from chutedyn.simulation.plots import plot_deployment, plot_run, stage_starts

    if result.loads is None:
        plot_run(result.series, path, units, title=title)
    else:
        loads = result.loads
        filled = loads.start + np.nan_to_num(loads.fill_time)
        end = float(np.max(filled[np.isfinite(filled)], initial=0.0))
        plot_deployment(result.series, path, units, title=f"{title}: deployment",
                        stage_starts=stage_starts(loads.start),
                        window=DEPLOYMENT_WINDOW * end if end > 0 else None)


def run(args):
    scenario = scenario_from_args(args)
    until = _until(args.until)
    out = args.out
    check_table_path(out)
    output_file(out, "--out", create=False)
    if args.plot:
        output_file(args.plot, "--plot", create=False)
    from chutedyn.model.options import ModelOptions, SolverOptions
    from chutedyn.simulation.simulate import simulate

    with spelled(**FLAGS):
        start = _start(args)
        result = simulate(scenario, args.model, initial=start, until=until, start=args.start,
                          options=ModelOptions(capsule=args.capsule, aero=args.aero,
                                               density=args.density, wind=_wind(args),
                                               apparent_mass=args.apparent_mass),
                          solver=SolverOptions(**given(args, rtol="rtol", atol="atol",
                                                       dt_out="dt_out")))
    series = result.series
    summary = result.landing.to_dict(args.units) if result.landing else {}
    series.write(out, units=args.units)
    if args.plot:
        _plot(result, args.plot, args.units, f"{scenario.name} ({args.model})")
    if args.format == "json":
        written = [str(out)] + ([str(args.plot)] if args.plot else [])
        d = result.to_dict(args.units)
        print(dumps_json({"out": str(out), "aero": d["meta"]["aero"],
                          "landing": d["landing"] or {}, "written": written,
                          **({"loads": d["loads"]} if "loads" in d else {})}))
    else:
        print(f"scenario: {scenario.name or '-'}  model: {args.model}  "
              f"aero: {series.meta['aero']}  rows: {len(series)}")
        if summary:
            print("landing:")
            print(format_quantity_table([(k, v["value"], v["unit"], "") for k, v in
                                         summary.items()]))
        if result.loads is not None:
            print("riser loads per canopy and stage:")
            print(result.loads.to_pandas(args.units).to_string())
            print("x1: the peak over the stage's drag at its start; pflanz_x1: Pflanz's "
                  "closed form at the stage's mass_ratio (docs/deployment.md)")
        print_written([out] + ([args.plot] if args.plot else []))
    return 0

