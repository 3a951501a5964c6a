"""Units at the edge: parse quantities with pint, convert once to SI, format outputs.

Everything inside :mod:`chutedyn.core` is plain floats and arrays in SI units
(m, kg, s, N, rad). This module is the only place that knows about unit strings.

Two output unit systems are offered: ``"us"`` (US customary, the paper's: ft, slug,
lbf, s) and ``"si"`` (m, kg, N, s). Each physical *kind* of quantity has one display
unit per system, listed in :data:`DISPLAY_UNITS`: angles, angular rates and angular
accelerations are shown in degrees in both systems, angular frequencies in rad/s (the table
of every kind with its unit in each system is in the docs' "Model and conventions", Units).
"""

from __future__ import annotations

import functools
import math
import numbers
import pickle
import re
import sys
import tokenize

import numpy as np

from chutedyn.base.errors import ChutedynError

# the unit systems and the default of every output, re-exported here
from chutedyn.base.unit_systems import DEFAULT_UNITS, UNIT_SYSTEMS  # noqa: F401


def _import_pint():
    """pint, imported without its optional Dask support unless Dask is imported already.

    pint imports ``dask.base`` whenever Dask is installed (``pint.compat``, to wrap Dask
    arrays in quantities, which this package never does), and that costs 0.1 to 0.2 s of
    every command's start. While pint is imported, ``sys.modules["dask"]`` is ``None``,
    which Python's import system reads as "not installed"; the entry is then removed, so
    Dask itself (the Monte Carlo clusters) imports as usual afterwards. In a process that
    has imported Dask before this package, pint finds it and keeps its support.
    """
    if "pint" in sys.modules or "dask" in sys.modules:
        import pint
        return pint
    sys.modules["dask"] = None
    try:
        import pint
    finally:
        if sys.modules.get("dask", 0) is None:
            del sys.modules["dask"]
    return pint


pint = _import_pint()


def _make_registry() -> pint.UnitRegistry:
    """pint's default registry, its parsed definitions cached on disk.

    Parsing pint's definition files takes about 0.35 s at every start; with
    ``cache_folder=":auto:"`` (pint's user cache folder) later starts load the parsed
    definitions in about 0.04 s. Where the cache cannot be used (a read-only home, a
    file being written by another process) the definitions are parsed as without it.
    """
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except (OSError, EOFError, pickle.UnpicklingError):
        return pint.UnitRegistry()


ureg = _make_registry()
"""The package's one unit registry (pint)."""

#: SI unit of each kind of quantity (the unit of the numeric core).
SI_UNITS: dict[str, str] = {
    "length": "m",
    "area": "m**2",
    "mass": "kg",
    "force": "N",
    "acceleration": "m/s**2",
    "velocity": "m/s",
    "pressure": "Pa",
    "density": "kg/m**3",
    "time": "s",
    "frequency": "rad/s",
    "rate": "1/s",
    "angle": "rad",
    "angular_rate": "rad/s",
    "angular_acceleration": "rad/s**2",
    "per_angle": "1/rad",
    "time_per_angle": "s/rad",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "inertia": "kg*m**2",
    "dimensionless": "",
}

#: What a user reads of angles, in either unit system: degrees (the numeric core and
#: Python objects stay in radians). Angular frequencies (``frequency``) and slopes per
#: angle stay per radian, as in the paper.
_DEGREES = {"angle": "deg", "angular_rate": "deg/s", "angular_acceleration": "deg/s**2"}

#: Display unit of each kind of quantity in each output unit system.
DISPLAY_UNITS: dict[str, dict[str, str]] = {
    "si": {**SI_UNITS, **_DEGREES},
    "us": {
        **SI_UNITS,
        **_DEGREES,
        "length": "ft",
        "area": "ft**2",
        "mass": "slug",
        "force": "lbf",
        "acceleration": "ft/s**2",
        "velocity": "ft/s",
        "pressure": "lbf/ft**2",
        "density": "slug/ft**3",
        "stiffness": "lbf/ft",
        "damping": "lbf*s/ft",
        "inertia": "slug*ft**2",
    },
}

#: Short, human spelling of display units (for tables, JSON and column names).
_PRETTY = {
    "m**2": "m^2",
    "ft**2": "ft^2",
    "m/s**2": "m/s^2",
    "ft/s**2": "ft/s^2",
    "kg/m**3": "kg/m^3",
    "slug/ft**3": "slug/ft^3",
    "lbf/ft**2": "lbf/ft^2",
    "kg*m**2": "kg*m^2",
    "slug*ft**2": "slug*ft^2",
    "deg/s**2": "deg/s^2",
    "": "-",
}


def pretty_unit(unit: str) -> str:
    """Return the printable spelling of a pint unit string (``"ft**2"`` -> ``"ft^2"``)."""
    return _PRETTY.get(unit, unit)


def check_unit_system(units: str) -> str:
    """Validate an output unit system name; return it.

    Raises
    ------
    ChutedynError
        If ``units`` is not ``"us"`` or ``"si"``.
    """
    if units not in UNIT_SYSTEMS:
        raise ChutedynError(f"unit system {units!r} is not known; use one of {UNIT_SYSTEMS}")
    return units


def display_unit(kind: str, units: str) -> str:
    """Display unit (pint spelling) of quantity kind ``kind`` in unit system ``units``."""
    return DISPLAY_UNITS[check_unit_system(units)][kind]


def unit_label(kind: str, units: str = DEFAULT_UNITS) -> str:
    """The printable display unit of quantity kind ``kind`` in unit system ``units``
    (``"ft^2"``): what every column name, axis label and ``{"value", "unit"}`` pair shows."""
    return pretty_unit(display_unit(kind, units))


def from_si(value, kind: str, units: str):
    """Convert ``value`` (float or array) of kind ``kind`` from SI to unit system ``units``."""
    target = display_unit(kind, units)
    source = SI_UNITS[kind]
    if target == source:
        return value
    return ureg.Quantity(np.asarray(value, dtype=float), source).to(target).magnitude


class QuantityError(ValueError):
    """Raised by :func:`parse_quantity` with a message that says what is allowed."""


#: The one number at the start of a quantity's text: a decimal number with an optional
#: exponent, or nan/inf, with an optional sign.
_NUMBER = re.compile(r"\s*(?P<number>[+-]?\s*(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
                     r"|(?:nan|inf(?:inity)?)(?![\w.])))", re.IGNORECASE)

_ONE_NUMBER = "write one number, then at most one unit, e.g. '235 ft' or '0.85 1/rad'"


def quantity(text: str):
    """Read the text of one value: ONE number and at most one unit expression.

    The number comes first (``"235"``, ``"-5"``, ``"1e-3"``, ``".5"``, ``"nan"``), then,
    with or without a space, one unit expression (``"ft"``, ``"1/rad"``, ``"kg/m^3"``,
    ``"m/s**2"``). Text pint would read as something else than written is refused rather
    than guessed: a unit with no number (``"m"`` is not 1 m), several numbers (``"0.5.5"``
    is not 0.5 * .5; ``"2 * 3 m"``, ``"1/2 ft"``, ``"3 ft 2 in"``), a comma (``"1,5 m"`` is
    neither 1.5 m nor 15 m). The only numbers a unit expression may hold are exponents and
    the ``1`` of ``1/...``.

    pint evaluates integer arithmetic exactly, so a power such as ``"9**9**9 ft"`` would
    compute a number of 370 million digits. Text with a power is therefore first evaluated
    with every number as a float, where such a power overflows at once.

    Parameters
    ----------
    text : str
        A number with a unit (``"235 ft"``, ``"10deg"``) or a plain number (``"0.85"``).

    Returns
    -------
    pint.Quantity
        The value in the unit as written (dimensionless for a plain number).

    Raises
    ------
    QuantityError
        If the text is not one number and at most one unit expression, pint cannot read
        the unit, or a power in it is too large (beyond about 1e308).
    """
    if "**" in text or "^" in text:
        _check_powers(text)
    _check_comma(text)
    m = _NUMBER.match(text)
    if m is None:
        if text.strip() and _is_unit(text):
            raise QuantityError(f"it has a unit but no number; {_ONE_NUMBER}")
        raise QuantityError(f"it does not start with a number; {_ONE_NUMBER}")
    number = float(m.group("number").replace(" ", ""))
    rest = text[m.end():].strip()
    if not rest:
        return ureg.Quantity(number, "")
    if rest.startswith("*"):          # "2*m", "2 * m": the number times the unit
        rest = rest[1:].lstrip()
    elif rest.startswith("/"):        # "2/s": 2 per second
        rest = "1" + rest
    return number * unit(rest, _what="value")


def unit(text: str, _what: str = "unit"):
    """Read the text of a unit alone (``"ft"``, ``"1/rad"``, ``"kg/m^3"``, ``"ft/s"``).

    The path for text that is legitimately a bare unit (a column header's ``[unit]``, a
    command-line option naming a unit); never used for values, whose text needs a number
    (:func:`quantity`). A unit expression holds names, ``*``, ``/``, powers (``**``,
    ``^``) and parentheses; its only numbers are exponents and the ``1`` of ``1/...``.

    Parameters
    ----------
    text : str
        The unit expression.

    Returns
    -------
    pint.Quantity
        One of the unit (magnitude 1 for a plain unit).

    Raises
    ------
    QuantityError
        If the text is empty, holds a number other than an exponent or the ``1`` of
        ``1/...``, pint cannot read it, or a power in it is too large.
    """
    if not isinstance(text, str) or not text.strip():
        raise QuantityError("it has no unit")
    if "**" in text or "^" in text:
        _check_powers(text)
    _check_comma(text)
    _check_unit_numbers(text, _what)
    try:
        q = ureg.Quantity(text)
    except Exception as exc:  # pint raises several kinds of errors on bad text
        raise QuantityError(
            f"cannot read {text.strip()!r} as a unit ({exc.__class__.__name__})") from None
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(q, "")
    return q


def _check_comma(text: str) -> None:
    if "," in text:  # pint drops commas: "1,5 m" would be 15 m
        raise QuantityError("a comma is neither a decimal point nor a thousands separator "
                            "here; write e.g. '1.5 m' or '10563 ft^2'")


def _unit_tokens(text: str):
    from pint.pint_eval import tokenizer
    from pint.util import string_preprocessor

    return [t for t in tokenizer(string_preprocessor(text))
            if t.type not in (tokenize.NEWLINE, tokenize.ENDMARKER, tokenize.NL)]


def _check_unit_numbers(text: str, what: str) -> None:
    """Refuse a number in a unit expression other than an exponent or a leading ``1/``."""
    try:
        tokens = _unit_tokens(text)
    except Exception as exc:  # tokenize.TokenError on unbalanced parentheses
        raise QuantityError(
            f"cannot read {text.strip()!r} as a unit ({exc.__class__.__name__})") from None
    for i, tok in enumerate(tokens):
        if tok.type != tokenize.NUMBER:
            continue
        before = [t.string for t in tokens[max(i - 3, 0):i]]
        while before and before[-1] in ("-", "+", "("):
            before.pop()
        exponent = bool(before) and before[-1] == "**"
        after = tokens[i + 1].string if i + 1 < len(tokens) else ""
        prev = tokens[i - 1].string if i else ""
        numerator = tok.string == "1" and after == "/" and prev in ("", "(")
        if not (exponent or numerator):
            if what == "value":
                raise QuantityError(f"it holds more than one number; {_ONE_NUMBER} "
                                    "(arithmetic is not read)")
            raise QuantityError(f"a unit holds no number other than an exponent or the 1 of "
                                f"1/..., not {tok.string!r}; e.g. 'ft', '1/rad', 'kg/m^3'")


def _is_unit(text: str) -> bool:
    """Whether ``text`` reads as a unit expression (for the message on a missing number)."""
    try:
        unit(text)
    except QuantityError:
        return False
    return True


def _check_powers(text: str) -> None:
    """Raise :class:`QuantityError` if ``text`` with float numbers is not finite."""
    from pint.pint_eval import tokenizer
    from pint.util import string_preprocessor

    tokens = []
    try:
        for tok in tokenizer(string_preprocessor(text)):
            if tok.type == tokenize.NUMBER:
                tokens.append((tok.type, repr(_float_literal(tok.string))))
            elif tok.type == tokenize.NAME and tok.string.lower() in ("nan", "inf", "infinity"):
                tokens.append((tokenize.NUMBER, "1.0"))  # not a power: checked as a value
            else:
                tokens.append((tok.type, tok.string))
        q = ureg.Quantity(tokenize.untokenize(tokens))
        finite = math.isfinite(float(getattr(q, "magnitude", q)))
    except (OverflowError, ZeroDivisionError):
        finite = False
    except Exception as exc:  # pint raises several kinds of errors on bad text
        raise QuantityError(f"cannot read it as a number with a unit "
                            f"({exc.__class__.__name__})") from None
    if not finite:
        raise QuantityError("a power in it is too large to evaluate (the value, or a part "
                            "of it, is beyond 1e308)")


def _float_literal(text: str) -> float:
    try:
        return float(text)
    except ValueError:  # 0x.., 0o.., 0b.. literals
        return float(int(text, 0))


def parse_quantity(raw, kind: str) -> float:
    """Parse a configuration value of kind ``kind`` and return it in SI units.

    Parameters
    ----------
    raw : str, pint.Quantity, int or float
        A string holding a number and a unit (``"235 ft"``, ``"71.63 m"``,
        ``"0.85 1/rad"``), a pint quantity (of any registry; an array is converted
        element-wise), or a bare number for dimensionless kinds.
    kind : str
        A key of :data:`SI_UNITS`.

    Returns
    -------
    float or numpy.ndarray
        The value in the SI unit of ``kind`` (an array for a pint quantity of an array).

    Raises
    ------
    QuantityError
        If the text is not a quantity, has no unit where one is needed, or has the
        wrong dimension.
    """
    si_unit = SI_UNITS[kind]
    if isinstance(raw, bool):
        raise QuantityError("a boolean is not a quantity")
    if isinstance(raw, numbers.Real):
        if kind == "dimensionless":
            return float(raw)
        raise QuantityError(f"a bare number has no unit; write it with a unit of {_expected(kind)}")
    if isinstance(raw, pint.Quantity):
        return _in_si(raw, kind)
    if not isinstance(raw, str):
        example = "a number" if kind == "dimensionless" else \
            f"a string such as '1.0 {pretty_unit(si_unit)}'"
        raise QuantityError(f"expected {example}")
    return _text_in_si(raw, kind)


def checked_quantity(raw, kind: str, where: str, *, finite: bool = False, forms: str = "",
                     error: type[ChutedynError] = ChutedynError):
    """The SI value of an input value (:func:`parse_quantity`), or a refusal naming it.

    The one reader of a dimensional value for the scenario files, the Monte Carlo
    distributions, the flight-test observations and the start and options of a run.

    Parameters
    ----------
    raw : str, pint.Quantity, int or float
        The value as given (``"235 ft"``; a bare number for dimensionless kinds).
    kind : str
        A key of :data:`SI_UNITS`.
    where : str
        What names the value in a refusal: the file and the key
        (``"s.toml: system.riser_length"``) or the argument (``"InitialCondition.altitude"``).
    finite : bool
        Refuse a value that is not finite (nan, inf).
    forms : str
        The forms the value may take, added to a refusal of its text or unit
        (``"text such as '4500 ft' or a pint quantity"``).
    error : type
        The :class:`~chutedyn.base.errors.ChutedynError` raised
        (:class:`~chutedyn.base.errors.ConfigError` for a file).

    Returns
    -------
    float or numpy.ndarray
        The value in the SI unit of ``kind``.

    Raises
    ------
    ChutedynError
        ``"{where} = {raw!r}: {why}"`` (and ``"; give {forms}"``) if the value is not a
        quantity of ``kind``; ``"{where} = {raw!r} is not allowed: must be a finite
        number"`` if ``finite`` and it is not.
    """
    try:
        value = parse_quantity(raw, kind)
    except QuantityError as exc:
        raise error(f"{where} = {raw!r}: {exc}" + (f"; give {forms}" if forms else "")) from None
    if finite and not np.all(np.isfinite(value)):
        raise error(f"{where} = {raw!r} is not allowed: must be a finite number")
    return value


@functools.lru_cache(maxsize=8192)
def _text_in_si(text: str, kind: str) -> float:
    """:func:`parse_quantity` of a string, remembered: a scenario's values are read again
    each time a preset or a file is loaded, and reading one with pint takes about 0.3 ms.
    A refusal is not remembered (the error is raised again)."""
    return _in_si(quantity(text), kind)


def parse_unit(text: str, kind: str) -> float:
    """The SI value of one unit of kind ``kind``: the factor that converts numbers in it.

    For text that is legitimately a unit alone (a column header's ``[unit]``, a
    command-line option naming a unit); values go through :func:`parse_quantity`.

    Parameters
    ----------
    text : str
        A unit expression (``"ft"``, ``"kn"``, ``"1/rad"``, ``"kg/m^3"``).
    kind : str
        A key of :data:`SI_UNITS`.

    Returns
    -------
    float
        One ``text`` in the SI unit of ``kind`` (``0.3048`` for ``"ft"``, kind length).

    Raises
    ------
    QuantityError
        If the text is not a unit expression (:func:`unit`) or not a unit of ``kind``.
    """
    return _in_si(unit(text), kind)


def _in_si(q, kind: str):
    """The magnitude of pint quantity ``q`` in the SI unit of ``kind``, its unit checked."""
    si_unit = SI_UNITS[kind]
    if kind == "dimensionless":
        if not q.dimensionless or "radian" in str(q.units) or "degree" in str(q.units):
            raise QuantityError("expected a plain number")
        return _magnitude(q.to(""))
    if q.unitless and si_unit:
        raise QuantityError(f"it has no unit; write it with a unit of {_expected(kind)}")
    if not q.is_compatible_with(si_unit):
        raise QuantityError(f"its unit {q.units:~} is not a unit of {_expected(kind)}")
    if kind in ("angle", "per_angle", "time_per_angle", "angular_rate", "frequency"):
        # radian is dimensionless in pint; insist that an angle unit is written
        text = str(q.units)
        if not any(a in text for a in ("radian", "degree", "arcminute", "arcsecond",
                                        "revolution", "turn", "gradian")):
            raise QuantityError(f"it needs an angle unit, e.g. {pretty_unit(si_unit)}")
    return _magnitude(q.to(si_unit))


def _magnitude(q):
    """The magnitude of pint quantity ``q``: a float, or a read-only float array."""
    m = q.magnitude
    if np.ndim(m) == 0:
        return float(m)
    arr = np.array(m, dtype=float)
    arr.setflags(write=False)
    return arr


_EXPECTED = {
    "length": "length (e.g. ft, m)",
    "area": "area (e.g. ft^2, m^2)",
    "mass": "mass (e.g. slug, kg)",
    "force": "force (e.g. lbf, N)",
    "acceleration": "acceleration (e.g. ft/s^2, m/s^2)",
    "velocity": "velocity (e.g. ft/s, m/s)",
    "pressure": "pressure (e.g. lbf/ft^2, Pa)",
    "density": "density (e.g. slug/ft^3, kg/m^3)",
    "time": "time (e.g. s)",
    "frequency": "angular frequency (e.g. rad/s)",
    "rate": "rate (e.g. 1/s)",
    "angle": "angle (e.g. deg, rad)",
    "angular_rate": "angular rate (e.g. rad/s, deg/s)",
    "angular_acceleration": "angular acceleration (e.g. rad/s^2)",
    "per_angle": "per angle (e.g. 1/rad, 1/deg)",
    "time_per_angle": "time per angle (e.g. s/rad)",
    "stiffness": "stiffness (e.g. lbf/ft, N/m)",
    "damping": "damping (e.g. lbf*s/ft, N*s/m)",
    "inertia": "moment of inertia (e.g. slug*ft^2, kg*m^2)",
}


def _expected(kind: str) -> str:
    return _EXPECTED.get(kind, kind)


def format_si(value_si: float, kind: str, units: str = DEFAULT_UNITS, digits: int = 6) -> str:
    """Format an SI value as ``"<number> <unit>"`` in unit system ``units`` (for TOML output)."""
    v = float(from_si(value_si, kind, units))
    unit = display_unit(kind, units)
    if not unit:
        return f"{v:.{digits}g}"
    if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
        num = f"{int(v)}"
    else:
        num = f"{v:.{digits}g}"
    return f"{num} {pretty_unit(unit)}"
