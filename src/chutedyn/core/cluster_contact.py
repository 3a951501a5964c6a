"""Canopy-canopy contact in a cluster: a repulsion that never pulls, and the drag loss.

Pure numeric core (floats, SI). :mod:`chutedyn.simulation.multibody.physics` compiles
:func:`repulsion_shape` through :func:`chutedyn.base.compiled.kernel`; the model layer
(:mod:`chutedyn.simulation.multibody.model`) calibrates the strength with
:func:`flyout_balance` and the drag loss with :func:`cluster_efficiency`
(docs/multibody.md, "Contact and flyout").

The force on canopy ``i`` from canopy ``j``, along their separation ``s = r_i - r_j``
away from ``j``, is

    F(d) = F_c (1 - d / R)^2   for d < R,   0 for d >= R,   d = |s|,

with strength ``F_c`` [N] and range ``R`` [m]. It is never negative (it pushes, never
pulls), vanishes beyond ``R``, and is C1 at ``d = R`` (value and slope both 0 there).
Equal and opposite on the two canopies and a function of ``d`` alone, it is a
conservative internal force: it exerts no net force or torque on the cluster.
"""

from __future__ import annotations

import math

import numpy as np

from chutedyn.core.aerodynamics import nominal_diameter

#: Ratio of the inflated (projected) diameter to the nominal diameter, ``D_p / D_0``.
#: An assumption shaped like the ratios that Knacke, *Parachute Recovery Systems Design
#: Manual*, NWC TP 6575 (1987), Tables 5-1 to 5-5, lists for solid and slotted canopies
#: (about 0.6 to 0.7); not confirmed here against the manual's table.
PROJECTED_DIAMETER_RATIO = 0.7

#: Contact range in inflated diameters, ``R / D_p``. An assumption: two canopies touch
#: when their centres are ``D_p`` apart; the flow each one displaces reaches about half
#: a diameter further, so the repulsion fades to zero at ``1.5 D_p`` (about ``1.05 D_0``).
RANGE_PER_PROJECTED_DIAMETER = 1.5

#: Drag lost per canopy added, the slope of :func:`cluster_efficiency` [-]. An assumption
#: shaped like Knacke's cluster drag efficiency by canopy count (NWC TP 6575, 1987,
#: Ch. 5, "Parachute clusters": the cluster's drag coefficient falls below the single
#: canopy's as canopies are added); the manual's numbers were not confirmed here.
EFFICIENCY_LOSS_PER_CANOPY = 0.05


def contact_range(reference_area: float) -> float:
    """Range ``R`` [m] of the repulsion for canopies of reference area [m^2]:
    ``R = RANGE_PER_PROJECTED_DIAMETER * PROJECTED_DIAMETER_RATIO * D_0`` (assumptions
    above, shaped like Knacke, NWC TP 6575, Tables 5-1 to 5-5; ``D_0`` from
    :func:`chutedyn.core.aerodynamics.nominal_diameter`)."""
    return (RANGE_PER_PROJECTED_DIAMETER * PROJECTED_DIAMETER_RATIO
            * float(nominal_diameter(reference_area)))


def repulsion_shape(d: float, reach: float) -> float:
    """``(1 - d / R)^2`` for ``d < R``, else 0 (module docstring); ``d``, ``reach`` [m].

    The shape of the contact between the canopies of Fig. 2b (an assumption: C1 at the
    range, never negative)."""
    if d >= reach:
        return 0.0
    x = 1.0 - d / reach
    return x * x


def repulsion(d, strength: float, reach: float):
    """The repulsion ``F(d)`` [N] at separations ``d`` [m] (float or array), strength
    ``F_c`` [N] and range ``R`` [m] (module docstring; the canopies of Fig. 2b)."""
    x = np.clip(1.0 - np.asarray(d, dtype=float) / reach, 0.0, None)
    out = strength * x * x
    return float(out) if np.ndim(out) == 0 else out


def cluster_efficiency(n: int) -> float:
    """Drag efficiency of a cluster of ``n`` canopies, ``C_D,cluster / C_D,single`` [-]:
    ``1 - EFFICIENCY_LOSS_PER_CANOPY (n - 1)``, 1 for one canopy (assumption above,
    shaped like Knacke, NWC TP 6575, Sec. 5, cluster drag).

    Raises
    ------
    ValueError
        If ``n < 1`` or the relation gives no drag (``n > 20``).
    """
    eta = 1.0 - EFFICIENCY_LOSS_PER_CANOPY * (n - 1)
    if n < 1 or eta <= 0.0:
        raise ValueError(f"cluster_efficiency: n = {n} canopies is outside 1..20")
    return eta


def flyout_balance(psi: float, azimuth, length: float, reach: float, c_n: float,
                   c_a: float, reference_area: float, dry_weight: float,
                   total_weight: float, capsule_drag_area: float = 0.0):
    """Strength ``F_c`` [N] that makes the symmetric vertical descent at flyout ``psi``
    an equilibrium, and the dynamic pressure there [Pa].

    Each canopy at ``length`` [m] from the attachment point, flown out by ``psi`` [rad]
    at ``azimuth`` [rad] (array), is at the total angle of attack ``psi`` with normal
    coefficient ``c_n = C_N(psi)`` and (efficiency-reduced) axial coefficient ``c_a``
    (Eqs. 17-18 per canopy).
    Vertical balance of the system: ``W_tot = q (N S (c_a cos psi + c_n sin psi) + C_D S_L)``.
    Balance of one canopy across its riser, in the plane of riser and cluster axis
    (riser tension and axial force lie along the riser): its normal force ``q S c_n``
    inward, its dry weight's part ``W_dry sin psi`` and the repulsions' parts
    ``F(d_ij) cos psi |sin(dphi_ij / 2)|`` outward.

    Returns
    -------
    (strength, q, pull, shape) : float
        ``strength`` [N] (<= 0 where no repulsion can hold the flyout), ``q`` [Pa], the
        net inward force the repulsions balance [N], and ``sum_j shape |sin|`` [-] (0 when
        every other canopy is beyond the range).
    """
    az = np.asarray(azimuth, dtype=float)
    n = az.size
    q = total_weight / (n * reference_area * (c_a * math.cos(psi) + c_n * math.sin(psi))
                        + capsule_drag_area)
    pull = q * reference_area * c_n - dry_weight * math.sin(psi)
    total = 0.0
    for j in range(1, n):
        half = abs(math.sin(0.5 * (az[j] - az[0])))
        d = 2.0 * length * math.sin(psi) * half
        total += repulsion_shape(d, reach) * half
    if total <= 0.0:
        return 0.0, q, pull, 0.0
    return pull / (math.cos(psi) * total), q, pull, total
