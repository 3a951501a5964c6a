"""Published flight-test observations of cluster pendulum motion, and chutedyn beside them.

- :mod:`.observations`: the shipped table of published numbers (swing amplitude and
  period, the vertical-velocity oscillation, descent rates, single-canopy oscillation),
  each with its citation, where in the source it stands and whether it was read there or
  only quoted elsewhere (:func:`load_observations`);
- :mod:`.swingstats`: what a test reports of a swing, from a finished time history --
  whole swing periods, amplitude, the mean descent rate over them, the vertical
  velocity's oscillation at the swing frequency and twice it (:func:`swing_statistics`);
- :mod:`.comparison`: the linear period over the riser length, simulations started at the
  observed amplitude, and the amplitudes, beside the observations (:func:`compare`);
- :mod:`.plots`: the figures of docs/flight-tests.md.

``chutedyn observations`` runs it from the command line.
"""

from chutedyn.flight.comparison.comparison import (
    AmplitudeEntry,
    FlightTestComparison,
    ModelRun,
    PeriodCurve,
    compare,
    fly_swing,
    period_curve,
)
from chutedyn.flight.comparison.observations import (
    QUANTITIES,
    Observation,
    ObservationTable,
    load_observations,
)
from chutedyn.flight.comparison.swingstats import (
    SwingStatistics,
    descent_rate_between,
    harmonic_amplitudes,
    swing_statistics,
    window_mean,
)

__all__ = [
    "QUANTITIES",
    "AmplitudeEntry",
    "FlightTestComparison",
    "ModelRun",
    "Observation",
    "ObservationTable",
    "PeriodCurve",
    "SwingStatistics",
    "compare",
    "descent_rate_between",
    "fly_swing",
    "harmonic_amplitudes",
    "load_observations",
    "period_curve",
    "swing_statistics",
    "window_mean",
]
