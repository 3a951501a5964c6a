"""``chutedyn limitcycle``: the limit cycles of the nonlinear dumbbell and its bifurcation
diagram."""

from __future__ import annotations

from chutedyn.app.cli.common import (
    add_quiet_option,
    add_scenario_options,
    choice_list,
    dumps_json,
    print_written,
    progress_printer,
    scenario_from_args,
)
from chutedyn.base.errors import ChutedynError
from chutedyn.model.aero_tables import DEFAULT_AERO, DEFAULT_UNSTEADY_FORM, UNSTEADY_FORMS

#: The diagram's parameters, in the order of the panels.
DIAGRAM_PARAMETERS = ("damping_total", "normal_force_slope", "riser_length", "unstable_depth")


def register(sub):
    p = sub.add_parser(
        "limitcycle", help="the steady swing: limit cycles, their stability and a "
                           "bifurcation diagram",
        description="Find the periodic orbits of the nonlinear dumbbell (shooting with "
                    "Floquet multipliers, continuation in amplitude, long simulations as a "
                    "check) at constant density: each cycle's swing amplitude, the canopy's "
                    "angle of attack, period, stability and descent rate, the trim's basin, "
                    "the harmonic-balance estimate and its error; then the bifurcation "
                    "diagram, amplitude against (C_N_alpha_dot)_tot, C_N_alpha, the riser "
                    "length and the depth of C_N's unstable region, with simulation points. "
                    "See docs/limitcycles.md.")
    add_scenario_options(p)
    p.add_argument("--aero", default=DEFAULT_AERO, metavar="MODEL",
                   help="canopy coefficient model: cubic (calibrated from [aero], bounded), "
                        "stable or unstable (the shipped tables), a CSV table file, or linear "
                        f"(default: {DEFAULT_AERO})")
    p.add_argument("--unsteady-form", choices=UNSTEADY_FORMS, default=DEFAULT_UNSTEADY_FORM,
                   help="form of the canopy's unsteady term: lag (the curve at the lagged "
                        "angle of attack) or additive (C_N_alpha_dot alpha_dot added to the "
                        f"curve; default: {DEFAULT_UNSTEADY_FORM}; docs/dumbbell.md)")
    p.add_argument("--apparent-mass", action="store_true",
                   help="include the canopies' apparent mass (the scenario's [apparent_mass] "
                        "section)")
    p.add_argument("--starts", metavar="DEG[,DEG]",
                   help="swing angles in deg from which long simulations look for stable "
                        "cycles (default: chutedyn.stability.limitcycle.search.STARTS, 3,10,25,45)")
    p.add_argument("--no-follow", action="store_true",
                   help="keep to the family born at the trim and the cycles the long "
                        "simulations settle on: do not follow each settled cycle's own "
                        "family (its unstable partner and folds away from the trim); most "
                        "of the time of a run without the diagram")
    p.add_argument("--diagram", default="limitcycles.png", metavar="FILE",
                   help="write the bifurcation diagram to this PNG (default: "
                        "limitcycles.png)")
    p.add_argument("--no-diagram", action="store_true",
                   help="only the cycles at the scenario: skip the bifurcation diagram (its "
                        "continuations in each of --parameters and their simulation points)")
    p.add_argument("--parameters", default=",".join(DIAGRAM_PARAMETERS), metavar="P[,P]",
                   help="panels of the diagram, comma-separated (default: "
                        f"{','.join(DIAGRAM_PARAMETERS)})")
    p.add_argument("--no-simulations", action="store_true",
                   help="leave the simulation points out of the diagram")
    p.add_argument("--multibody", metavar="FILE",
                   help="start the multibody model on each stable cycle (one lumped canopy, "
                        "and the scenario's cluster), print how its swing compares and write "
                        "the time histories to this PNG (needs [riser] and [cluster])")
    p.add_argument("--out", metavar="TABLE",
                   help="also write the cycles as a table: .csv or .parquet, units in the "
                        "column names")
    add_quiet_option(p)
    p.set_defaults(func=run)


def _starts(text: str) -> tuple[float, ...]:
    import math

    out = []
    for t in (t.strip() for t in text.split(",") if t.strip()):
        try:
            a = float(t)
        except ValueError:
            raise ChutedynError(f"--starts: {t!r} is not a number (angles in deg, "
                                "comma-separated)") from None
        if not (math.isfinite(a) and 0.0 < a < 90.0):
            raise ChutedynError(f"--starts: {t} is not allowed: angles in (0, 90) deg")
        out.append(a)
    if not out:
        raise ChutedynError("--starts: give at least one angle")
    return tuple(out)


def run(args):
    import math
    from pathlib import Path

    from chutedyn.base.files import check_table_path, output_folder
    from chutedyn.base.results import write_table
    from chutedyn.model.options import ModelOptions

    ModelOptions(aero=args.aero)  # the model's name, checked like every other command's
    parameters = choice_list("--parameters", args.parameters, DIAGRAM_PARAMETERS)
    starts = None if args.starts is None else _starts(args.starts)
    if args.out:
        check_table_path(args.out)
    if not args.no_diagram:
        if Path(args.diagram).suffix.lower() != ".png":
            raise ChutedynError(f"--diagram {args.diagram}: the diagram is a .png file")
        output_folder(Path(args.diagram).parent or ".", "--diagram", create=False)
    if args.out:
        output_folder(Path(args.out).parent or ".", "--out", create=False)
    if args.multibody:
        if Path(args.multibody).suffix.lower() != ".png":
            raise ChutedynError(f"--multibody {args.multibody}: the figure is a .png file")
        output_folder(Path(args.multibody).parent or ".", "--multibody", create=False)
    scenario = scenario_from_args(args)
    say = progress_printer(args)

    from chutedyn.stability.limitcycle import limit_cycles
    from chutedyn.stability.limitcycle.diagram import bifurcations
    from chutedyn.stability.limitcycle.search import STARTS

    result = limit_cycles(scenario, args.aero, apparent_mass=args.apparent_mass,
                          starts=starts or STARTS, follow=not args.no_follow,
                          progress=say, unsteady_form=args.unsteady_form)
    paths = []
    if args.out:
        paths.append(write_table(args.out, result.to_pandas(args.units),
                                 {"limitcycles": result.to_dict(args.units)}))
    if not args.no_diagram:
        from chutedyn.stability.limitcycle.plots import plot_diagrams

        diagrams = bifurcations(scenario, args.aero, parameters, result,
                                apparent_mass=args.apparent_mass,
                                simulate=not args.no_simulations, progress=say)
        paths.append(plot_diagrams(diagrams, result, args.diagram, args.units,
                                   title=f"Limit cycles: {scenario.name or 'scenario'}, "
                                         f"aero {args.aero}"))
    checks, refused = [], []
    if args.multibody:
        from chutedyn.stability.limitcycle import multibody_on_cycle
        from chutedyn.stability.limitcycle.check import LAYOUTS
        from chutedyn.stability.limitcycle.plots import plot_multibody_checks

        if scenario.riser is None or scenario.cluster is None:
            raise ChutedynError("--multibody needs the scenario's [riser] and [cluster] "
                                "sections (the multibody model)")
        for cycle in (c for c in result.cycles if c.stable):
            runs = []
            for layout in LAYOUTS:
                say(LAYOUTS.index(layout), len(LAYOUTS), f"multibody ({layout}) on the "
                    f"{math.degrees(cycle.swing_amplitude):.2f} deg cycle")
                try:
                    runs.append(multibody_on_cycle(scenario, args.aero, cycle, layout=layout,
                                                   unsteady_form=args.unsteady_form))
                except ChutedynError as exc:  # e.g. a cluster the curve cannot hold flown out
                    refused.append((cycle, layout, str(exc)))
            checks.append((cycle, runs))
        if checks:
            paths.append(plot_multibody_checks(checks, args.multibody))
    if args.format == "json":
        data = result.to_dict(args.units)
        data["multibody"] = [
            {"cycle_swing_amplitude_deg": math.degrees(c.swing_amplitude),
             "layout": r.layout, "swing_amplitude_deg": math.degrees(r.swing_amplitude),
             "period_s": r.period, "amplitude_error": r.amplitude_error,
             "period_error": r.period_error} for c, runs in checks for r in runs]
        data["multibody_not_flown"] = [
            {"cycle_swing_amplitude_deg": math.degrees(c.swing_amplitude), "layout": layout,
             "reason": reason} for c, layout, reason in refused]
        print(dumps_json({**data, "written": [str(p) for p in paths]}))
        return 0
    print(_text(result, args.units))
    for cycle, runs in checks:
        for r in runs:
            print(f"multibody ({r.layout}) started on the "
                  f"{math.degrees(cycle.swing_amplitude):.3f} deg cycle: swing "
                  f"{math.degrees(r.swing_amplitude):.3f} deg ({100 * r.amplitude_error:+.1f} %), "
                  f"period {r.period:.4f} s ({100 * r.period_error:+.2f} %)")
    for cycle, layout, reason in refused:
        print(f"multibody ({layout}) not flown on the {math.degrees(cycle.swing_amplitude):.3f} "
              f"deg cycle: {reason}")
    if args.multibody and not checks:
        print(f"multibody not flown: no stable cycle to start it on ({args.multibody} not "
              "written)")
    print_written(paths)
    return 0


def _text(result, units: str) -> str:
    """The cycles as an aligned table under a summary of the trim."""
    import math

    lines = [f"scenario {result.scenario or '<unnamed>'}, aero {result.aero}, unsteady "
             f"{result.unsteady_form}, (C_N_alpha_dot)_tot = {result.damping_total:.6g} s/rad",
             f"trim: small swings {'decay' if result.trim_stable else 'grow'} at "
             f"{result.trim_growth:+.4g} 1/s, period {result.trim_period:.4f} s"]
    if result.basin is not None:
        lines.append(f"trim's basin: swings above {math.degrees(result.basin):.3f} deg escape it")
    elif result.basin_below is not None:
        lines.append(f"trim's basin: smaller than {math.degrees(result.basin_below):.3g} deg "
                     "(the trim's family of cycles starts above this damping)")
    for s in result.settling:
        amp = (f", swing {math.degrees(s.swing_amplitude):.3f} deg, period {s.period:.4f} s"
               if s.outcome in ("cycle", "unsettled") else "")
        lines.append(f"simulation from {math.degrees(s.theta_0):g} deg: {s.outcome} "
                     f"after {s.time:.0f} s{amp}")
    if not result.cycles:
        lines.append("no limit cycle found")
        return "\n".join(lines)
    lines.append("")
    lines.append(result.table_text(units))
    return "\n".join(lines)
