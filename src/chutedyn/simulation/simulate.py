"""One entry point for every model: :func:`simulate` returns a :class:`Simulation`.

Models (:data:`chutedyn.model.options.MODELS`):

- ``"dumbbell"``: the nonlinear planar dumbbell (Eqs. 13, 16-19, 22) with the
  aerodynamics at the instantaneous state (:mod:`chutedyn.simulation.dumbbell`);
- ``"reduced"``: the paper's reduced dumbbell (Eq. 29 with Eq. 13, A_x = W_tot, A_z of
  Eq. 26), the black curves of Figs. 11-12;
- ``"multibody"``: a capsule (particle or rigid body) under N canopies on elastic risers
  (:mod:`chutedyn.simulation.multibody`, docs/multibody.md).

Each takes the same :class:`~chutedyn.model.options.ModelOptions` (what is flown),
:class:`~chutedyn.model.options.SolverOptions` (how it is integrated; a setting left ``None``
takes the model's default: rtol = atol = 1e-10 with DOP853 for the dumbbells, 1e-6 with
the compiled DOPRI5 for the multibody model) and :class:`~chutedyn.model.options.InitialCondition`
(B* at 4,500 ft, theta = 0, theta_dot = 0.02 rad/s at the model's trim velocity by
default, Sec. IV.B), and writes the same columns for the same quantity, in SI
(:mod:`chutedyn.model.outputs`):

============================  ==========================================================
``r_PL_n1``, ``v_PL_n3``, ...  position and velocity of the capsule P_L in N (n1 the
                               paper's west, n2 north in 3-D, n3 down)
``r_PC_*``, ``v_PC_*``         the canopy point P_C (the multibody canopies' centroid;
                               each canopy ``PC1`` ... ``PCN``)
``r_Q_*``, ``v_Q_*``           the pivot point Q (Eq. 41)
``r_Bstar_*``, ``v_Bstar_*``   the mass centre B*
``h_PL``                       the capsule's altitude
``theta``, ``theta_dot``       signed swing angle in the pendulum plane (Table 1), rate
``swing``, ``swing_rate``      the P_C-P_L line's angle from the vertical (>= 0), rate
``alpha_PC``, ``q_PC``         angle of attack and dynamic pressure at P_C (dumbbells;
                               ``alpha_PCi``, ``q_PCi`` per multibody canopy)
``A_x``, ``A_z``               parachute forces (dumbbells, Eqs. 17-19, 26)
``T_i``, ``l_i``               tension and length of riser i (multibody)
============================  ==========================================================

Output size: a run's rows (every ``dt_out`` up to the end) times its columns is checked
against :data:`chutedyn.base.limits.MAX_BYTES` before it starts.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import TimeSeries, jsonable
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.model.choices import DEFAULT_UNTIL
from chutedyn.model.options import MODELS, InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.outputs import Landing
from chutedyn.model.params import Scenario

if TYPE_CHECKING:
    from chutedyn.simulation.multibody.deployment import DeploymentLoads


@dataclass(frozen=True, eq=False)
class Simulation:
    """A simulated descent, whatever the model.

    Attributes
    ----------
    model : str
        One of :data:`chutedyn.model.options.MODELS`.
    landing : Landing or None
        Ground-contact conditions of the capsule (``None`` if the run ended in the air).
    meta : mapping
        Scenario, model and solver settings, solver statistics.
    series : TimeSeries
        The time history (module docstring), built on first access (for the multibody
        model it costs more than the run).
    build : callable
        What ``series`` calls, once, to build the time history.
    loads : DeploymentLoads or None
        The riser loads per canopy and stage of a multibody run with a [deployment]
        section (:class:`chutedyn.simulation.multibody.deployment.DeploymentLoads`).
    """

    model: str
    landing: Landing | None
    meta: Mapping
    build: Callable[[], TimeSeries] = field(repr=False)
    loads: DeploymentLoads | None = None

    @cached_property
    def series(self) -> TimeSeries:
        """The time history, built once on first access."""
        return self.build()

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready ``{"model", "landing", "meta"}`` in unit system ``units``: the
        landing as :meth:`Landing.to_dict` (``None`` if the run ended in the air), and
        ``"loads"`` after a deployment (:meth:`DeploymentLoads.to_dict`). The time
        history is :meth:`to_pandas` (or ``series.to_dict(units)``), not repeated here."""
        out = {"model": self.model,
               "landing": self.landing.to_dict(units) if self.landing is not None else None,
               "meta": jsonable(self.meta)}
        if self.loads is not None:
            out["loads"] = self.loads.to_dict(units)
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """The time history as a :class:`pandas.DataFrame` (:meth:`TimeSeries.to_pandas`)."""
        return self.series.to_pandas(units)

    def to_xarray(self, units: str = DEFAULT_UNITS):
        """The time history as an :class:`xarray.Dataset` (:meth:`TimeSeries.to_xarray`)."""
        return self.series.to_xarray(units)


def simulate(scenario: Scenario, model: str = "dumbbell", *,
             initial: InitialCondition | None = None, until=DEFAULT_UNTIL,
             options: ModelOptions | None = None,
             solver: SolverOptions | None = None, start: str = "trim") -> Simulation:
    """Simulate a descent of ``scenario`` with ``model`` (module docstring).

    Parameters
    ----------
    scenario : Scenario
        One case (:func:`chutedyn.preset`, :func:`chutedyn.load_scenario`); needs
        [flight], and for the multibody model [riser], [cluster] (and [capsule] for the
        rigid capsule).
    model : {"dumbbell", "reduced", "multibody"}
    initial : InitialCondition, optional
        The start; default ``InitialCondition()`` (Sec. IV.B at the trim velocity).
    until : "ground" or float
        Stop where the capsule reaches the ground (``landing`` is then set), or at this
        time [s].
    options : ModelOptions, optional
        Capsule, aerodynamics, density, wind; default ``ModelOptions()``.
    solver : SolverOptions, optional
        Tolerances, output spacing, ...; ``None`` settings take the model's defaults.
    start : {"trim", "line-stretch", "stage"}
        The multibody model's starting configuration: the open cluster's trim, that
        configuration at line stretch (risers taut and unloaded), or the steady descent
        reefed at the stage before the [deployment] section's ``first_stage``, at that
        stage's start (:func:`chutedyn.simulation.multibody.simulate.fly`). A scenario's
        [deployment] section is flown by the multibody model alone (docs/deployment.md).

    Returns
    -------
    Simulation

    Raises
    ------
    ChutedynError
        On an unknown model, a choice the model does not have (naming it, its value and
        what is allowed), an output that would not fit in memory, no steady descent, or
        an integration that stops (giving the time and the cause).
    """
    if model not in MODELS:
        raise ChutedynError(f"model = {model!r} is not allowed: must be one of "
                            f"{', '.join(map(repr, MODELS))}")
    options = options or ModelOptions()
    solver = (solver or SolverOptions()).for_model(model)
    initial = initial or InitialCondition()
    if model == "multibody":
        from chutedyn.simulation.multibody.simulate import fly

        run = fly(scenario, options, solver, initial, until, start=start)
        return Simulation(model, run.landing, run.meta, lambda: run.series, run.loads)
    if start != "trim" or scenario.deployment is not None:
        what = (f"start = {start!r}" if start != "trim" else "a [deployment] section")
        raise ChutedynError(f"{what} is not allowed for the {model} model: its canopies are "
                            "open from the start (the multibody model flies a deployment)")
    from chutedyn.simulation.dumbbell import fly

    series, landing = fly(scenario, model, options, solver, initial, until)
    return Simulation(model, landing, series.meta, lambda: series)
