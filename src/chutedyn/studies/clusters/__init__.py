"""Why two main parachutes swing and three do not: the cluster mechanism study.

In drop tests a capsule under two main parachutes swings in a large pendulum and under
the nominal three it does not (paper Sec. I). This study flies the multibody model
(docs/multibody.md) of one capsule under ``n`` identical canopies and measures the swing,
over the factors that could make the difference:

- the *canopy count* and the cluster's *layout*: ``n`` canopies flown out by ``psi`` at a
  *clocking* about the cluster axis (for each ``n`` the two layouts symmetric about the
  pendulum plane, :func:`symmetric_clockings`), or ``lumped`` into one canopy of ``n``
  times the area and mass (the same loading, no cluster geometry);
- the canopy's curve ``C_N(alpha)``, its *aero* choice as in
  :class:`chutedyn.model.options.ModelOptions` (the shipped ``unstable`` and ``stable``
  tables, the ``cubic`` and ``linear`` models calibrated from [aero]);
- the canopy's *unsteady derivative* as a fraction ``lambda`` of the one that cancels the
  damping induced by the swing (Eq. 25): ``C_N_alpha_dot = -lambda C_N_alpha L_C / V_inf``
  in the pendulum plane, so ``lambda = 0`` is quasi-steady aerodynamics and ``lambda = 1``
  the paper's cases a-c, ``(C_N_alpha_dot)_tot = 0``;
- the *flyout* ``psi`` and the *range* of the canopies' contact repulsion (the model's
  interference: it pushes the canopies apart and, with their own normal force, holds
  the flyout; docs/multibody.md, "Contact and flyout");
- the size of the disturbance, the Sec. IV.B swing rate ``theta_dot_0``.

Each case keeps the canopies of the base scenario (per canopy: area, dry weight,
entrapped-air mass) and its capsule, so more canopies mean a lighter loading. Every run
is :func:`chutedyn.simulate` with the multibody model from the cluster's own steady
descent, for a fixed time; its swing angle is fitted with :mod:`chutedyn.linear.sinusoid`
(growth rate ``-b`` of Eq. 33 over the first :data:`FIT_WINDOW` seconds) and its amplitude
read at the end (largest swing from vertical in the last :data:`LATE_WINDOW` seconds).

Beside each run stands the linear prediction of the cluster as the paper's effective
parachute (:func:`predict`): the cluster's own curve (:mod:`chutedyn.core.cluster_aero`)
gives its trim, ``C_N_alpha``, ``C_A`` and the share ``D`` of the canopies' unsteady term;
the canopies spread in the swing plane add a damping that a lumped parachute lacks
(:func:`chutedyn.core.cluster_aero.spin_derivatives`); the coupled modes of the dumbbell
(:mod:`chutedyn.stability.modes`) with these coefficients give the growth rate. The figures
are in :mod:`chutedyn.studies.figures`, the findings in docs/clusters.md.

The study in modules: :mod:`.design` (a case, the grid, the time flown), :mod:`.scenario`
(what a case flies), :mod:`.curves` (the cluster's effective curve), :mod:`.prediction`
(the linear prediction), :mod:`.measurement` (what a run shows), :mod:`.table` (the result,
one row per case) and :mod:`.runner` (the study itself).
"""

from chutedyn.studies.clusters.curves import (
    CURVE_ANGLES,
    ClusterCurve,
    cluster_curve,
    study_curves,
)
from chutedyn.studies.clusters.design import (
    AERO_CHOICES,
    BASE_AERO,
    DURATION,
    EARLY_WINDOW,
    FIT_WINDOW,
    LATE_WINDOW,
    LAYOUTS,
    MAX_CANOPIES,
    ClusterCase,
    ClusterGrid,
    symmetric_clockings,
)
from chutedyn.studies.clusters.measurement import Measured, measure
from chutedyn.studies.clusters.prediction import Prediction, predict
from chutedyn.studies.clusters.runner import DT_OUT, cluster_study, fly_case, run_case
from chutedyn.studies.clusters.scenario import (
    NO_CONTACT,
    NO_EQUILIBRIUM,
    cluster_initial,
    cluster_options,
    cluster_scenario,
    curve_trim,
    no_equilibrium,
)
from chutedyn.studies.clusters.table import COLUMNS, ClusterStudy

__all__ = [
    "AERO_CHOICES", "BASE_AERO", "COLUMNS", "CURVE_ANGLES", "DT_OUT", "DURATION",
    "EARLY_WINDOW", "FIT_WINDOW", "LATE_WINDOW", "LAYOUTS", "MAX_CANOPIES", "NO_CONTACT",
    "NO_EQUILIBRIUM", "ClusterCase", "ClusterCurve", "ClusterGrid", "ClusterStudy",
    "Measured", "Prediction", "cluster_curve", "cluster_initial", "cluster_options",
    "cluster_scenario", "cluster_study", "curve_trim", "fly_case", "measure",
    "no_equilibrium", "predict", "run_case", "study_curves", "symmetric_clockings",
]
