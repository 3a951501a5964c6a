"""A descent from the trim to the ground in two compiled calls, measured at touchdown.

:func:`descend` flies what :func:`.simulate.fly` flies from ``start="trim"`` to the
ground, with the same functions, and returns only what a Monte Carlo sample records
(:mod:`chutedyn.montecarlo.multibody_landing`): the landing record, the largest swings in
a window before touchdown and the first and last states. Its two compiled calls hold
the work that :func:`~.simulate.fly` does in Python between its compiled parts:

1. :func:`start_state`: the trim (:func:`.trim.trim_search` from the guesses of
   :func:`.trim.trim_problem`), its steady state (:func:`.trim.trimmed_state`) and the
   start placed and perturbed on it (:func:`.trim.perturb`);
2. :func:`fly_down`: the compiled integration (:func:`.physics.integrate`) and the
   measures of the touchdown (:func:`.outputs.line_angles`) and of the final window
   (:func:`.outputs.swing_rows`, :func:`.outputs.plane_rows`, :func:`.physics.peak_tension`).

Both release the GIL: a thread of this process (a Dask cluster starting beside a Monte
Carlo run, :mod:`chutedyn.montecarlo.engine`) runs while they compute. Between them
Python sizes the run (:func:`chutedyn.model.options.end_time`,
:func:`chutedyn.base.limits.check_output_grid`), so the limits are those of
:func:`~.simulate.fly`. The results agree with :func:`~.simulate.fly`'s to round-off
(its single run computes the same functions interpreted: NumPy's and the compiled
code's last bits of a sine may differ); tested.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from chutedyn.base.compiled import kernel
from chutedyn.base.errors import ChutedynError
from chutedyn.base.limits import check_output_grid
from chutedyn.model.options import (
    InitialCondition,
    ModelOptions,
    SolverOptions,
    end_time,
    request_text,
)
from chutedyn.model.outputs import Landing
from chutedyn.model.params import Scenario
from chutedyn.simulation.multibody.outputs import (
    canopy_means,
    line_angles,
    plane_rows,
    series_width,
    swing_rows,
    tilt_angles,
)
from chutedyn.simulation.multibody.physics import (
    D_TENSION,
    ND,
    P_G,
    P_N,
    P_RIGID,
    integrate,
    peak_tension,
)
from chutedyn.simulation.multibody.simulate import built_model, check_status
from chutedyn.simulation.multibody.trim import (
    GAUSS_NEWTON,
    SLACK_TRIM,
    TRIM_RESIDUAL,
    no_trim,
    perturb,
    trim_problem,
    trim_search,
    trimmed_state,
)

#: :func:`start_state`'s codes: a start, no trim, a slack riser in the trim.
STARTED, NO_TRIM, SLACK = 0, 1, 2

#: The entries of :func:`fly_down`'s measures: the touchdown's time [s], the capsule's
#: velocity (n1, n2, n3) [m/s], the swing angles and rates of the centroid-capsule line
#: (:func:`.outputs.line_angles`: ``theta`` [rad], ``theta_dot`` [rad/s], ``swing``
#: [rad], ``swing_rate`` [rad/s]), the largest ``swing`` and the largest magnitudes of the
#: in-plane and out-of-plane angles (:func:`.outputs.plane_rows`) on the output rows of
#: the final window [rad], and the largest riser tension of the descent [N].
(M_TIME, M_V1, M_V2, M_V3, M_THETA, M_THETA_DOT, M_SWING, M_SWING_RATE, M_MAX_SWING,
 M_MAX_IN_PLANE, M_MAX_OUT_OF_PLANE, M_PEAK) = range(12)
NM = 12


@kernel(nogil=True)
def start_state(x0s, work, M, altitude, wind, length, iterations, tol, ftol, theta,
                theta_dot, v_air, cross_rate):
    """The trim of ``work`` from the guesses ``x0s`` and the start on it.

    ``x0s``, ``work``, ``wind`` are :func:`.trim.trim_problem`'s at ``altitude`` [m],
    ``length`` the loaded riser length [m], ``iterations``, ``tol``, ``ftol``
    :data:`.trim.GAUSS_NEWTON`; ``M`` is the model flown, whose ``l0`` the trim sets.
    ``theta`` [rad], ``theta_dot``, ``cross_rate`` [rad/s] as
    :func:`.trim.initial_state`; ``v_air`` is B*'s ``(v1, v3)`` through the air [m/s],
    NaN for the trim's velocity.

    Returns
    -------
    code : int
        :data:`STARTED`, :data:`NO_TRIM` or :data:`SLACK`.
    worst : float
        The trim's largest acceleration left [m/s^2].
    y0 : ndarray
        The start (meaningful with :data:`STARTED`).
    descent_rate : float
        The trim's ``V3`` over the ground [m/s].
    """
    n = int(M.P[P_N])
    size = (13 if M.P[P_RIGID] > 0.5 else 6) + 6 * n
    y, dy, diag = np.empty(size), np.empty(size), np.empty((n, ND))
    x, _fun, worst = trim_search(x0s, work, altitude, wind, length, iterations, tol, ftol)
    if not worst <= TRIM_RESIDUAL * M.P[P_G]:
        return NO_TRIM, worst, y, np.nan
    velocity = trimmed_state(x, M, altitude, wind, y, dy, diag)
    for i in range(n):
        if diag[i, D_TENSION] <= 0.0:
            return SLACK, worst, y, np.nan
    v_b = velocity.copy()
    if not np.isnan(v_air[0]):
        v_b[0], v_b[1], v_b[2] = v_air[0] + wind[0], wind[1], v_air[1] + wind[2]
    perturb(y, M, altitude, theta, theta_dot, v_b, cross_rate)
    return STARTED, worst, y, velocity[2]


@kernel(nogil=True)
def fly_down(y0, M, t_end, dt_out, rtol, atol, h0, max_steps, window):
    """Fly ``M`` from ``y0`` to the ground (:func:`.physics.integrate`) and measure the
    touchdown and the output rows of its last ``window`` seconds.

    Returns
    -------
    status : int
        :func:`.physics.integrate`'s (1: on the ground).
    t_stop : float
        Where the integration stopped [s].
    measures : ndarray
        :data:`NM` entries (``M_TIME`` ...); NaN unless ``status`` is 1.
    last : ndarray
        The last state.
    """
    t, Y, status, t_stop, peak, _counts = integrate(y0, M, 0.0, t_end, dt_out, rtol, atol,
                                                    True, h0, max_steps)
    out = np.full(NM, np.nan)
    last = Y[Y.shape[0] - 1:]
    if status != 1:
        return status, t_stop, out, last[0].copy()
    c = canopy_means(last, M.P, 6)
    theta, theta_dot, swing, swing_rate = line_angles(last[:, 0:3] - c[:, 0:3],
                                                      last[:, 3:6] - c[:, 3:6])
    out[M_TIME] = t[-1]
    out[M_V1], out[M_V2], out[M_V3] = last[0, 3], last[0, 4], last[0, 5]
    out[M_THETA], out[M_THETA_DOT] = theta[0], theta_dot[0]
    out[M_SWING], out[M_SWING_RATE] = swing[0], swing_rate[0]
    rows = Y[np.searchsorted(t, t[-1] - window):]
    in_plane, out_of_plane = plane_rows(rows, M.P)
    out[M_MAX_SWING] = np.max(swing_rows(rows, M.P))
    out[M_MAX_IN_PLANE] = np.max(np.abs(in_plane))
    out[M_MAX_OUT_OF_PLANE] = np.max(np.abs(out_of_plane))
    # the peak over the accepted steps and the output points between them
    out[M_PEAK] = max(np.max(peak), peak_tension(Y, M))
    return status, t_stop, out, last[0].copy()


class Touchdown(NamedTuple):
    """What :func:`descend` measured (SI): a sample's raw measures, which the Monte Carlo
    runner turns into its results (:func:`chutedyn.montecarlo.multibody_landing.landing`).

    Attributes
    ----------
    landing : Landing
        The landing record (its ``trim_descent_rate`` NaN: not computed).
    max_swing, max_in_plane, max_out_of_plane : float
        Largest swing angle from the vertical, and largest magnitudes of the in-plane and
        out-of-plane angles, on the output rows of the final window [rad].
    start, end : ndarray
        The first and the last state.
    """

    landing: Landing
    max_swing: float
    max_in_plane: float
    max_out_of_plane: float
    start: np.ndarray
    end: np.ndarray


def descend(scenario: Scenario, options: ModelOptions, solver: SolverOptions,
            initial: InitialCondition, window: float) -> Touchdown:
    """Fly ``scenario`` from its trim to the ground and measure the touchdown.

    Unlike :func:`~.simulate.fly` it computes no spin rate and so does not warn of a
    cluster that turns about the vertical (a Monte Carlo sample's warnings are not shown).

    Parameters
    ----------
    scenario : Scenario
        Needs what :func:`.simulate.fly` needs; a [deployment] section is refused (a
        descent from line stretch is :func:`~.simulate.fly`'s).
    options : ModelOptions
    solver : SolverOptions
        Filled in for the multibody model (:meth:`SolverOptions.for_model`); the trim is
        always the compiled solver's.
    initial : InitialCondition
        As :func:`~.simulate.fly`'s from ``start="trim"``.
    window : float
        The final window [s] of :attr:`Touchdown.max_swing` and the others.

    Returns
    -------
    Touchdown

    Raises
    ------
    ChutedynError
        As :func:`~.simulate.fly`: no trim, a slack riser, a run too large for memory, an
        integration that stops or does not reach the ground.
    """
    if scenario.deployment is not None:
        raise ChutedynError("descend flies the open canopies from their trim: a scenario "
                            "with a [deployment] section is flown by fly()")
    model = built_model(scenario, options, initial, "trim")
    altitude = float(initial.altitude)
    x0s, work, wind, _rho = trim_problem(model, altitude)
    M = model.compiled._replace(l0=model.l0.copy())
    v_air = (np.full(2, np.nan) if initial.velocity is None
             else np.array(initial.velocity, dtype=float))
    code, worst, y0, rate = start_state(x0s, work, M, altitude, wind, model.riser_length,
                                        *GAUSS_NEWTON, float(initial.theta),
                                        float(initial.theta_dot), v_air,
                                        float(initial.cross_rate))
    if code == NO_TRIM:
        raise no_trim(altitude, worst)
    if code == SLACK:
        raise ChutedynError(SLACK_TRIM)
    t_end, _ground = end_time("ground", altitude, rate)
    check_output_grid(request_text(True, t_end, solver.dt_out), t_end, solver.dt_out,
                      y0.size + series_width(model))
    status, t_stop, m, end = fly_down(y0, M, t_end, solver.dt_out, solver.rtol, solver.atol,
                                      min(0.01, solver.dt_out), solver.max_steps,
                                      float(window))
    check_status(status, t_stop, True)
    tilt = float(tilt_angles(end[None, :])[0]) if model.rigid else float("nan")
    landing = Landing.at(m[M_TIME], m[M_V1:M_V3 + 1], m[M_THETA:M_SWING_RATE + 1], tilt=tilt,
                         peak_tension=m[M_PEAK], trim_descent_rate=float("nan"))
    return Touchdown(landing, float(m[M_MAX_SWING]), float(m[M_MAX_IN_PLANE]),
                     float(m[M_MAX_OUT_OF_PLANE]), y0, end)
