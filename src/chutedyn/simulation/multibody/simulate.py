"""Fly the multibody model: trim, initial state, compiled integration, results.

:func:`fly` is what :func:`chutedyn.simulate` runs for ``model="multibody"``; the Monte
Carlo runner calls it directly for the landing record and the states, without the
derived time history.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from chutedyn.base.errors import ChutedynError, ChutedynWarning
from chutedyn.base.limits import check_output_grid
from chutedyn.base.results import TimeSeries, jsonable
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.model.choices import STARTS
from chutedyn.model.options import (
    InitialCondition,
    ModelOptions,
    SolverOptions,
    end_time,
    request_text,
)
from chutedyn.model.outputs import Landing
from chutedyn.model.params import Scenario, copy_with
from chutedyn.simulation.multibody import integrator
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.deployment import (
    DeploymentLoads,
    deployment_loads,
    fly_schedule,
)
from chutedyn.simulation.multibody.model import MultibodyModel, build_model
from chutedyn.simulation.multibody.outputs import (
    SPIN_WARNING_RATE,
    build_series,
    diagnostics,
    landing_record,
    series_width,
    spin_rate,
)
from chutedyn.simulation.multibody.physics import D_TENSION, integrate
from chutedyn.simulation.multibody.trim import Trim, at_line_stretch, initial_state, solve_trim

#: The integrator's status codes (:data:`.integrator.STATUS`), its event the ground contact.
STATUS = {**integrator.STATUS, 1: "the capsule reached the ground"}


@dataclass(frozen=True, eq=False)
class MultibodyRun:
    """A multibody run.

    Attributes
    ----------
    t : ndarray
        Output times [s]: every ``dt_out``, and the ground contact.
    states : ndarray, shape (len(t), state size)
        The state vector at ``t`` (SI, :mod:`.physics`).
    series : TimeSeries
        States and derived outputs (:mod:`.outputs`), built on first access (they cost
        more than the run itself; a Monte Carlo sample needs only ``landing``).
    landing : Landing or None
        Ground-contact conditions (``None`` if the run ended in the air).
    trim : Trim
        The steady descent the run started from.
    model : MultibodyModel
        The model flown (with a deployment schedule, its fill times as flown).
    meta : dict
        The series' metadata (model, options, solver status, accepted and rejected steps,
        right-hand side evaluations ``nfev``).
    loads : DeploymentLoads or None
        The riser loads per canopy and stage of a run with a [deployment] section.
    """

    t: np.ndarray
    states: np.ndarray
    landing: Landing | None
    trim: Trim
    model: MultibodyModel
    meta: dict
    loads: DeploymentLoads | None = None

    @cached_property
    def series(self) -> TimeSeries:
        """States and derived outputs (:func:`.outputs.build_series`), built once, on first
        access."""
        return build_series(self.model, self.t, self.states, self.meta)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready ``{"model", "landing", "trim", "meta"}`` in unit system ``units``
        (:meth:`Landing.to_dict`, ``None`` if the run ended in the air;
        :meth:`.trim.Trim.to_dict`), and ``"loads"`` (:meth:`.deployment.DeploymentLoads.to_dict`)
        after a deployment. The time history is :meth:`to_pandas`."""
        out = {"model": "multibody",
               "landing": self.landing.to_dict(units) if self.landing is not None else None,
               "trim": self.trim.to_dict(units), "meta": jsonable(self.meta)}
        if self.loads is not None:
            out["loads"] = self.loads.to_dict(units)
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """The time history as a :class:`pandas.DataFrame` (:meth:`TimeSeries.to_pandas`)."""
        return self.series.to_pandas(units)

    def to_xarray(self, units: str = DEFAULT_UNITS):
        """The time history as an :class:`xarray.Dataset` (:meth:`TimeSeries.to_xarray`)."""
        return self.series.to_xarray(units)


def prepare(scenario: Scenario, options: ModelOptions | None, initial: InitialCondition, *,
            compiled_trim: bool = False, start: str = "trim"):
    """Build, trim and place the model: ``(trim, y0)`` (``compiled_trim``:
    :func:`.trim.solve_trim`'s compiled solver; ``start``: :func:`fly`'s). The trim is
    the open canopies', or in a run from a stage the canopies' reefed at the stage before
    (:meth:`.model.MultibodyModel.steady_model`)."""
    return _prepared(scenario, options, initial, compiled_trim, start)[1:]


def _prepared(scenario, options, initial, compiled_trim, start):
    """``(the model to fly, its trim, y0)`` of :func:`prepare`."""
    if start not in STARTS:
        raise ChutedynError(f"start = {start!r} is not allowed: must be one of "
                            f"{', '.join(map(repr, STARTS))}")
    model = built_model(scenario, options, initial, start)
    trim = solve_trim(model.steady_model(), initial.altitude, compiled=compiled_trim)
    placed = at_line_stretch(trim) if start == "line-stretch" else trim
    y0 = initial_state(placed, altitude=initial.altitude, theta=initial.theta,
                       theta_dot=initial.theta_dot, velocity=initial.velocity,
                       cross_rate=initial.cross_rate)
    return copy_with(trim.model, {"P": model.P}), trim, y0


def built_model(scenario: Scenario, options: ModelOptions | None, initial: InitialCondition,
                start: str) -> MultibodyModel:
    """The model of a run from ``start`` (:func:`fly`), its environment table up to three
    riser lengths and 500 m above the start's ``initial.altitude``."""
    _check_first_stage(scenario, start)
    l_max = scenario.system.riser_length * 3
    return build_model(scenario, options, h_max=initial.altitude + l_max + 500.0)


def check_status(status: int, t_stop: float, ground: bool) -> None:
    """Raise ChutedynError for an integration that stopped (``status`` >= 2,
    :data:`STATUS`) or, in a run to the ``ground``, ended in the air."""
    if status >= 2:
        raise ChutedynError(f"multibody simulation stopped at t = {t_stop:.6g} s: "
                            f"{STATUS[status]}")
    if ground and status != 1:
        raise ChutedynError(f"the capsule did not reach the ground by t = {t_stop:.6g} s")


def _check_first_stage(scenario: Scenario, start: str) -> None:
    """Refuse a run from a stage without a [deployment] ``first_stage`` after the first,
    and such a ``first_stage`` with another start (ChutedynError)."""
    dep = scenario.deployment
    first = 1 if dep is None else dep.first_stage
    if start == "stage" and first == 1:
        raise ChutedynError("start = 'stage' is not allowed without a [deployment] section "
                            "whose first_stage is 2 or more (the stage the run begins at; "
                            "stage 1 begins at line stretch: start = 'line-stretch')")
    if start != "stage" and first > 1:
        raise ChutedynError(f"deployment.first_stage = {first} is not allowed with start = "
                            f"{start!r}: it is the stage a run from a stage begins at "
                            "(start = 'stage', --from stage); 1 for the other starts")


def fly(scenario: Scenario, options: ModelOptions, solver: SolverOptions,
        initial: InitialCondition, until, *, start: str = "trim") -> MultibodyRun:
    """Simulate the capsule and its N canopies.

    Parameters
    ----------
    scenario : Scenario
        Needs [flight], [riser], [cluster] (and [capsule] for the rigid capsule).
    options : ModelOptions
    solver : SolverOptions
        Filled in for the multibody model (:meth:`SolverOptions.for_model`).
    initial : InitialCondition
    until : "ground" or float
        Stop at ground contact, or at this time [s].
    start : {"trim", "line-stretch", "stage"}
        The open cluster's trim configuration (Sec. IV.B), or that configuration at line
        stretch, each riser taut at its unstretched length (:func:`.trim.at_line_stretch`),
        or the steady descent of the cluster reefed at the stage before the [deployment]
        section's ``first_stage``, at that stage's start; each placed and perturbed by
        ``initial``. A [deployment] section's stages start at ``t = 0`` from the first two,
        from ``first_stage`` on from the third (docs/deployment.md).

    Returns
    -------
    MultibodyRun

    Raises
    ------
    ChutedynError
        On invalid input, if no trim exists, or if the integration fails (the message
        gives the time and the cause).
    """
    model, trim, y0 = _prepared(scenario, options, initial, solver.trim == "compiled", start)
    t_end, ground = end_time(until, initial.altitude, trim.descent_rate)
    # the integrator's output, then the time history derived from it
    check_output_grid(request_text(ground, t_end, solver.dt_out), t_end, solver.dt_out,
                      y0.size + series_width(model))
    t, Y, status, t_stop, peak, counts, model, segments = _integrate(model, y0, t_end,
                                                                     solver, ground)
    check_status(status, t_stop, ground)
    options = model.options
    spin = spin_rate(model, t, Y)
    if spin > SPIN_WARNING_RATE:
        warnings.warn(
            f"the cluster turned about the vertical at a mean {math.degrees(spin):.3g} deg/s "
            f"over the run (more than {math.degrees(SPIN_WARNING_RATE):g} deg/s): with the "
            f"{options.aero!r} canopy curve at this flyout the cluster is not held in azimuth "
            f"(docs/multibody.md, 'Spin about the vertical')", ChutedynWarning, stacklevel=3)
    meta = {"model": "multibody", "scenario": scenario.name, "capsule": options.capsule,
            "aero": options.aero, "unsteady_form": options.unsteady_form,
            "density": options.density, "canopies": model.n,
            "apparent_mass": (f"k_a = {model.P[ph.P_KA]:g}, k_n = {model.P[ph.P_KN]:g}"
                              if options.apparent_mass else "off"),
            "rtol": solver.rtol, "atol": solver.atol, "status": STATUS[status],
            "flyout_deg": math.degrees(model.flyout), "kappa": model.kappa,
            "unsteady_derivative_s_per_rad": model.unsteady,
            "trim_glide_deg": math.degrees(trim.glide_angle),
            "spin_rate_deg_s": math.degrees(spin),
            **dict(zip(("accepted_steps", "rejected_steps", "nfev"), counts.tolist(),
                       strict=True))}
    landing = None
    if status == 1:
        rho_ground = float(model.environment.density(0.0))
        # the peak over the accepted steps and the output points between them
        peak = max(float(np.maximum.reduce(peak)), float(ph.peak_tension(Y, model.compiled)))
        landing = landing_record(model, t, Y, peak,
                                 trim.descent_rate_at(rho_ground))
    if start != "trim" or segments is not None:
        meta["start"] = start
    loads = None if segments is None else deployment_loads(
        model.P, segments, t, diagnostics(Y, model.compiled, t)[:, :, D_TENSION], trim.tension)
    return MultibodyRun(t, Y, landing, trim, model, meta, loads)


def _integrate(model: MultibodyModel, y0, t_end: float, solver: SolverOptions, ground: bool):
    """The compiled integration of ``model`` from ``y0``: :func:`.physics.integrate`'s
    ``(t, Y, status, t_stop, peak, counts)``, then the model flown and the deployment's
    segments (:func:`.deployment.fly_schedule`; ``None`` without a schedule)."""
    if model.deployed:
        t, Y, status, t_stop, peak, counts, P, segments = fly_schedule(
            model, y0, t_end, solver, ground)
        return t, Y, status, t_stop, peak, counts, copy_with(model, {"P": P}), segments
    return (*integrate(y0, model.compiled, 0.0, t_end, solver.dt_out, solver.rtol, solver.atol,
                       ground, min(0.01, solver.dt_out), solver.max_steps), model, None)
