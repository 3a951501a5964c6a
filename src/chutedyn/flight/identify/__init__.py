"""Flight-test reconstruction: period, damping, pendulum plane and pivot point from data.

Reads measured capsule and canopy trajectories (CSV or Parquet, local NED or WGS-84
latitude/longitude/altitude) and returns the quantities the paper speaks in: the swing
angle theta(t) of the capsule-cluster line and its pendulum plane, the period and damping
rate b of Eq. 30 from a damped-sinusoid fit of Eq. 33, the pivot distance L_L as the
point of the line with the least acceleration (Sec. III.G), and -- given the masses, L
and C_A of a scenario -- Eq. 41's prediction and C_N_alpha, (C_N_alpha_dot)_tot from
Eqs. 31-32 solved backwards. See ``docs/identify.md``.

Modules: :mod:`.columns` (column mapping), :mod:`.reading` (files), :mod:`.geodetic`
(WGS-84 to NED), :mod:`.swing` (theta and the plane), :mod:`.sinusoid` (fit),
:mod:`.smoothing` (gaps, outliers, derivatives), :mod:`.pivot_search` (L_L),
:mod:`.inversion` (Eqs. 31-32), :mod:`.result`, :mod:`.pipeline`, :mod:`.synthetic`
(test files from simulations), :mod:`.plots`.
"""

from pathlib import Path

from chutedyn.flight.identify.columns import BodyColumns, ColumnMap
from chutedyn.flight.identify.pipeline import identify, identify_file
from chutedyn.flight.identify.reading import Trajectory, read_trajectory
from chutedyn.flight.identify.result import IdentifyResult
from chutedyn.flight.identify.synthetic import synthetic_flight_data

#: The shipped simulated drop test (``benchmarks/make_drop_test.py`` writes it).
DROP_TEST = Path(__file__).resolve().parents[2] / "data" / "drop_test.csv"

#: The scenario of the drop test's test article.
DROP_TEST_SCENARIO = DROP_TEST.with_suffix(".toml")

__all__ = [
    "BodyColumns",
    "ColumnMap",
    "DROP_TEST",
    "DROP_TEST_SCENARIO",
    "IdentifyResult",
    "Trajectory",
    "identify",
    "identify_file",
    "read_trajectory",
    "synthetic_flight_data",
]
