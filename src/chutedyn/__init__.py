"""chutedyn: pendulum dynamics of a payload under a cluster of parachutes.

The reference is "Linear Analysis of a Two-Parachute System Undergoing Pendulum
Motion" (NESC, 2019); docstrings cite its equation numbers.

Layers: :mod:`chutedyn.core` (pure numeric functions, SI) under the validated model
layer (:mod:`chutedyn.model.params`, :mod:`chutedyn.model.config`, :mod:`chutedyn.linear.analysis`,
...)
under I/O, plots and the command line (:mod:`chutedyn.app.cli`).
"""

#: Public names of the package and the module each comes from. They are imported on
#: first use (PEP 562), so that ``import chutedyn.app.cli`` or ``import chutedyn.base.units``
#: does not import the whole library (the command line's start-up time).
_EXPORTS = {
    "LinearAnalysis": "linear.analysis", "analyze": "linear.analysis",
    "linear_analysis": "linear.analysis",
    "load_scenario": "model.config", "scenario_from_dict": "model.config",
    "scenario_to_toml": "model.config",
    "ChutedynError": "base.errors", "ChutedynWarning": "base.errors", "ConfigError": "base.errors",
    "ModalAnalysis": "stability.modes", "modal_analysis": "stability.modes",
    "InitialCondition": "model.options", "ModelOptions": "model.options",
    "SolverOptions": "model.options",
    "Landing": "model.outputs",
    "AeroParameters": "model.params", "FlightParameters": "model.params",
    "Scenario": "model.params", "SystemParameters": "model.params",
    "CASES": "model.presets", "preset": "model.presets",
    "Simulation": "simulation.simulate", "simulate": "simulation.simulate",
}


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("chutedyn")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0.0.0"


def __getattr__(name):
    """Import a public name of :data:`_EXPORTS` from its module on first use, and look
    ``__version__`` up in the installed metadata (importlib.metadata takes 25 ms)."""
    if name == "__version__":
        value = _version()
    else:
        try:
            module = _EXPORTS[name]
        except KeyError:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
        from importlib import import_module

        value = getattr(import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | {"__version__"})


__all__ = ["__version__", *sorted(_EXPORTS)]
