"""The paper's cases a-f (Table 3) on the system parameters of Table 2.

The presets are written in the paper's units and read through the same validating
path as a user's TOML file (:func:`chutedyn.config.scenario_from_dict`).

Gravity
-------
Table 2 does not state g. Table 3's printed L_L (Eq. 41) and Table 2's R_L = 114.43 ft
(Eq. 3) are all reproduced to the printed two decimals only for
32.16999 ft/s^2 <= g <= 32.17243 ft/s^2; the standard 32.174 ft/s^2 gives 174.03 ft and
135.53 ft for cases b and f instead of the printed 174.02 ft and 135.52 ft. The presets
therefore use g = 32.17 ft/s^2, the value the paper evidently used
(``tests/test_table3.py`` checks both statements).
"""

from __future__ import annotations

from .config import scenario_from_dict
from .errors import ChutedynError
from .params import Scenario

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

CASES = tuple(TABLE3)

#: Sec. IV.B: |v_B*(0)| = |-5.94 n1 + 33.67 n3| ft/s for C_A = 0.85 and
#: |-8.3351 n1 + 47.27 n3| ft/s for case f (C_A = 0.425).
AIRSPEED = {0.85: "34.19 ft/s", 0.425: "48.0 ft/s"}

#: Trim angle of attack of Sec. IV.B ("a trim angle of attack of 10 deg").
TRIM_ANGLE = "10 deg"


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
    }


def preset(case: str) -> Scenario:
    """The validated scenario of Table 3 case ``case`` (``"a"`` ... ``"f"``)."""
    return scenario_from_dict(preset_dict(case), source=f"preset {case}", name=case)


def _row(case: str) -> dict:
    if case not in TABLE3:
        raise ChutedynError(f"case {case!r} is not a preset; choose one of {', '.join(CASES)}")
    return TABLE3[case]
