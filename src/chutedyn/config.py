"""Scenario TOML files: read, validate, write.

A scenario file has one table per section of :data:`chutedyn.params.SECTIONS`.
Every dimensional value is a string holding a number and a unit, parsed with pint
(``"235 ft"`` and ``"71.63 m"`` are the same length); dimensionless values are bare
numbers. Unknown, missing or ill-typed keys, wrong dimensions, non-finite values and
values that physics forbids are rejected with a :class:`~chutedyn.errors.ConfigError`
whose message names the file, the key, the value and what is allowed.
"""

from __future__ import annotations

import tomllib
from dataclasses import fields
from pathlib import Path

from .errors import ConfigError
from .params import CHECKS, OPTIONAL_SECTIONS, SECTIONS, ParameterError, Scenario
from .units import SI_UNITS, QuantityError, format_si, parse_quantity, pretty_unit

#: Sections a scenario file may hold for other layers; the scenario reader skips them
#: (``[montecarlo]``: input distributions, read by :mod:`chutedyn.montecarlo.spec`).
OTHER_SECTIONS = frozenset({"montecarlo"})


def _section_fields(cls):
    return [f for f in fields(cls) if "kind" in f.metadata]


def scenario_from_dict(data: dict, source: str = "<config>", name: str = "") -> Scenario:
    """Build a validated :class:`Scenario` from a parsed TOML document.

    Parameters
    ----------
    data : dict
        The TOML document as nested dicts.
    source : str
        The file name used in error messages.
    name : str
        The scenario's label.

    Raises
    ------
    ConfigError
        On any invalid content, naming ``source``, the key, the value and what is allowed.
    """
    unknown = sorted(set(data) - set(SECTIONS) - OTHER_SECTIONS)
    if unknown:
        allowed = [*SECTIONS, *sorted(OTHER_SECTIONS)]
        raise ConfigError(f"{source}: unknown section [{unknown[0]}]; "
                          f"allowed sections are {', '.join(f'[{s}]' for s in allowed)}")
    sections = {}
    for sec, cls in SECTIONS.items():
        table = data.get(sec)
        if table is None and sec in OPTIONAL_SECTIONS:
            continue
        if table is None:
            raise ConfigError(f"{source}: missing section [{sec}]")
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: {sec} must be a table [{sec}], not {table!r}")
        flds = _section_fields(cls)
        names = [f.name for f in flds]
        extra = sorted(set(table) - set(names))
        if extra:
            raise ConfigError(f"{source}: unknown key {sec}.{extra[0]}; "
                              f"allowed keys in [{sec}] are {', '.join(names)}")
        values = {}
        for f in flds:
            key = f"{sec}.{f.name}"
            if f.name not in table:
                unit = pretty_unit(SI_UNITS[f.metadata['kind']])
                hint = f"'<number> {unit}'" if unit != "-" else "a number"
                raise ConfigError(f"{source}: missing key {key} ({f.metadata['doc']}); "
                                  f"give it as {hint}")
            raw = table[f.name]
            try:
                values[f.name] = parse_quantity(raw, f.metadata["kind"])
            except QuantityError as exc:
                raise ConfigError(f"{source}: {key} = {raw!r}: {exc}") from None
        try:
            sections[sec] = cls(**values)
        except ParameterError as exc:
            raw = table.get(exc.key, exc.value)
            raise ConfigError(f"{source}: {sec}.{exc.key} = {raw!r} is not allowed: "
                              f"must be {exc.allowed}") from None
    return Scenario(name=name, **sections)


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
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the file ({exc.strerror})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    return scenario_from_dict(data, source=str(path), name=path.stem)


def scenario_to_toml(scenario: Scenario, units: str = "us") -> str:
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
    return "\n".join(lines)


def describe_keys() -> str:
    """A Markdown table of every section and key, with kind, check and meaning."""
    rows = ["| key | symbol | unit (SI) | allowed | meaning |", "|---|---|---|---|---|"]
    for sec, cls in SECTIONS.items():
        for f in _section_fields(cls):
            m = f.metadata
            rows.append(f"| `{sec}.{f.name}` | {m['symbol']} | "
                        f"{pretty_unit(SI_UNITS[m['kind']])} | {CHECKS[m['check']]} | "
                        f"{m['doc'].split(' [')[0]} |")
    return "\n".join(rows)
