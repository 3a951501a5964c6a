"""The names a run chooses among, and the defaults among them: the models of
:func:`chutedyn.simulate`, the multibody capsule, where a run stops, and the models of the
damping budget, and the forms of the derived equations.

:mod:`chutedyn.model.options`, :func:`chutedyn.simulate` and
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

#: Where a run stops unless told otherwise (:func:`chutedyn.simulate`'s ``until``, else a
#: time in s): where the capsule reaches the ground.
DEFAULT_UNTIL = "ground"

#: The models a damping budget is made for
#: (:func:`chutedyn.stability.damping.damping_budget`), and the default.
BUDGET_MODELS = ("dumbbell", "multibody")
DEFAULT_BUDGET_MODEL = "dumbbell"

#: The forms :func:`chutedyn.simulation.symbolic.render_equations` writes the derived
#: equations in, and the default.
EQUATION_FORMATS = ("text", "latex")
DEFAULT_EQUATION_FORMAT = "text"
