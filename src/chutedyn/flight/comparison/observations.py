"""The table of published flight-test observations, each with its source.

The table ships as ``chutedyn/data/flight_observations.toml``: one ``[[observation]]``
per published number, with its quantity (:data:`QUANTITIES`), its value as published (a
number with its unit, or a range ``low``-``high``), the number of canopies of the system
observed, the vehicle or test, the citation, where in the source the number stands, and
whether it was read in the source itself (``second_hand = false``) or only where another
text quotes it (``second_hand = true``, with that text in ``seen_in``).

:func:`load_observations` reads and validates it (or a file of the same form) and returns
an immutable :class:`ObservationTable`; :meth:`ObservationTable.to_pandas` gives the
table with the published units or converted to US or SI units.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import resources

from chutedyn.base.errors import ChutedynError
from chutedyn.base.files import read_toml
from chutedyn.base.units import (
    DEFAULT_UNITS,
    checked_quantity,
    from_si,
    quantity,
    unit_label,
)

#: Quantities an observation may give: name -> (kind of quantity, description).
QUANTITIES: dict[str, tuple[str, str]] = {
    "pendulum_observed": ("dimensionless", "pendulum motion seen (1) or not seen (0)"),
    "swing_amplitude": ("angle", "amplitude of the capsule's swing from the vertical"),
    "swing_period": ("time", "period of the capsule's swing"),
    "vz_frequency_ratio": ("dimensionless", "frequency of the vertical-velocity oscillation "
                                            "over the swing frequency"),
    "descent_rate_during_swing": ("velocity", "mean descent rate during the swing"),
    "descent_rate_test_average": ("velocity", "descent rate averaged over the whole test"),
    "descent_rate": ("velocity", "steady descent rate"),
    "descent_rate_limit": ("velocity", "largest descent rate allowed (a requirement)"),
    "canopy_oscillation": ("angle", "average oscillation angle of a single canopy"),
}

#: Keys of an ``[[observation]]`` entry that must be present.
REQUIRED = ("id", "quantity", "canopies", "vehicle", "source", "second_hand")

#: Keys that may be present (text, empty where unknown or unconfirmed).
OPTIONAL = ("value", "low", "high", "source_id", "url", "where_in_source", "seen_in",
            "group", "note")

#: The shipped table's file name in the package's ``data`` folder.
SHIPPED = "flight_observations.toml"


@dataclass(frozen=True)
class Observation:
    """One published number and its source (values SI; published text kept).

    Attributes
    ----------
    id : str
        Unique name of the row.
    quantity : str
        One of :data:`QUANTITIES`.
    value : float
        The value in SI (rad, s, m/s, -); NaN for a range.
    low, high : float
        The ends of a published range in SI; NaN for a single value.
    published_unit : str
        The unit the source gives (``"deg"``, ``"ft/s"``, ``"mph"``; ``"-"`` if none).
    published : str
        The value as published, with its unit (``"24.5 deg"``, ``"10 deg to 40 deg"``).
    canopies : int
        Number of canopies of the system observed.
    vehicle : str
        The vehicle, test or canopy type.
    source : str
        The citation.
    source_id : str
        A report-server or catalogue number; empty if none.
    url : str
        Where the source was read; empty if not confirmed.
    where_in_source : str
        Section, page or table of the number in the source; empty where it could not be
        read there (then unconfirmed).
    second_hand : bool
        True if the number was read only where another text quotes it.
    seen_in : str
        That text (second-hand rows).
    group : str
        Rows compared with each other share a group (a mean during a swing and the same
        test's average); empty otherwise.
    note : str
        What the number means and what is not known about it.
    """

    id: str
    quantity: str
    value: float
    low: float
    high: float
    published_unit: str
    published: str
    canopies: int
    vehicle: str
    source: str
    source_id: str
    url: str
    where_in_source: str
    second_hand: bool
    seen_in: str
    group: str
    note: str

    @property
    def kind(self) -> str:
        """Kind of quantity (:data:`chutedyn.base.units.SI_UNITS`)."""
        return QUANTITIES[self.quantity][0]

    @property
    def is_range(self) -> bool:
        """Whether the source gives a range rather than one value."""
        return math.isnan(self.value)

    def in_units(self, units: str = "published") -> tuple[float, float, float, str]:
        """``(value, low, high, unit)`` as published (``"published"``) or in ``"us"`` or
        ``"si"`` units (angles in deg either way)."""
        if units == "published":
            convert = _published_converter(self.published_unit, self.kind)
            return (*(convert(v) for v in (self.value, self.low, self.high)),
                    self.published_unit)
        unit = unit_label(self.kind, units)
        return (*(float(from_si(v, self.kind, units)) for v in (self.value, self.low,
                                                                  self.high)), unit)


#: Columns of :meth:`ObservationTable.to_pandas`, in order.
COLUMNS = ("id", "quantity", "value", "low", "high", "unit", "canopies", "vehicle", "source",
           "source_id", "url", "where_in_source", "second_hand", "seen_in", "group", "note")


@dataclass(frozen=True, eq=False)
class ObservationTable:
    """An immutable table of :class:`Observation` rows, in file order.

    Attributes
    ----------
    rows : tuple of Observation
    path : str
        Where the table was read from.
    """

    rows: tuple[Observation, ...]
    path: str

    def __iter__(self) -> Iterator[Observation]:
        return iter(self.rows)

    def __len__(self) -> int:
        return len(self.rows)

    def __getitem__(self, id_: str) -> Observation:
        """The row named ``id_``."""
        for row in self.rows:
            if row.id == id_:
                return row
        raise KeyError(f"no observation {id_!r}; ids are {[r.id for r in self.rows]}")

    def select(self, quantity: str | None = None, canopies: int | None = None,
               second_hand: bool | None = None) -> tuple[Observation, ...]:
        """The rows of ``quantity``, with ``canopies`` canopies and of the given
        ``second_hand`` flag (``None``: any)."""
        return tuple(r for r in self.rows
                     if (quantity is None or r.quantity == quantity)
                     and (canopies is None or r.canopies == canopies)
                     and (second_hand is None or r.second_hand == second_hand))

    def groups(self) -> dict[str, tuple[Observation, ...]]:
        """``group -> rows`` of every non-empty group, in file order."""
        out: dict[str, list[Observation]] = {}
        for row in self.rows:
            if row.group:
                out.setdefault(row.group, []).append(row)
        return {k: tuple(v) for k, v in out.items()}

    def to_records(self, units: str = "published") -> list[dict]:
        """One dict per row with the :data:`COLUMNS` keys; numbers in ``units``
        (``"published"``, ``"us"`` or ``"si"``), ``None`` where a row has none."""
        out = []
        for r in self.rows:
            value, low, high, unit = r.in_units(units)
            rec = {name: getattr(r, name) for name in COLUMNS if hasattr(r, name)}
            rec.update(value=_none(value), low=_none(low), high=_none(high), unit=unit)
            out.append({name: rec[name] for name in COLUMNS})
        return out

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready ``{"path", "observations"}``: the table's file and one record per row
        (:meth:`to_records`) with its numbers in unit system ``units`` (``"us"``, ``"si"``,
        or ``"published"``: each row in its source's unit)."""
        return {"path": self.path, "observations": self.to_records(units)}

    def to_pandas(self, units: str = "published"):
        """A :class:`pandas.DataFrame`, one row per observation, columns :data:`COLUMNS`
        (``value``, ``low``, ``high`` in the row's ``unit``; NaN where none)."""
        import pandas as pd

        df = pd.DataFrame(self.to_records(units), columns=list(COLUMNS))
        for name in ("value", "low", "high"):
            df[name] = df[name].astype(float)
        df.attrs["path"] = self.path
        return df


def load_observations(path=None) -> ObservationTable:
    """Read and validate a table of observations (module docstring).

    Parameters
    ----------
    path : str or Path, optional
        A TOML file of ``[[observation]]`` entries; default the shipped table.

    Returns
    -------
    ObservationTable

    Raises
    ------
    ChutedynError
        If the file cannot be read, is not UTF-8 TOML, or an entry has a missing or
        unknown key, an unknown quantity, a value of the wrong unit, a range whose low end
        is above its high end, a number of canopies that is not a whole number >= 1, no
        source, a second-hand number without ``seen_in``, or an id used twice; the message
        names the file, the entry, the key, the value and what is allowed.
    """
    if path is None:
        resource = resources.files("chutedyn").joinpath("data", SHIPPED)
        doc, where = tomllib.loads(resource.read_text(encoding="utf-8")), f"the shipped {SHIPPED}"
    else:
        doc, _ = read_toml(path)
        where = str(path)
    extra = sorted(set(doc) - {"observation"})
    if extra:
        raise ChutedynError(f"{where}: unknown key {extra[0]!r}; the file holds only "
                            f"[[observation]] entries")
    entries = doc.get("observation")
    if not isinstance(entries, list) or not entries:
        raise ChutedynError(f"{where}: no [[observation]] entries")
    rows, seen = [], set()
    for k, entry in enumerate(entries, start=1):
        row = _observation(entry, f"{where}, observation {k}")
        if row.id in seen:
            raise ChutedynError(f"{where}, observation {k}: id = {row.id!r} is used twice; "
                                f"each id must be unique")
        seen.add(row.id)
        rows.append(row)
    return ObservationTable(tuple(rows), where)


def _observation(entry: dict, where: str) -> Observation:
    if not isinstance(entry, dict):
        raise ChutedynError(f"{where}: expected a table of keys")
    if isinstance(entry.get("id"), str) and entry["id"]:
        where = f"{where} ({entry['id']})"
    unknown = sorted(set(entry) - set(REQUIRED) - set(OPTIONAL))
    if unknown:
        raise ChutedynError(f"{where}: unknown key {unknown[0]!r}; allowed keys are "
                            f"{', '.join(REQUIRED + OPTIONAL)}")
    for key in REQUIRED:
        if key not in entry:
            raise ChutedynError(f"{where}: missing key {key!r}")
    for key in (*REQUIRED, *OPTIONAL):
        if key in ("value", "low", "high", "canopies", "second_hand") or key not in entry:
            continue
        if not isinstance(entry[key], str):
            _refuse(where, key, entry[key], "text (a string)")
    for key in ("id", "vehicle", "source"):
        if not entry[key].strip():
            _refuse(where, key, entry[key], "non-empty text")
    name = entry["quantity"]
    if name not in QUANTITIES:
        _refuse(where, "quantity", name, f"one of {', '.join(QUANTITIES)}")
    kind = QUANTITIES[name][0]
    canopies = entry["canopies"]
    if isinstance(canopies, bool) or not isinstance(canopies, int) or canopies < 1:
        _refuse(where, "canopies", canopies, "a whole number >= 1")
    second = entry["second_hand"]
    if not isinstance(second, bool):
        _refuse(where, "second_hand", second, "true or false")
    seen_in = entry.get("seen_in", "")
    if second and not seen_in.strip():
        _refuse(where, "seen_in", seen_in, "the text that quotes the number (second_hand = "
                                           "true)")
    has_value = "value" in entry
    has_range = "low" in entry or "high" in entry
    if has_value == has_range or (has_range and not ("low" in entry and "high" in entry)):
        raise ChutedynError(f"{where}: give either value, or both low and high")
    numbers, units = {}, set()
    for key in ("value", "low", "high"):
        if key in entry:
            numbers[key], unit = _number(where, key, entry[key], kind)
            units.add(unit)
    if len(units) > 1:
        raise ChutedynError(f"{where}: low and high are in different units "
                            f"({', '.join(sorted(units))}); write both in one unit")
    if has_range and not numbers["low"] <= numbers["high"]:
        _refuse(where, "low", entry["low"], f"at most high = {entry['high']!r}")
    if name == "pendulum_observed" and numbers.get("value") not in (0.0, 1.0):
        _refuse(where, "value", entry["value"], "1 (seen) or 0 (not seen)")
    published = (_text(entry["value"]) if has_value
                 else f"{_text(entry['low'])} to {_text(entry['high'])}")
    nan = float("nan")
    return Observation(
        id=entry["id"], quantity=name, value=numbers.get("value", nan),
        low=numbers.get("low", nan), high=numbers.get("high", nan),
        published_unit=units.pop(), published=published, canopies=canopies,
        vehicle=entry["vehicle"], source=entry["source"],
        source_id=entry.get("source_id", ""), url=entry.get("url", ""),
        where_in_source=entry.get("where_in_source", ""), second_hand=second,
        seen_in=seen_in, group=entry.get("group", ""), note=entry.get("note", ""))


def _number(where: str, key: str, raw, kind: str) -> tuple[float, str]:
    """``(SI value, published unit)`` of one number of an entry."""
    value = checked_quantity(raw, kind, f"{where}: {key}", finite=True)
    if isinstance(raw, str):
        q = quantity(raw)
        unit = f"{q.units:~}" if hasattr(q, "units") and not q.unitless else "-"
    else:
        unit = "-"
    return value, unit.replace(" ", "")


def _published_converter(unit: str, kind: str):
    """SI -> the published unit, for one unit string of :func:`_number`."""
    if unit == "-":
        return float
    from chutedyn.base.units import SI_UNITS, ureg

    factor = float(ureg.Quantity(1.0, SI_UNITS[kind] or "").to(unit).magnitude)
    return lambda v: float(v) * factor


def _text(raw) -> str:
    return raw if isinstance(raw, str) else f"{raw:g}"


def _none(v: float):
    return None if math.isnan(v) else v


def _refuse(where: str, key: str, value, allowed: str):
    raise ChutedynError(f"{where}: {key} = {value!r} is not allowed: must be {allowed}")
