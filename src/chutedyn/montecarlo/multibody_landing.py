"""The multibody descent to the ground as a Monte Carlo runner.

Each sample flies the multibody model as :func:`chutedyn.simulate` does and nothing else:
the runner only turns the map inputs into the model's frame and its results into landing
quantities. A descent from the trim is
:func:`chutedyn.simulation.multibody.touchdown.descend` (trim, start, compiled integration
and the touchdown's measures in two compiled calls, no time history); a run from line
stretch is :func:`chutedyn.simulation.multibody.simulate.fly`.

- **Start**: the sample's scenario trimmed at ``altitude`` (the altitude of the system's
  mass centre B*, :class:`~chutedyn.InitialCondition`), turned by
  ``initial_swing_angle`` about n2 and spun at ``initial_swing_rate`` about n2 and at
  ``initial_cross_rate`` about n1 (out of the swing plane: with both, the swing cones),
  at the trim velocity through the air; a [deployment] section is not flown (the canopies
  are open: the descent only). A runner built with ``start="line-stretch"``
  (``multibody-deployment``) starts instead at line stretch at ``line_stretch_speed`` and
  flies the section's stages, drawn per sample (:mod:`.opening`), to touchdown.
- **Frame** (:mod:`.landing_frame`): n1 points to ``swing_azimuth`` (n1 west is the
  multibody model's CAPDYN/FAST axes), n2 90 deg clockwise from it, n3 down; the ground
  is the plane h = 0 (sea level of the US Standard Atmosphere 1976).
- **Wind** (docs/montecarlo.md, "Real winds"): a study gives either a steady wind,
  ``wind_speed`` from ``wind_direction``, the constant air velocity ``(w . n1, w . n2, 0)``
  in N, or ``wind_profile``, a sounding drawn from a folder of sounding files (the
  ``profiles`` distribution), whose wind against altitude is turned into the same axes
  and whose density ``p / (R T)``, where it gives temperature and pressure, replaces the
  US Standard Atmosphere 1976. With ``turbulence_w20`` > 0 (the wind speed at 20 ft of
  MIL-F-8785C's Dryden model, 0 by default) a seeded Dryden gust field
  (:func:`chutedyn.core.turbulence.dryden_gusts`) is added to that mean wind on the
  environment table's altitude grid: u along the mean wind at 20 ft (n1 in calm air), v
  across it, w along n3. The field is frozen and varies with altitude alone, so a
  descent at the trim rate ``V_z`` meets it as a record in time with ``h(t) = h_0 - V_z
  t`` (the Dryden time spectrum at ``V = V_z``); horizontal motion through it, and the
  gusts shorter than the table's spacing (:data:`~chutedyn.core.atmosphere.TABLE_STEP`,
  wavelengths under 10 m), are left out.
- **Landing** (:class:`~chutedyn.model.outputs.Landing`): the capsule's mass centre
  reaches the ground. ``swing_angle`` and ``swing_rate`` are the 3-D angle of the
  canopy-centroid-to-capsule line from the vertical (>= 0) and its rate;
  ``max_swing_final`` is the largest of that angle on the output rows (every ``dt_out``
  of :class:`~chutedyn.SolverOptions`, 0.1 s by default, and the ground
  row) in the last ``final_window`` seconds, and ``max_swing_in_plane_final`` and
  ``max_swing_out_of_plane_final`` the largest magnitudes of that line's angles in the
  start's swing plane (n1-n3) and across it (n2-n3) in the same window
  (:func:`~chutedyn.simulation.multibody.outputs.plane_angles`): a planar swing has the
  second near 0, a coning one both; ``landing_east`` and ``landing_north`` are
  the capsule's displacement over the ground from its start.
- **Tilt**: only a rigid capsule has an attitude, so ``tilt`` (body z from vertical at
  touchdown) and its ``pitch`` and ``roll`` relative to the horizontal velocity
  (:func:`~chutedyn.simulation.multibody.outputs.attitude_to_motion`) are outputs of the
  runners built with ``capsule="rigid"``
  (:data:`MULTIBODY_LANDING_RIGID`, which needs the scenario's [capsule] section) and of
  no other: a particle capsule's results have no tilt column rather than a NaN one.

The model is deterministic (compiled code, no randomness): the sample's seed draws only the
turbulence (:data:`TURBULENCE_SPAWN`), and the same inputs and seed give bit-identical
outputs in any process on the same platform.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.core.atmosphere import TABLE_STEP
from chutedyn.core.turbulence import dryden_gusts
from chutedyn.model.aero_tables import DEFAULT_AERO
from chutedyn.model.choices import STARTS
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.montecarlo import opening
from chutedyn.montecarlo.landing_frame import SHARED_INPUTS, plane_axes, wind_velocity
from chutedyn.montecarlo.runners import Quantity, Runner
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.outputs import attitude_to_motion, plane_angles, swing_angle
from chutedyn.simulation.multibody.simulate import fly
from chutedyn.simulation.multibody.touchdown import descend

#: The starts of a runner (:data:`chutedyn.model.choices.STARTS` but a run from a stage,
#: which :func:`chutedyn.simulate` flies).
RUNNER_STARTS = tuple(s for s in STARTS if s != "stage")

INPUTS = {
    "altitude": Quantity("length", "altitude of the system's mass centre B* at t = 0",
                         "positive"),
    **SHARED_INPUTS,
    "initial_cross_rate": Quantity("angular_rate", "swing rate out of the swing plane "
                                   "(about n1) at t = 0"),
    "wind_profile": Quantity("dimensionless", "a sounding drawn from a folder of sounding "
                             "files (instead of wind_speed and wind_direction)", "nonnegative",
                             sounding=True),
    "turbulence_w20": Quantity("velocity", "wind speed at 20 ft setting the Dryden "
                               "turbulence (MIL-F-8785C); 0: none", "nonnegative",
                               default=0.0),
    "wind_scale": Quantity("dimensionless", "factor on the wind's speed at every altitude "
                           "(the steady wind's or the sounding's); 1: as given",
                           "nonnegative", default=1.0),
    "wind_rotation": Quantity("angle", "turn of the wind's direction at every altitude, "
                              "clockwise seen from above; 0: as given", default=0.0),
}

#: The study gives a steady wind or a sounding (:attr:`~.runners.Runner.alternatives`).
WIND_ALTERNATIVES = ((("wind_speed", "wind_direction"), ("wind_profile",)),)

#: The spawn key of the turbulence's random numbers under the sample's seed (the inputs
#: are drawn under ``(0,)``: :mod:`.sampling`).
TURBULENCE_SPAWN = (1,)

#: Height of the gust field above the start's altitude [m]: it covers the canopies above
#: B* (beyond its top the top gust holds).
TURBULENCE_MARGIN = 300.0

#: Altitude of the wind that sets the turbulence's u axis [m] (20 ft, MIL-F-8785C).
W20_ALTITUDE = 20 * 0.3048

OUTPUTS = {
    "time_to_ground": Quantity("time", "time from t = 0 to touchdown"),
    "horizontal_speed": Quantity("velocity", "capsule speed over the ground at touchdown"),
    "vertical_speed": Quantity("velocity", "capsule descent speed at touchdown (down > 0)"),
    "swing_angle": Quantity("angle", "centroid-capsule line from vertical at touchdown"),
    "swing_rate": Quantity("angular_rate", "rate of that angle at touchdown"),
    "max_swing_final": Quantity("angle", "largest swing angle during the final window"),
    "max_swing_in_plane_final": Quantity("angle", "largest swing in the start's swing plane "
                                         "during the final window"),
    "max_swing_out_of_plane_final": Quantity("angle", "largest swing across the start's "
                                             "swing plane during the final window"),
    "peak_riser_tension": Quantity("force", "largest riser tension of the descent from the "
                                   "trim (the opening not included)"),
    "landing_east": Quantity("length", "touchdown point east of the capsule's start"),
    "landing_north": Quantity("length", "touchdown point north of the capsule's start"),
}

#: Integrator steps allowed per sample: a descent from 4,500 ft takes about 600 (a few
#: thousand from 10 km); a sample whose step size keeps collapsing stops here after about
#: 0.3 s instead of the 5 s that the multibody model's default limit costs
#: (:data:`chutedyn.model.options.SOLVER_DEFAULTS`).
MAX_STEPS = 100_000

#: The scenario sections every multibody runner needs (the rigid capsule's also [capsule]).
SECTIONS = ("flight", "riser", "cluster")

#: ``peak_riser_tension`` of a run from line stretch.
PEAK_WITH_OPENING = Quantity("force", "largest riser tension from line stretch to touchdown "
                             "(the opening included)")

#: The rigid capsule's extra output.
ATTITUDE = {"tilt": Quantity("angle", "capsule tilt (body z from vertical) at touchdown"),
        "pitch": Quantity("angle", "body z from vertical toward the horizontal velocity at "
                                   "touchdown"),
        "roll": Quantity("angle", "body z from vertical to the right of the horizontal "
                                  "velocity at touchdown")}


def landing(scenario, inputs: dict, seed: int, *, options: ModelOptions,
            solver: SolverOptions, start: str = "trim") -> dict:
    """Landing conditions of one multibody descent (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        One case; needs [flight], [riser], [cluster] (and [capsule] for a rigid capsule).
    inputs : dict
        SI values of the names in :data:`INPUTS` that the study gives: altitude [m],
        angles [rad], rates [rad/s], wind speed [m/s], final window [s]; within what each
        allows (checked by the :class:`~.runners.Runner`); ``wind_profile`` a
        :class:`~chutedyn.model.soundings.Sounding` in place of ``wind_speed`` and
        ``wind_direction``.
    seed : int
        The sample's seed: draws the turbulence (:data:`TURBULENCE_SPAWN`).
    options : ModelOptions
        Modelling choices; its ``wind`` is replaced by the sample's, and its density by a
        sounding's that gives temperature and pressure.
    solver : SolverOptions
        Filled in for the multibody model (:meth:`~chutedyn.SolverOptions.for_model`); its
        ``max_steps`` limits each sample (a failing one stops there).
    start : {"trim", "line-stretch"}
        From the open cluster's trim (a [deployment] section not flown), or from line
        stretch through the [deployment] section's stages changed by the sample's
        :data:`.opening.INPUTS` (``line_stretch_speed`` [m/s] ...).

    Returns
    -------
    dict
        SI values of every name in :data:`OUTPUTS` (and ``tilt``, ``pitch``, ``roll``
        [rad] for a rigid capsule; the :data:`.opening.OUTPUTS` from line stretch).

    Raises
    ------
    ChutedynError
        On a scenario the model cannot fly, no steady descent, or an integration that
        stops (its message gives time and cause).
    """
    axes = plane_axes(inputs["swing_azimuth"])
    air = sample_air(options, inputs, axes, seed)
    if start == "trim":
        if scenario.deployment is not None:  # the descent only
            scenario = scenario.replace(deployment=None)
        initial = InitialCondition.si(inputs["altitude"], inputs["initial_swing_angle"],
                                      inputs["initial_swing_rate"],
                                      cross_rate=inputs["initial_cross_rate"])
        down = descend(scenario, air, solver, initial, inputs["final_window"])
        return _record(down.landing, down.max_swing, down.max_in_plane,
                       down.max_out_of_plane, down.start, down.end, axes,
                       options.capsule == "rigid")
    initial = InitialCondition.si(inputs["altitude"], inputs["initial_swing_angle"],
                                  inputs["initial_swing_rate"],
                                  (0.0, inputs["line_stretch_speed"]),
                                  cross_rate=inputs["initial_cross_rate"])
    run = fly(opening.sample_deployment(scenario, inputs), air, solver, initial, "ground",
              start=start)
    # the rows with t >= touchdown - final_window (t increases)
    last = run.states[run.t.searchsorted(run.landing.time - inputs["final_window"]):]
    in_plane, out_of_plane = plane_angles(run.model, last)
    out = _record(run.landing, float(np.max(swing_angle(run.model, last))),
                  float(np.max(np.abs(in_plane))), float(np.max(np.abs(out_of_plane))),
                  run.states[0], run.states[-1], axes, options.capsule == "rigid")
    out.update(opening.opening_record(run.loads))
    return out


def _record(land, max_swing, max_in_plane, max_out_of_plane, start, end, axes,
            rigid: bool) -> dict:
    """:data:`OUTPUTS` (and a ``rigid`` capsule's :data:`ATTITUDE`) of a descent that landed
    with the record ``land``, from the state ``start`` to ``end``, in the swing frame
    ``axes``."""
    e1, e2 = axes
    d1, d2 = end[0] - start[0], end[1] - start[1]  # over the ground, along n1 and n2
    out = {
        "time_to_ground": land.time,
        "horizontal_speed": land.horizontal_speed,
        "vertical_speed": land.vertical_speed,
        "swing_angle": land.swing_angle,
        "swing_rate": land.swing_rate,
        "max_swing_final": max_swing,
        "max_swing_in_plane_final": max_in_plane,
        "max_swing_out_of_plane_final": max_out_of_plane,
        "peak_riser_tension": land.peak_tension,
        "landing_east": float(d1 * e1[0] + d2 * e2[0]),
        "landing_north": float(d1 * e1[1] + d2 * e2[1]),
    }
    if rigid:
        out["tilt"] = land.tilt
        out["pitch"], out["roll"] = attitude_to_motion(end)
    return out


def sample_air(options: ModelOptions, inputs: dict, axes, seed: int) -> ModelOptions:
    """``options`` with a sample's wind (and a sounding's density) in the swing frame.

    Parameters
    ----------
    options : ModelOptions
        The runner's modelling choices.
    inputs : dict
        The sample's inputs (:func:`landing`): ``wind_speed`` and ``wind_direction`` or
        ``wind_profile``, ``turbulence_w20`` (0 [m/s] if left out), ``wind_scale`` (1)
        and ``wind_rotation`` (0 [rad]) applied to either, ``altitude`` [m].
    axes : (ndarray, ndarray)
        The swing frame's n1 and n2 on the map, ``(east, north)`` (:func:`.plane_axes`).
    seed : int
        The sample's seed (the turbulence's, :data:`TURBULENCE_SPAWN`).

    Returns
    -------
    ModelOptions
        With the wind ``(w1, w2, w3)`` [m/s] or a table ``(h [m], w [m/s])`` in N.
    """
    sounding = inputs.get("wind_profile")
    scale = inputs.get("wind_scale", INPUTS["wind_scale"].default)
    turn = inputs.get("wind_rotation", INPUTS["wind_rotation"].default)
    if sounding is None:
        h, wind = None, wind_velocity(scale * inputs["wind_speed"],
                                      inputs["wind_direction"] + turn)
    else:
        h, wind = sounding.altitude, wind_velocity(scale * sounding.speed,
                                                   sounding.wind_from + turn).T
        if sounding.density is not None:
            options = options.with_density_si(sounding.density)
    down = None
    w20 = inputs.get("turbulence_w20", INPUTS["turbulence_w20"].default)
    if w20 > 0:
        grid = np.arange(0.0, inputs["altitude"] + TURBULENCE_MARGIN + TABLE_STEP, TABLE_STEP)
        mean = (np.broadcast_to(wind, (grid.size, 2)) if h is None else
                np.column_stack([np.interp(grid, h, wind[:, k]) for k in range(2)]))
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=TURBULENCE_SPAWN))
        gust = dryden_gusts(grid[::-1], w20, rng)[::-1]  # met from the top down
        at20 = np.array([np.interp(W20_ALTITUDE, grid, mean[:, k]) for k in range(2)])
        speed20 = float(np.hypot(*at20))
        u = at20 / speed20 if speed20 > 0 else axes[0]
        v = np.array([u[1], -u[0]])  # 90 deg clockwise from u, seen from above
        h, wind, down = grid, mean + np.outer(gust[:, 0], u) + np.outer(gust[:, 1], v), gust[:, 2]
    if h is None:
        return options.with_wind_si((float(wind @ axes[0]), float(wind @ axes[1]), 0.0))
    w = np.column_stack([wind @ axes[0], wind @ axes[1],
                         np.zeros(h.size) if down is None else down])
    return options.with_wind_si((h, w))


def multibody_runner(name: str, options: ModelOptions, solver: SolverOptions | None = None,
                     *, start: str = "trim") -> Runner:
    """A multibody landing runner called ``name`` with the modelling choices ``options``.

    For a model the built-in runners do not cover (a coefficient table, constant
    density, other tolerances), e.g. in ``mymodels.py``::

        CONSTANT = multibody_runner("multibody-constant-density",
                                    ModelOptions(density="constant"))
        TIGHT = multibody_runner("multibody-landing-1e-8", OPTIONS,
                                 SOLVER.replace(rtol=1e-8, atol=1e-8))

    and ``runner = "mymodels:CONSTANT"`` in the config. The options and solver settings
    are the runner's :attr:`~.runners.Runner.settings` (recorded with the results). The
    runner needs the scenario's :data:`SECTIONS` (and [capsule] for ``capsule="rigid"``): a
    study without one is refused when it is loaded. With ``start="line-stretch"`` it also
    needs [deployment], takes the :data:`.opening.INPUTS` (``line_stretch_speed`` required),
    returns the :data:`.opening.OUTPUTS` and records ``start`` with its settings.

    Parameters
    ----------
    name : str
        Recorded with the results.
    options : ModelOptions
        Capsule, canopy aerodynamics, density model (its wind is the sample's).
    solver : SolverOptions, optional
        Tolerances, output spacing [s], trim solver, step limit per sample; default
        :data:`SOLVER`, and the multibody model's defaults for what it leaves ``None``.
    start : {"trim", "line-stretch"}
        Where each sample starts (:func:`landing`).

    Raises
    ------
    ChutedynError
        On another ``start``.
    """
    if start not in RUNNER_STARTS:
        raise ChutedynError(f"start = {start!r} is not allowed: must be one of "
                            f"{', '.join(map(repr, RUNNER_STARTS))}")
    solver = (SOLVER if solver is None else solver).for_model("multibody")
    rigid, deploys = options.capsule == "rigid", start == "line-stretch"
    outputs = ({**OUTPUTS, "peak_riser_tension": PEAK_WITH_OPENING, **opening.OUTPUTS}
               if deploys else dict(OUTPUTS))
    outputs.update(ATTITUDE if rigid else {})
    settings = {k: getattr(options, k) for k in ("capsule", "aero", "unsteady_form", "density")}
    settings.update({k: getattr(solver, k) for k in ("rtol", "atol", "dt_out", "trim",
                                                     "max_steps")})
    settings.update({"start": start} if deploys else {})
    return Runner(name, partial(landing, options=options, solver=solver, start=start),
                  {**INPUTS, **(opening.INPUTS if deploys else {})}, outputs, settings,
                  SECTIONS + (("capsule",) if rigid else ()) + (("deployment",) if deploys
                                                                 else ()),
                  partial(build_model, options=options), WIND_ALTERNATIVES)


#: Integrator tolerance (rtol = atol) of the built-in runners. Against rtol = atol = 1e-8,
#: over the first 200 samples of the shipped example from 4,500 ft, every landing
#: quantity's median error is <= 1.3e-4 of its spread across samples (peak_riser_tension,
#: sampled at the steps), its 90th percentile <= 2.8e-3, and the 5/50/95 % points agree
#: within 1.8e-2 of the spread, for about 15 % less time per sample than 1e-6; 4 of the
#: 199 samples that land at both are sensitive to the integration (a quantity off by > 5 %
#: of its spread; none at 1e-6): docs/montecarlo.md, "Integration tolerance"; tested.
TOLERANCE = 1e-5

#: The built-in runners' modelling choices: the default canopy model
#: (:data:`chutedyn.model.options.DEFAULT_AERO`, the bounded ``cubic``), smooth through alpha = 0,
#: which the swings of a wide distribution reach (the ``linear`` model's normal force
#: jumps there), with the default unsteady form (the lag); the US Standard Atmosphere
#: 1976. With these none of the shipped example's first 1,000 samples (seed 1, from
#: 4,500 ft) stops; with the unsteady term added to the curve most of them do
#: (docs/montecarlo.md, "Modelling choices").
OPTIONS = ModelOptions(aero=DEFAULT_AERO, density="us1976")

#: The built-in runners' solver settings: rtol = atol = :data:`TOLERANCE`, the compiled
#: trim solver, at most :data:`MAX_STEPS` steps per sample.
SOLVER = SolverOptions(rtol=TOLERANCE, atol=TOLERANCE, trim="compiled", max_steps=MAX_STEPS)

#: Particle capsule (``"multibody-landing"``).
MULTIBODY_LANDING = multibody_runner("multibody-landing", OPTIONS)

#: The same with the 6-DOF capsule (``"multibody-landing-rigid"``, needs [capsule]); adds
#: ``tilt``.
MULTIBODY_LANDING_RIGID = multibody_runner("multibody-landing-rigid",
                                           OPTIONS.replace(capsule="rigid"))

#: Particle capsule from line stretch through the [deployment] section to touchdown
#: (``"multibody-deployment"``, needs [deployment]); adds the opening loads.
MULTIBODY_DEPLOYMENT = multibody_runner("multibody-deployment", OPTIONS, start="line-stretch")
