"""Shooting, monodromy and continuation (chutedyn.core.periodic) against the Hopf normal
form, whose cycles, periods and Floquet multipliers are known in closed form."""

import math

import numpy as np
import pytest

from chutedyn.core import periodic
from chutedyn.core.jacobian import jacobian, oscillatory_mode

OMEGA = 1.3


def supercritical(y, mu):
    """x' = mu x - w y - x r^2, y' = w x + mu y - y r^2: a cycle r = sqrt(mu) for mu > 0."""
    x, v = y
    r2 = x * x + v * v
    return np.array([mu * x - OMEGA * v - x * r2, OMEGA * x + mu * v - v * r2])


def subcritical(y, mu):
    """The same with r' = r (mu + r^2 - r^4): cycles where mu = r^4 - r^2, a fold at
    mu = -1/4, r^2 = 1/2 (stable above it, unstable below)."""
    x, v = y
    r2 = x * x + v * v
    g = mu + r2 - r2 * r2
    return np.array([g * x - OMEGA * v, OMEGA * x + g * v])


@pytest.mark.parametrize("mu", [0.04, 0.25, 1.0])
def test_shooting_finds_the_cycle_and_its_multiplier(mu):
    orbit = periodic.shoot(supercritical, [0.8 * math.sqrt(mu), 0.0], 5.0, mu, phase=1)
    assert orbit is not None
    assert orbit.y0[0] == pytest.approx(math.sqrt(mu), rel=1e-7)
    assert orbit.period == pytest.approx(2 * math.pi / OMEGA, rel=1e-9)
    # r' = r (mu - r^2) linearised at r^2 = mu: the multiplier exp(-2 mu T)
    (m,) = orbit.multipliers
    assert abs(m) == pytest.approx(math.exp(-2 * mu * orbit.period), rel=1e-5)


def test_a_cycle_repeats_over_many_periods():
    orbit = periodic.shoot(supercritical, [0.4, 0.0], 5.0, 0.25, phase=1)
    n = 20
    out = periodic.flow(supercritical, orbit.y0[:, None], n * orbit.period, 0.25,
                        t_eval=orbit.period * np.arange(1, n + 1))
    assert np.max(np.abs(out.y - orbit.y0[:, None])) < 1e-8


def _mode(f, lam):
    """The oscillatory mode of ``f`` at the origin (the one linearisation of the package)."""
    return oscillatory_mode(jacobian(lambda y: f(y, lam), [0.0, 0.0], [1.0, 1.0]), (0, 1))


def test_continuation_follows_the_family_through_a_fold():
    amplitudes = np.linspace(0.2, 1.1, 19)
    start = periodic.hopf_guess([0.0, 0.0], _mode(subcritical, -0.04), -0.04, 0, 0.2)
    branch = periodic.continue_in_amplitude(subcritical, start, 1, 0, 0.0, amplitudes)
    assert branch.amplitudes.size == amplitudes.size, branch.stop
    lam = np.array([o.lam for o in branch.orbits])
    r2 = branch.amplitudes ** 2
    np.testing.assert_allclose(lam, r2 * r2 - r2, atol=1e-6)
    stable = np.array([abs(o.multipliers[0]) < 1 for o in branch.orbits])
    np.testing.assert_array_equal(stable, r2 > 0.5 + 1e-9)  # the fold at r^2 = 1/2


def test_a_guess_far_from_any_cycle_fails_cleanly():
    assert periodic.shoot(supercritical, [0.5, 0.0], 5.0, -0.5, phase=1) is None


def test_the_equilibrium_mode_and_the_hopf_guess():
    """The normal form's eigenvalues at the origin are mu +/- i omega; the guess is the
    linear orbit of amplitude A, started at the maximum of x, period 2 pi / omega."""
    mode = _mode(supercritical, 0.1)
    assert mode.omega == pytest.approx(OMEGA, rel=1e-9)
    assert mode.growth == pytest.approx(0.1, rel=1e-6)
    y0, period, lam = periodic.hopf_guess([0.0, 0.0], mode, 0.1, 0, 0.3)
    np.testing.assert_allclose(y0, [0.3, 0.0], atol=1e-12)
    assert period == pytest.approx(2 * math.pi / OMEGA, rel=1e-9) and lam == 0.1
    assert oscillatory_mode(np.diag([-1.0, -2.0]), (0,)) is None


def test_the_mode_is_picked_by_the_states_it_moves():
    """Two oscillators, uncoupled: the swing of states (2, 3) is picked by its
    participation, though the other one decays more slowly."""
    J = np.zeros((4, 4))
    J[:2, :2] = [[-0.01, -3.0], [3.0, -0.01]]  # least damped, not the swing
    J[2:, 2:] = [[-0.2, -0.5], [0.5, -0.2]]
    mode = oscillatory_mode(J, (2, 3))
    assert (mode.omega, mode.growth) == pytest.approx((0.5, -0.2), rel=1e-12)
    assert oscillatory_mode(J, (0, 1)).omega == pytest.approx(3.0, rel=1e-12)


def test_a_flow_that_spends_its_evaluation_budget_fails_cleanly():
    """A trajectory that needs more than ``MAX_EVALUATIONS`` right-hand-side calls counts
    as a failed flow (``FloatingPointError``, which shooting treats as no orbit) instead of
    running on; within the budget the same flow succeeds."""
    def runaway(y, lam):  # y' = y^2 blows up at t = 1 from y = 1
        return y * y

    ok = periodic.flow(runaway, np.array([[1.0]]), 0.5, 0.0)
    assert ok.y[0, -1] == pytest.approx(2.0, rel=1e-8)
    with pytest.raises(FloatingPointError):
        periodic.flow(runaway, np.array([[1.0]]), 2.0, 0.0)
    with pytest.raises(FloatingPointError, match="right-hand-side evaluations"):
        periodic.flow(runaway, np.array([[1.0]]), 0.5, 0.0, max_evaluations=ok.nfev - 1)
    assert periodic.flow(runaway, np.array([[1.0]]), 0.5, 0.0,
                         max_evaluations=None).nfev == ok.nfev
