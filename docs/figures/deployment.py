"""Draw docs/images/deployment.png and deployment_two.png: the deployment of three CPAS-like
mains and of preset a's two mains from line stretch (docs/deployment.md), and print their
riser loads.

The ``cpas-like-3`` preset with (C_N_alpha_dot)_tot = 3.15 s/rad, which makes each canopy's
own unsteady derivative about 0 (Eq. 25 solved; with the preset's 0 it is -3.15 s/rad and a
reefed canopy swings out about its riser), flown from line stretch at 150 ft/s and 8,000 ft:
a reefed stage at 8 % of the full drag area, a second at 25 % from 6 s, full open from 12 s
(canopy 3 disreefing 1 s late to full open), fill constants 4, 2, 2 (assumptions). Run from
the repository root::

    python docs/figures/deployment.py

The two mains of preset a, with (C_N_alpha_dot)_tot = 3.0 s/rad for the same reason, from
line stretch at 150 ft/s and 8,000 ft: reefed at 10 % of the full drag area, full open from
8 s with canopy 2 disreefing 0.5 s late (fill constants 4 and 2, assumptions).

docs/images/opening_loads.png: the opening-load factor X1 of one canopy flown from line
stretch against Pflanz's closed form, over ballistic mass ratios 0.1 to 100
(:func:`level_canopy`, :func:`opening_loads`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from chutedyn import preset
from chutedyn.core.opening_load import opening_load_factor
from chutedyn.model.config import scenario_from_dict
from chutedyn.model.options import InitialCondition, ModelOptions, SolverOptions
from chutedyn.model.params import DeploymentParameters, DeploymentStage
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.simulate import fly
from chutedyn.simulation.plots import plot_deployment, plot_opening_loads, stage_starts

IMAGES = Path(__file__).resolve().parents[2] / "docs" / "images"
OUT, OUT_TWO = IMAGES / "deployment.png", IMAGES / "deployment_two.png"
OUT_LOADS = IMAGES / "opening_loads.png"

#: The level canopy (:func:`level_canopy`): reference area [m^2], axial force coefficient
#: [-], fill constant [-] and line-stretch speed [m/s] (t_f = n D_0 / V = 0.5 s), the
#: canopy's dry mass [kg], gravity [m/s^2] and the constant density [kg/m^3].
AREA, C_A, FILL, SPEED = 10.0, 0.85, 14.0, 100.0
DRY, G, RHO = 0.2, 9.80665, 1.0
D0 = math.sqrt(4 * AREA / math.pi)
#: The aerodynamics the level canopy flies (the linear curve, trim at alpha = 0).
LINEAR = ModelOptions(aero="linear")
#: The mass ratios of the flown opening loads.
RATIOS = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0)

#: The deployment drawn (module docstring).
DEPLOYMENT = DeploymentParameters(stages=(
    DeploymentStage(drag_area=0.08, trigger_time="0 s", fill_constant=4.0),
    DeploymentStage(drag_area=0.25, trigger_time="6 s", fill_constant=2.0, exponent=2.0),
    DeploymentStage(drag_area=1.0, trigger_time="12 s", fill_constant=2.0, exponent=2.0,
                    delays=("0 s", "0 s", "1 s"))))


#: The two-canopy deployment drawn (module docstring).
DEPLOYMENT_TWO = DeploymentParameters(stages=(
    DeploymentStage(drag_area=0.10, trigger_time="0 s", fill_constant=4.0),
    DeploymentStage(drag_area=1.0, trigger_time="8 s", fill_constant=2.0, exponent=2.0,
                    delays=("0 s", "0.5 s"))))


def deploy(name: str, damping_total: str, deployment: DeploymentParameters):
    """The multibody run of preset ``name`` with ``damping_total`` and ``deployment`` from
    line stretch at 150 ft/s and 8,000 ft, for 60 s."""
    scenario = preset(name)
    scenario = scenario.replace(aero=scenario.aero.replace(damping_total=damping_total),
                                deployment=deployment)
    return fly(scenario, ModelOptions(), SolverOptions(dt_out=0.02).for_model("multibody"),
               InitialCondition(altitude="8000 ft", velocity=("0 ft/s", "150 ft/s"),
                                theta_dot="0.02 rad/s"), 60.0, start="line-stretch")


def _canopy_doc(mass: float, stages, unsteady: float, air: float, damping: str) -> dict:
    """The scenario document of :func:`level_canopy`."""
    airspeed = math.sqrt(2 * mass * G / (RHO * AREA * C_A))  # the density RHO
    return {"system": {"parachute_count": 1, "reference_area": f"{AREA} m^2",
                       "riser_length": "10 m", "capsule_weight": f"{(mass - DRY) * G} N",
                       "parachute_dry_weight": f"{DRY * G} N",
                       "parachute_mass": f"{DRY + air} kg", "gravity": f"{G} m/s^2"},
            "aero": {"axial_force_coefficient": C_A, "normal_force_slope": "0.85 1/rad",
                     "damping_total": f"{unsteady} s/rad", "trim_angle": "0 deg"},
            "flight": {"airspeed": f"{airspeed} m/s"},
            "riser": {"stiffness": "1e5 N/m", "damping": damping},
            "cluster": {"flyout_angle": "0 deg"},
            "deployment": {"stages": list(stages)}}


def level_canopy(mass: float, stages, *, air: float = 0.0, damping: str = "0 N*s/m"):
    """One canopy of AREA and C_A on a 10 m riser of 1e5 N/m (``damping``), under a capsule,
    ``mass`` [kg] with the canopy's DRY, flown through ``stages`` ([deployment] tables),
    with entrapped air ``air`` [kg] when open. The [flight] airspeed sets the constant
    density RHO (``2 W / (S C_A V^2)``); (C_N_alpha_dot)_tot makes the canopy's own unsteady
    derivative 0 (docs/deployment.md, "Limits": with a negative one, the light canopy swings
    out about its riser)."""
    scenario = scenario_from_dict(_canopy_doc(mass, stages, 0.0, air, damping),
                                  source="level canopy")
    own = build_model(scenario, LINEAR).P[ph.P_CNAD]
    return scenario_from_dict(_canopy_doc(mass, stages, -own, air, damping),
                              source="level canopy")


def fly_level(scenario, until: float, solver: SolverOptions, options: ModelOptions = LINEAR):
    """``scenario`` flown with ``options`` from line stretch level at SPEED, the riser
    horizontal, at 3000 m, to ``until`` [s]."""
    return fly(scenario, options, solver.for_model("multibody"),
               InitialCondition.si(altitude=3000.0, theta=math.pi / 2, theta_dot=0.0,
                                   velocity=(SPEED, 0.0)), until, start="line-stretch")


def opening_loads(exponent: float, ratios=RATIOS):
    """The level canopy opened from line stretch in one stage, its drag area from 0 as
    ``(t / t_f)^j``, at the mass ratios ``ratios``: the runs (to three fill times) and their
    loads' ``X_1`` and Pflanz's."""
    fill_time = FILL * D0 / SPEED
    stages = [{"drag_area": 1.0, "trigger_time": "0 s", "fill_constant": FILL,
               "exponent": exponent}]
    runs = [fly_level(level_canopy(a * RHO * AREA * C_A * SPEED * fill_time / 2, stages),
                      3 * fill_time, SolverOptions(dt_out=1e-3)) for a in ratios]
    return (runs, np.array([r.loads.x1[0, 0] for r in runs]),
            np.array([r.loads.pflanz_x1[0, 0] for r in runs]))


def draw_opening_loads(out=OUT_LOADS) -> None:
    """Draw the level canopy's X1 against Pflanz's over the mass ratio and print both."""
    curve = np.geomspace(0.1, 100.0, 121)
    curves, flown = {}, {}
    for j in (1.0, 2.0):
        _, x1, pflanz = opening_loads(j)
        print(f"j = {j:g}: A {RATIOS}\n  flown   {np.round(x1, 4)}\n  Pflanz  "
              f"{np.round(pflanz, 4)}")
        curves[f"Pflanz, j = {j:g}"] = opening_load_factor(curve, j)[0]
        flown[f"flown, j = {j:g}"] = (np.array(RATIOS), x1)
    plot_opening_loads(curve, curves, flown, out,
                       title="one canopy from line stretch at 100 m/s: X1 against Pflanz's")


def main() -> None:
    for name, damping, deployment, out, title in (
            ("cpas-like-3", "3.15 s/rad", DEPLOYMENT, OUT,
             "cpas-like-3 from line stretch: reefed 8 %, 25 %, full open"),
            ("a", "3.0 s/rad", DEPLOYMENT_TWO, OUT_TWO,
             "preset a from line stretch: reefed 10 %, full open, canopy 2 0.5 s late")):
        run = deploy(name, damping, deployment)
        print(run.loads.to_pandas("us").round(3).to_string())
        print(f"trim descent rate {run.trim.descent_rate / 0.3048:.2f} ft/s, at 60 s "
              f"{run.series['v_PL_n3'][-1] / 0.3048:.2f} ft/s")
        plot_deployment(run.series, out, "us", title=title,
                        stage_starts=stage_starts(run.loads.start))
    draw_opening_loads()


if __name__ == "__main__":
    main()
