"""``chutedyn montecarlo``: landing dispersions, serially or on Dask; and their summary.

``chutedyn montecarlo CONFIG --samples N --seed S --out results.parquet`` runs (or
continues) a study; ``chutedyn montecarlo summarize results.parquet [--limit ...]`` prints
percentiles and exceedance probabilities and draws the figures (and, for a study with a
drop point, the landing maps); ``chutedyn montecarlo sensitivity CONFIG --samples N --seed S
--out DIR`` computes the Sobol' indices of its outputs.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from chutedyn.app.cli.common import (
    add_format_option,
    add_units_option,
    dumps_json,
    given,
    print_written,
    progress_bar,
    showing_defaults,
    value_shown,
    whole_number,
)
from chutedyn.base.errors import ChutedynError
from chutedyn.montecarlo.choices import (
    BATCH,
    CHUNK_SIZE,
    CONFIDENCE,
    DEFAULT_INTERVAL,
    INTERVALS,
    SCHEDULER,
    WORST,
)

SUMMARIZE, RERUN = "summarize", "rerun"
SENSITIVITY = "sensitivity"


def register(sub):
    p = sub.add_parser(
        "montecarlo", help="Monte Carlo landing dispersions (Dask); summarize results",
        usage="chutedyn montecarlo CONFIG --samples N --seed S --out RESULTS [options]\n"
              "       chutedyn montecarlo summarize RESULTS [--limit NAME>VALUE ...] [options]\n"
              "       chutedyn montecarlo rerun RESULTS --sample K --out SAMPLE.parquet\n"
              "       chutedyn montecarlo sensitivity CONFIG --samples N --seed S --out DIR",
        description="Run the [montecarlo] study of CONFIG into the Parquet dataset folder "
                    "RESULTS (rerun the same command to continue an interrupted run), "
                    "summarize a RESULTS folder, or compute one of its samples again alone "
                    "(rerun); or compute the Sobol' indices of the study's outputs "
                    "(sensitivity).",
        formatter_class=showing_defaults(
            scheduler=value_shown(SCHEDULER), chunk_size=value_shown(CHUNK_SIZE),
            confidence=value_shown(CONFIDENCE), interval=value_shown(DEFAULT_INTERVAL),
            worst=value_shown(WORST), batch=value_shown(BATCH)))
    p.add_argument("config", metavar="CONFIG", help=f"scenario TOML with [montecarlo], or "
                                                    f"'{SUMMARIZE}', '{RERUN}' or "
                                                    f"'{SENSITIVITY}'")
    p.add_argument("results", nargs="?", metavar="RESULTS",
                   help="results folder to summarize or to rerun a sample of; with "
                        f"'{SENSITIVITY}', the scenario TOML with [montecarlo]")
    run = p.add_argument_group("run options")
    run.add_argument("--samples", type=whole_number(1), metavar="N",
                     help="number of samples (required to run); with "
                          f"'{SENSITIVITY}', the base samples N, a power of two (N (D + 2) "
                          "runs for D varied inputs)")
    run.add_argument("--seed", type=whole_number(0), metavar="S",
                     help="root seed (required to run)")
    run.add_argument("--out", metavar="RESULTS",
                     help="results folder, e.g. results.parquet (required to run); with "
                          f"'{RERUN}', the .parquet or .csv file of the sample; with "
                          f"'{SENSITIVITY}', the folder of the design's runs and the indices")
    run.add_argument("--distributions", metavar="FILE",
                     help="TOML file with the [montecarlo] section (default: CONFIG's)")
    run.add_argument("--scheduler", metavar="ADDRESS",
                     help="'auto' (this process, and processes forked from it for a long "
                          "run), 'serial', 'processes' (forked), 'threads', 'local' (a Dask "
                          "LocalCluster) or a Dask scheduler tcp://HOST:PORT")
    run.add_argument("--workers", type=whole_number(1), metavar="W",
                     help="processes, threads or local-cluster workers (default: one a "
                          "CPU, as Dask's LocalCluster counts them)")
    run.add_argument("--chunk-size", type=whole_number(1), metavar="K",
                     help="samples per task and part file")
    run.add_argument("--half-width", type=_half_width, metavar="H",
                     help="run in batches until the confidence interval of every --limit's "
                          "exceedance probability is at most +-H (a probability, e.g. 0.005); "
                          "--samples is then the cap")
    run.add_argument("--batch", type=whole_number(1), metavar="B",
                     help="with --half-width: samples of the first batch and least extension")
    run.add_argument("-q", "--quiet", "--no-progress", dest="no_progress",
                     action="store_true",
                     help="no progress bar on standard error (it is also left out when "
                          "standard error is not a terminal)")
    run.add_argument("--dashboard", action="store_true",
                     help="open the local cluster's Dask dashboard, on this machine only (its "
                          "address is printed on standard error)")
    summ = p.add_argument_group("summarize options")
    summ.add_argument("--limit", action="append", metavar="NAME>VALUE",
                      help="exceedance limit, e.g. horizontal_speed>10ft/s; a value without a unit "
                           "is in SI; repeatable (default: none)")
    summ.add_argument("--confidence", type=_confidence,
                      help="confidence level of the intervals, in (0, 1)")
    summ.add_argument("--interval", choices=INTERVALS,
                      help="confidence interval of the exceedance probabilities: exact "
                           "(clopper-pearson) or wilson")
    summ.add_argument("--worst", type=whole_number(0), metavar="N",
                      help="rows of the table of the samples that meet the most limits")
    summ.add_argument("--aim", type=_aim, metavar="EAST,NORTH",
                      help="aim point of the landing dispersion's circles, two lengths east "
                           "and north of the point beneath the start, e.g. '1200 ft,-300 ft' "
                           "(default: that point)")
    summ.add_argument("--sample", type=whole_number(0), metavar="K",
                      help=f"with '{RERUN}': the index of the sample to compute again")
    summ.add_argument("--plots", metavar="DIR",
                      help="folder for the figures and tables (default: RESULTS_summary)")
    add_units_option(summ, "the table, figures and JSON")
    add_format_option(summ)
    p.set_defaults(func=run_command)


def _aim(text: str) -> tuple[str, str]:
    """argparse type of ``--aim``: two comma-separated lengths (read by the library)."""
    parts = [t.strip() for t in text.split(",")]
    if len(parts) != 2 or not all(parts):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be EAST,NORTH, two "
                                         "lengths such as '1200 ft,-300 ft'")
    return parts[0], parts[1]


def _half_width(text: str) -> float:
    """argparse type of ``--half-width``: a probability in (0, 0.5) (argparse names the flag)."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value < 0.5:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a probability "
                                         "in (0, 0.5), e.g. 0.005")
    return value


def _confidence(text: str) -> float:
    """argparse type of ``--confidence``: a level in (0, 1) (argparse names the flag)."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: must be a number in "
                                         f"(0, 1), e.g. {CONFIDENCE:g}")
    return value


def run_command(args):
    """Run a Monte Carlo study, or summarise one (``montecarlo summarize FILE``)."""
    if args.config == SUMMARIZE:
        return _summarize(args)
    if args.config == RERUN:
        return _rerun(args)
    if args.config == SENSITIVITY:
        return _sensitivity(args)
    if args.results is not None:
        raise ChutedynError(f"unexpected argument {args.results!r}; did you mean "
                            f"'chutedyn montecarlo {SUMMARIZE} {args.results}'?")
    return _run(args)


def _run(args):
    from chutedyn.montecarlo import load_study

    missing = [o for o, v in (("--samples", args.samples), ("--seed", args.seed),
                              ("--out", args.out)) if v is None]
    if missing:
        raise ChutedynError(f"{missing[0]} is required to run a study")
    if args.limit and args.half_width is None:
        raise ChutedynError(f"--limit is an option of '{SUMMARIZE}', or of a run with "
                            "--half-width (run until known)")
    if args.half_width is not None and not args.limit:
        raise ChutedynError("--half-width needs at least one --limit whose probability to "
                            "know")
    study = load_study(args.config, args.distributions)
    try:
        with progress_bar(args, unit="sample", unit_scale=True, smoothing=0.05) as bar:
            options = dict(workers=args.workers, dashboard=args.dashboard, progress=bar,
                           **given(args, chunk_size="chunk_size", scheduler="scheduler"))
            stopped = None if args.half_width is None else _until_known(args, study, options)
            report = stopped.rounds[-1] if stopped else _one_run(args, study, options)
    except KeyboardInterrupt as exc:
        saved = f", {exc}" if str(exc) else ""
        again = shlex.join(["chutedyn", *args.argv])
        raise KeyboardInterrupt(f"interrupted{saved}; to continue, run: {again}") from None
    rate = report.computed / report.compute_time if report.compute_time > 0 else float("nan")
    settings = study.spec.runner.settings
    print(f"runner {study.spec.runner.name}, aero {settings.get('aero', '-')}, unsteady "
          f"{settings.get('unsteady_form', '-')}")
    print(f"{report.path}: {report.done_before + report.computed} samples "
          f"({report.done_before} already done, {report.computed} computed in "
          f"{report.chunks} parts on {report.workers} workers, {report.scheduler}); "
          f"{report.elapsed:.1f} s total, {rate:.0f} samples/s while computing")
    if stopped is not None:
        print(stopped.message)
        for e in stopped.exceedance:
            print(f"  P({e['limit']}) = {e['p']:.4g} +- {e['half_width']:.3g} "
                  f"({e['k']}/{e['n']}; {100 * e['confidence']:g}% {e['interval']} interval "
                  f"[{e['low']:.4g}, {e['high']:.4g}])")
    return 0


def _one_run(args, study, options):
    from chutedyn.montecarlo import run_montecarlo

    return run_montecarlo(study, args.out, args.samples, args.seed, **options)


def _until_known(args, study, options):
    from chutedyn.montecarlo.stopping import run_until_known

    return run_until_known(study, args.out, args.seed, args.limit, args.half_width,
                           max_samples=args.samples,
                           **given(args, batch="batch", confidence="confidence",
                                   method="interval"), **options)


def _summarize(args):
    from chutedyn.base.files import output_folder, write_text, written
    from chutedyn.montecarlo.plots import plot_summary
    from chutedyn.montecarlo.summary import summarize

    if args.results is None:
        raise ChutedynError(f"{SUMMARIZE} needs a RESULTS folder")
    out = output_folder(args.plots or f"{Path(args.results).with_suffix('')}_summary",
                        "--plots", create=False)
    s = summarize(args.results, **given(args, limits="limit", confidence="confidence",
                                        method="interval", aim="aim", worst="worst"))
    for d in s.damaged:
        print(f"damaged part {d}; its samples are counted as missing", file=sys.stderr)
    table = s.percentiles_in(args.units)
    with written(out / "percentiles.csv") as tmp:
        table.to_csv(tmp, index_label="output")
    tables = [out / "percentiles.csv"]
    if s.worst is not None:
        tables.append(out / "worst.csv")
        with written(tables[-1]) as tmp:
            s.worst_in(args.units).to_csv(tmp, index=False)
    if s.dispersion is not None:
        tables.append(out / "dispersion.csv")
        with written(tables[-1]) as tmp:
            s.dispersion.to_pandas(args.units).to_csv(tmp, index=False)
    if s.drop_point is not None and s.dispersion is not None:
        from chutedyn.montecarlo.maps import write_maps

        tables += write_maps(s, out, args.units)
    figures = plot_summary(s, out, args.units)
    result = {"results": str(args.results), **s.to_dict(args.units),
              "figures": [str(f) for f in figures],
              "written": [*(str(t) for t in tables), str(out / "summary.json"),
                          *(str(f) for f in figures)]}
    write_text(out / "summary.json", dumps_json(result))
    if args.format == "json":
        print(dumps_json(result))
        return 0
    print(f"{args.results}: {s.samples} samples, {s.failed} failed, {s.missing} missing "
          f"(seed {s.manifest['seed']}, runner {s.manifest['runner']}, "
          f"aero {s.setting('aero')}, unsteady {s.setting('unsteady_form')}, "
          f"{s.manifest['package']})")
    for msg, n in s.failures.items():
        print(f"  failed x{n}: {msg}")
    print(table.to_string(float_format=lambda v: f"{v:.5g}"))
    for e in s.exceedance:
        print(f"P({e['limit']}) = {e['p']:.4g}  ({e['k']}/{e['n']}; "
              f"{100 * e['confidence']:g}% {e['interval']} interval "
              f"[{e['low']:.4g}, {e['high']:.4g}])")
    if s.any_limit is not None:
        e = s.any_limit
        print(f"P({e['limit']}) = {e['p']:.4g}  ({e['k']}/{e['n']}; "
              f"{100 * e['confidence']:g}% {e['interval']} interval "
              f"[{e['low']:.4g}, {e['high']:.4g}])")
    if s.worst is not None and len(s.worst):
        print(f"samples meeting the most limits (rerun one: chutedyn montecarlo {RERUN} "
              f"{shlex.quote(str(args.results))} --sample K --out sample.parquet):")
        print(s.worst_in(args.units).to_string(index=False, float_format=lambda v: f"{v:.5g}"))
    if s.dispersion is not None:
        _print_dispersion(s.dispersion, args.units)
    print_written([*tables, out / "summary.json", *figures])
    return 0


def _print_dispersion(d, units: str) -> None:
    """The landing dispersion's headline, wind frame and regions (all from ``d``)."""
    dd = d.to_dict(units)

    def q(entry):
        return f"{entry['value']:.5g} {entry['unit']}"

    print(f"landing dispersion of {dd['samples']} points: mean {q(dd['mean_east'])} east, "
          f"{q(dd['mean_north'])} north; std {q(dd['std_east'])} east, "
          f"{q(dd['std_north'])} north, correlation {dd['correlation']:.3f}; aim "
          f"{q(dd['aim_east'])} east, {q(dd['aim_north'])} north")
    w = dd["wind"]
    if w is not None:
        print(f"mean wind {q(w['speed'])} toward {q(w['toward_azimuth'])} (steadiness "
              f"{w['steadiness']:.3f}): mean point {q(w['mean_downwind'])} downwind and "
              f"{q(w['mean_crosswind'])} crosswind of the aim, std {q(w['std_downwind'])} "
              f"downwind, {q(w['std_crosswind'])} crosswind")
    print(d.to_pandas(units).to_string(index=False, float_format=lambda v: f"{v:.5g}"))


def _rerun(args):
    from chutedyn.base.results import write_table
    from chutedyn.montecarlo.rerun import rerun_sample

    missing = [o for o, v in (("RESULTS", args.results), ("--sample", args.sample),
                              ("--out", args.out)) if v is None]
    if missing:
        raise ChutedynError(f"{RERUN} needs {missing[0]}")
    r = rerun_sample(args.results, args.sample)
    path = write_table(args.out, r.table().to_pandas(),
                       {"results": str(args.results), "sample": args.sample,
                        "identical": r.identical}, name="--out")
    if args.format == "json":
        print(dumps_json({"results": str(args.results), **r.to_dict(args.units),
                          "written": [str(path)]}))
        return 0
    same = {True: "identical to the stored sample, bit for bit",
            False: "DIFFERENT from the stored sample", None: "not in the store"}[r.identical]
    print(f"sample {args.sample} of {args.results} (seed {r.row['seed']}): {same}")
    print(r.to_pandas(args.units).T.to_string(header=False))
    print_written([path])
    return 0 if r.identical is not False else 1


def _sensitivity(args):
    from chutedyn.base.files import output_folder, write_text, written
    from chutedyn.montecarlo import load_study
    from chutedyn.montecarlo.plots import plot_sobol
    from chutedyn.montecarlo.sensitivity import sobol_indices

    missing = [o for o, v in (("CONFIG", args.results), ("--samples", args.samples),
                              ("--seed", args.seed), ("--out", args.out)) if v is None]
    if missing:
        raise ChutedynError(f"{SENSITIVITY} needs {missing[0]}")
    if args.scheduler not in (None, "serial") or args.workers or args.dashboard:
        raise ChutedynError(f"{SENSITIVITY} runs its design in this process (serial); "
                            "--scheduler, --workers and --dashboard are options of a run")
    study = load_study(args.results, args.distributions)
    out = output_folder(args.out, "--out")
    try:
        with progress_bar(args, unit="run", unit_scale=True, smoothing=0.05) as bar:
            r = sobol_indices(study, args.samples, args.seed, out=out / "design.parquet",
                              progress=bar, **given(args, confidence="confidence",
                                                    chunk_size="chunk_size"))
    except KeyboardInterrupt:
        again = shlex.join(["chutedyn", *args.argv])
        raise KeyboardInterrupt(f"interrupted; the finished runs are in {out / 'design.parquet'}"
                                f"; to continue, run: {again}") from None
    table = r.to_pandas(args.units)
    with written(out / "sobol.csv") as tmp:
        table.to_csv(tmp, index=False)
    figure = plot_sobol(r, out / "sobol.png")
    paths = [out / "sobol.csv", figure, out / "sobol.json", out / "design.parquet"]
    result = {"config": str(args.results), **r.to_dict(args.units),
              "written": [str(p) for p in paths]}
    write_text(out / "sobol.json", dumps_json(result))
    if args.format == "json":
        print(dumps_json(result))
        return 0
    print(f"Sobol' indices of {len(r.outputs)} outputs to {len(r.inputs)} inputs: "
          f"N = {r.base_samples}, {r.runs} runs (seed {r.seed}, runner "
          f"{study.spec.runner.name}); +- the half-widths of the {100 * r.confidence:g}% "
          "bootstrap intervals")
    for name in r.constant:
        print(f"  {name}: constant over the design, no indices")
    print(table.to_string(index=False, float_format=lambda v: f"{v:.4f}"))
    print_written(paths)
    return 0
