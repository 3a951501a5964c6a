"""The cluster's opening in the multibody Monte Carlo runner: its inputs and its loads.

A multibody runner built with ``start="line-stretch"``
(:func:`~.multibody_landing.multibody_runner`, the built-in ``multibody-deployment``) flies
each sample from line stretch through the scenario's [deployment] stages to touchdown
(docs/deployment.md, "Starting at line stretch"). Its inputs besides the descent's
(:data:`INPUTS`):

- ``line_stretch_speed``: every body's speed through the air at line stretch, straight
  down (``InitialCondition.velocity = (0, V)``, as ``chutedyn simulate --speed0``);
- ``trigger_offset``: added to the trigger time of every stage after the first (the
  disreef times of every canopy; the first stage starts at line stretch), to its
  ``trigger_time`` or its ``trigger_after`` (each timer counted from the stage before runs
  late by it); an altitude trigger is not shifted;
- ``fill_constant_scale``: a factor on every stage's fill constant ``n``;
- ``canopy_lag_<i>``: added to every stage's start of canopy ``i`` (a canopy that inflates
  and disreefs late; its delays of the section kept);
- ``missed_stages_<i>``: how many of its stages canopy ``i`` does not reach, counted back
  from full open (a whole number: 0 opens fully, 1 stays in its last reefed stage, all of
  them never opens it), of those the section's ``opened_stages`` gives it. A failure is a
  discrete draw: the ``categorical`` distribution (:mod:`.distributions`);
- ``skipped_stage_<i>``: a stage canopy ``i`` skips (its reefing fails: it fills at the
  stage's start straight on to the next stage's drag area, ``skipped_stages`` of the
  section, docs/deployment.md, "A skipped stage"), beside those the section gives it: 0
  skips none, ``k`` skips stage ``k``, one before the last stage the canopy reaches.

Canopies ``1`` to :data:`DRAWN_CANOPIES` have these inputs; one given for a canopy the
cluster does not have fails the sample. The loads (:data:`OUTPUTS`) are those of
:class:`~chutedyn.simulation.multibody.deployment.DeploymentLoads`: each canopy's peak riser
tension in each of its stages (from the stage's start to the next's; the last lasts to
touchdown), summarised per sample by the opening-load factor, the cluster's load-sharing
imbalance and the canopy that carries the peak.
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.model.params import DeploymentParameters, DeploymentStage, ParameterError
from chutedyn.montecarlo.runners import INPUTS_TABLE, Quantity

#: The canopies with their own lag and failure inputs (``canopy_lag_1`` ...).
DRAWN_CANOPIES = 8

INPUTS = {
    "line_stretch_speed": Quantity("velocity", "speed of every body through the air at line "
                                   "stretch (t = 0), straight down", "positive"),
    "trigger_offset": Quantity("time", "added to the trigger time of every stage after the "
                               "first (the disreef times; trigger_time or trigger_after, "
                               "altitude triggers as given); 0: as given", default=0.0),
    "fill_constant_scale": Quantity("dimensionless", "factor on every stage's fill constant "
                                    "n; 1: as given", "nonnegative", default=1.0),
    **{f"canopy_lag_{i}": Quantity("time", f"added to the start of every stage of canopy {i} "
                                   "(it inflates and disreefs late); 0: none", "nonnegative",
                                   default=0.0)
       for i in range(1, DRAWN_CANOPIES + 1)},
    **{f"missed_stages_{i}": Quantity("dimensionless", f"stages canopy {i} does not reach, "
                                      "from full open back: 0 opens fully, all of them "
                                      "never opens it", "whole", default=0.0)
       for i in range(1, DRAWN_CANOPIES + 1)},
    **{f"skipped_stage_{i}": Quantity("dimensionless", f"a stage canopy {i} skips (it fills "
                                      "straight on to the next stage's drag area): 0 none, "
                                      "k stage k", "whole", default=0.0)
       for i in range(1, DRAWN_CANOPIES + 1)},
}

OUTPUTS = {
    "opening_load_factor": Quantity("dimensionless", "largest riser tension over the "
                                    "deployment's stages over that riser's tension in the "
                                    "open cluster's trim at the start altitude"),
    "opening_imbalance": Quantity("dimensionless", "largest over the stages of the largest "
                                  "canopy's peak riser tension over the mean of the peaks of "
                                  "the canopies that reach the stage (1: shared equally)"),
    "peak_tension_canopy": Quantity("dimensionless", "the canopy (1 to N) whose riser carries "
                                    "peak_riser_tension"),
}


def _key(name: str) -> str:
    return f"{INPUTS_TABLE}.{name}"


def sample_deployment(scenario, inputs: dict):
    """``scenario`` with its [deployment] section changed by a sample's inputs.

    Parameters
    ----------
    scenario : Scenario
        The sample's scenario; needs [deployment].
    inputs : dict
        SI values of the names of :data:`INPUTS` that the study gives: ``trigger_offset``
        and ``canopy_lag_<i>`` [s], ``fill_constant_scale``, ``missed_stages_<i>`` and
        ``skipped_stage_<i>`` [-] (each within its :class:`~.runners.Quantity` check
        already).

    Returns
    -------
    Scenario
        The scenario itself where no input changes the section.

    Raises
    ------
    ChutedynError
        Naming the input: an input of a canopy the cluster does not have, a
        ``missed_stages_<i>`` above the canopy's stages, a ``skipped_stage_<i>`` that is not
        a stage before the last the canopy reaches, a ``trigger_offset`` that puts the
        second stage at or before the first, or no canopy left to open.
    """
    dep = scenario.deployment
    n, k = int(scenario.system.parachute_count), len(dep.stages)
    dep.check_canopies(n)
    offset = inputs.get("trigger_offset", INPUTS["trigger_offset"].default)
    scale = inputs.get("fill_constant_scale", INPUTS["fill_constant_scale"].default)
    lags, missed, skip = np.zeros(n), np.zeros(n, dtype=int), np.zeros(n, dtype=int)
    for i in range(DRAWN_CANOPIES):
        for name in (f"canopy_lag_{i + 1}", f"missed_stages_{i + 1}", f"skipped_stage_{i + 1}"):
            if name not in inputs:
                continue
            if i >= n:
                raise ChutedynError(f"{_key(name)} = {inputs[name]:g} is not allowed: the "
                                    f"cluster has {n} canopies (system.parachute_count)")
            if name.startswith("canopy_lag"):
                lags[i] = inputs[name]
            elif name.startswith("missed"):
                missed[i] = _missed(name, inputs[name], dep, i, k)
            else:
                skip[i] = int(inputs[name])
    if (offset == 0.0 and scale == 1.0 and not lags.any() and not missed.any()
            and not skip.any()):
        return scenario
    first, second = dep.stages[0].trigger_time, dep.stages[1].trigger_time if k > 1 else None
    if first is not None and second is not None and not second + offset > first:
        raise ChutedynError(f"{_key('trigger_offset')} = {offset:g} s is not allowed: it puts "
                            f"the second stage's trigger ({second:g} s) at or before the "
                            f"first's ({first:g} s)")
    opened = np.array(dep.opened_stages or (k,) * n) - missed
    if not opened.any():
        raise ChutedynError(f"no canopy opens: {_key('missed_stages_1')} ... "
                            f"{_key(f'missed_stages_{n}')} = {missed.tolist()} leave every "
                            "canopy packed")
    where = ""
    try:
        stages = []
        for j, s in enumerate(dep.stages):
            where = f"stages[{j}]."
            stages.append(DeploymentStage.si(
                drag_area=s.drag_area, **_shifted_trigger(s, offset if j else 0.0),
                fill_constant=s.fill_constant * scale, exponent=s.exponent,
                delays=tuple(lags + (0.0 if s.delays is None else np.asarray(s.delays)))))
        where = ""
        shifted = DeploymentParameters.si(stages, dep.nominal_diameter,
                                          tuple(int(m) for m in opened),
                                          _skipped(skip, dep, opened), dep.first_stage)
    except ParameterError as exc:
        raise ChutedynError(f"{_key('trigger_offset')} = {offset:g} s is not allowed: it "
                            f"makes {exc.section}.{where}{exc.key} = {exc.value!r}, which "
                            f"must be {exc.allowed}") from None
    return scenario.replace(deployment=shifted)


def _shifted_trigger(stage, offset: float) -> dict:
    """The trigger of ``stage`` with ``offset`` [s] added to its time (``trigger_time`` or
    ``trigger_after``); an altitude trigger as it is."""
    name = next(n for n in stage.TRIGGERS if getattr(stage, n) is not None)
    value = getattr(stage, name)
    return {name: value if name == "trigger_altitude" else value + offset}


def _missed(name: str, value: float, dep, i: int, k: int) -> int:
    """``value`` (a whole number, checked) of ``missed_stages_<i+1>``, at most the stages
    canopy ``i`` reaches in ``dep`` (of ``k``)."""
    reached = k if dep.opened_stages is None else dep.opened_stages[i]
    if value > reached:
        raise ChutedynError(f"{_key(name)} = {value:g} is not allowed: canopy {i + 1} reaches "
                            f"{reached} stages (0 ... {reached})")
    return int(value)


def _skipped(skip, dep, opened) -> tuple | None:
    """The section's ``skipped_stages`` with each canopy's drawn ``skip`` (0: none) added,
    each a stage before the last the canopy reaches (``opened``, after the missed stages);
    ``None`` where neither gives one."""
    given = dep.skipped_stages or ((),) * len(opened)
    for i, (s, m) in enumerate(zip(skip, opened, strict=True)):
        if s and s >= m:
            reach = f"one of 1 ... {m - 1}" if m > 1 else "none"
            raise ChutedynError(f"{_key(f'skipped_stage_{i + 1}')} = {s:g} is not allowed: "
                                f"canopy {i + 1} reaches {m} stages and skips a stage "
                                f"before the last it reaches, {reach} (0: none)")
    if dep.skipped_stages is None and not skip.any():
        return None
    return tuple(tuple(sorted(set(row) | ({int(s)} if s else set())))
                 for row, s in zip(given, skip, strict=True))


def opening_record(loads) -> dict:
    """The :data:`OUTPUTS` of a run's :class:`~chutedyn.simulation.multibody.deployment.
    DeploymentLoads` ``loads``.

    Parameters
    ----------
    loads : DeploymentLoads
        The run's riser loads per canopy and stage (NaN where a stage was not reached).

    Returns
    -------
    dict
        SI values: the largest opening-load factor of any canopy and stage; the largest
        over the stages of the cluster's imbalance (:attr:`~chutedyn.simulation.multibody.
        deployment.DeploymentLoads.imbalance`), each among the canopies that reach the
        stage; the canopy (1-based) of the largest stage peak.
    """
    reached = ~np.isnan(loads.peak)
    stages = reached.any(axis=0)
    peak = np.where(reached, loads.peak, 0.0)[:, stages]
    mean = peak.sum(axis=0) / reached[:, stages].sum(axis=0)
    canopy = np.unravel_index(np.argmax(peak), peak.shape)[0]
    return {"opening_load_factor": float(np.fmax.reduce(loads.opening_load_factor.ravel())),
            "opening_imbalance": float(np.max(peak.max(axis=0) / mean)),
            "peak_tension_canopy": float(canopy + 1)}
