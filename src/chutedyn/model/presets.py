"""The paper's cases a-f (Table 3) on the system parameters of Table 2, and two realistic
presets (:data:`REALISTIC`: a capsule under two or three CPAS-like mains, capsule
aerodynamics on; the paper's cases keep it off).

The presets are written in the paper's units and read through the same validating
path as a user's TOML file (:func:`chutedyn.model.config.scenario_from_dict`).

Gravity
-------
Table 2 does not state g. Table 3's printed L_L (Eq. 41) and Table 2's R_L = 114.43 ft
(Eq. 3) are all reproduced to the printed two decimals only for
32.16999 ft/s^2 <= g <= 32.17243 ft/s^2; the standard 32.174 ft/s^2 gives 174.03 ft and
135.53 ft for cases b and f instead of the printed 174.02 ft and 135.52 ft. The presets
therefore use g = 32.17 ft/s^2, the value the paper evidently used
(``tests/paper/test_table3.py`` checks both statements).
"""

from __future__ import annotations

import copy
import math
from typing import TYPE_CHECKING

from chutedyn.base.errors import ChutedynError
from chutedyn.model.starts import SEC4B_START

if TYPE_CHECKING:
    from chutedyn.model.params import Scenario

#: Table 2, in the paper's units (g: see the module docstring).
TABLE2 = {
    "parachute_count": 2,
    "reference_area": "10563 ft^2",
    "riser_length": "235 ft",
    "capsule_weight": "20814 lbf",
    "parachute_dry_weight": "656 lbf",
    "parachute_mass": "614 slug",
    "gravity": "32.17 ft/s^2",
}

#: Table 3 rows: C_A, C_N_alpha [1/rad], (C_N_alpha_dot)_tot [s/rad], and the printed
#: L_L [ft] and q_inf [lbf/ft^2] (kept for comparison only; never used as input).
TABLE3 = {
    "a": {"C_A": 0.85, "C_N_alpha": 0.85, "damping": 0.0, "L_L": 114.43, "q_inf": 1.190},
    "b": {"C_A": 0.85, "C_N_alpha": 0.30, "damping": 0.0, "L_L": 174.02, "q_inf": 1.198},
    "c": {"C_A": 0.85, "C_N_alpha": 0.00, "damping": 0.0, "L_L": 243.07, "q_inf": 1.215},
    "d": {"C_A": 0.85, "C_N_alpha": 0.85, "damping": -0.160, "L_L": 114.43, "q_inf": 1.190},
    "e": {"C_A": 0.85, "C_N_alpha": 0.85, "damping": 0.304, "L_L": 114.43, "q_inf": 1.190},
    "f": {"C_A": 0.425, "C_N_alpha": 0.30, "damping": 0.0, "L_L": 135.52, "q_inf": 2.391},
}

#: The case letters of Table 3, ``("a", ..., "f")``: ``preset(case)`` and ``--case``.
CASES = tuple(TABLE3)

#: Sec. IV.B: |v_B*(0)| = |-5.94 n1 + 33.67 n3| ft/s for C_A = 0.85 and
#: |-8.3351 n1 + 47.27 n3| ft/s for case f (C_A = 0.425).
AIRSPEED = {0.85: "34.19 ft/s", 0.425: "48.0 ft/s"}

#: Trim angle of attack of Sec. IV.B ("a trim angle of attack of 10 deg").
TRIM_ANGLE = "10 deg"


#: Multibody sections of every preset. The paper gives no riser, flyout or capsule data
#: (Sec. IV.B); these are our documented assumptions (docs/multibody.md): risers that
#: stretch about 2 % under their steady load, a 12 deg flyout (beyond the canopies' own
#: 10 deg trim cone, so that their normal force holds them in against the contact that
#: pushes them apart: docs/multibody.md, "Contact and flyout"), and a
#: capsule of Orion-like inertia (16.5 ft diameter, 647 slug) attached 6 ft above its
#: mass centre, without drag (the paper neglects capsule aerodynamics).
MULTIBODY = {
    "riser": {"stiffness": "2300 lbf/ft", "damping": "400 lbf*s/ft"},
    "cluster": {"flyout_angle": "12 deg"},
    "capsule": {
        "inertia_xx": "5000 slug*ft^2", "inertia_yy": "5000 slug*ft^2",
        "inertia_zz": "7000 slug*ft^2", "inertia_xy": "0 slug*ft^2",
        "inertia_xz": "0 slug*ft^2", "inertia_yz": "0 slug*ft^2",
        "attachment_x": "0 ft", "attachment_y": "0 ft", "attachment_z": "-6 ft",
        "drag_area": "0 ft^2",
    },
}

#: Apparent-mass section of every preset, used only where a run turns the model on
#: (``ModelOptions(apparent_mass=True)``, ``--apparent-mass``; off, the presets are the
#: paper's cases). The paper gives no apparent mass; these are the exact potential-flow
#: coefficients of the oblate spheroid c/a = 1/2 -- the enclosed air of a hemispherical
#: canopy of radius R, volume (2/3) pi R^3, reshaped as the spheroid of the same radius
#: and volume (:func:`chutedyn.core.dynamics.spheroid_added_mass_coefficients`; Lamb,
#: *Hydrodynamics*, 1932, Ch. V, the translating ellipsoid; Tuckerman, NACA Report 210,
#: 1925). They are not measured parachute values (an assumption): docs/apparent-mass.md
#: gives the reasoning and its limits. With them the multibody model's cases a and d
#: (10 deg flyout) swing up until the run stops (docs/apparent-mass.md).
APPARENT_MASS_ASPECT = 0.5


def apparent_mass_reference() -> dict:
    """The presets' [apparent_mass] section (:data:`APPARENT_MASS_ASPECT`), as TOML values."""
    from chutedyn.core.dynamics import spheroid_added_mass_coefficients

    k_a, k_n = spheroid_added_mass_coefficients(APPARENT_MASS_ASPECT)
    return {"axial_coefficient": round(k_a, 6), "normal_coefficient": round(k_n, 6)}


def sec4b_start(case: str) -> dict:
    """The Sec. IV.B initial condition of preset ``case`` in SI.

    Returns
    -------
    dict
        ``altitude`` of B* [m], ``theta`` [rad], ``theta_dot`` [rad/s] and ``velocity``
        ``(v1, v3)`` of B* in N [m/s].
    """
    from chutedyn.base.units import parse_quantity

    v1, v3 = SEC4B_START["velocity"][_row(case)["C_A"]]
    return {"altitude": parse_quantity(SEC4B_START["altitude"], "length"),
            "theta": parse_quantity(SEC4B_START["theta"], "angle"),
            "theta_dot": parse_quantity(SEC4B_START["theta_dot"], "angular_rate"),
            "velocity": (parse_quantity(v1, "velocity"), parse_quantity(v3, "velocity"))}


def preset_dict(case: str) -> dict:
    """The TOML document (as nested dicts, paper units) of preset ``case``."""
    row = _row(case)
    return {
        "system": dict(TABLE2),
        "aero": {
            "axial_force_coefficient": row["C_A"],
            "normal_force_slope": f"{row['C_N_alpha']} 1/rad",
            "damping_total": f"{row['damping']} s/rad",
            "trim_angle": TRIM_ANGLE,
        },
        "flight": {"airspeed": AIRSPEED[row["C_A"]]},
        **copy.deepcopy(MULTIBODY),
        "apparent_mass": apparent_mass_reference(),
    }


#: Diameter of the Orion-like capsule [ft]: the MULTIBODY inertia's 16.5 ft (an assumption,
#: above), the reference length of the shipped capsule table.
CAPSULE_DIAMETER_FT = 16.5


def _capsule_drag_area_ft2() -> float:
    """``C_A(0) pi D^2 / 4`` [ft^2] of the shipped capsule table (C_A(0) = 1.30, an
    assumption: chutedyn/data/capsule.csv) on the 16.5 ft capsule: about 278 ft^2."""
    from chutedyn.model.aero_tables import capsule_table

    return round(float(capsule_table()[0, 1]) * math.pi / 4 * CAPSULE_DIAMETER_FT ** 2, 1)


#: Main parachute of the realistic presets: Orion CPAS main, a 116 ft nominal-diameter
#: ringsail, so S_0 = pi D_0^2 / 4 = 10568 ft^2 (D_0 as Ray and Machin, "Pendulum Motion in
#: Main Parachute Clusters", AIAA 2015, NASA 20150003485, define it: D_0 = sqrt(4 S_0 / pi)).
#: Per canopy: the paper's Table 2 dry weight and mass shared by its two canopies,
#: 328 lbf and 307 slug (an assumption: the paper's model of the CPAS drop tests, not
#: a measured CPAS value).
CPAS_MAIN = {"reference_area": "10568 ft^2", "dry_weight_lbf": 328.0, "mass_slug": 307.0}

#: The realistic presets (``preset("cpas-like-2")``, ``--preset cpas-like-2``): name ->
#: (canopy count, flyout angle, airspeed V_inf). A capsule under two or three CPAS-like
#: mains, with capsule aerodynamics on. Sources and assumptions, number by number:
#:
#: - capsule weight 20814 lbf, riser length 235 ft, g: the paper's Table 2 (the paper's
#:   model of the CPAS two-main tests);
#: - canopy: :data:`CPAS_MAIN`; C_A = 0.85, C_N_alpha = 0.85 1/rad,
#:   (C_N_alpha_dot)_tot = 0, trim 10 deg: the paper's case a (Table 3), not measured;
#: - airspeed: chosen so that the flight condition's density (rho = 2 q_inf / V_inf^2,
#:   canopies alone) is just below sea level, 0.00236 slug/ft^3: under two mains that is a
#:   31.8 ft/s descent, inside the CPAS limit of 33 ft/s under two mains at sea level
#:   (E. S. Ray, "Measurement of CPAS Main Parachute Rate of Descent", NASA 20110011560);
#:   the capsule's drag slows the steady descent further;
#: - flyout 12 deg (two mains, as :data:`MULTIBODY`: beyond the canopies' own 10 deg trim
#:   cone, so that their normal force holds them against the contact) and 15 deg (three
#:   mains): assumptions;
#: - [riser], capsule inertia and attachment: :data:`MULTIBODY`'s
#:   assumptions;
#: - capsule drag area: the shipped capsule table's C_A(0) = 1.30 (an assumption,
#:   chutedyn/data/capsule.csv) on a 16.5 ft diameter: 278 ft^2; the rigid capsule's moment
#:   reference point at its mass centre (an assumption).
REALISTIC = {
    "cpas-like-2": (2, "12 deg", "31.8 ft/s"),
    "cpas-like-3": (3, "15 deg", "26.2 ft/s"),
}

#: Every preset name: the paper's cases, then the realistic presets.
PRESETS = CASES + tuple(REALISTIC)


def realistic_preset_dict(name: str) -> dict:
    """The TOML document (nested dicts, US units) of the realistic preset ``name``
    (:data:`REALISTIC`)."""
    if name not in REALISTIC:
        raise ChutedynError(f"preset {name!r} is not a realistic preset; choose one of "
                            f"{', '.join(REALISTIC)}")
    n, flyout, airspeed = REALISTIC[name]
    doc = {
        "system": {
            "parachute_count": n,
            "reference_area": CPAS_MAIN["reference_area"],
            "riser_length": TABLE2["riser_length"],
            "capsule_weight": TABLE2["capsule_weight"],
            "parachute_dry_weight": f"{n * CPAS_MAIN['dry_weight_lbf']:g} lbf",
            "parachute_mass": f"{n * CPAS_MAIN['mass_slug']:g} slug",
            "gravity": TABLE2["gravity"],
        },
        "aero": {"axial_force_coefficient": 0.85, "normal_force_slope": "0.85 1/rad",
                 "damping_total": "0 s/rad", "trim_angle": TRIM_ANGLE},
        "flight": {"airspeed": airspeed},
        **copy.deepcopy(MULTIBODY),
        "apparent_mass": apparent_mass_reference(),
    }
    doc["cluster"]["flyout_angle"] = flyout
    doc["capsule"]["drag_area"] = f"{_capsule_drag_area_ft2():g} ft^2"
    for axis in "xyz":
        doc["capsule"][f"moment_reference_{axis}"] = "0 ft"
    return doc


def preset(case: str) -> Scenario:
    """The validated scenario of Table 3 case ``case`` (``"a"`` ... ``"f"``), or of a
    realistic preset (:data:`REALISTIC`: ``"cpas-like-2"``, ``"cpas-like-3"``)."""
    from chutedyn.model.config import scenario_from_dict

    if case in REALISTIC:
        return scenario_from_dict(realistic_preset_dict(case), source=f"preset {case}",
                                  name=case)
    return scenario_from_dict(preset_dict(case), source=f"preset {case}", name=case)


def _row(case: str) -> dict:
    if case not in TABLE3:
        raise ChutedynError(f"case {case!r} is not a preset; choose one of "
                            f"{', '.join(PRESETS)}")
    return TABLE3[case]
