"""What sets the integrator's step in a Monte Carlo descent (docs/montecarlo.md, "What sets
the step"): not the canopies' relative motion.

The shipped multibody study (``src/chutedyn/data/montecarlo_multibody.toml``) linearised
about its trim: the mode that moves the canopies apart and together (the cluster's
"breathing") is slow and well damped, and the fastest modes are the risers' bounce. A
single canopy carrying the cluster's drag area, mass and riser stiffness has no such
mode, and its descents from the same starts take at least as many steps.
"""

from __future__ import annotations

import warnings
from importlib import resources

import numpy as np
import pytest

from chutedyn.base.errors import ChutedynWarning
from chutedyn.model.options import InitialCondition
from chutedyn.montecarlo import load_study
from chutedyn.montecarlo.multibody_landing import OPTIONS, SOLVER
from chutedyn.simulation.multibody.linear import linearise
from chutedyn.simulation.multibody.model import build_model
from chutedyn.simulation.multibody.simulate import fly

FT = 0.3048


@pytest.fixture(scope="module")
def scenario():
    return load_study(resources.files("chutedyn") / "data" / "montecarlo_multibody.toml").scenario


def _single_canopy(scenario):
    """One canopy with the cluster's drag area, canopy mass and riser stiffness and
    damping (the same trim speed and bounce frequency, no canopy spacing)."""
    sy, ri = scenario.system, scenario.riser
    n = sy.parachute_count
    return scenario.replace(
        system=sy.replace_si(parachute_count=1, reference_area=n * sy.reference_area,
                             parachute_mass=n * sy.parachute_mass,
                             parachute_dry_weight=n * sy.parachute_dry_weight),
        riser=ri.replace_si(stiffness=n * ri.stiffness, damping=n * ri.damping))


def _spacing_share(model, y0, vec):
    """Share of the canopies' separation along their joining line in the mode ``vec``,
    against the mode's largest position component."""
    b1, b2 = model.base(0), model.base(1)
    u = (y0[b1:b1 + 3] - y0[b2:b2 + 3]) / np.linalg.norm(y0[b1:b1 + 3] - y0[b2:b2 + 3])
    c = np.zeros(y0.size)
    c[b1:b1 + 3], c[b2:b2 + 3] = u, -u
    positions = [0, 1, 2, *range(b1, b1 + 3), *range(b2, b2 + 3)]
    return abs(c @ vec) / np.abs(vec[positions]).max()


def test_the_breathing_mode_is_slow_and_damped_and_the_fastest_modes_are_the_bounce(scenario):
    lin = linearise(build_model(scenario, OPTIONS), 1000.0)
    y0 = np.array(lin.trim.state)
    lam, vec = np.linalg.eig(lin.jacobian)
    share = np.array([_spacing_share(lin.trim.model, y0, vec[:, k]) for k in range(lam.size)])
    breathing = lam[np.argmax(np.where(lam.imag > 0, share, 0.0))]
    assert abs(breathing) < 1.0  # rad/s: slower than the risers' bounce
    assert -breathing.real / abs(breathing) > 0.3  # well damped
    assert np.abs(lam).max() < 4.0  # rad/s: the bounce, no mode near 8 rad/s
    assert abs(breathing) < 0.3 * np.abs(lam).max()


def test_a_single_canopy_of_the_same_drag_and_mass_takes_at_least_as_many_steps(scenario):
    one = _single_canopy(scenario)
    solver = SOLVER.for_model("multibody")
    rng = np.random.default_rng(1)
    steps = np.zeros(2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChutedynWarning)
        for _ in range(5):
            start = InitialCondition.si(4500 * FT, *rng.normal(0.0, 0.05, 2),
                                        cross_rate=rng.normal(0.0, 0.05))
            options = OPTIONS.with_wind_si((*rng.uniform(-8.0, 8.0, 2), 0.0))
            for k, case in enumerate((scenario, one)):
                meta = fly(case, options, solver, start, "ground").meta
                steps[k] += meta["accepted_steps"] + meta["rejected_steps"]
    assert 0 < steps[0] <= steps[1]
