"""Steady descent (trim) of the multibody model, and the initial state built on it.

The trim is the state in which every body moves with one constant velocity, the wind
at the trim altitude plus ``V = (V1, 0, V3)`` through the air (glide in the pendulum
plane n1-n3): the accelerations that
:func:`.physics.evaluate` returns vanish, and each riser's loaded length equals the
configured ``L / cos(psi)``, which sets its unstretched length ``l0`` (the issue's
derived default). The flyout is not imposed: the canopies sit where the contact's
repulsion balances their own normal force and dry weight, which the model's contact
strength makes ``psi`` in the symmetric vertical descent (:mod:`.model`).
Unknowns: ``V1, V3``, each canopy's position from the attachment point, each ``l0``;
equations: the 3 N + 3 accelerations and the N lengths, solved in
the least-squares sense by Gauss-Newton with a central-difference Jacobian and step
halving, from the symmetric guess (one equation is redundant: the system's yaw
about n3 is free). The residual is the compiled right-hand side
(:func:`.physics.evaluate`), the model's own physics, and the solver is compiled with
it, so a trim costs well under a millisecond (a Monte Carlo sample solves one). The
rigid capsule is held level with zero rate: its trim is exact when the risers'
resultant passes through its mass centre (no drag, or an attachment point on the
vertical through it); otherwise it settles from there. In a wind that changes with
altitude (a sounding, turbulence) no state is steady: the trim is then that of air
moving everywhere with the wind at the trim altitude (the density still that of each
body's altitude), and the start settles into the changing wind from there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.compiled import interpreted, kernel
from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import quantity_entry
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.core.aerodynamics import equilibrium_airspeed
from chutedyn.core.atmosphere import EnvironmentTable, environment_at
from chutedyn.model.params import copy_with
from chutedyn.simulation.multibody.deployment import drag_area_fractions
from chutedyn.simulation.multibody.model import MultibodyModel
from chutedyn.simulation.multibody.physics import (
    D_ALPHA,
    D_TENSION,
    ND,
    P_DH,
    P_G,
    P_H0,
    P_K,
    P_ML,
    P_N,
    P_RIGID,
    canopy_mass,
    evaluate,
)


@dataclass(frozen=True, eq=False)
class Trim:
    """A steady descent (SI).

    Attributes
    ----------
    model : MultibodyModel
        The model with the trimmed ``l0``.
    altitude : float
        Altitude of the attachment point at which the trim was solved [m].
    velocity : ndarray
        Common velocity in N [m/s] (over the ground: air velocity plus the wind).
    wind : ndarray
        Wind at the trim altitude [m/s].
    offsets : ndarray, shape (N, 3)
        Canopy positions from the attachment point [m].
    tension, alpha : ndarray
        Riser tensions [N] and total angles of attack [rad].
    residual : float
        Largest remaining acceleration [m/s^2].
    density : float
        Air density at the trim altitude [kg/m^3].
    state : ndarray
        The state vector of the steady descent (read-only): the attachment point at
        ``altitude``, the canopies at ``offsets`` from it, every body at ``velocity``.
    """

    model: MultibodyModel
    altitude: float
    velocity: np.ndarray
    wind: np.ndarray
    offsets: np.ndarray
    tension: np.ndarray
    alpha: np.ndarray
    residual: float
    density: float
    state: np.ndarray

    @property
    def descent_rate(self) -> float:
        """``V3`` [m/s]."""
        return float(self.velocity[2])

    @property
    def airspeed(self) -> float:
        """``|V - w|`` [m/s]."""
        return float(np.linalg.norm(self.velocity - self.wind))

    @property
    def glide_angle(self) -> float:
        """Flight path angle through the air, ``tan(gamma) = V1 / V3`` (Sec. II) [rad]."""
        air = self.velocity - self.wind
        return math.atan2(air[0], air[2])

    @property
    def flyout(self) -> np.ndarray:
        """Angle of each riser from the capsule-centroid line [rad]."""
        axis = self.offsets.mean(axis=0)
        axis = axis / np.linalg.norm(axis)
        u = self.offsets / np.linalg.norm(self.offsets, axis=1)[:, None]
        return np.arccos(np.clip(u @ axis, -1.0, 1.0))

    def descent_rate_at(self, rho: float) -> float:
        """Steady descent rate through the air at density ``rho`` [m/s].

        Every steady force is ``~ rho V^2``, so ``V3 ~ rho^-1/2``.
        """
        return (self.velocity[2] - self.wind[2]) * math.sqrt(self.density / rho)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units`` (display units: docs/model.md,
        "Units"; angles in degrees in both): each quantity ``{"value", "unit"}``, the vectors
        (``velocity``, ``wind``: n1, n2, n3) and the per-canopy values (``offsets``, N rows of
        n1, n2, n3; ``tension``, ``alpha``, ``flyout``) as lists, and ``canopies``."""
        return {"altitude": quantity_entry(self.altitude, "length", units),
                **{name: quantity_entry(getattr(self, name), "velocity", units)
                   for name in ("velocity", "wind", "descent_rate", "airspeed")},
                "glide_angle": quantity_entry(self.glide_angle, "angle", units),
                "offsets": quantity_entry(self.offsets, "length", units),
                "tension": quantity_entry(self.tension, "force", units),
                "alpha": quantity_entry(self.alpha, "angle", units),
                "flyout": quantity_entry(self.flyout, "angle", units),
                "residual": quantity_entry(self.residual, "acceleration", units),
                "density": quantity_entry(self.density, "density", units),
                "canopies": len(self.offsets)}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """One row per canopy: its offset from the attachment point along n1, n2, n3, its
        riser's tension and flyout and its angle of attack, in ``"name [unit]"`` columns
        (the steady velocity and the other single values are in :meth:`to_dict`)."""
        import pandas as pd

        cols = {f"offset_{axis} [{unit_label('length', units)}]":
                from_si(self.offsets[:, k], "length", units)
                for k, axis in enumerate(("n1", "n2", "n3"))}
        for name, kind in (("tension", "force"), ("alpha", "angle"), ("flyout", "angle")):
            cols[f"{name} [{unit_label(kind, units)}]"] = from_si(getattr(self, name), kind,
                                                                  units)
        return pd.DataFrame(cols, index=pd.RangeIndex(1, len(self.offsets) + 1,
                                                      name="canopy"))


@kernel()
def _place(y, altitude, velocity, offsets, M):
    """Fill ``y``: the capsule's attachment point at ``altitude`` (level capsule), the
    canopies at ``offsets`` from it, every body moving with ``velocity``."""
    P, r_att = M.P, M.r_att
    rigid = P[P_RIGID] > 0.5
    base = 13 if rigid else 6
    y[:] = 0.0
    for k in range(3):
        y[k] = -r_att[k]  # level capsule: body axes = N axes
        y[3 + k] = velocity[k]
    y[2] -= altitude
    if rigid:
        y[6] = 1.0
    for i in range(int(P[P_N])):
        b = base + 6 * i
        for k in range(3):
            y[b + k] = offsets[i, k]
            y[b + 3 + k] = velocity[k]
        y[b + 2] -= altitude


@kernel()
def trimmed_state(x, M, altitude, wind, y, dy, diag):
    """The state of the trim unknowns ``x`` (:func:`_residual`'s; a solution of
    :func:`trim_search` gives the steady descent): ``M.l0`` set to its unstretched
    lengths, ``y`` its state with the attachment point at ``altitude``
    [m] (:func:`_place`), ``diag`` its diagnostics (:func:`.physics.evaluate`: the riser
    tensions and angles of attack). Returns the common velocity over the ground [m/s]:
    ``(V1, 0, V3)`` through the air plus the ``wind``."""
    n = int(M.P[P_N])
    M.l0[:] = x[2 + 3 * n:]
    offsets = np.empty((n, 3))
    for i in range(n):
        for k in range(3):
            offsets[i, k] = x[2 + 3 * i + k]
    velocity = np.array([x[0] + wind[0], wind[1], x[1] + wind[2]])
    _place(y, altitude, velocity, offsets, M)
    evaluate(y, M, dy, diag)
    return velocity


@kernel()
def _residual(x, M, altitude, wind, length, y, dy, diag, out):
    """Trim equations at unknowns ``x = (V1, V3, offsets, l0)`` into ``out``.

    The 3 N + 3 translational accelerations from :func:`.physics.evaluate` (the model
    itself) at the uniform translation ``(V1, 0, V3)`` through the air, then the N loaded
    riser lengths minus ``length``, scaled by ``g / length``.
    """
    P = M.P
    n = int(P[P_N])
    # M's l0 is the work copy of the unknowns (trim_problem); M keeps evaluate's types
    trimmed_state(x, M, altitude, wind, y, dy, diag)
    base = 13 if P[P_RIGID] > 0.5 else 6
    for k in range(3):
        out[k] = dy[3 + k]
        for i in range(n):
            out[3 + 3 * i + k] = dy[base + 6 * i + 3 + k]
    for i in range(n):
        b = 2 + 3 * i  # canopy i's offset in x
        d = math.sqrt(x[b] ** 2 + x[b + 1] ** 2 + x[b + 2] ** 2)
        out[3 + 3 * n + i] = (d - length) * (P[P_G] / length)


@kernel()
def gauss_newton(x0, M, altitude, wind, length, iterations, tol, ftol):
    """Least-squares root of the trim equations (:func:`_residual`) from ``x0``.

    Gauss-Newton with step halving, at most ``iterations`` steps; the Jacobian is by
    central differences (relative step 1e-6). The iteration stops when the step is below
    ``tol`` relative to ``x``, when every residual is at most ``ftol`` g (its round-off is
    some 1e-15 g: the step that would confirm it costs a whole iteration), or when the
    residual stops decreasing (:data:`GAUSS_NEWTON` holds the trim's settings; every
    argument is passed: a numba function called with a default left out takes a slow
    dispatch, some 0.2 ms a call). Compiled: a trim takes some 40 to 100 evaluations of
    the right-hand side, which interpreted would cost more than the descent itself.

    Returns
    -------
    x, fun : ndarray
        The solution and the residual there.
    """
    n = int(M.P[P_N])
    y = np.empty((13 if M.P[P_RIGID] > 0.5 else 6) + 6 * n)
    dy = np.empty_like(y)
    diag = np.empty((n, ND))
    m = 3 + 4 * n
    x = x0.copy()
    fun = np.empty(m)
    _residual(x, M, altitude, wind, length, y, dy, diag, fun)
    fp, fm, trial = np.empty(m), np.empty(m), np.empty(m)
    jac = np.empty((m, x.size))
    for _ in range(iterations):
        for j in range(x.size):
            step = 1e-6 * max(1.0, abs(x[j]))
            xp, xm = x.copy(), x.copy()
            xp[j] += step
            xm[j] -= step
            _residual(xp, M, altitude, wind, length, y, dy, diag, fp)
            _residual(xm, M, altitude, wind, length, y, dy, diag, fm)
            jac[:, j] = (fp - fm) / (2 * step)
        # rcond = -1: singular values cut at machine precision, numba's default and the
        # same for NumPy 1 and 2 (NumPy 1 warns without it)
        dx = np.linalg.lstsq(jac, -fun, rcond=-1.0)[0]
        norm0 = np.sqrt(np.sum(fun * fun))
        accepted = False
        for _halving in range(30):
            _residual(x + dx, M, altitude, wind, length, y, dy, diag, trial)
            if np.all(np.isfinite(trial)) and np.sqrt(np.sum(trial * trial)) < norm0:
                accepted = True
                break
            dx = dx / 2
        if not accepted:
            return x, fun
        x = x + dx
        fun[:] = trial
        if (np.max(np.abs(dx) / np.maximum(1.0, np.abs(x))) < tol
                or np.max(np.abs(fun)) <= ftol * M.P[P_G]):
            break
    return x, fun


def glide_guesses(model: MultibodyModel) -> list[float]:
    """Starting in-plane glide angles for the trim: the trim cone's, then vertical descent.

    A canopy trimmed at ``alpha_t`` and flown out by ``psi`` glides at
    ``arccos(cos(alpha_t) / cos(psi))`` in the pendulum plane when ``alpha_t > psi``
    (two canopies); a cluster that cannot (three or more canopies around the axis, or a
    flyout beyond the trim) may descend vertically instead.
    """
    trims = model.aero.trims()
    guesses = []
    if trims.size and trims[0] > model.flyout:
        guesses.append(math.acos(math.cos(trims[0]) / math.cos(model.flyout)))
    return guesses + [0.0]


#: :func:`gauss_newton`'s ``iterations``, ``tol`` and ``ftol`` in :func:`solve_trim`.
GAUSS_NEWTON = (50, 1e-13, 1e-12)

#: Largest acceleration a trim may leave, in g [-]: a guess whose solution leaves at most
#: this ends the search (:func:`trim_search`), and a search that leaves more finds no
#: steady descent.
TRIM_RESIDUAL = 1e-7


@kernel()
def trim_search(x0s, M, altitude, wind, length, iterations, tol, ftol):
    """The trim (:func:`gauss_newton`) from each row of ``x0s`` in turn, until one leaves
    at most :data:`TRIM_RESIDUAL` g.

    Returns
    -------
    x, fun : ndarray
        The solution that leaves the smallest acceleration, and its residual.
    worst : float
        Its largest residual [m/s^2]; ``inf`` where the solution or a residual is not
        finite (no steady descent from that guess).
    """
    best_x, best_fun, best = x0s[0].copy(), np.full(3 + 4 * int(M.P[P_N]), np.inf), np.inf
    for g in range(x0s.shape[0]):
        x, fun = gauss_newton(x0s[g], M, altitude, wind, length, iterations, tol, ftol)
        worst = np.max(np.abs(fun))
        if not (np.all(np.isfinite(x)) and np.isfinite(worst)):
            worst = np.inf
        if g == 0 or worst < best:
            best_x, best_fun, best = x, fun, worst
        if worst <= TRIM_RESIDUAL * M.P[P_G]:
            break
    return best_x, best_fun, best


#: The interpreted twins of :func:`trim_search` and :func:`trimmed_state` (the same
#: source), calling the compiled model :func:`.physics.evaluate` that the integrator needs
#: anyway: a single run then compiles nothing more (the compiled solver costs about 12 s
#: cold).
_trim_search_interpreted = interpreted(trim_search, {evaluate: evaluate})
_trimmed_state_interpreted = interpreted(trimmed_state, {evaluate: evaluate})
#: The same with the model interpreted too: a trim without numba (a linearisation's).
_trim_search_python = interpreted(trim_search)
_trimmed_state_python = interpreted(trimmed_state)


def _steady_fraction(model: MultibodyModel) -> float:
    """The canopies' mean drag area at ``t = inf`` as a fraction of the full
    (:func:`.deployment.drag_area_fractions`): that of the steady descent of a model whose
    schedule holds them reefed (:meth:`.model.MultibodyModel.steady_model`)."""
    return float(np.mean(drag_area_fractions(model.P, [math.inf])))


def _uniform_wind(env: EnvironmentTable, wind: np.ndarray) -> np.ndarray:
    """The values of the environment table ``env`` with the wind ``wind`` [m/s] at every
    altitude (the table's own where its wind is steady)."""
    if env.steady_wind:
        return env.values
    uniform = env.values.copy()
    uniform[:, 1:] = wind
    return uniform


def trim_problem(model: MultibodyModel, altitude: float):
    """What :func:`trim_search` solves for ``model`` at ``altitude`` [m].

    Returns
    -------
    x0s : ndarray
        One starting point per glide guess (:func:`glide_guesses`): the speed of the
        equilibrium dynamic pressure along the guess, the symmetric canopy offsets and
        each riser's ``l0`` stretched by its share of the weight.
    work : physics.Model
        The compiled model with its own copy of ``l0`` (an unknown) and air that moves with
        the wind at ``altitude`` everywhere (module docstring).
    wind : ndarray
        That wind [m/s].
    density : float
        The air density at ``altitude`` [kg/m^3].
    """
    n = model.n
    length = model.riser_length
    air = model.environment.at(altitude)
    rho, wind = air[0], air[1:]
    tension = model.total_weight / (n * math.cos(model.flyout))
    area = model.scenario.system.reference_area * (_steady_fraction(model) if model.deployed
                                                   else 1.0)
    guesses = []
    for glide in glide_guesses(model):
        c_a = model.aero(math.acos(math.cos(glide) * math.cos(model.flyout)))[1]
        c_a = c_a * model.efficiency  # the cluster's drag loss
        # each riser carries the weight's share along its flyout angle
        speed = float(equilibrium_airspeed(model.total_weight, rho, area,
                                           c_a * math.cos(model.flyout), n))
        guesses.append(np.concatenate([[-speed * math.sin(glide), speed * math.cos(glide)],
                                       model.canopy_offsets.ravel(),
                                       [length - tension / model.P[P_K]] * n]))
    M = model.compiled
    work = M._replace(l0=M.l0.copy(), env=_uniform_wind(model.environment, wind))
    return np.array(guesses), work, wind, rho


def no_trim(altitude: float, worst: float) -> ChutedynError:
    """The error of a trim search that leaves ``worst`` [m/s^2] at ``altitude`` [m]."""
    return ChutedynError(f"no steady descent found at altitude {altitude:.6g} m "
                         f"(largest acceleration left {worst:.3g} m/s^2)")


#: The error of a trim whose riser is slack.
SLACK_TRIM = "the steady descent found has a slack riser"


def solve_trim(model: MultibodyModel, altitude: float, *, compiled: bool = False,
               interpreted_model: bool = False) -> Trim:
    """Solve the steady descent of ``model`` at ``altitude`` (module docstring).

    ``compiled`` chooses the compiled Gauss-Newton solver (about 0.15 ms a trim, after
    about 12 s of compilation once per machine) over its interpreted twin (about 3 ms),
    which calls the compiled model; ``interpreted_model`` runs the model interpreted too
    (about 5 ms a trim, and no numba: :mod:`chutedyn.base.compiled`).

    Raises
    ------
    ChutedynError
        If no steady descent is found, or both ``compiled`` and ``interpreted_model``
        are set.
    """
    if compiled and interpreted_model:
        raise ChutedynError("solve_trim: compiled = True and interpreted_model = True are "
                            "not allowed together: the compiled solver calls the compiled "
                            "model")
    n = model.n
    x0s, work, wind, rho = trim_problem(model, altitude)
    search = (trim_search if compiled else
              _trim_search_python if interpreted_model else _trim_search_interpreted)
    steady = _trimmed_state_python if interpreted_model else _trimmed_state_interpreted
    x, fun, worst = search(x0s, work, float(altitude), wind, model.riser_length,
                           *GAUSS_NEWTON)
    if not worst <= TRIM_RESIDUAL * model.P[P_G]:
        raise no_trim(altitude, worst)
    trimmed = model.with_l0(x[2 + 3 * n:])
    y, dy = np.empty(model.state_size), np.empty(model.state_size)
    diag = np.empty((n, ND))
    velocity = steady(x, trimmed.compiled, float(altitude), wind, y, dy, diag)
    if any(t <= 0 for t in diag[:, D_TENSION].tolist()):
        raise ChutedynError(SLACK_TRIM)
    y.setflags(write=False)
    return Trim(trimmed, altitude, velocity, wind, x[2:2 + 3 * n].reshape(n, 3),
                diag[:, D_TENSION].copy(), diag[:, D_ALPHA].copy(), worst, rho, y)


@kernel()
def _mass_centre(y, M):
    """:func:`mass_centre` of the compiled model ``M``."""
    P = M.P
    base = 13 if P[P_RIGID] > 0.5 else 6
    total = P[P_ML]
    r = np.empty(3)
    for k in range(3):
        r[k] = P[P_ML] * y[k]
    for i in range(int(P[P_N])):
        b = base + 6 * i
        m = canopy_mass(environment_at(-y[b + 2], P[P_H0], P[P_DH], M.env)[0], P)
        total += m
        for k in range(3):
            r[k] += m * y[b + k]
    return r / total


def mass_centre(model: MultibodyModel, y: np.ndarray) -> np.ndarray:
    """Position of the system's mass centre B* [m] (canopy masses at local density)."""
    return _mass_centre_interpreted(np.asarray(y, dtype=float), model.compiled)


def at_line_stretch(trim: Trim) -> Trim:
    """The trim with each canopy moved in along its riser to the riser's unstretched
    length ``l0``: the risers taut and unloaded, the configuration of line stretch
    (:func:`initial_state` places and perturbs it as the trim's)."""
    model = trim.model
    y = trim.state.copy()
    att = y[0:3] + model.r_att  # the level capsule's attachment point
    for i in range(model.n):
        b = model.base(i)
        d = y[b:b + 3] - att
        y[b:b + 3] = att + d * (model.l0[i] / np.linalg.norm(d))
    y.setflags(write=False)
    return copy_with(trim, {"state": y})


@kernel()
def perturb(y, M, altitude, theta, theta_dot, v_b, cross_rate):
    """:func:`initial_state` of the steady state ``y`` of the compiled model ``M``, in place:
    ``v_b`` is the velocity of every body before the turn [m/s]; the other arguments as
    there."""
    b_star = _mass_centre(y, M)
    c, s = math.cos(theta), math.sin(theta)
    base = 13 if M.P[P_RIGID] > 0.5 else 6
    for j in range(int(M.P[P_N]) + 1):
        b = 0 if j == 0 else base + 6 * (j - 1)
        d1, d2, d3 = y[b] - b_star[0], y[b + 1] - b_star[1], y[b + 2] - b_star[2]
        # turned about n2 by theta about B*, B* moved to (0, 0, -altitude)
        r1, r2, r3 = c * d1 + s * d3, d2, -s * d1 + c * d3
        y[b], y[b + 1], y[b + 2] = r1, r2, r3 - altitude
        # v_b + omega x r, omega = (cross_rate, theta_dot, 0)
        y[b + 3] = v_b[0] + theta_dot * r3
        y[b + 4] = v_b[1] - cross_rate * r3
        y[b + 5] = v_b[2] + cross_rate * r2 - theta_dot * r1
    if base == 13:
        y[6], y[7], y[8], y[9] = math.cos(theta / 2), 0.0, math.sin(theta / 2), 0.0
        # omega in body axes: the transpose of the turn about n2 applied to it
        y[10], y[11], y[12] = c * cross_rate, theta_dot, s * cross_rate


_mass_centre_interpreted = interpreted(_mass_centre)
_perturb_interpreted = interpreted(perturb)


def initial_state(trim: Trim, *, altitude: float, theta: float = 0.0, theta_dot: float = 0.0,
                  velocity=None, cross_rate: float = 0.0) -> np.ndarray:
    """The trim configuration placed and perturbed as in Sec. IV.B.

    Parameters
    ----------
    trim : Trim
    altitude : float
        Altitude of the mass centre B* [m] (Sec. IV.B: ``r^{OB*}(0) = -4500 n3`` ft).
    theta, theta_dot : float
        Swing angle [rad] and rate [rad/s]: the trim configuration is turned by
        ``theta`` about n2 through B* and spun at ``theta_dot`` (``omega = theta_dot n2``).
    velocity : (float, float), optional
        ``(v1, v3)`` of B* relative to the air [m/s] (the wind at the trim altitude is
        added); the trim velocity if omitted.
    cross_rate : float
        Swing rate out of the pendulum plane [rad/s]: the system also spins about n1
        through B*, ``omega = cross_rate n1 + theta_dot n2``.

    Returns
    -------
    ndarray
        The state vector.
    """
    y = trim.state.copy()
    v_b = trim.velocity if velocity is None else (
        np.array([velocity[0], 0.0, velocity[1]]) + trim.wind)
    _perturb_interpreted(y, trim.model.compiled, float(altitude), float(theta),
                         float(theta_dot), np.asarray(v_b, dtype=float), float(cross_rate))
    return y
