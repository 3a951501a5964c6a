"""The measured pivot point: the point of the capsule-cluster line whose acceleration is least.

Sec. III.G defines the pivot point Q as the point of the line P_L P_C whose acceleration
in N is (nearly) zero; Eq. 38 fixes its distance L_L from the capsule by the
acceleration across the line, ``a^Q . b3 = 0``, and Eq. 41 predicts it. From data, the
point at fraction ``f`` of the way from P_L to P_C is ``r(f) = (1 - f) r_L + f r_C``, so
its acceleration is ``(1 - f) a_L + f a_C`` exactly, even if the risers stretch. Its
mean-square acceleration about the record mean,

    J(f) = < |a(f) - <a(f)>|^2 > = <|A|^2> + 2 f <A . D> + f^2 <|D|^2>,
    A = a_L - <a_L>,  D = (a_C - a_L) - <a_C - a_L>,

is a parabola in ``f``, least at ``f* = -<A . D> / <|D|^2>``; ``L_L = f* L`` with ``L``
the mean measured length. Two versions are computed: the *transverse* one, with each
acceleration projected across the line (``a - (a . b1) b1``: Eq. 38's criterion, in
three dimensions), which is the reported L_L, and the *total* one with the whole
acceleration. They agree for small swings; at larger ones the total version also
weighs the centripetal ``theta_dot^2`` terms along the line (Eq. 42) and moves away
from Eq. 41 (by ~1 % at 10 deg, see ``docs/identify.md``).

White measurement noise of variance ``n_L``, ``n_C`` in the two accelerations adds
``(1 - f)^2 n_L + f^2 n_C`` to ``J``, which would pull ``f*`` towards the quieter body;
that term is subtracted (the noise variances come from
:func:`chutedyn.flight.identify.smoothing.smoothed_derivative`).

The standard error of ``L_L`` comes from a moving-block bootstrap over time, with blocks
of one swing period (accelerations are correlated over a period).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import quantity_entry
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label

#: Bootstrap resamples.
BOOTSTRAP = 400

#: Positions along the line of the profile, as fractions of L (capsule 0, cluster 1).
PROFILE = np.linspace(-0.25, 1.25, 121)


@dataclass(frozen=True, eq=False)
class PivotSearch:
    """Result of :func:`pivot_search` (SI).

    Attributes
    ----------
    L : float
        Mean measured distance P_L P_C [m].
    L_L : float
        Distance from the capsule to the point of least acceleration [m].
    L_L_sigma : float
        Its bootstrap standard error [m].
    s : ndarray
        Positions along the line from the capsule towards the cluster [m] (the profile).
    rms : ndarray
        RMS acceleration about the mean at ``s``, noise removed [m/s^2].
    rms_raw : ndarray
        The same before the noise is removed [m/s^2].
    noise : tuple of float
        RMS acceleration noise of the capsule and of the cluster [m/s^2].
    samples : int
        Number of acceleration samples used.
    transverse : bool
        Whether the accelerations were projected across the line.
    """

    L: float
    L_L: float
    L_L_sigma: float
    s: np.ndarray
    rms: np.ndarray
    rms_raw: np.ndarray
    noise: tuple[float, float]
    samples: int
    transverse: bool

    def __post_init__(self):
        for name in ("s", "rms", "rms_raw"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def rms_min(self) -> float:
        """Least RMS acceleration on the line (at L_L) [m/s^2]."""
        return float(np.min(self.rms))

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units``: ``L``, ``L_L`` (with ``"sigma"``),
        ``rms_min``, ``noise`` (``capsule``, ``cluster``) as ``{"value", "unit"}``,
        ``samples``, ``transverse``, and ``profile`` (``s``, ``rms``, ``rms_raw`` as lists)."""
        return {"L": quantity_entry(self.L, "length", units),
                "L_L": quantity_entry(self.L_L, "length", units, self.L_L_sigma),
                "rms_min": quantity_entry(self.rms_min, "acceleration", units),
                "noise": {body: quantity_entry(v, "acceleration", units)
                          for body, v in zip(("capsule", "cluster"), self.noise, strict=True)},
                "samples": int(self.samples), "transverse": bool(self.transverse),
                "profile": {"s": quantity_entry(self.s, "length", units),
                            "rms": quantity_entry(self.rms, "acceleration", units),
                            "rms_raw": quantity_entry(self.rms_raw, "acceleration", units)}}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """The profile along the line, one row per position: ``"s [unit]"``,
        ``"rms [unit]"``, ``"rms_raw [unit]"`` (the single values are :meth:`to_dict`)."""
        import pandas as pd

        return pd.DataFrame({
            f"{name} [{unit_label(kind, units)}]": from_si(getattr(self, name), kind, units)
            for name, kind in (("s", "length"), ("rms", "acceleration"),
                               ("rms_raw", "acceleration"))})


def _moments(a_L, D, n_L, n_C):
    """Per-sample columns whose means give the parabola's coefficients, noise removed."""
    return np.column_stack([a_L, D, np.sum(a_L * D, axis=1) + n_L,
                            np.sum(D * D, axis=1) - n_L - n_C, np.sum(a_L * a_L, axis=1) - n_L])


def _coefficients(means):
    """``(<|A|^2>, <A.D>, <|D|^2>)`` from column means ``(..., 9)`` of :func:`_moments`."""
    mA, mD = means[..., 0:3], means[..., 3:6]
    return (means[..., 8] - np.sum(mA * mA, axis=-1), means[..., 6] - np.sum(mA * mD, axis=-1),
            means[..., 7] - np.sum(mD * mD, axis=-1))


def pivot_search(a_L, a_C, var_L, var_C, length, block: int, rng,
                 axis=None) -> PivotSearch:
    """Locate the point of least acceleration on the line P_L P_C (module docstring).

    Parameters
    ----------
    a_L, a_C : ndarray, shape (m, 3)
        Accelerations [m/s^2] of the capsule and the cluster at the same times (NED).
    var_L, var_C : array_like, shape (3,)
        Noise variances of their north, east, down components [m^2/s^4].
    length : float
        Mean distance P_L P_C [m].
    block : int
        Bootstrap block length in samples (about one swing period).
    rng : numpy.random.Generator
    axis : ndarray, shape (m, 3), optional
        Unit vectors b1 of the line: project the accelerations (and the noise) across it.

    Raises
    ------
    ChutedynError
        If the noise swamps the difference of the capsule's and the cluster's
        accelerations (the swing does not show above it).
    """
    a_L = np.asarray(a_L, dtype=float)
    a_C = np.asarray(a_C, dtype=float)
    weights = np.ones_like(a_L) if axis is None else 1.0 - np.asarray(axis) ** 2
    if axis is not None:
        a_L = a_L - np.sum(a_L * axis, axis=1, keepdims=True) * axis
        a_C = a_C - np.sum(a_C * axis, axis=1, keepdims=True) * axis
    n_L, n_C = weights @ np.asarray(var_L, float), weights @ np.asarray(var_C, float)
    D = a_C - a_L
    q = _moments(a_L, D, n_L, n_C)
    AA, AD, DD = _coefficients(q.mean(axis=0))
    noise_L, noise_C = float(n_L.mean()), float(n_C.mean())
    if not DD > 0.25 * (DD + noise_L + noise_C):
        raise ChutedynError(
            "the pivot search failed: the accelerations of the capsule and the cluster differ "
            f"by {np.sqrt(max(DD, 0.0)):.3g} m/s^2 RMS, less than their noise "
            f"({np.sqrt(noise_L + noise_C):.3g} m/s^2): the swing does not show above the noise")
    m = len(q)
    block = int(np.clip(block, 1, m))
    starts = rng.integers(0, m - block + 1, size=(BOOTSTRAP, -(-m // block)))
    csum = np.vstack([np.zeros(q.shape[1]), np.cumsum(q, axis=0)])
    sums = (csum[starts + block] - csum[starts]).sum(axis=1)
    _, bAD, bDD = _coefficients(sums / (starts.shape[1] * block))
    f_boot = -bAD[bDD > 0] / bDD[bDD > 0]
    f = -AD / DD
    J = AA + 2 * PROFILE * AD + PROFILE**2 * DD
    noise_part = (1 - PROFILE) ** 2 * noise_L + PROFILE**2 * noise_C
    return PivotSearch(L=float(length), L_L=float(f * length),
                       L_L_sigma=float(np.std(f_boot) * length), s=PROFILE * length,
                       rms=np.sqrt(np.maximum(J, 0.0)),
                       rms_raw=np.sqrt(np.maximum(J + noise_part, 0.0)),
                       noise=(float(np.sqrt(noise_L)), float(np.sqrt(noise_C))), samples=m,
                       transverse=axis is not None)
