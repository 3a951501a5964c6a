"""From a trajectory to period, damping, pendulum plane and pivot point.

The steps, each in its own module:

1. split the record at gaps (:func:`~chutedyn.flight.identify.smoothing.segments`);
2. screen outliers with local cubic fits
   (:func:`~chutedyn.flight.identify.smoothing.reject_outliers`);
3. on the samples kept: the swing angle and pendulum plane
   (:func:`~chutedyn.flight.identify.swing.swing_angle`) and the damped-sinusoid fit
   (:func:`~chutedyn.linear.sinusoid.fit_damped_sinusoid`), which must show a real
   oscillation (:func:`~chutedyn.linear.sinusoid.check_oscillation`);
4. accelerations of the capsule and of the cluster from smoothing splines with the cut-off
   ``cutoff_factor x omega_d`` (second derivative of positions, or first of velocities
   where the file has them), and their noise;
5. the point of least acceleration on the line, across the line (Eq. 38, the reported
   L_L) and in total (:func:`~chutedyn.flight.identify.pivot_search.pivot_search`);
6. with a scenario, Eq. 41 and the inversion of Eqs. 31-32
   (:func:`~chutedyn.flight.identify.inversion.invert_linear_model`) and, where
   :mod:`chutedyn.stability.modes` is present and the scenario has a [flight] airspeed, of the
   coupled
   pendulum mode (:func:`~chutedyn.flight.identify.modal.invert_coupled_modes`).
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.flight.identify.columns import ColumnMap
from chutedyn.flight.identify.inversion import invert_linear_model
from chutedyn.flight.identify.pivot_search import pivot_search
from chutedyn.flight.identify.reading import Trajectory, read_trajectory
from chutedyn.flight.identify.result import IdentifyResult
from chutedyn.flight.identify.smoothing import (
    GAP_FACTOR,
    reject_outliers,
    segments,
    smoothed_derivative,
)
from chutedyn.flight.identify.swing import swing_angle
from chutedyn.linear.sinusoid import check_oscillation, fit_damped_sinusoid
from chutedyn.model.params import Scenario

#: Fewest samples accepted.
MIN_SAMPLES = 30


def identify(trajectory: Trajectory, scenario: Scenario | None = None, *,
             cutoff_factor: float = 2.5, gap_factor: float = GAP_FACTOR,
             outlier_threshold: float = 5.0, seed: int = 0) -> IdentifyResult:
    """Reconstruct the pendulum motion of a measured trajectory (module docstring).

    Parameters
    ----------
    trajectory : Trajectory
        Capsule and cluster positions (:func:`~chutedyn.flight.identify.reading.read_trajectory`).
    scenario : Scenario, optional
        Masses, L, C_A (and nominal aerodynamics): adds Eq. 41 and the inferred C_N_alpha
        and (C_N_alpha_dot)_tot.
    cutoff_factor : float
        Cut-off of the acceleration splines in units of the swing frequency (> 1). Lower
        removes more noise; the swing itself is kept to ``1 / (1 + cutoff_factor^-4)``
        (97.5 % at 2.5), alike in all bodies.
    gap_factor : float
        A step longer than this many median steps is a gap.
    outlier_threshold : float
        Outlier threshold in robust standard deviations of the position residuals.
    seed : int
        Seed of the noise probes and the bootstrap (results are reproducible).

    Returns
    -------
    IdentifyResult

    Raises
    ------
    ChutedynError
        Too few samples, no oscillation found, or a pivot search the data cannot support.
    """
    for name, value, low in (("cutoff_factor", cutoff_factor, 1.0),
                             ("gap_factor", gap_factor, 1.0),
                             ("outlier_threshold", outlier_threshold, 2.0)):
        if not np.isfinite(value) or value <= low:
            raise ChutedynError(f"{name} = {value!r} is not allowed: must be a number > {low:g}")
    rng = np.random.default_rng(seed)
    t = trajectory.t
    _check_count(len(t), f"in {trajectory.source}")
    bodies = [trajectory.capsule, trajectory.canopy]
    if trajectory.has_velocity:
        bodies += [trajectory.capsule_velocity, trajectory.canopy_velocity]
    values = np.hstack(bodies)
    keep = reject_outliers(t, values, segments(t, gap_factor), outlier_threshold)
    t, values = t[keep], values[keep]
    _check_count(len(t), f"in {trajectory.source} after removing outliers")
    segs = segments(t, gap_factor)
    _check_geometry(t, values[:, 0:3] - values[:, 3:6])

    swing = swing_angle(values[:, 0:3], values[:, 3:6])
    fit = fit_damped_sinusoid(t, swing.theta, kind="angle")
    check_oscillation(fit)

    cutoff = cutoff_factor * fit.omega_d
    order, cols = (1, slice(6, 12)) if trajectory.has_velocity else (2, slice(0, 6))
    acc, noise, usable = smoothed_derivative(t, values[:, cols], segs, cutoff, order, rng)
    block = int(round(fit.period / np.median(np.diff(t))))
    line = values[usable, 0:3] - values[usable, 3:6]
    line /= np.linalg.norm(line, axis=1, keepdims=True)
    search = [pivot_search(acc[usable, 0:3], acc[usable, 3:6], noise[0:3], noise[3:6],
                           float(np.mean(swing.length)), block, rng, axis)
              for axis in (line, None)]
    model = coupled = None
    if scenario is not None:
        cov = fit.covariance[3:5, 3:5]
        model = invert_linear_model(scenario, fit.b, fit.omega_d, cov)
        coupled = _coupled(scenario, fit.b, fit.omega_d, cov,
                           (model.C_N_alpha, model.damping_total))
    return IdentifyResult(
        source=trajectory.source, t=t, theta=swing.theta, theta_fit=fit.model(t),
        phi=swing.phi, azimuth=swing.azimuth, in_plane_fraction=swing.in_plane_fraction,
        fit=fit, pivot=search[0], pivot_total=search[1], model=model, coupled=coupled,
        samples=len(t),
        outliers=int(np.count_nonzero(~keep)), missing=trajectory.missing,
        segments=len(segs), canopy_count=trajectory.canopy_count, cutoff=float(cutoff),
        acceleration_from="velocities" if trajectory.has_velocity else "positions")


def identify_file(path, columns: ColumnMap | None = None, scenario: Scenario | None = None,
                  **options) -> IdentifyResult:
    """:func:`identify` of a CSV or Parquet file (see :func:`read_trajectory`)."""
    return identify(read_trajectory(path, columns), scenario, **options)


def _coupled(scenario, b, omega_d, cov, start):
    """The coupled-mode inversion (:mod:`chutedyn.stability.modes`) where V_inf is given."""
    if scenario.flight is None:
        return None
    from chutedyn.flight.identify.modal import invert_coupled_modes

    return invert_coupled_modes(scenario, b, omega_d, cov, start)


def _check_geometry(t, line):
    """The capsule must hang below the cluster: a swing of less than 90 deg."""
    bad = ~(line[:, 2] > 0)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ChutedynError(
            f"the capsule is not below the cluster at t = {t[i]:.6g} s (down offset "
            f"{line[i, 2]:.4g} m): check the column map -- is an altitude mapped as 'down', "
            "or the capsule and a canopy swapped?")


def _check_count(n, where):
    if n < MIN_SAMPLES:
        raise ChutedynError(f"too few samples {where}: {n}; at least {MIN_SAMPLES} are needed "
                            "(and at least 1.5 swing periods)")
