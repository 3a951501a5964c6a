"""Running the cluster study: each case flown with the multibody model, measured and
predicted."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from types import MappingProxyType

from chutedyn.base.errors import ChutedynError
from chutedyn.base.progress import Progress, no_progress
from chutedyn.base.results import readonly
from chutedyn.model.options import SolverOptions
from chutedyn.model.params import Scenario
from chutedyn.studies.clusters.curves import study_curves
from chutedyn.studies.clusters.design import DURATION, ClusterCase, ClusterGrid
from chutedyn.studies.clusters.measurement import Measured, measure
from chutedyn.studies.clusters.prediction import Prediction, predict
from chutedyn.studies.clusters.scenario import (
    cluster_initial,
    cluster_options,
    cluster_scenario,
    no_equilibrium,
)
from chutedyn.studies.clusters.table import ClusterStudy

#: Output spacing of the runs [s].
DT_OUT = 0.1

#: The integrator's own message when it stops: "... stopped at t = <time> s: <cause>".
_STOPPED = re.compile(r"stopped at t = ([-+0-9.eE]+) s")


def fly_case(base: Scenario, case: ClusterCase, duration: float = DURATION):
    """Fly ``case`` with :func:`chutedyn.simulate` (the multibody model) for ``duration``
    seconds; returns the :class:`~chutedyn.simulation.simulate.Simulation`."""
    from chutedyn.simulation.simulate import simulate

    return simulate(cluster_scenario(base, case), "multibody", initial=cluster_initial(case),
                    until=duration, options=cluster_options(case),
                    solver=SolverOptions(dt_out=DT_OUT))


def run_case(base: Scenario, case: ClusterCase, duration: float = DURATION):
    """Fly, measure and predict one case.

    Returns
    -------
    measured : Measured
        ``status`` holds the message if the run could not start or stopped early.
    prediction : Prediction
    history : (ndarray, ndarray) or None
        Time [s] and swing angle ``theta`` in the pendulum plane [rad] of the run
        (read-only).
    """
    history = None
    try:
        run = fly_case(base, case, duration)
    except ChutedynError as exc:
        text = no_equilibrium(exc) or str(exc)
        stop = _STOPPED.search(text)
        measured = Measured(text, float(stop.group(1)) if stop else math.nan)
        alpha = None
    else:
        measured = measure(run, duration)
        alpha = measured.trim_alpha
        history = (readonly(run.series.t), readonly(run.series["theta"]))
    try:
        prediction = predict(base, case, alpha)
    except ChutedynError:
        prediction = Prediction()
    return measured, prediction, history


def cluster_study(base: Scenario, grid: ClusterGrid | None = None, *,
                  progress: Progress = no_progress,
                  cases: Iterable[ClusterCase] | None = None) -> ClusterStudy:
    """Run the study: every case of ``grid`` (or ``cases``) flown, measured and predicted.

    Parameters
    ----------
    base : Scenario
        Its capsule and canopies (per canopy), [flight], [riser], [cluster].
    grid : ClusterGrid, optional
        The design (default :class:`ClusterGrid`); a grid without a base flyout flies the
        scenario's (:meth:`ClusterGrid.for_scenario`).
    progress : Progress, optional
        ``progress(done, total, case)`` after each case has run (:mod:`chutedyn.base.progress`).
    cases : iterable of ClusterCase, optional
        Instead of the grid's cases (a case without a flyout flies the scenario's).

    Returns
    -------
    ClusterStudy
    """
    grid = (grid or ClusterGrid()).for_scenario(base)
    todo = tuple(c.for_scenario(base) for c in (grid.cases() if cases is None else cases))
    measured, predicted, histories = [], [], {}
    for case in todo:
        m, p, h = run_case(base, case, grid.duration)
        measured.append(m)
        predicted.append(p)
        if h is not None:
            histories[case.key()] = h
        progress(len(measured), len(todo), case.label)
    return ClusterStudy(base, grid, todo, tuple(measured), tuple(predicted),
                        MappingProxyType(histories), study_curves(base, grid))
