"""Swing angle of the capsule-cluster line and the pendulum plane, from positions.

The line's unit vector is the paper's b1, from the cluster point P_C to the capsule
P_L (Sec. III.A). The pendulum plane is the vertical plane through the principal
direction of b1's horizontal motion: the major axis ``e1`` of the covariance of b1's
north-east components (mean removed). In that plane the paper's Table 1 gives
``n1 . b1 = sin(theta)``, ``n3 . b1 = cos(theta)`` with n1 = e1, n3 = down, so
``theta = atan2(b1 . e1, b1 . n3)``; the swing across the plane is
``phi = atan2(b1 . e2, b1 . n3)``, e2 = n3 x e1 (n2 of Fig. 2, to the right of e1).
``e1`` is signed to have a positive north component (positive east for an east-west
plane), so a file whose north axis is the paper's n1 gives the paper's theta.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chutedyn.base.results import quantity_entry
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label

#: The per-sample arrays of :class:`SwingAngle` and their kinds.
_SAMPLES = (("theta", "angle"), ("phi", "angle"), ("length", "length"))


@dataclass(frozen=True, eq=False)
class SwingAngle:
    """Swing angles and the pendulum plane.

    Attributes
    ----------
    theta : ndarray
        Swing angle in the pendulum plane [rad] (Table 1's theta).
    phi : ndarray
        Swing angle across the plane [rad] (0 for planar motion).
    length : ndarray
        Distance P_L P_C [m].
    azimuth : float
        Direction of e1, from north towards east [rad], in (-pi/2, pi/2].
    in_plane_fraction : float
        Share of the horizontal variance of b1 along e1 (1: planar, 0.5: conical).
    """

    theta: np.ndarray
    phi: np.ndarray
    length: np.ndarray
    azimuth: float
    in_plane_fraction: float

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units`` (angles in degrees in both):
        ``theta``, ``phi``, ``length`` (lists) and ``azimuth`` as ``{"value", "unit"}``,
        and ``in_plane_fraction``."""
        out = {name: quantity_entry(getattr(self, name), kind, units) for name, kind in _SAMPLES}
        out["azimuth"] = quantity_entry(self.azimuth, "angle", units)
        out["in_plane_fraction"] = float(self.in_plane_fraction)
        return out

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """One row per sample: ``"theta [deg]"``, ``"phi [deg]"``, ``"length [unit]"``
        (the azimuth and in-plane fraction are :meth:`to_dict`)."""
        import pandas as pd

        return pd.DataFrame({f"{name} [{unit_label(kind, units)}]":
                             from_si(getattr(self, name), kind, units)
                             for name, kind in _SAMPLES})


def swing_angle(capsule, canopy) -> SwingAngle:
    """Swing angles of the line from ``canopy`` to ``capsule`` (both ``(n, 3)`` NED [m])."""
    r = np.asarray(capsule, dtype=float) - np.asarray(canopy, dtype=float)
    length = np.linalg.norm(r, axis=1)
    b1 = r / length[:, None]
    horizontal = b1[:, :2] - b1[:, :2].mean(axis=0)
    evals, evecs = np.linalg.eigh(horizontal.T @ horizontal)
    e1 = evecs[:, 1]
    if e1[0] < 0 or (e1[0] == 0 and e1[1] < 0):
        e1 = -e1
    e2 = np.array([-e1[1], e1[0]])  # n3 x e1 with n3 down: east of north is to the right
    total = float(evals.sum())
    return SwingAngle(
        theta=np.arctan2(b1[:, :2] @ e1, b1[:, 2]),
        phi=np.arctan2(b1[:, :2] @ e2, b1[:, 2]),
        length=length,
        azimuth=float(np.arctan2(e1[1], e1[0])),
        in_plane_fraction=float(evals[1] / total) if total > 0 else 1.0,
    )
