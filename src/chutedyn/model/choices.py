"""The names a run chooses among, and the defaults among them: the models of
:func:`chutedyn.simulate`, the multibody capsule, the density models, where a run stops,
each model's solver settings and the output spacing, the models of the damping budget, and
the forms of the derived equations.

:mod:`chutedyn.model.params`, :mod:`chutedyn.model.options`, :func:`chutedyn.simulate` and
:func:`chutedyn.stability.damping.damping_budget` read them from here, and so does the
command line's parser; the module imports nothing, so building the parser stays light.
"""

#: The models of :func:`chutedyn.simulate`: the nonlinear dumbbell (Eqs. 13, 16-19, 22),
#: the paper's reduced dumbbell (Eqs. 13, 26, 29; Figs. 11-12) and the multibody model
#: (docs/multibody.md).
MODELS = ("dumbbell", "reduced", "multibody")

#: The multibody model's capsules (``ModelOptions.capsule``): a 3-DOF particle or a 6-DOF
#: rigid body; the default is the particle.
CAPSULES = ("particle", "rigid")
DEFAULT_CAPSULE = "particle"

#: Density models of the multibody environment (``ModelOptions.density``, the scenario's
#: ``environment.density``; :func:`chutedyn.core.atmosphere.make_environment`).
DENSITY_MODELS = ("constant", "us1976")

#: Where a multibody run starts (:func:`chutedyn.simulate`'s ``start``): the open cluster's
#: trim configuration, that configuration at line stretch, or the steady descent reefed at
#: the stage before the [deployment] section's ``first_stage``, at that stage's start
#: (docs/deployment.md).
STARTS = ("trim", "line-stretch", "stage")

#: Where a run stops unless told otherwise (:func:`chutedyn.simulate`'s ``until``, else a
#: time in s): where the capsule reaches the ground.
DEFAULT_UNTIL = "ground"

#: Each model's solver defaults, and the settings it has: the dumbbells integrate with
#: SciPy's ``solve_ivp`` (DOP853 by default, or LSODA), the multibody model with its
#: compiled Dormand-Prince 5(4) (:mod:`chutedyn.simulation.multibody.integrator`), which alone has a
#: step limit and a trim solver.
SOLVER_DEFAULTS = {
    "dumbbell": {"rtol": 1e-10, "atol": 1e-10, "method": "DOP853", "methods": ("DOP853", "LSODA")},
    "reduced": {"rtol": 1e-10, "atol": 1e-10, "method": "DOP853", "methods": ("DOP853", "LSODA")},
    "multibody": {"rtol": 1e-6, "atol": 1e-6, "method": "DOPRI5", "methods": ("DOPRI5",),
                  "max_steps": 2_000_000, "trim": "interpreted"},
}

#: The spacing of a run's output rows unless told otherwise (``SolverOptions.dt_out``) [s].
DEFAULT_DT_OUT = 0.1

#: The models a damping budget is made for
#: (:func:`chutedyn.stability.damping.damping_budget`), and the default.
BUDGET_MODELS = ("dumbbell", "multibody")
DEFAULT_BUDGET_MODEL = "dumbbell"

#: The forms :func:`chutedyn.simulation.symbolic.render_equations` writes the derived
#: equations in, and the default.
EQUATION_FORMATS = ("text", "latex")
DEFAULT_EQUATION_FORMAT = "text"
