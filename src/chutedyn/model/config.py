"""Scenario TOML files: read, validate, write.

A scenario file has one table per section of :data:`chutedyn.model.params.SECTIONS`, and
optionally an [environment] section (density model and wind of the multibody model,
:class:`~chutedyn.model.params.EnvironmentParameters`; keys in :data:`ENVIRONMENT_KEYS`).
Every dimensional value is a string holding a number and a unit, parsed with pint
(``"235 ft"`` and ``"71.63 m"`` are the same length); dimensionless values are bare
numbers. A key with a default (``cluster.clocking_angle``) may be left out. Unknown,
missing or ill-typed keys, wrong dimensions, non-finite values and
values that physics forbids are rejected with a :class:`~chutedyn.base.errors.ConfigError`
whose message names the file, the key, the value and what is allowed.
"""

from __future__ import annotations

import math
from dataclasses import MISSING, fields
from pathlib import Path

from chutedyn.base.errors import ConfigError
from chutedyn.base.files import read_toml
from chutedyn.base.units import (
    DEFAULT_UNITS,
    SI_UNITS,
    checked_quantity,
    format_si,
    pretty_unit,
)
from chutedyn.model.params import (
    CHECKS,
    DENSITY_MODELS,
    OPTIONAL_SECTIONS,
    SECTIONS,
    DeploymentParameters,
    DeploymentStage,
    EnvironmentParameters,
    ParameterError,
    Scenario,
    check_plausibility,
    resolve_unsteady_derivative,
)
from chutedyn.model.soundings import GridPoint, read_sounding

#: Sections a scenario file may hold for other layers; the scenario reader skips them
#: (``[montecarlo]``: input distributions, read by :mod:`chutedyn.montecarlo.spec`).
OTHER_SECTIONS = frozenset({"montecarlo"})

#: Keys of the optional [deployment] section besides its stages, and of each of its
#: ``[[deployment.stages]]`` besides the fields of
#: :class:`~chutedyn.model.params.DeploymentStage`: ``key -> (symbol, SI unit, allowed,
#: meaning)``.
DEPLOYMENT_KEYS = {
    "nominal_diameter": ("D_0", "m", CHECKS["positive"],
                         "nominal diameter of the fill time (default sqrt(4 S_ref / pi))"),
    "opened_stages": ("-", "-", "one whole number in 0 ... stages per canopy",
                      "stages each canopy goes through (fewer: stays reefed; 0: never "
                      "opens); default all"),
    "skipped_stages": ("-", "-", "one list per canopy of increasing stage numbers in 1 ... "
                       "stages - 1", "stages each canopy skips (its reefing fails: it fills "
                       "straight on to the next stage's drag area); default none"),
    "first_stage": ("-", "-", "a stage number in 1 ... stages",
                    "the stage a run from a stage (start 'stage', --from stage) begins at, "
                    "reefed at the stage before; default 1"),
    "stages": ("-", "-", "an array of tables, >= 1", "the stages, each with the keys "
               "deployment.stages.*"),
    "stages.delays": ("-", "s", "one time >= 0 per canopy",
                      "each canopy's start of the stage after its trigger "
                      "(default: all at once)"),
}

#: Keys of the optional [environment] section: ``key -> (symbol, SI unit, allowed, meaning)``.
ENVIRONMENT_KEYS = {
    "density": ("rho(h)", "-", " or ".join(map(repr, DENSITY_MODELS)),
                "density model: constant rho = 2 q_inf / V_inf^2 (default) or the US Standard "
                "Atmosphere 1976"),
    "wind_speed": ("V_w", "m/s", CHECKS["nonnegative"],
                   "constant wind speed, with wind_from (default: calm)"),
    "wind_from": ("psi_w", "rad", CHECKS["finite"],
                  "direction the constant wind blows from, clockwise from north (225 deg: "
                  "from the southwest)"),
    "wind_profile": ("w(h)", "-", "a sounding file or an array of tables, >= 2 rows",
                     "wind against altitude: rows of altitude, speed and from "
                     "(instead of wind_speed); a sounding with temperature and pressure "
                     "gives the density too (chutedyn.model.soundings)"),
    "wind_profile_at": ("-", "-", "a table of latitude, longitude, time and optionally "
                        "elevation", "where and when a gridded (NetCDF, .nc) wind_profile is "
                        "read: the nearest grid point and time (chutedyn.model.soundings)"),
    "density_profile": ("rho(h)", "-", "an array of tables, >= 2 rows",
                        "density against altitude: rows of altitude and density "
                        "(instead of density)"),
}

#: Columns of an inline wind profile and their kinds.
PROFILE_COLUMNS = {"altitude": "length", "speed": "velocity", "from": "angle"}

#: Columns of an inline density profile and their kinds.
DENSITY_COLUMNS = {"altitude": "length", "density": "density"}


def _section_fields(cls):
    return [f for f in fields(cls) if "kind" in f.metadata]


def scenario_from_dict(data: dict, source: str = "<config>", name: str = "",
                       base_dir=None) -> Scenario:
    """Build a validated :class:`Scenario` from a parsed TOML document.

    Parameters
    ----------
    data : dict
        The TOML document as nested dicts.
    source : str
        The file name used in error messages.
    name : str
        The scenario's label.
    base_dir : str or pathlib.Path, optional
        Folder against which a relative ``environment.wind_profile`` CSV path is read
        (the TOML file's folder); the current folder if omitted.

    Raises
    ------
    ConfigError
        On any invalid content, naming ``source``, the key, the value and what is allowed.

    Warns
    -----
    ChutedynWarning
        For each value that is allowed but probably not meant
        (:func:`chutedyn.model.params.check_plausibility`).
    """
    own = {EnvironmentParameters.SECTION, DeploymentParameters.SECTION}
    unknown = sorted(set(data) - set(SECTIONS) - OTHER_SECTIONS - own)
    if unknown:
        allowed = [*SECTIONS, *own, *sorted(OTHER_SECTIONS)]
        raise ConfigError(f"{source}: unknown section [{unknown[0]}]; "
                          f"allowed sections are {', '.join(f'[{s}]' for s in allowed)}")
    sections = {}
    for sec, cls in SECTIONS.items():
        table = data.get(sec)
        if table is None and sec in OPTIONAL_SECTIONS:
            continue
        if table is None:
            raise ConfigError(f"{source}: missing section [{sec}]")
        sections[sec] = _section_from_table(source, sec, cls, table)
    if EnvironmentParameters.SECTION in data:
        sections["environment"] = environment_from_dict(
            data[EnvironmentParameters.SECTION], source,
            Path.cwd() if base_dir is None else Path(base_dir))
    if DeploymentParameters.SECTION in data:
        sections["deployment"] = deployment_from_dict(data[DeploymentParameters.SECTION],
                                                      source)
    scenario = Scenario(name=name, **sections)
    try:
        scenario = resolve_unsteady_derivative(scenario)
    except ParameterError as exc:
        raise ConfigError(f"{source}: {exc.section}.{exc.key} = "
                          f"{data['aero'].get(exc.key, exc.value)!r} is not allowed: must be "
                          f"{exc.allowed}") from None
    check_plausibility(scenario, written=data)
    return scenario


def _check_table(source: str, sec: str, table, names) -> None:
    """Refuse a section ``sec`` that is not a TOML table or holds a key not in ``names``.

    Raises
    ------
    ConfigError
        Naming ``source``, the section or the key, and what is allowed.
    """
    if not isinstance(table, dict):
        raise ConfigError(f"{source}: {sec} must be a table [{sec}], not {table!r}")
    extra = sorted(set(table) - set(names))
    if extra:
        raise ConfigError(f"{source}: unknown key {sec}.{extra[0]}; "
                          f"allowed keys in [{sec}] are {', '.join(names)}")


def _section_from_table(source: str, sec: str, cls, table):
    """The validated section ``sec`` (dataclass ``cls``) of the TOML table ``table``.

    Raises
    ------
    ConfigError
        Naming ``source``, the key, the value and what is allowed.
    """
    flds = _section_fields(cls)
    _check_table(source, sec, table, [f.name for f in flds])
    values = _derived_keys(source, sec, table)
    for f in flds:
        key = f"{sec}.{f.name}"
        if f.name in values or (f.name not in table and f.default is not MISSING):
            continue  # given by another key, or an optional key: the field's default
        if f.name not in table:
            unit = pretty_unit(SI_UNITS[f.metadata['kind']])
            hint = f"'<number> {unit}'" if unit != "-" else "a number"
            raise ConfigError(f"{source}: missing key {key} ({f.metadata['doc']}); "
                              f"give it as {hint}")
        values[f.name] = _quantity(source, key, table[f.name], f.metadata["kind"])
    try:
        return cls.si(**values)
    except ParameterError as exc:
        raw = table.get(exc.key, exc.value)
        raise ConfigError(f"{source}: {sec}.{exc.key} = {raw!r} is not allowed: "
                          f"must be {exc.allowed}") from None


def _derived_keys(source: str, sec: str, table: dict) -> dict:
    """Placeholders of the keys that another key of the section gives: [aero]
    ``damping_total`` when ``unsteady_derivative_nd`` is given (the two are one
    quantity; :func:`chutedyn.model.params.resolve_unsteady_derivative` sets the total)."""
    if sec != "aero" or "unsteady_derivative_nd" not in table:
        return {}
    if "damping_total" in table:
        raise ConfigError(f"{source}: aero.damping_total = {table['damping_total']!r} and "
                          f"aero.unsteady_derivative_nd = {table['unsteady_derivative_nd']!r}"
                          " are both given: give one (the dimensional total of Eq. 25, or "
                          "the canopy's nondimensional unsteady derivative per D_0 / (2 V))")
    return {"damping_total": 0.0}  # replaced by the total the derivative implies


def _grid_point(source: str, raw) -> GridPoint | None:
    """The :class:`~chutedyn.model.soundings.GridPoint` of ``environment.wind_profile_at``
    (None if left out)."""
    if raw is None:
        return None
    key = f"{EnvironmentParameters.SECTION}.wind_profile_at"
    form = ('{ latitude = "28.5 deg", longitude = "-80.6 deg", time = "2026-06-01T12:00" } '
            '(elevation optional, e.g. "3 m")')
    if not isinstance(raw, dict):
        raise ConfigError(f"{source}: {key} = {raw!r} is not allowed: must be {form}")
    allowed = ("latitude", "longitude", "time", "elevation")
    extra = sorted(set(raw) - set(allowed))
    missing = [k for k in ("latitude", "longitude") if k not in raw]
    if extra or missing:
        what = f"unknown key {key}.{extra[0]}" if extra else f"no {key}.{missing[0]}"
        raise ConfigError(f"{source}: {what}; {key} takes {', '.join(allowed)}: {form}")
    try:
        return GridPoint(**{k: str(v) if k == "time" else v for k, v in raw.items()})
    except ConfigError as exc:
        raise ConfigError(f"{source}: {str(exc).replace('GridPoint.', key + '.')}") from None


def environment_from_dict(table, source: str, base_dir: Path) -> EnvironmentParameters:
    """The validated [environment] section ``table`` (keys :data:`ENVIRONMENT_KEYS`).

    Raises
    ------
    ConfigError
        Naming ``source``, the key, the value and what is allowed.
    """
    sec = EnvironmentParameters.SECTION
    _check_table(source, sec, table, ENVIRONMENT_KEYS)
    values = {"density": table.get("density")}
    for key, kind in (("wind_speed", "velocity"), ("wind_from", "angle")):
        if key in table:
            values[key] = _quantity(source, f"{sec}.{key}", table[key], kind)
    if "wind_profile" in table:
        raw = table["wind_profile"]
        key = f"{sec}.wind_profile"
        if "wind_speed" in values or "wind_from" in values:
            raise ConfigError(f"{source}: {key} = {raw!r} is not allowed: must be left out "
                              "when wind_speed and wind_from give a constant wind")
        if isinstance(raw, str):
            sounding = read_sounding(base_dir / raw, f"{source}: {key}",
                                     _grid_point(source, table.get("wind_profile_at")))
            values["wind_profile"] = sounding.profile
            if sounding.density is not None:
                for other in ("density", "density_profile"):
                    if other in table:
                        raise ConfigError(f"{source}: {sec}.{other} = {table[other]!r} is not "
                                          f"allowed: must be left out when the sounding "
                                          f"{raw!r} gives temperature and pressure (its "
                                          "density)")
                values["density_profile"] = sounding.density
        elif "wind_profile_at" in table:
            raise ConfigError(f"{source}: {sec}.wind_profile_at is not allowed: it applies "
                              f"only to a gridded file {key} = \"gfs.nc\"")
        elif isinstance(raw, list) and all(isinstance(row, dict) for row in raw):
            values["wind_profile"] = _profile_rows(source, key, raw, PROFILE_COLUMNS)
        else:
            raise ConfigError(f"{source}: {key} = {raw!r} is not allowed: must be the path "
                              "of a sounding file (a CSV file or a University of Wyoming "
                              "TEXT:LIST, chutedyn.model.soundings) or an array of tables "
                              "[[environment.wind_profile]] with keys altitude, speed, from")
    elif "wind_profile_at" in table:
        raise ConfigError(f"{source}: {sec}.wind_profile_at is not allowed without "
                          f"{sec}.wind_profile, the gridded file it reads")
    if "density_profile" in table:
        raw = table["density_profile"]
        if not (isinstance(raw, list) and all(isinstance(row, dict) for row in raw)):
            raise ConfigError(f"{source}: {sec}.density_profile = {raw!r} is not allowed: "
                              "must be an array of tables [[environment.density_profile]] "
                              "with keys altitude, density")
        values["density_profile"] = _profile_rows(source, f"{sec}.density_profile", raw,
                                                  DENSITY_COLUMNS)
    try:
        return EnvironmentParameters.si(**values)
    except ParameterError as exc:
        raw = table.get(exc.key, exc.value)
        raise ConfigError(f"{source}: {sec}.{exc.key} = {raw!r} is not allowed: "
                          f"must be {exc.allowed}") from None


def deployment_from_dict(table, source: str) -> DeploymentParameters:
    """The validated [deployment] section ``table`` (keys :data:`DEPLOYMENT_KEYS`, each
    stage a table of :class:`~chutedyn.model.params.DeploymentStage`'s fields).

    Raises
    ------
    ConfigError
        Naming ``source``, the key, the value and what is allowed.
    """
    sec = DeploymentParameters.SECTION
    _check_table(source, sec, table, [k for k in DEPLOYMENT_KEYS if "." not in k])
    rows = table.get("stages")
    if not (isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows)):
        raise ConfigError(f"{source}: {sec}.stages = {rows!r} is not allowed: must be an "
                          "array of one or more tables [[deployment.stages]] with keys "
                          f"{', '.join(f.name for f in fields(DeploymentStage))}")
    stages = []
    for k, row in enumerate(rows):
        where = f"{sec}.stages[{k}]"
        names = [f.name for f in fields(DeploymentStage)]
        extra = sorted(set(row) - set(names))
        if extra:
            raise ConfigError(f"{source}: unknown key {where}.{extra[0]}; allowed keys in "
                              f"{where} are {', '.join(names)}")
        row = dict(row)
        delays = row.pop("delays", None)
        stage = _section_from_table(source, where, DeploymentStage, row)
        if delays is not None:
            if not isinstance(delays, list):
                raise ConfigError(f"{source}: {where}.delays = {delays!r} is not allowed: "
                                  "must be a list of times, one per canopy")
            given = tuple(_quantity(source, f"{where}.delays[{i}]", v, "time")
                          for i, v in enumerate(delays))
            stage = _checked(source, where, row,
                             lambda s=stage, d=given: s.replace_si(delays=d))
        stages.append(stage)
    diameter = table.get("nominal_diameter")
    if diameter is not None:
        diameter = _quantity(source, f"{sec}.nominal_diameter", diameter, "length")
    return _checked(source, sec, table, lambda: DeploymentParameters.si(
        stages, nominal_diameter=diameter, opened_stages=table.get("opened_stages"),
        skipped_stages=table.get("skipped_stages"), first_stage=table.get("first_stage", 1)))


def _checked(source: str, sec: str, table: dict, make):
    """``make()``, its ParameterError a ConfigError quoting the value as written."""
    try:
        return make()
    except ParameterError as exc:
        raw = table.get(exc.key, exc.value)
        raise ConfigError(f"{source}: {sec}.{exc.key} = {raw!r} is not allowed: "
                          f"must be {exc.allowed}") from None


def _quantity(source, key, raw, kind) -> float:
    return checked_quantity(raw, kind, f"{source}: {key}", error=ConfigError)


def _profile_rows(source, key, rows, columns: dict):
    """The SI columns (lists) of inline rows holding the keys of ``columns``
    (``name -> kind``)."""
    cols = {c: [] for c in columns}
    for i, row in enumerate(rows):
        if set(row) != set(columns):
            raise ConfigError(f"{source}: {key}[{i}] has keys {', '.join(sorted(row))}; each "
                              f"row needs exactly {', '.join(columns)}")
        for c, kind in columns.items():
            cols[c].append(_quantity(source, f"{key}[{i}].{c}", row[c], kind))
    return tuple(cols.values())


def load_scenario(path) -> Scenario:
    """Read and validate a scenario TOML file.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        If the file cannot be read, is not valid TOML, or has invalid content.
    """
    path = Path(path)
    data, _ = read_toml(path)
    return scenario_from_dict(data, source=str(path), name=path.stem, base_dir=path.parent)


def scenario_to_toml(scenario: Scenario, units: str = DEFAULT_UNITS) -> str:
    """Write a scenario as TOML text, each value with its unit in system ``units``.

    The text reads back with :func:`load_scenario` to the same scenario (to the
    printed number of digits). Each key is followed by a comment with its paper
    symbol and meaning.
    """
    lines = [f"# chutedyn scenario{(' ' + scenario.name) if scenario.name else ''}", ""]
    for sec in SECTIONS:
        obj = getattr(scenario, sec)
        if obj is None:
            continue
        lines.append(f"[{sec}]")
        for f in _section_fields(type(obj)):
            kind = f.metadata["kind"]
            value = getattr(obj, f.name)
            if value is None or (f.name == "damping_total"
                                 and getattr(obj, "unsteady_derivative_nd", None) is not None):
                continue  # left out, or given by the nondimensional derivative
            if kind == "dimensionless":
                text = f"{value}" if f.metadata["check"] == "count" else f"{value:.10g}"
            else:
                u = "us" if units == "us" else "si"
                if kind in ("angle",):
                    text = f'"{value * 180 / 3.141592653589793:.10g} deg"'
                else:
                    text = f'"{format_si(value, kind, u, digits=10)}"'
            doc = f.metadata["doc"].split(" [")[0]
            lines.append(f"{f.name} = {text}  # {f.metadata['symbol']}: {doc}")
        lines.append("")
    if scenario.environment is not None:
        lines += _environment_toml(scenario.environment, "us" if units == "us" else "si")
    if scenario.deployment is not None:
        lines += _deployment_toml(scenario.deployment, "us" if units == "us" else "si")
    return "\n".join(lines)


def _environment_toml(env: EnvironmentParameters, units: str) -> list[str]:
    """TOML lines of the [environment] section (wind profile rows inline)."""
    def deg(x):
        return f'"{math.degrees(x):.10g} deg"'

    def speed(x):
        return f'"{format_si(x, "velocity", units, digits=10)}"'

    lines = [f"[{env.SECTION}]"]
    if env.density is not None:
        lines.append(f'density = "{env.density}"')
    if env.wind_speed is not None:
        lines.append(f"wind_speed = {speed(env.wind_speed)}")
        lines.append(f"wind_from = {deg(env.wind_from)}  # clockwise from north")
    lines.append("")
    if env.wind_profile is not None:
        for h, v, d in zip(*env.wind_profile, strict=True):
            lines += [f"[[{env.SECTION}.wind_profile]]",
                      f'altitude = "{format_si(h, "length", units, digits=10)}"',
                      f"speed = {speed(v)}", f"from = {deg(d)}", ""]
    if env.density_profile is not None:
        for h, rho in zip(*env.density_profile, strict=True):
            lines += [f"[[{env.SECTION}.density_profile]]",
                      f'altitude = "{format_si(h, "length", units, digits=10)}"',
                      f'density = "{format_si(rho, "density", units, digits=10)}"', ""]
    return lines


def _deployment_toml(dep: DeploymentParameters, units: str) -> list[str]:
    """TOML lines of the [deployment] section (each stage a [[deployment.stages]] table)."""
    lines = [f"[{dep.SECTION}]"]
    if dep.nominal_diameter is not None:
        diameter = format_si(dep.nominal_diameter, "length", units, digits=10)
        lines.append(f'nominal_diameter = "{diameter}"')
    if dep.opened_stages is not None:
        lines.append(f"opened_stages = {list(dep.opened_stages)}")
    if dep.skipped_stages is not None:
        lines.append(f"skipped_stages = {[list(row) for row in dep.skipped_stages]}")
    if dep.first_stage != 1:
        lines.append(f"first_stage = {dep.first_stage}")
    lines.append("")
    for stage in dep.stages:
        lines += [f"[[{dep.SECTION}.stages]]", f"drag_area = {stage.drag_area:.10g}",
                  _trigger_toml(stage, units),
                  f"fill_constant = {stage.fill_constant:.10g}",
                  f"exponent = {stage.exponent:.10g}"]
        if stage.delays is not None:
            lines.append("delays = [" + ", ".join(f'"{d:.10g} s"' for d in stage.delays)
                         + "]")
        lines.append("")
    return lines


def _trigger_toml(stage: DeploymentStage, units: str) -> str:
    """The TOML line of a deployment stage's trigger (the one of its three fields given)."""
    if stage.trigger_altitude is not None:
        altitude = format_si(stage.trigger_altitude, "length", units, digits=10)
        return f'trigger_altitude = "{altitude}"'
    name = "trigger_time" if stage.trigger_time is not None else "trigger_after"
    return f'{name} = "{getattr(stage, name):.10g} s"'


def describe_keys() -> str:
    """A Markdown table of every section and key, with kind, check and meaning."""
    rows = ["| key | symbol | unit (SI) | allowed | meaning |", "|---|---|---|---|---|"]
    for sec, cls in SECTIONS.items():
        for f in _section_fields(cls):
            m = f.metadata
            rows.append(f"| `{sec}.{f.name}` | {m['symbol']} | "
                        f"{pretty_unit(SI_UNITS[m['kind']])} | {CHECKS[m['check']]} | "
                        f"{m['doc'].split(' [')[0]} |")
    for key, (symbol, unit, allowed, doc) in ENVIRONMENT_KEYS.items():
        rows.append(f"| `{EnvironmentParameters.SECTION}.{key}` | {symbol} | {unit} | {allowed} "
                    f"| {doc} |")
    sec = DeploymentParameters.SECTION
    for key, (symbol, unit, allowed, doc) in DEPLOYMENT_KEYS.items():
        rows.append(f"| `{sec}.{key}` | {symbol} | {unit} | {allowed} | {doc} |")
        if key == "stages":
            for f in _section_fields(DeploymentStage):
                m = f.metadata
                rows.append(f"| `{sec}.stages.{f.name}` | {m['symbol']} | "
                            f"{pretty_unit(SI_UNITS[m['kind']])} | {CHECKS[m['check']]} | "
                            f"{m['doc'].split(' [')[0]} |")
    return "\n".join(rows)
