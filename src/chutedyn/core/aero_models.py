"""Parachute force-coefficient models C_N(alpha), C_A(alpha) (paper Eqs. 17-19, Fig. 1).

Three models, each a function of the angle of attack ``alpha`` [rad]:

- ``"linear"``: ``C_N = C_N_alpha (alpha - alpha_0)``, ``C_A`` constant -- the paper's
  Eq. 19 without its unsteady term (:func:`unsteady_coefficients` adds it, or evaluates
  the curve at a lagged angle of attack);
- ``"cubic"`` (bounded): ``C_A`` constant and, with ``a = |alpha|``,

      C_N = c(alpha) = C_N_alpha alpha (alpha^2 - alpha_0^2) / (2 alpha_0^2)      a <= alpha_b
      C_N = sign(alpha) h [1 + tanh(c'(alpha_b) (a - alpha_b) / h)]            a >  alpha_b

  with ``h = C_N,max / 2`` and ``alpha_b > alpha_0`` the angle where the cubic reaches
  ``h``. Up to ``alpha_b`` it is the cubic: ``C_N(0) = 0`` (unstable equilibrium, slope
  ``-C_N_alpha/2``) and stable trims at ``+/- alpha_0`` with slope ``C_N_alpha`` -- the
  solid curve of Fig. 1 near its zeros. Beyond ``alpha_b`` a tanh tail, matched in
  value and slope (C1; the curvature jumps there), rises monotonically towards the
  ceiling ``C_N,max`` (reached only in rounding), so ``|C_N| <= C_N,max`` beyond the
  trims (between 0 and a trim the cubic's hump, at most ``C_N_alpha alpha_0 / 3^1.5``). The
  ceiling is the model's ``c_n_max``; the calibrated canopy
  (:func:`chutedyn.model.aero_tables.cubic_ceiling`) takes the least, over
  ``|alpha| >= 2 alpha_0``, of the shipped tables' envelope (the larger ``|C_N|`` of
  ``stable.csv`` and ``unstable.csv`` at each angle), so the curve never rises above
  the Fig. 1 shapes beyond twice its trim angle. The unbounded cubic grows as
  ``alpha^3 / alpha_0^2`` (``C_N = 4.2`` at 40 deg for a 14 deg trim with slope 1.7/rad,
  against ``C_A = 0.86``); the tail is an assumption of this package (a smooth
  saturation, not a measured curve) that keeps a small ``alpha_0`` usable;
- ``"table"``: ``C_N`` and ``C_A`` interpolated linearly in a table over
  ``0 <= alpha <= alpha_max`` parsed from CSV text (:func:`parse_table`); ``C_N`` is
  extended as an odd and ``C_A`` as an even function to negative angles, and the end
  values hold beyond ``alpha_max``. ``chutedyn/data/stable.csv`` and ``unstable.csv`` are
  curves shaped like the dashed and solid curves of Fig. 1; reading them, or a table file,
  is :mod:`chutedyn.model.aero_tables`'s (the numeric core reads no files).

The sign convention is the paper's: a positive ``C_N`` gives a normal force along
``-b3`` (Eq. 18), so a positive slope at a zero of ``C_N`` is a stable trim.

:func:`coefficients` is compiled (numba) and is what the multibody right-hand side
calls; :class:`AeroModel` is the validated, vectorised Python face of the same code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.compiled import kernel
from chutedyn.base.errors import ChutedynError
from chutedyn.core.signals import upward_crossings

#: Model names, indexed by the integer code the compiled core uses.
MODELS = ("linear", "cubic", "table")

#: The cubic's index in :data:`MODELS`.
CUBIC = MODELS.index("cubic")


@kernel(inline="always")
def bracket(table, a):
    """Row ``k`` and weight ``f`` of the linear interpolation at ``a`` in a table whose
    first column increases: ``table[k, 0] <= a < table[k + 1, 0]`` (bisection), ``f`` the
    fraction of the way from row ``k`` to ``k + 1``; ``a`` within the first column's range.
    The lookup of every coefficient table (Fig. 1's curves, the capsule's)."""
    lo, hi = 0, table.shape[0] - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if table[mid, 0] <= a:
            lo = mid
        else:
            hi = mid
    return lo, (a - table[lo, 0]) / (table[lo + 1, 0] - table[lo, 0])


@kernel(inline="always")
def coefficients(alpha, model, alpha_0, slope, c_a, table):
    """Normal and axial force coefficients ``(C_N, C_A)`` at angle of attack ``alpha``.

    Parameters
    ----------
    alpha : float
        Angle of attack [rad].
    model : int
        Index into :data:`MODELS`.
    alpha_0 : float
        Trim angle of the linear and cubic models [rad].
    slope : float
        ``C_N_alpha`` at trim of the linear and cubic models [1/rad].
    c_a : float
        Axial force coefficient of the linear and cubic models.
    table : ndarray, shape (m, 3)
        Rows ``(alpha [rad], C_N, C_A)`` of the table model, alpha increasing from 0;
        for the cubic, one row ``(alpha_b [rad], C_N,max, c'(alpha_b) [1/rad])`` of its
        bounded tail (:attr:`AeroModel.table_array`); ignored by the linear model.

    Returns
    -------
    (float, float)
        ``C_N`` and ``C_A``.
    """
    if model == 0:
        return slope * (alpha - alpha_0), c_a
    a = abs(alpha)
    sign = 1.0 if alpha >= 0.0 else -1.0
    if model == 1:
        if a <= table[0, 0]:
            a0_2 = alpha_0 * alpha_0
            return slope * alpha * (alpha * alpha - a0_2) / (2.0 * a0_2), c_a
        h = 0.5 * table[0, 1]
        return sign * h * (1.0 + math.tanh(table[0, 2] * (a - table[0, 0]) / h)), c_a
    m = table.shape[0]
    if a >= table[m - 1, 0]:
        return sign * table[m - 1, 1], table[m - 1, 2]
    k, f = bracket(table, a)
    cn = table[k, 1] + f * (table[k + 1, 1] - table[k, 1])
    ca = table[k, 2] + f * (table[k + 1, 2] - table[k, 2])
    return sign * cn, ca


@kernel(inline="always")
def lag_time(c_n_alpha_dot, c_n_alpha):
    """The canopy's lag time ``tau = C_N_alpha_dot / C_N_alpha`` [s] (Eq. 19's unsteady
    derivative [s/rad] over the slope at trim [1/rad]); 0 where the slope is 0.

    See :func:`unsteady_coefficients`: the normal force of a canopy whose angle of attack
    changes at the rate ``alpha_dot`` is its static curve at ``alpha + tau alpha_dot``.
    """
    if c_n_alpha == 0.0:
        return 0.0
    return c_n_alpha_dot / c_n_alpha


@kernel(inline="always")
def unsteady_coefficients(alpha, rate, model, alpha_0, slope, c_a, table, c_n_alpha_dot,
                          lag):
    """``(C_N, C_A)`` of a canopy whose angle of attack ``alpha`` [rad] changes at ``rate``
    [rad/s]: the static curve with the unsteady term of Eq. 19, in one of two forms.

    With ``lag = 0`` (``ModelOptions(unsteady_form="additive")``) the term is Eq. 19's
    ``C_N_alpha_dot alpha_dot`` added to the curve at every angle. With the lag of
    ``ModelOptions(unsteady_form="lag")`` (the default) the normal force is the static curve
    at the lagged angle,
    ``C_N = C_N(alpha + tau alpha_dot)`` with the lag time ``tau`` [s] of
    :func:`lag_time`; ``C_A(alpha)`` is static. On the linear curve this *is* Eq. 19,
    ``C_N_alpha (alpha - alpha_0) + C_N_alpha_dot alpha_dot``, and about a trim of any
    curve it is Eq. 19 to first order (slope ``C_N_alpha`` there), so the paper's cases and
    every linearisation keep ``C_N_alpha_dot``. Away from trim the unsteady force follows
    the curve's local slope, ``C_N'(alpha) tau alpha_dot`` to first order, and it is
    bounded with the static curve: together with the pivot-point term
    (``C_N'(alpha) L_C theta_dot / V_inf``, Eq. 23) the damping a swing feels is
    ``C_N'(alpha) (C_N_alpha_dot)_tot / C_N_alpha`` (Eq. 25 at the local slope), whose
    sign is that of the total damping wherever the curve rises. This is the quasi-steady
    lag by which flight dynamics explains alpha-dot derivatives (the lag of the flow behind
    the angle of attack, e.g. the downwash lag of a tail: Etkin and Reid, *Dynamics of
    Flight*, 3rd ed., 1996); for a parachute it is a modelling assumption of this package,
    not a measured relation. A curve whose slope at trim is 0 has no lag (:func:`lag_time`
    is 0) and gets the added term.

    Parameters
    ----------
    alpha, rate : float
        Angle of attack [rad] and its rate [rad/s].
    model, alpha_0, slope, c_a, table
        The coefficient model, as :func:`coefficients` takes it.
    c_n_alpha_dot : float
        The unsteady derivative ``C_N_alpha_dot`` [s/rad].
    lag : float
        :func:`lag_time` of ``C_N_alpha_dot`` and the slope at trim [s].
    """
    if model == 0 or lag == 0.0:
        cn, ca = coefficients(alpha, model, alpha_0, slope, c_a, table)
        return cn + c_n_alpha_dot * rate, ca
    cn, ca = coefficients(alpha + lag * rate, model, alpha_0, slope, c_a, table)
    if model == 2:  # only a table's C_A changes with alpha: the static one, at alpha
        _, ca = coefficients(alpha, model, alpha_0, slope, c_a, table)
    return cn, ca


def lagged_coefficients(curve, alpha, rate, c_n_alpha_dot, c_n_alpha):
    """:func:`unsteady_coefficients` for any curve: ``(C_N, C_A)`` arrays of
    ``curve(alpha) -> (C_N, C_A)`` at angles ``alpha`` [rad] changing at ``rate`` [rad/s],
    with the unsteady derivative ``c_n_alpha_dot`` [s/rad] of a canopy whose slope at trim
    is ``c_n_alpha`` [1/rad]; every argument broadcasts (the nonlinear dumbbell's stacked
    states and parameters).

    ``C_N = C_N(alpha + tau alpha_dot) + (C_N_alpha_dot - tau C_N_alpha) alpha_dot`` with
    ``tau`` of :func:`lag_time`: the lagged curve where the slope at trim is not 0 (the
    second term vanishes), Eq. 19's added term where it is.
    """
    cnad = np.asarray(c_n_alpha_dot, dtype=float)
    cna = np.asarray(c_n_alpha, dtype=float)
    if not np.any(cna):  # no lag anywhere: Eq. 19's term added, one evaluation of the curve
        cn, ca = curve(alpha)
        return cn + cnad * rate, ca
    lag = np.divide(cnad, cna, out=np.zeros(np.broadcast(cnad, cna).shape), where=cna != 0)
    cn, _ = curve(alpha + lag * rate)
    _, ca = curve(alpha)
    return cn + (cnad - lag * cna) * rate, ca


@kernel()
def coefficients_many(alpha, model, alpha_0, slope, c_a, table):
    """:func:`coefficients` at each of the angles ``alpha`` (a 1-D array [rad]); returns
    the arrays ``(C_N, C_A)``."""
    cn = np.empty(alpha.size)
    ca = np.empty(alpha.size)
    for i in range(alpha.size):
        cn[i], ca[i] = coefficients(alpha[i], model, alpha_0, slope, c_a, table)
    return cn, ca


_NO_TABLE = np.zeros((2, 3))


@dataclass(frozen=True, eq=False)
class AeroModel:
    """A validated coefficient model; see the module docstring for the formulas.

    Parameters
    ----------
    kind : {"linear", "cubic", "table"}
    alpha_0 : float
        Trim angle [rad] (linear: any finite value; cubic: > 0).
    slope : float
        ``C_N_alpha`` at trim [1/rad] (cubic: >= 0, so that the trims are not unstable;
        0 gives ``C_N = 0``).
    c_a : float
        Axial force coefficient (> 0) of the linear and cubic models.
    c_n_max : float, optional
        Ceiling of the cubic's ``|C_N|`` (> 0; required by the cubic, ignored by the
        others): :func:`chutedyn.model.aero_tables.cubic_ceiling` gives the shipped tables'.
    table : ndarray, shape (m, 3), optional
        Rows ``(alpha [rad], C_N, C_A)`` of the table model (see :func:`parse_table`).
    name : str
        A label (the table's file name).
    """

    kind: str
    alpha_0: float = 0.0
    slope: float = 0.0
    c_a: float = 0.0
    table: np.ndarray | None = None
    name: str = ""
    c_n_max: float | None = None

    def __post_init__(self):
        if self.kind not in MODELS:
            raise ChutedynError(f"aerodynamic model {self.kind!r} is not known; use one of "
                                f"{', '.join(MODELS)}")
        if self.kind == "table":
            if self.table is None:
                raise ChutedynError("the table model needs a table")
            object.__setattr__(self, "table", check_table(self.table, self.name or "table"))
            return
        for key in ("alpha_0", "slope", "c_a"):
            if not math.isfinite(getattr(self, key)):
                raise ChutedynError(f"aerodynamic model {key} must be finite")
        if self.c_a <= 0:
            raise ChutedynError(f"aerodynamic model c_a = {self.c_a!r} must be > 0")
        if self.kind == "cubic":
            if not (self.alpha_0 > 0 and self.slope >= 0):
                raise ChutedynError(f"the cubic model needs alpha_0 > 0 and slope >= 0 (stable "
                                    f"trims), not alpha_0 = {self.alpha_0!r} rad, slope = "
                                    f"{self.slope!r} 1/rad")
            if self.c_n_max is None or not (math.isfinite(self.c_n_max) and self.c_n_max > 0):
                raise ChutedynError(f"the cubic model's c_n_max = {self.c_n_max!r} must be a "
                                    "finite number > 0 (its ceiling of |C_N|; "
                                    "chutedyn.model.aero_tables.cubic_ceiling gives the shipped "
                                    "tables')")
            object.__setattr__(self, "_tail", _cubic_tail(self.alpha_0, self.slope,
                                                          self.c_n_max))

    @property
    def code(self) -> int:
        """Integer code of the model in the compiled core."""
        return MODELS.index(self.kind)

    @property
    def table_array(self) -> np.ndarray:
        """The table passed to the compiled core (a dummy for the analytic models)."""
        if self.kind == "cubic":
            return self._tail
        return self.table if self.table is not None else _NO_TABLE

    @property
    def tail_start(self) -> float:
        """``alpha_b`` [rad]: where the cubic gives way to its bounded tail (cubic only)."""
        if self.kind != "cubic":
            raise ChutedynError(f"the {self.kind} model has no bounded tail")
        return float(self._tail[0, 0])

    def __call__(self, alpha):
        """``(C_N, C_A)`` arrays at angles ``alpha`` [rad] (any shape)."""
        alpha = np.asarray(alpha, dtype=float)
        args = (self.code, self.alpha_0, self.slope, self.c_a, self.table_array)
        if alpha.ndim == 0:  # one angle (a trim's guess, a dumbbell step): no loop
            cn, ca = coefficients.py_func(float(alpha), *args)
            return np.array(cn, dtype=float), np.array(ca, dtype=float)
        cn, ca = coefficients_many(np.ascontiguousarray(alpha).ravel(), *args)
        return cn.reshape(alpha.shape), ca.reshape(alpha.shape)

    def trims(self) -> np.ndarray:
        """Angles ``alpha >= 0`` [rad] where ``C_N = 0`` with a positive slope (stable trims)."""
        if self.kind == "linear":
            return np.array([self.alpha_0]) if self.slope > 0 else np.array([])
        if self.kind == "cubic":
            return np.array([self.alpha_0]) if self.slope > 0 else np.array([])
        return upward_crossings(self.table[:, 0], self.table[:, 1])


#: Step [rad] of the central difference that gives a curve's slope at its trim
#: (:func:`trim_coefficients`).
TRIM_STEP = 1e-4


def trim_coefficients(model: AeroModel, step: float = TRIM_STEP) -> tuple[float, float, float]:
    """The paper's coefficients of a curve at its first stable trim (Eqs. 17-19).

    Eq. 19 linearises the normal-force curve about its trim: ``alpha_0``, the first angle
    ``>= 0`` where ``C_N = 0`` with a positive slope (:meth:`AeroModel.trims`); the slope
    ``C_N_alpha`` there, the central difference ``(C_N(alpha_0 + h) - C_N(alpha_0 - h)) /
    (2 h)`` with ``h = step`` [rad]; and the axial coefficient ``C_A(alpha_0)`` of
    Eq. 17. A table is linear between its rows, so the step matters only where the trim
    sits on a row (there the slope is the mean of the two rows' segments).

    Returns
    -------
    (float, float, float)
        ``alpha_0`` [rad], ``C_N_alpha`` [1/rad] and ``C_A``.

    Raises
    ------
    ChutedynError
        If the curve has no stable trim.
    """
    trims = model.trims()
    if trims.size == 0:
        raise ChutedynError(f"the {model.name or model.kind} curve has no stable trim "
                            "(C_N = 0 with a positive slope)")
    a0 = float(trims[0])
    cn, ca = model(np.array([a0 - step, a0, a0 + step]))
    return a0, float((cn[2] - cn[0]) / (2 * step)), float(ca[1])


def _cubic_tail(alpha_0: float, slope: float, c_n_max: float) -> np.ndarray:
    """The cubic's tail row ``(alpha_b, C_N,max, c'(alpha_b))``, read-only: ``alpha_b >
    alpha_0`` solves ``c(alpha_b) = C_N,max / 2`` (module docstring,
    :func:`_tail_angle`); a zero slope gives ``C_N = 0`` everywhere and ``alpha_b = inf``."""
    if slope == 0:  # C_N = 0 at every angle (the paper's case c): no tail
        tail = np.array([[math.inf, c_n_max, 0.0]])
    else:
        a_b = _tail_angle(float(alpha_0), float(slope), 0.5 * float(c_n_max))
        g = slope * (3.0 * a_b * a_b - alpha_0 * alpha_0) / (2.0 * alpha_0 * alpha_0)
        tail = np.array([[a_b, c_n_max, g]])
    tail.setflags(write=False)
    return tail


@kernel()
def _tail_angle(alpha_0, slope, h):
    """The angle ``alpha_b > alpha_0`` [rad] where the cubic reaches ``h``, by bisection in
    ``[alpha_0, alpha_0 + h / C_N_alpha]`` (``c(alpha_0 + x) >= C_N_alpha x`` for ``x >=
    0``) to 4e-16 relative (compiled: a Monte Carlo sample builds one curve)."""
    untailed = np.array([[np.inf, 0.0, 0.0]])  # the cubic at every angle
    lo, hi = alpha_0, alpha_0 + h / slope
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if coefficients(mid, CUBIC, alpha_0, slope, 0.0, untailed)[0] < h:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 4e-16 * hi:
            break
    return 0.5 * (lo + hi)


def check_table(table, name: str) -> np.ndarray:
    """Validate a coefficient table (curves like the paper's Fig. 1); return it read-only.

    The rows are ``(alpha [rad], C_N, C_A)``: at least two, finite, alpha strictly
    increasing from 0 with ``C_N(0) = 0`` (so that the odd extension is continuous)
    and ``C_A > 0``.
    """
    t = np.array(table, dtype=float)
    if t.ndim != 2 or t.shape[1] != 3 or t.shape[0] < 2:
        raise ChutedynError(f"{name}: a coefficient table has rows alpha, C_N, C_A "
                            f"(at least two), not shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ChutedynError(f"{name}: the table holds a value that is not a finite number")
    if t[0, 0] != 0 or np.any(np.diff(t[:, 0]) <= 0):
        raise ChutedynError(f"{name}: alpha must start at 0 and increase strictly")
    if t[0, 1] != 0:
        raise ChutedynError(f"{name}: C_N at alpha = 0 must be 0, not {t[0, 1]!r}")
    if np.any(t[:, 2] <= 0):
        raise ChutedynError(f"{name}: C_A must be > 0")
    t.setflags(write=False)
    return t


def parse_table(text: str, source: str = "table", name: str | None = None) -> AeroModel:
    """The table model of a coefficient table's CSV text (Fig. 1): columns ``alpha [deg]``,
    ``C_N``, ``C_A``.

    Lines starting with ``#`` are comments; the first other line is the header. Reading
    the file (a path, or a shipped table by name) is
    :func:`chutedyn.model.aero_tables.read_table`'s; this function only parses text.

    Parameters
    ----------
    text : str
        The CSV text.
    source : str
        Where the text came from (a file's path), for messages.
    name : str, optional
        The model's label (default: ``source``).

    Raises
    ------
    ChutedynError
        If the text is not a valid table.
    """
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    header = [h.strip() for h in lines[0].split(",")] if lines else []
    if header != ["alpha [deg]", "C_N", "C_A"]:
        raise ChutedynError(f"{source}: the header must be 'alpha [deg],C_N,C_A', not "
                            f"{','.join(header)!r}")
    try:
        rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    except ValueError as exc:
        raise ChutedynError(f"{source}: {exc}") from None
    if rows.ndim != 2 or rows.shape[1:] != (3,):
        raise ChutedynError(f"{source}: every row needs three numbers")
    rows[:, 0] = np.deg2rad(rows[:, 0])
    name = source if name is None else name
    return AeroModel("table", table=check_table(rows, name), name=name)


def canopy_model(spec, trim_angle: float, normal_force_slope: float,
                 axial_force_coefficient: float, flyout: float,
                 c_n_max: float | None = None) -> tuple[AeroModel, float]:
    """One canopy's coefficient model in a cluster flown out by ``flyout`` [rad], and its
    ``kappa``.

    The paper's coefficients (``trim_angle`` alpha_0 [rad], ``normal_force_slope``
    C_N_alpha [1/rad], ``axial_force_coefficient`` C_A, Eqs. 17-19) are the cluster's in
    the pendulum plane. A canopy flown out by ``psi`` with the cluster trimmed at alpha_0
    sees the total angle ``alpha_t = arccos(cos(alpha_0) cos(psi))``; the analytic models
    are set so that the cluster reproduces the in-plane coefficients to first order: trim
    at alpha_t, ``C_A,t = C_A / cos(psi)``, and slope (and unsteady derivative) scaled by
    ``kappa = sin^2(alpha_t) / (cos(psi) sin^2(alpha_0))``. With ``psi = 0`` these are the
    paper's values and ``kappa = 1``.

    Parameters
    ----------
    spec : str or AeroModel
        ``"linear"`` or ``"cubic"`` (calibrated as above), or a model used as it is (a
        table: :func:`parse_table`; a shipped table or a CSV file by name:
        :func:`chutedyn.model.aero_tables.canopy_model`).
    trim_angle, normal_force_slope, axial_force_coefficient : float
        The scenario's [aero] values, SI.
    flyout : float
        The canopy's flyout angle psi [rad]; 0 for the planar dumbbell.
    c_n_max : float, optional
        The cubic's ceiling of ``|C_N|`` at its trim alpha_t (required by ``"cubic"``;
        :func:`chutedyn.model.aero_tables.canopy_model` passes the shipped tables'
        :func:`~chutedyn.model.aero_tables.cubic_ceiling`). The tail starts beyond the trim, so
        the calibration above holds unchanged.

    Returns
    -------
    (AeroModel, float)
        The model and ``kappa`` (1 for a model used as it is).

    Raises
    ------
    ChutedynError
        If ``spec`` is none of these, or the trim angle is not > 0 with a flyout (the
        calibration needs alpha_0 > 0).
    """
    if isinstance(spec, AeroModel):
        return spec, 1.0
    if spec not in ("linear", "cubic"):
        raise ChutedynError(f"canopy model {spec!r}: use 'linear', 'cubic' or an AeroModel "
                            "(a table by name or file: chutedyn.model.aero_tables.canopy_model)")
    a0, psi = trim_angle, flyout
    if psi > 0 and a0 <= 0:
        raise ChutedynError("aero.trim_angle must be > 0 for the linear and cubic canopy "
                            "models when the flyout angle is > 0")
    alpha_t = math.acos(math.cos(a0) * math.cos(psi))
    kappa = 1.0 if psi == 0 else math.sin(alpha_t) ** 2 / (math.cos(psi) * math.sin(a0) ** 2)
    model = AeroModel(spec, alpha_0=alpha_t, slope=kappa * normal_force_slope,
                      c_a=axial_force_coefficient / math.cos(psi), name=spec,
                      c_n_max=c_n_max if spec == "cubic" else None)
    return model, kappa
