"""Gaps, outliers and derivatives of noisy, irregularly sampled positions.

Derivatives come from cubic smoothing splines (:func:`scipy.interpolate.
make_smoothing_spline`), fitted to each gap-free segment separately, which take any
sample spacing. The spline minimises ``sum (y_i - f(t_i))^2 + lam int f''^2 dt``; for
spacing ``h`` it acts as the low-pass filter ``H(omega) = 1 / (1 + lam h omega^4)``, so
``lam = 1 / (h omega_c^4)`` puts its half-power point at a chosen cut-off ``omega_c``
(:func:`spline_lambda`). Tying ``omega_c`` to the pendulum frequency keeps the swing
(attenuated alike in every body, which leaves the pivot search unbiased) and removes the
noise above it. Within ``6.5 / omega_c`` of a segment's ends the spline's natural end
conditions bias the second derivative by more than 1 %; those samples are not used.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_smoothing_spline

from chutedyn.base.errors import ChutedynError

#: Residuals below this [m or m/s] are never outliers.
RESOLUTION = 1e-2

#: Samples in each local fit of the outlier screen.
OUTLIER_WINDOW = 15

#: End margin of a segment, in units of 1 / omega_c (see the module docstring).
END_MARGIN = 6.5

#: Random unit-noise series used to propagate noise through the spline derivative.
NOISE_PROBES = 8

#: Cut-off of the spline whose residuals measure the noise, in units of the cut-off.
NOISE_CUTOFF = 4.0

#: Fewest samples of a segment that is smoothed.
MIN_SEGMENT = 8


#: Default gap factor: a step of more than this many median steps splits the record.
GAP_FACTOR = 5.0


def segments(t, gap_factor: float = GAP_FACTOR) -> list[slice]:
    """Gap-free runs of samples: split where a step exceeds ``gap_factor`` x the median step."""
    steps = np.diff(t)
    cuts = np.flatnonzero(steps > gap_factor * np.median(steps)) + 1
    edges = np.r_[0, cuts, len(t)]
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def spline_lambda(t, cutoff: float) -> float:
    """Smoothing parameter that puts the spline's half-power point at ``cutoff`` [rad/s]."""
    h = (t[-1] - t[0]) / (len(t) - 1)
    return 1.0 / (h * cutoff**4)


def _fit(t, y, cutoff):
    return make_smoothing_spline(t, y, lam=spline_lambda(t, cutoff))


def reject_outliers(t, values, segs, threshold: float, window: int = OUTLIER_WINDOW,
                    max_passes: int = 5) -> np.ndarray:
    """Mask of samples that are not outliers in any column of ``values``.

    Each sample is compared with a cubic in time fitted by least squares to the
    ``window`` samples around it in its segment (shifted inwards at the segment's ends,
    the sample itself left out, so an outlier cannot hide itself). A sample whose
    residual exceeds ``threshold`` robust standard deviations of its column (1.4826 x
    the median absolute deviation, at least :data:`RESOLUTION`) in any column is
    dropped, and the fits are repeated without the dropped samples until the set no
    longer changes. Local fits take any spacing and have no end effects; the cubic
    follows the swing to within millimetres if a swing period holds at least about
    ``2 window`` samples.

    Parameters
    ----------
    t : ndarray, shape (n,)
    values : ndarray, shape (n, k)
        Positions [m] (or velocities [m/s]) of every body, side by side.
    segs : list of slice
        Gap-free segments (:func:`segments`); segments shorter than 6 samples are dropped.
    threshold : float
        Rejection threshold in robust standard deviations.
    window : int
        Samples in each local fit.
    max_passes : int
        Most passes of fitting and rejecting; each pass refits without the samples the
        last one rejected, and the passes stop when one keeps the same samples.
    """
    keep = np.zeros(len(t), dtype=bool)
    for seg in segs:
        ts, ys = t[seg], values[seg]
        m = len(ts)
        if m < 6:
            continue
        w = min(window, m)
        idx = np.clip(np.arange(m) - w // 2, 0, m - w)[:, None] + np.arange(w)
        tau = (ts[idx] - ts[:, None]) / (ts[-1] - ts[0]) * (m - 1) / w
        X = tau[..., None] ** np.arange(4)
        good = np.ones(m, dtype=bool)
        for _ in range(max_passes):
            wt = (good[idx] & (idx != np.arange(m)[:, None]))[..., None] * X
            XtX = np.einsum("iwp,iwq->ipq", wt, X) + 1e-9 * np.eye(4)
            coef = np.linalg.solve(XtX, np.einsum("iwp,iwk->ipk", wt, ys[idx]))
            r = ys - coef[:, 0, :]
            dev = np.abs(r - np.median(r[good], axis=0))
            scale = np.maximum(1.4826 * np.median(dev[good], axis=0), RESOLUTION)
            new = np.all(dev <= threshold * scale, axis=1)
            if np.array_equal(new, good):
                break
            good = new
        keep[seg] = good
    return keep


def smoothed_derivative(t, values, segs, cutoff: float, order: int, rng):
    """Derivative of smoothed columns, their noise variance, and the usable samples.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times [s].
    values : ndarray, shape (n, k)
        Columns to smooth (e.g. positions [m] of two bodies side by side).
    segs : list of slice
        Gap-free segments; each is smoothed on its own.
    cutoff : float
        Cut-off of the spline [rad/s].
    order : int
        Derivative order (2: acceleration from positions; 1: from velocities).
    rng : numpy.random.Generator
        For the noise probes.

    Returns
    -------
    derivative : ndarray, shape (n, k)
        The ``order``-th derivative of each smoothed column (NaN outside the usable samples).
    noise : ndarray, shape (k,)
        Mean variance of ``derivative`` due to white noise in ``values``: the noise
        variance of each column times the spline's variance gain. The gain comes from
        :data:`NOISE_PROBES` random unit-noise series run through the same spline; the
        noise variance from the residuals of a spline with :data:`NOISE_CUTOFF` times the
        cut-off (which leaves the swing in the fit), divided by the same residual of the
        unit-noise probes (which accounts for the noise the fit absorbs).
    usable : ndarray of bool, shape (n,)
        Samples farther than :data:`END_MARGIN` / ``cutoff`` from their segment's ends.
    """
    n, k = values.shape
    out = np.full((n, k), np.nan)
    usable = np.zeros(n, dtype=bool)
    margin = END_MARGIN / cutoff
    res2 = np.zeros(k)
    probe_res2 = gain = 0.0
    count = 0
    for seg in segs:
        ts = t[seg]
        inner = (ts >= ts[0] + margin) & (ts <= ts[-1] - margin)
        if len(ts) < MIN_SEGMENT or not np.any(inner):
            continue
        ys = values[seg]
        spline = _fit(ts, ys, cutoff)
        idx = np.arange(seg.start, seg.stop)[inner]
        out[idx] = spline.derivative(order)(ts[inner])
        usable[idx] = True
        probes = rng.standard_normal((len(ts), NOISE_PROBES))
        gain += float(np.sum(np.mean(_fit(ts, probes, cutoff).derivative(order)(ts[inner]) ** 2,
                                     axis=1)))
        count += int(np.count_nonzero(inner))
        wide = NOISE_CUTOFF * cutoff
        res2 += np.sum((ys - _fit(ts, ys, wide)(ts)) ** 2, axis=0)
        probe_res2 += float(np.mean(np.sum((probes - _fit(ts, probes, wide)(ts)) ** 2, axis=0)))
    if count == 0:
        raise ChutedynError(
            f"no gap-free stretch is longer than {2 * margin:.3g} s (twice the smoothing end "
            "margin, set by the swing period): the record is too fragmented for the pivot "
            "search")
    return out, res2 / probe_res2 * gain / count, usable
