"""Run the multibody model: trim, initial state, compiled integration, results.

:func:`simulate_multibody` is the model layer's entry point (the CLI's
``chutedyn simulate --model multibody`` calls it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import ChutedynError
from ..limits import check_duration, check_output_grid
from ..params import Scenario
from ..results import TimeSeries
from . import integrator
from .model import MultibodyModel, MultibodyOptions, build_model
from .physics import integrate
from .results import Landing, build_series
from .trim import Trim, initial_state, solve_trim

#: The integrator's status codes (:data:`.integrator.STATUS`), its event the ground contact.
STATUS = {**integrator.STATUS, 1: "the capsule reached the ground"}

#: What an initial condition's values may be.
_NUMBERS = (int, float)


@dataclass(frozen=True)
class InitialCondition:
    """Start of a run (SI): B* altitude, swing angle and rate, B* velocity.

    ``velocity`` is ``(v1, v3)`` of B* relative to the air [m/s] (Sec. IV.B's runs have no
    wind), or ``None`` for the trim velocity.
    """

    altitude: float
    theta: float = 0.0
    theta_dot: float = 0.0
    velocity: tuple | None = None

    def __post_init__(self):
        vals = (self.altitude, self.theta, self.theta_dot, *(self.velocity or ()))
        if not all(isinstance(v, _NUMBERS) and math.isfinite(v) for v in vals):
            raise ChutedynError(f"initial condition values must be finite numbers: {self}")
        if self.altitude <= 0:
            raise ChutedynError(f"initial altitude {self.altitude:.6g} m is not allowed: must "
                                "be > 0")
        if self.velocity is not None and len(self.velocity) != 2:
            raise ChutedynError("initial velocity is (v1, v3)")

    @classmethod
    def sec4b(cls, case: str) -> InitialCondition:
        """The paper's Sec. IV.B start of preset ``case``."""
        from ..presets import sec4b_start

        return cls(**sec4b_start(case))


@dataclass(frozen=True, eq=False)
class MultibodyResult:
    """A multibody run.

    Attributes
    ----------
    t : ndarray
        Output times [s]: every ``dt_out``, and the ground contact.
    states : ndarray, shape (len(t), state size)
        The state vector at ``t`` (SI, :mod:`.physics`).
    series : TimeSeries
        States and derived outputs (:mod:`.results`), built on first access (they cost
        more than the run itself; a Monte Carlo sample needs only ``landing``).
    landing : Landing or None
        Ground-contact conditions (``None`` if the run ended in the air).
    trim : Trim
        The steady descent the run started from.
    model : MultibodyModel
    counts : dict
        Accepted and rejected steps, right-hand side evaluations.
    meta : dict
        The series' metadata (model, options, solver status).
    """

    t: np.ndarray
    states: np.ndarray
    landing: Landing | None
    trim: Trim
    model: MultibodyModel
    counts: dict
    meta: dict

    @cached_property
    def series(self) -> TimeSeries:
        """States and derived outputs (:func:`.results.build_series`), built once, on first
        access."""
        return build_series(self.model, self.t, self.states, self.meta)


def prepare(scenario: Scenario, options: MultibodyOptions | None, initial: InitialCondition):
    """Build, trim and place the model: ``(trim, y0)``."""
    options = options or MultibodyOptions()
    l_max = scenario.system.riser_length * 3
    model = build_model(scenario, options, h_max=initial.altitude + l_max + 500.0)
    trim = solve_trim(model, initial.altitude, compiled=options.trim == "compiled")
    y0 = initial_state(trim, altitude=initial.altitude, theta=initial.theta,
                       theta_dot=initial.theta_dot, velocity=initial.velocity)
    return trim, y0


def simulate_multibody(scenario: Scenario, options: MultibodyOptions | None = None, *,
                       initial: InitialCondition, until="ground",
                       max_steps: int = 2_000_000) -> MultibodyResult:
    """Simulate the capsule and its N canopies.

    Parameters
    ----------
    scenario : Scenario
        Needs [flight], [riser], [cluster] (and [capsule] for the rigid capsule).
    options : MultibodyOptions, optional
    initial : InitialCondition
    until : "ground" or float
        Stop at ground contact, or at this time [s].
    max_steps : int
        Limit on integrator steps.

    Returns
    -------
    MultibodyResult

    Raises
    ------
    ChutedynError
        On invalid input, if no trim exists, or if the integration fails (the message
        gives the time and the cause).
    """
    options = options or MultibodyOptions()
    trim, y0 = prepare(scenario, options, initial)
    model = trim.model
    ground = until == "ground"
    if ground:
        t_end = 3.0 * initial.altitude / max(trim.descent_rate, 1e-3) + 120.0
    else:
        t_end = check_duration("until", until)
    what = (f"a descent of up to {t_end:.4g} s" if ground else f"until = {t_end:g} s") + \
        f" at dt_out = {options.dt_out:g} s"
    # the integrator's output, then the time history derived from it: about 3 values a state
    check_output_grid(what, t_end, options.dt_out, 3 * y0.size)
    t, Y, status, t_stop, peak, counts = integrate(
        y0, model.compiled, t_end, options.dt_out, options.rtol, options.atol, ground,
        min(0.01, options.dt_out), max_steps)
    if status >= 2:
        raise ChutedynError(f"multibody simulation stopped at t = {t_stop:.6g} s: "
                            f"{STATUS[status]}")
    if ground and status != 1:
        raise ChutedynError(f"the capsule did not reach the ground by t = {t_stop:.6g} s")
    meta = {"model": "multibody", "scenario": scenario.name, "capsule": options.capsule,
            "aero": options.aero, "density": model.options.density, "canopies": model.n,
            "rtol": options.rtol, "atol": options.atol, "status": STATUS[status],
            "flyout_deg": math.degrees(model.flyout), "kappa": model.kappa,
            "unsteady_derivative_s_per_rad": model.unsteady}
    landing = None
    if status == 1:
        rho_ground = float(model.environment.density(0.0))
        landing = Landing.from_states(model, t, Y, float(np.maximum.reduce(peak)),
                                      trim.descent_rate_at(rho_ground))
    stats = dict(zip(("accepted", "rejected", "evaluations"), counts.tolist(), strict=True))
    return MultibodyResult(t, Y, landing, trim, model, stats, meta)
