"""The multibody model linearised about its steady descent: eigenvalues and the pendulum mode.

The right-hand side (:func:`.physics.evaluate`, the model's one source of physics; its
interpreted twin unless asked for compiled: a linearisation evaluates it a few dozen
times, which costs less than starting numba, :mod:`chutedyn.base.compiled`) is
differentiated by central differences about the trim of :func:`.trim.solve_trim` (the
scheme of :func:`chutedyn.core.jacobian.jacobian`), and the eigenvalues of that Jacobian
are the model's small-motion modes.

The *pendulum* mode is the complex pair that carries the cluster's swing: the swing angle
``theta = atan2(d1, d3)`` of the line ``d`` from the canopies' centroid to the capsule,
projected on the pendulum plane n1-n3 (the angle the multibody runs report,
:func:`.outputs.line_angles`). Released from the trim turned by a small swing angle
about the mass centre B* (the start of Sec. IV.B, :func:`.trim.initial_state`), the
swing is ``theta(t) = sum_k (c . v_k)(w_k . d) exp(lambda_k t)`` with ``c = dtheta/dy``,
``d = dy/dtheta_0``, ``v_k`` the right and ``w_k`` the left eigenvectors; the pendulum
mode is the complex pair with the largest ``|(c . v_k)(w_k . d)|``, the mode in which the
swing angle takes the largest part. The measure does not depend on how the states are
scaled.

Neutral directions: at constant density the right-hand side does not depend on where
the system is, so the common translation gives zero eigenvalues (the
:mod:`chutedyn.stability.modes` position modes). With the US Standard Atmosphere the steady
descent is not an equilibrium (the density grows as the system descends); the Jacobian
is then taken about the trim at the given altitude, the quasi-steady linearisation whose
altitude columns carry the density gradient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.errors import ChutedynError
from chutedyn.base.results import quantity_entry, readonly
from chutedyn.base.units import DEFAULT_UNITS
from chutedyn.core.jacobian import FD_STEP, jacobian
from chutedyn.simulation.multibody.interpreted import evaluate_py
from chutedyn.simulation.multibody.model import MultibodyModel
from chutedyn.simulation.multibody.outputs import plane_angles
from chutedyn.simulation.multibody.physics import ND, evaluate
from chutedyn.simulation.multibody.trim import Trim, initial_state, solve_trim


@dataclass(frozen=True, eq=False)
class MultibodyLinearisation:
    """Result of :func:`linearise`; arrays SI and read-only.

    Attributes
    ----------
    trim : Trim
        The steady descent linearised about.
    jacobian : ndarray, shape (n, n)
        ``d(dy/dt)/dy`` at the trim state [1/s and mixed SI units].
    eigenvalues : ndarray of complex, shape (n,)
        All eigenvalues [1/s].
    swing_share : ndarray, shape (n,)
        ``|(c . v_k)(w_k . d)|`` of each eigenvalue, normalised to sum 1 (module
        docstring): the share of each mode in the swing after a small release.
    pendulum_index : int
        Index into ``eigenvalues`` of the pendulum mode (its ``Im > 0`` member).
    swing_weight : ndarray of complex, shape (n,)
        ``(c . v_k)(w_k . d)`` of each eigenvalue [rad of swing per rad of release]
        (module docstring), for :meth:`swing`.
    """

    trim: Trim
    jacobian: np.ndarray
    eigenvalues: np.ndarray
    swing_share: np.ndarray
    pendulum_index: int
    swing_weight: np.ndarray

    def swing(self, t, theta0: float, *, modes=None) -> np.ndarray:
        """Linear swing angle [rad] at times ``t`` [s] after a release by ``theta0`` [rad]
        (module docstring): ``theta0 sum_k (c . v_k)(w_k . d) exp(lambda_k t)``, over all
        modes or over the indices ``modes`` only."""
        t = np.asarray(t, dtype=float)
        keep = range(self.eigenvalues.size) if modes is None else modes
        out = np.zeros(t.shape, dtype=complex)
        for k in keep:
            out += self.swing_weight[k] * np.exp(self.eigenvalues[k] * t)
        return theta0 * out.real

    @property
    def pendulum_pair(self) -> tuple[int, int]:
        """Indices of the pendulum mode and of its complex conjugate."""
        k = self.pendulum_index
        others = [j for j in range(self.eigenvalues.size) if j != k]
        j = min(others, key=lambda j: abs(self.eigenvalues[j] - np.conj(self.eigenvalues[k])))
        return k, j

    @property
    def pendulum(self) -> complex:
        """Eigenvalue of the pendulum mode, ``Im > 0`` member [1/s]."""
        return complex(self.eigenvalues[self.pendulum_index])

    @property
    def b(self) -> float:
        """Pendulum damping rate ``-Re(lambda)`` [1/s] (Eq. 30's b; negative: growth)."""
        return -self.pendulum.real

    @property
    def omega_d(self) -> float:
        """Pendulum damped frequency ``Im(lambda)`` [rad/s] (Eq. 34's omega_d)."""
        return self.pendulum.imag

    @property
    def period(self) -> float:
        """``2 pi / omega_d`` [s]."""
        return 2 * math.pi / self.omega_d

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready, in unit system ``units``: the ``trim`` (``altitude``, ``airspeed``,
        ``descent_rate``), the ``pendulum`` mode (``eigenvalue`` as ``{"real", "imag",
        "unit"}``, ``b``, ``omega_d``, ``period``) and every eigenvalue with its
        ``swing_share``; quantities as ``{"value", "unit"}``."""
        def q(value, kind):
            return quantity_entry(value, kind, units)

        def eigenvalue(lam):
            return {"real": float(lam.real), "imag": float(lam.imag), "unit": "1/s"}

        trim = self.trim
        return {
            "trim": {"altitude": q(trim.altitude, "length"),
                     "airspeed": q(trim.airspeed, "velocity"),
                     "descent_rate": q(trim.descent_rate, "velocity")},
            "pendulum": {"eigenvalue": eigenvalue(self.pendulum), "b": q(self.b, "rate"),
                         "omega_d": q(self.omega_d, "frequency"),
                         "period": q(self.period, "time")},
            "eigenvalues": [{**eigenvalue(lam), "swing_share": float(share),
                             "pendulum": k == self.pendulum_index}
                            for k, (lam, share) in enumerate(zip(self.eigenvalues,
                                                                  self.swing_share,
                                                                  strict=True))],
        }

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """A :class:`pandas.DataFrame`, one row per eigenvalue: ``"real [1/s]"``,
        ``"imag [1/s]"``, ``"swing_share [-]"`` and ``pendulum`` (whether it is the pendulum
        mode's ``Im > 0`` member); ``attrs`` hold the trim's altitude and airspeed in
        ``units``. The rates are the same in both unit systems."""
        import pandas as pd

        df = pd.DataFrame({"real [1/s]": self.eigenvalues.real,
                           "imag [1/s]": self.eigenvalues.imag,
                           "swing_share [-]": self.swing_share,
                           "pendulum": np.arange(self.eigenvalues.size) == self.pendulum_index})
        trim = self.to_dict(units)["trim"]
        df.attrs.update({f"{k} [{v['unit']}]": v["value"] for k, v in trim.items()})
        return df


def in_plane_angle(model: MultibodyModel, y) -> float:
    """In-plane swing angle ``atan2(d1, d3)`` [rad] of the line from the canopies'
    centroid to the capsule at the state ``y`` (:func:`.outputs.plane_angles`)."""
    return float(plane_angles(model, np.asarray(y, dtype=float)[None, :])[0][0])


def state_scale(model: MultibodyModel, trim: Trim) -> np.ndarray:
    """Typical size of each state component, for the difference steps: the riser length
    [m] for positions, the airspeed [m/s] for velocities, 1 for the quaternion, airspeed
    over riser length [rad/s] for the body rates."""
    length, speed = model.riser_length, trim.airspeed
    scale = np.empty(model.state_size)
    body = [(0, 1)] + [(model.base(i), 0) for i in range(model.n)]
    for b, _ in body:
        scale[b:b + 3] = length
        scale[b + 3:b + 6] = speed
    if model.rigid:
        scale[6:10] = 1.0
        scale[10:13] = speed / length
    return scale


def rhs(model: MultibodyModel, *, compiled: bool = True):
    """``f(y) = dy/dt`` of the model (:func:`.physics.evaluate`, compiled or its
    interpreted twin) as a function."""
    M = model.compiled
    model_rhs = evaluate if compiled else evaluate_py

    def fun(y):
        dy = np.empty_like(y)
        model_rhs(np.ascontiguousarray(y, dtype=float), M, dy, np.empty((model.n, ND)))
        return dy

    return fun


def linearise(model: MultibodyModel, altitude: float, *, step: float = FD_STEP,
              compiled: bool = False) -> MultibodyLinearisation:
    """Linearise ``model`` about its steady descent at ``altitude`` [m] (module docstring).

    The few dozen evaluations of the model run interpreted (about 7 ms in all, without
    loading numba: :mod:`chutedyn.base.compiled`) unless ``compiled`` (about 3 ms once
    numba is loaded, for many linearisations in one process).

    Raises
    ------
    ChutedynError
        If no steady descent is found (:func:`.trim.solve_trim`) or no oscillatory mode
        carries the swing.
    """
    trim = solve_trim(model, altitude, interpreted_model=not compiled)
    model = trim.model
    y0 = np.array(trim.state)
    fun = rhs(model, compiled=compiled)
    scale = state_scale(model, trim)
    J = jacobian(fun, y0, scale, step)
    lam, vec = np.linalg.eig(J)
    # c = dtheta/dy and d = dy/dtheta_0 (the Sec. IV.B start turned by theta_0), by the
    # same central differences
    c = np.array([(in_plane_angle(model, y0 + h * e) - in_plane_angle(model, y0 - h * e))
                  / (2 * h)
                  for h, e in zip(step * scale, np.eye(y0.size), strict=True)])
    h = 1e-4
    alt = altitude_of_mass_centre(trim)
    d = (initial_state(trim, altitude=alt, theta=h)
         - initial_state(trim, altitude=alt, theta=-h)) / (2 * h)
    weights = np.linalg.solve(vec, d)
    weight = (c @ vec) * weights
    share = np.abs(weight)
    share = share / share.sum()
    candidates = [k for k in range(lam.size) if lam[k].imag > 0]
    if not candidates:
        raise ChutedynError("the linearised multibody model has no oscillatory mode: no "
                            "pendulum mode to report")
    k = max(candidates, key=lambda k: share[k])
    J.setflags(write=False)
    return MultibodyLinearisation(trim, J, readonly(lam, None), readonly(share, None), int(k),
                                  readonly(weight, None))


def altitude_of_mass_centre(trim: Trim) -> float:
    """Altitude of B* in the trim state [m] (the trim sets the attachment point's)."""
    from chutedyn.simulation.multibody.trim import mass_centre

    return float(-mass_centre(trim.model, np.array(trim.state))[2])
