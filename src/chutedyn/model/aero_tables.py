"""Canopy coefficient tables from files: the shipped curves of Fig. 1 and CSV tables.

The numeric core (:mod:`chutedyn.core.aero_models`) reads no files: it parses a table's
text (:func:`~chutedyn.core.aero_models.parse_table`) and calibrates the analytic models
(:func:`~chutedyn.core.aero_models.canopy_model`). This module is the model layer's side:
it resolves a model name -- ``"linear"``, ``"cubic"``, a shipped table (:data:`TABLES`) or
the path of a CSV file -- reads the file and hands its text to the core.
"""

from __future__ import annotations

import math
from functools import cache, lru_cache
from importlib import resources
from pathlib import Path

from chutedyn.base.files import read_text

#: The canopy coefficient model every command and API entry point flies unless told
#: otherwise (:data:`chutedyn.model.options.DEFAULT_AERO`, defined here so that the command
#: line's parser reads it without importing the numeric libraries): the bounded ``cubic``
#: of :mod:`chutedyn.core.aero_models`, calibrated from [aero] -- the unstable equilibrium
#: at 0 and the stable trims of Fig. 1's solid curve, with ``|C_N|`` held inside the
#: shipped tables (:func:`cubic_ceiling`) beyond twice the trim. Runs that reproduce the
#: paper (Sec. IV, ``chutedyn reproduce``) name ``"linear"`` (Eq. 19).
DEFAULT_AERO = "cubic"
#: Forms of the canopies' unsteady term (``ModelOptions.unsteady_form``), and the default of
#: every command and of the API (docs/dumbbell.md, coefficient models).
UNSTEADY_FORMS = ("additive", "lag")
DEFAULT_UNSTEADY_FORM = "lag"

#: Shipped tables: name -> (file in chutedyn/data, description).
TABLES = {
    "stable": ("stable.csv", "stable canopy: C_N ~ 0 for |alpha| < 10 deg (Fig. 1, dashed)"),
    "unstable": ("unstable.csv", "unstable canopy: C_N = 0 at 0 and +/-20 deg (Fig. 1, solid)"),
}


#: The shipped capsule table (:func:`capsule_table`): file in chutedyn/data, description.
CAPSULE_TABLE = ("capsule.csv", "blunt capsule, heat shield first at 0 deg: C_A, C_N, C_m "
                 "against the angle of attack (shaped like an Apollo/Orion capsule; an "
                 "assumption, not measured data)")


@cache
def capsule_table():
    """The rigid capsule's aerodynamic table, shipped as ``chutedyn/data/capsule.csv``.

    Rows ``(alpha [rad], C_A, C_N, C_m)`` (read-only; parsed and checked by
    :func:`chutedyn.core.capsule_aero.parse_capsule_table`; its conventions are
    :mod:`chutedyn.core.capsule_aero`'s). The file's header says where its numbers come
    from: a shape like a blunt capsule's, chutedyn's assumption.
    """
    from chutedyn.core.capsule_aero import parse_capsule_table

    path = resources.files("chutedyn") / "data" / CAPSULE_TABLE[0]
    return parse_capsule_table(read_text(Path(str(path))), source=str(path))


def read_table(path):
    """Read a coefficient table (Fig. 1) from CSV: columns ``alpha [deg]``, ``C_N``, ``C_A``.

    Lines starting with ``#`` are comments; the first other line is the header.

    Parameters
    ----------
    path : str or pathlib.Path
        A CSV file, or the name of a shipped table (:data:`TABLES`).

    Returns
    -------
    chutedyn.core.aero_models.AeroModel
        The table model, named after the file.

    Raises
    ------
    ChutedynError
        If the file cannot be read or its content is not a valid table
        (:func:`chutedyn.core.aero_models.parse_table`).
    """
    from chutedyn.core.aero_models import parse_table  # the compiled core: imported when first used

    if str(path) in TABLES:
        path = resources.files("chutedyn") / "data" / TABLES[str(path)][0]
    path = Path(str(path))
    return parse_table(read_text(path), source=str(path), name=path.name)


def canopy_model(spec: str, trim_angle: float, normal_force_slope: float,
                 axial_force_coefficient: float, flyout: float):
    """One canopy's coefficient model in a cluster flown out by ``flyout`` [rad], and its
    ``kappa``: :func:`chutedyn.core.aero_models.canopy_model`, with a table read by name.

    Parameters
    ----------
    spec : str
        ``"linear"`` or ``"cubic"`` (calibrated from the [aero] values at the flyout), a
        shipped table name (:data:`TABLES`) or the path of a CSV table
        (:func:`read_table`), used as it is.
    trim_angle, normal_force_slope, axial_force_coefficient, flyout : float
        As :func:`chutedyn.core.aero_models.canopy_model` takes them (SI).

    Returns
    -------
    (AeroModel, float)
        The model and ``kappa`` (1 for a table).

    Raises
    ------
    ChutedynError
        If the table cannot be read, or the trim angle is not > 0 with a flyout.
    """
    from chutedyn.core import aero_models

    model = spec if spec in ("linear", "cubic") else read_table(spec)
    ceiling = None
    if spec == "cubic":
        psi = flyout
        ceiling = cubic_ceiling(math.acos(math.cos(trim_angle) * math.cos(psi)))
    return aero_models.canopy_model(model, trim_angle, normal_force_slope,
                                    axial_force_coefficient, flyout, c_n_max=ceiling)


def envelope(alpha):
    """The shipped tables' envelope: the larger ``|C_N|`` of ``stable`` and ``unstable``
    (:data:`TABLES`) at each angle of attack ``alpha`` [rad] (any shape)."""
    import numpy as np

    a = np.abs(np.asarray(alpha, dtype=float))
    return np.maximum(*(np.abs(_shipped(n)(a)[0]) for n in ("stable", "unstable")))


@cache
def _shipped(name: str):
    """The shipped table ``name``, read once."""
    return read_table(name)


@lru_cache(maxsize=256)
def cubic_ceiling(alpha_0: float) -> float:
    """The ``cubic`` model's ceiling ``C_N,max`` for trim angle ``alpha_0`` [rad]: the least
    of the shipped tables' :func:`envelope` over ``|alpha| >= 2 alpha_0``.

    Both tables interpolate linearly on their rows and hold their end values, so the
    envelope is piecewise linear: its least value beyond ``2 alpha_0`` lies at
    ``2 alpha_0``, at a row, or where the two curves cross, and those are the points
    compared. With it the bounded cubic (:mod:`chutedyn.core.aero_models`) never rises
    above the Fig. 1 shapes beyond twice its trim.
    """
    import numpy as np

    tables = [_shipped(n).table for n in ("stable", "unstable")]
    start = 2.0 * float(alpha_0)
    rows = np.unique(np.concatenate([t[:, 0] for t in tables]))
    points = [start, *rows[rows > start]]
    # crossings of the two tables' |C_N| on each row
    for lo, hi in zip(rows[:-1], rows[1:], strict=True):
        if hi <= start:
            continue
        (f_lo, g_lo), (f_hi, g_hi) = (envelope_pair(tables, lo), envelope_pair(tables, hi))
        d_lo, d_hi = f_lo - g_lo, f_hi - g_hi
        if d_lo * d_hi < 0:
            x = lo + (hi - lo) * d_lo / (d_lo - d_hi)
            if x > start:
                points.append(x)
    return float(np.min(envelope(np.array(points))))


def envelope_pair(tables, alpha):
    """``(|C_N| of the first table, |C_N| of the second)`` at one angle [rad]."""
    import numpy as np

    return tuple(abs(float(np.interp(alpha, t[:, 0], t[:, 1]))) for t in tables)
