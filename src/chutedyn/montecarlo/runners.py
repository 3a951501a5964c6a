"""Per-sample models of the Monte Carlo engine, pluggable.

A :class:`Runner` wraps a function ``run_sample(scenario, inputs, seed) -> dict`` with the
declaration of what it needs and what it returns:

- ``scenario`` is the base scenario with this sample's config-key values applied
  (validated);
- ``inputs`` maps each name of :attr:`Runner.inputs` (quantities that are not scenario
  keys: wind, initial swing, ...) to this sample's SI value, within what its
  :class:`Quantity` allows (checked before the call);
- ``seed`` is the sample's own seed (an int < 2**64) for any randomness inside the model;
- the result maps each name of :attr:`Runner.outputs` to an SI float (landing quantities).

A run raises :class:`~chutedyn.errors.ChutedynError` for a sample it cannot evaluate; the
engine records the message and keeps going. Runners are named in the config
(``[montecarlo] runner = "linear-landing"``): a built-in name (:func:`runner_names`:
``linear-landing``, ``multibody-landing``, ``multibody-landing-rigid``) or
``"package.module:attribute"`` of any importable :class:`Runner`, which is how a model that
lives elsewhere plugs in.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields

from ..errors import ChutedynError
from ..params import CHECKS, Scenario, check_value
from ..units import SI_UNITS

#: Where a config gives a runner's inputs: the prefix of their names in messages.
INPUTS_TABLE = "montecarlo.inputs"

#: The scenario sections a file may leave out, which a runner may need
#: (:attr:`Runner.sections`); [system] and [aero] are always there.
SCENARIO_SECTIONS = tuple(f.name for f in fields(Scenario)
                          if f.name not in ("system", "aero", "name"))


@dataclass(frozen=True)
class Quantity:
    """A declared input or output: its kind (:data:`chutedyn.units.SI_UNITS`) and meaning.

    ``check`` (a key of :data:`chutedyn.params.CHECKS`, e.g. ``"positive"``) is what an
    input may be: a fixed value outside it is refused when the study is loaded, a drawn
    one makes its sample fail (:meth:`Runner.__call__`). Outputs leave it as it is.
    """

    kind: str
    doc: str
    check: str = "finite"

    def __post_init__(self):
        if self.kind not in SI_UNITS:
            raise ValueError(f"unknown kind of quantity {self.kind!r}")
        if self.check not in CHECKS:
            raise ValueError(f"unknown check {self.check!r}; use one of {', '.join(CHECKS)}")


@dataclass(frozen=True)
class Runner:
    """A per-sample model (see the module docstring).

    Attributes
    ----------
    name : str
        Recorded in the results; a resumed run must use the same runner.
    function : callable
        ``function(scenario, inputs, seed) -> dict`` of SI floats.
    inputs : mapping
        ``name -> Quantity`` the function needs in ``inputs``.
    outputs : mapping
        ``name -> Quantity`` the function returns.
    settings : mapping
        The function's fixed modelling and solver choices (JSON-ready), e.g. the
        multibody runner's tolerances: recorded with the results and part of the study's
        digest, so that a run is continued only with the same.
    sections : tuple of str
        The optional scenario sections the function needs (:data:`SCENARIO_SECTIONS`,
        e.g. ``("flight", "riser", "cluster")``): a study whose scenario lacks one is
        refused when it is loaded, instead of every sample failing.
    """

    name: str
    function: Callable
    inputs: Mapping[str, Quantity]
    outputs: Mapping[str, Quantity]
    settings: Mapping[str, object] = field(default_factory=dict, compare=False)
    sections: tuple[str, ...] = ()

    def __post_init__(self):
        unknown = [s for s in self.sections if s not in SCENARIO_SECTIONS]
        if unknown:
            raise ValueError(f"unknown scenario section {unknown[0]!r}; use one of "
                             f"{', '.join(SCENARIO_SECTIONS)}")

    def __call__(self, scenario, inputs, seed) -> dict:
        """The function's outputs as floats, after each input is checked (its
        :attr:`Quantity.check`: :class:`~chutedyn.params.ParameterError` names it)."""
        for name, q in self.inputs.items():
            check_value(INPUTS_TABLE, name, inputs[name], q.check)
        result = self.function(scenario, inputs, seed)
        missing = [k for k in self.outputs if k not in result]
        if missing:
            raise RuntimeError(f"runner {self.name} did not return {missing[0]!r}")
        return {k: float(result[k]) for k in self.outputs}


def _builtin() -> dict:
    from .linear_landing import LINEAR_LANDING
    from .multibody_landing import MULTIBODY_LANDING, MULTIBODY_LANDING_RIGID

    return {r.name: r for r in (LINEAR_LANDING, MULTIBODY_LANDING, MULTIBODY_LANDING_RIGID)}


def runner_names() -> list[str]:
    """Names of the built-in runners."""
    return list(_builtin())


def resolve_runner(name: str) -> Runner:
    """The runner called ``name``: a built-in name or ``"module:attribute"``.

    Raises
    ------
    ChutedynError
        If the name is not a string or is unknown, the module cannot be imported (any
        error its import raises), or the attribute is not a :class:`Runner`.
    """
    builtin = _builtin()
    if isinstance(name, str) and name in builtin:
        return builtin[name]
    if not isinstance(name, str) or ":" not in name:
        raise ChutedynError(f"runner {name!r} is not known; use one of "
                            f"{', '.join(builtin)} or 'package.module:attribute'")
    module, _, attr = name.partition(":")
    try:
        obj = getattr(importlib.import_module(module), attr)
    except Exception as exc:  # the user's module: any error of its import, or a bad name
        raise ChutedynError(f"runner {name!r} cannot be loaded: {exc.__class__.__name__}: "
                            f"{exc}") from None
    if not isinstance(obj, Runner):
        raise ChutedynError(f"runner {name!r} is a {type(obj).__name__}, not a "
                            "chutedyn.montecarlo.Runner")
    return obj
