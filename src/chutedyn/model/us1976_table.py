"""The US Standard Atmosphere 1976's density on the environment table's grid, shipped.

The multibody model tabulates the air density on a 5 m grid for its compiled core
(:func:`chutedyn.core.atmosphere.make_environment`). With the 1976 model that meant
importing ``ambiance`` (which imports ``scipy.optimize``, 0.15 to 0.25 s) and evaluating
it at every grid point in each process that builds a model, a Monte Carlo run among them.
The package ships those densities instead, ambiance's values on the grid
:func:`~chutedyn.core.atmosphere.us1976_grid` from -200 m to 81,020 m, as
``chutedyn/data/us1976_density.npy`` (float64, 130 kB). This module reads it (the core
reads no files) and writes it again from ambiance (:func:`write_us1976_table`); the tests
compare it with ambiance at every point, bit for bit.
"""

from __future__ import annotations

from functools import cache
from importlib import resources

import numpy as np

from chutedyn.core.atmosphere import table_grid, us1976_density, us1976_grid

#: The shipped table's file in ``chutedyn/data``.
US1976_FILE = "us1976_density.npy"


@cache
def us1976_table() -> tuple[float, float, np.ndarray]:
    """``(h0 [m], dh [m], rho [kg/m^3])``: the shipped 1976 density at ``h0 + dh k``
    (read-only; read once a process), as
    :func:`~chutedyn.core.atmosphere.make_environment`'s ``us1976`` takes it."""
    with resources.as_file(resources.files("chutedyn") / "data" / US1976_FILE) as path:
        rho = np.load(path, allow_pickle=False)
    rho.setflags(write=False)
    h0, dh, _n = us1976_grid()
    return h0, dh, rho


def write_us1976_table(path) -> None:
    """Write the table of :func:`us1976_table` to ``path`` from ambiance
    (:func:`~chutedyn.core.atmosphere.us1976_density` on :func:`us1976_grid`)."""
    np.save(path, us1976_density(table_grid(*us1976_grid())), allow_pickle=False)
