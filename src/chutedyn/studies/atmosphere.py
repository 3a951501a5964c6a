"""Air density for the studies: the paper's flight point and the standard atmosphere.

The paper gives no altitude. Its simulations (Sec. IV.B) fix the speed V_inf of the pivot
point, and the equilibrium of Sec. III.E fixes q_inf (``W_tot = n_p q_inf S_ref C_A``), so
the density of the Table 2 point is ``rho = 2 q_inf / V_inf^2`` (about 1.05 kg/m^3, the
standard atmosphere near 1.6 km, for cases a-e). Density against altitude is the
US Standard Atmosphere 1976, through the ``ambiance`` package (its ICAO 1993 atmosphere
is identical to the 1976 one below 32 km), valid from -5.004 km to 81.02 km geometric
altitude.
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.core import aerodynamics
from chutedyn.core.atmosphere import US1976_RANGE, us1976_density
from chutedyn.linear.analysis import analyze
from chutedyn.model.params import Scenario


def standard_density(altitude):
    """US Standard Atmosphere 1976 density at geometric ``altitude`` [m] -> [kg/m^3].

    :func:`chutedyn.core.atmosphere.us1976_density`, returning a float for a scalar.

    Raises
    ------
    ChutedynError
        If an altitude is outside :data:`chutedyn.core.atmosphere.US1976_RANGE`.
    """
    rho = us1976_density(altitude)
    return rho if np.ndim(altitude) else float(rho)


def standard_altitude(density: float) -> float:
    """Geometric altitude [m] at which the standard atmosphere has ``density`` [kg/m^3]."""
    from ambiance import Atmosphere

    lo, hi = (standard_density(h) for h in US1976_RANGE)
    if not hi <= density <= lo:
        raise ChutedynError(f"air density {density:.6g} kg/m^3 is outside the standard "
                            f"atmosphere's {hi:.4g} .. {lo:.4g} kg/m^3")
    return float(Atmosphere.from_density(density).h[0])


def flight_density(scenario: Scenario) -> float:
    """Density of the scenario's flight point, ``2 q_inf / V_inf^2`` (Eqs. 17, 20) [kg/m^3].

    Raises
    ------
    ChutedynError
        If the scenario has no [flight] section.
    """
    if scenario.flight is None:
        raise ChutedynError("the air density needs [flight] airspeed (rho = 2 q_inf/V_inf^2) "
                            "or an altitude (standard atmosphere)")
    return float(aerodynamics.flight_density(analyze(scenario).q_inf, scenario.flight.airspeed))
