"""The deployment of a cluster: the schedule flown in segments, and the opening loads.

A [deployment] section (:class:`chutedyn.model.params.DeploymentParameters`) gives each
canopy's stages; the model reads them as a schedule (:func:`.model.schedule`,
:func:`.physics.area_fraction`). A stage's fill time ``t_f = n D_0 / V`` needs the
canopy's airspeed ``V`` when the stage starts, which only the flight gives: :func:`fly_schedule`
integrates from event to event (each stage's start and each fill's end, where the drag
area or its rate jumps), and at each start sets the stage's fill time from the canopy's
airspeed there and its start fraction from the drag area there. The compiled
integrator (:func:`.physics.integrate`) flies each segment; the run's outputs are the
segments' joined, on the one output grid. A stage that the capsule's altitude triggers
(``trigger_altitude``) starts where the integrator's event finds that altitude: the
segment is flown with the event :func:`.physics.ground` set to it (``P_EVENT_H``), and
flown again to the time found, as a stage triggered at that time is.

:class:`DeploymentLoads` gives the riser loads of the run per canopy and stage: the peak
tension, the opening-load factor (peak over the steady tension of the open cluster's
trim), the cluster's load-sharing imbalance (the largest canopy peak over the mean), and
Knacke's opening-load factor ``X_1`` (peak over the stage's drag at its start) beside
Pflanz's closed form of it for the same stage (:mod:`chutedyn.core.opening_load`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chutedyn.base.compiled import interpreted
from chutedyn.base.results import quantity_entry
from chutedyn.base.units import DEFAULT_UNITS, from_si, unit_label
from chutedyn.core.opening_load import ballistic_mass_ratio, opening_load_factor
from chutedyn.simulation.multibody import physics as ph
from chutedyn.simulation.multibody.model import first_index, trigger_starts

#: :func:`.physics.area_fraction` interpreted (a few calls per event).
_area_fraction = interpreted(ph.area_fraction)


def stage_table(P: np.ndarray) -> np.ndarray:
    """The schedule of the model parameters ``P`` as an array ``(N, K, NS)`` (a view)."""
    n, k = int(P[ph.P_N]), int(P[ph.P_NSTAGE])
    return P[ph.NP:ph.NP + n * k * ph.NS].reshape(n, k, ph.NS)


def drag_area_fractions(P: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Each canopy's drag area as a fraction of the full at the times ``t`` [s], shape
    ``(len(t), N)`` (:func:`.physics.area_fraction`; 1 without a schedule)."""
    n, k = int(P[ph.P_N]), int(P[ph.P_NSTAGE])
    out = np.ones((len(t), n))
    if k:
        for r, tr in enumerate(np.asarray(t, dtype=float).tolist()):
            for i in range(n):
                out[r, i] = _area_fraction(tr, P, i, k)[0]
    return out


def _start_stages(P, t: float, y, model) -> None:
    """Set the fill time and start fraction of every stage that starts at ``t`` [s], from
    each canopy's airspeed and drag area at ``t`` (state ``y``), and record that airspeed
    and the density there; then start the stages that hold a skipping fill's drag area no
    earlier than its end (:func:`_hold_until_filled`)."""
    table = stage_table(P)
    dep = model.scenario.deployment
    for i in range(model.n):
        starting = [k for k in range(table.shape[1])
                    if abs(table[i, k, ph.S_START] - t) <= _together(t)
                    and math.isnan(table[i, k, ph.S_FILL])]
        if not starting:
            continue
        b = model.base(i)
        air = model.environment.at(-float(y[b + 2]))
        speed = float(np.linalg.norm(y[b + 3:b + 6] - air[1:]))
        fraction = _area_fraction(t, P, i, starting[0])[0]
        for k in starting:
            row = table[i, k]
            row[ph.S_FROM] = fraction
            row[ph.S_FILL] = row[ph.S_DIST] / speed if speed > 0.0 else 0.0
            row[ph.S_SPEED], row[ph.S_RHO] = speed, float(air[0])
        _hold_until_filled(table[i], dep.skip_targets(i), starting)


def _hold_until_filled(rows, targets: dict, starting) -> None:
    """A skipping canopy's ``rows`` (:func:`stage_table`) with the stages after each run of
    skipped stages that starts now (``starting``), up to the stage skipped to
    (``targets``, :meth:`~chutedyn.model.params.DeploymentParameters.skip_targets`),
    started at their trigger or at the end of the run's fill, whichever is later, and no
    later than the next stage's start: they hold the drag area the fill reaches, and a
    trigger that comes while it fills does nothing."""
    for k in starting:
        if k not in targets or k - 1 in targets:
            continue
        target = targets[k]
        end = rows[k, ph.S_START] + rows[k, ph.S_FILL]
        cap = rows[target + 1, ph.S_START] if target + 1 < len(rows) else math.inf
        for h in range(k + 1, target + 1):
            rows[h, ph.S_START] = min(max(rows[h, ph.S_START], end), cap)


def _together(t: float) -> float:
    """How close to ``t`` [s] events count as at ``t``: ``1e-9 max(1, t)`` [s] (two
    canopies' fills that end a rounding error apart make no segment of their own)."""
    return 1e-9 * max(1.0, abs(t))


def _next_event(P, t: float, t_end: float) -> float:
    """The first stage start or fill end after ``t`` [s] (:func:`_together`), or
    ``t_end``."""
    table = stage_table(P)
    start, fill = table[:, :, ph.S_START], table[:, :, ph.S_FILL]
    events = np.concatenate([start.ravel(), (start + np.nan_to_num(fill, nan=0.0)).ravel()])
    later = events[(events > t + _together(t)) & (events < t_end)]
    return float(later.min()) if later.size else t_end


def fly_schedule(model, y0, t_end: float, solver, ground: bool):
    """Fly ``model`` (with a schedule) from ``y0`` at ``t = 0`` to ``t_end`` [s] or the
    ground, segment by segment (module docstring).

    Each segment ends at the next stage start or fill end; while a trigger altitude is
    still to come, the segment is flown with the capsule's event at that altitude
    (``P[P_EVENT_H]``; the event does not change the steps), and where the event comes
    first, the crossing time is the start of the stage (:func:`.model.trigger_starts`,
    for every canopy, with its delay) and the segment is flown again to it with the event
    at the ground (``P_EVENT_H = 0``), so that the run is the one with the stage
    triggered at that time.

    Returns
    -------
    t, Y, status, t_stop, peak, counts
        As :func:`.physics.integrate` for the whole run (``peak``: the largest tension of
        each riser at the accepted steps).
    P : ndarray
        The model parameters with every started stage's fill time and start fraction.
    segments : list of (float, float, ndarray)
        Each segment's start and end [s] and each riser's peak tension in it [N].
    """
    P = model.P.copy()
    M = model.compiled._replace(P=P)
    t0, y = 0.0, np.asarray(y0, dtype=float)
    times, states, segments = [], [], []
    counts = np.zeros(3, dtype=np.int64)
    altitudes, crossings = _altitude_triggers(model), {}
    while True:
        if altitudes:
            _cross(altitudes, crossings, t0, y)
            _place_starts(P, model, crossings)
        _start_stages(P, t0, y, model)
        t1 = _next_event(P, t0, t_end)
        waiting = [k for k in altitudes if k not in crossings]
        # the event at the next trigger altitude (0: the ground's)
        P[ph.P_EVENT_H] = altitudes[waiting[0]] if waiting else 0.0
        flown = _segment(y, M, t0, t1, solver, ground or bool(waiting), counts)
        P[ph.P_EVENT_H] = 0.0
        if waiting and flown[2] == 1:  # flown again to it, as a stage triggered then is
            counts += flown[5]
            crossings[waiting[0]] = t1 = float(flown[3])
            _place_starts(P, model, crossings)
            flown = _segment(y, M, t0, t1, solver, ground, counts)
        t, Y, status, t_stop, peak, cnt = flown
        counts += cnt
        segments.append((t0, float(t_stop), peak))
        first = not times
        keep = slice(0 if first else 1, None)
        times.append(t[keep])
        states.append(Y[keep])
        if status != 0 or t1 >= t_end:
            break
        t0, y = t1, Y[-1].copy()
        times[-1], states[-1] = _on_grid(times[-1], states[-1], solver.dt_out)
    peak = np.max([s[2] for s in segments], axis=0)
    return (np.concatenate(times), np.concatenate(states), status, t_stop, peak, counts, P,
            segments)


def _segment(y, M, t0: float, t1: float, solver, ground: bool, counts):
    """:func:`.physics.integrate` of ``M`` from ``y`` at ``t0`` to ``t1`` [s] with the
    ``solver``'s settings and the steps left after ``counts``."""
    return ph.integrate(y, M, t0, t1, solver.dt_out, solver.rtol, solver.atol, ground,
                        min(0.01, solver.dt_out),
                        solver.max_steps - int(counts[0] + counts[1]))


def _altitude_triggers(model) -> dict:
    """``{stage index: trigger altitude [m]}`` of the stages that some canopy reaches in
    the run (after the stage a run from a stage begins at) and an altitude triggers,
    highest first (the order the capsule reaches them)."""
    dep = model.scenario.deployment
    reached, first = max(dep.opened_stages or (len(dep.stages),)), first_index(dep)
    return {k: s.trigger_altitude for k, s in enumerate(dep.stages[:reached])
            if s.trigger_altitude is not None and k > first}


def _cross(altitudes: dict, crossings: dict, t: float, y) -> None:
    """Record ``t`` [s] as the crossing time of every trigger altitude not yet crossed at
    or above the capsule's altitude in state ``y`` (a run that starts below it)."""
    for k, h in altitudes.items():
        if k not in crossings and -float(y[2]) <= h:
            crossings[k] = t


def _place_starts(P, model, crossings: dict) -> None:
    """Set the start of every stage not yet started from its trigger
    (:func:`.model.trigger_starts`, with the trigger altitudes ``crossings`` reached so
    far), and again the holds of the skipping fills started (:func:`_hold_until_filled`)."""
    dep = model.scenario.deployment
    table = stage_table(P)
    triggered = trigger_starts(dep, model.n, crossings)
    for i in range(model.n):
        rows = table[i]
        waiting = np.isnan(rows[:, ph.S_FILL])
        rows[waiting, ph.S_START] = triggered[i, waiting]
        _hold_until_filled(rows, dep.skip_targets(i), np.flatnonzero(~waiting).tolist())


def _on_grid(t, Y, dt_out: float):
    """A segment's outputs without its end row (the next segment starts there and gives
    the grid points after it), unless that row is the grid point the integrator leaves to
    neither segment (within ``1e-12 dt_out`` at or below the end)."""
    end = t[-1]
    k = round(end / dt_out)
    if k * dt_out <= end and end - k * dt_out <= 1e-12 * dt_out:
        return t, Y
    return t[:-1], Y[:-1]


@dataclass(frozen=True, eq=False)
class DeploymentLoads:
    """The riser loads of a deployment, per canopy and stage (SI).

    Stage ``k`` of canopy ``i`` lasts from its start to the start of its next stage (or
    the end of the run); ``peak[i, k]`` is the largest tension of riser ``i`` in it, at
    the integrator's accepted steps and the output times. A canopy that skips stage ``k``
    (``skipped_stages``) fills in it to the drag area of the stage it skips to, and holds
    that area through the stages after (docs/deployment.md, "A skipped stage").

    Attributes
    ----------
    start : ndarray, shape (N, K)
        Start of each stage from line stretch [s] (``inf``: not reached).
    fill_time : ndarray, shape (N, K)
        Each stage's fill time ``n D_0 / V`` [s] (NaN: not started in the run; 0: a
        stage that holds a skipping fill's drag area).
    peak : ndarray, shape (N, K)
        Peak riser tension in each stage [N] (NaN: not started in the run, or a stage
        that holds a skipping fill's drag area and starts with the next).
    steady : ndarray, shape (N,)
        Each riser's tension in the open cluster's steady descent at the start altitude
        (the trim) [N].
    start_pressure : ndarray, shape (N, K)
        Dynamic pressure of each canopy's airspeed at the stage's start, ``q_s`` [Pa]
        (NaN: not started).
    drag_area : ndarray, shape (N, K)
        Each canopy's drag area at the end of the stage's fill, ``CdS_1`` [m^2] (the
        stage's fraction of ``S C_A`` times the cluster's drag efficiency).
    mass_ratio : ndarray, shape (N, K)
        Knacke's (Pflanz's) ballistic mass ratio of the stage, ``A = 2 m / (rho CdS_1 v_s
        t_f)`` [-] (:func:`chutedyn.core.opening_load.ballistic_mass_ratio`), with ``rho``
        and ``v_s`` at the stage's start and ``m`` the system's mass (capsule and canopies'
        dry masses) shared equally among the canopies; ``inf`` for a stage with no fill
        time (NaN: not started).
    pflanz_x1 : ndarray, shape (N, K)
        Pflanz's closed-form ``X_1`` of the stage for ``A``, the stage's exponent and its
        drag area at the start over ``CdS_1``
        (:func:`chutedyn.core.opening_load.opening_load_factor`) [-]: the peak force over
        ``q_s CdS_1`` without gravity, the canopy's mass or the riser's stretch, to
        compare with :attr:`x1` (NaN: not started, or a stage whose drag area does not
        grow).
    """

    start: np.ndarray
    fill_time: np.ndarray
    peak: np.ndarray
    steady: np.ndarray
    start_pressure: np.ndarray
    drag_area: np.ndarray
    mass_ratio: np.ndarray
    pflanz_x1: np.ndarray

    @property
    def opening_load_factor(self) -> np.ndarray:
        """Peak over steady tension of each canopy and stage [-], shape (N, K)."""
        return self.peak / self.steady[:, None]

    @property
    def x1(self) -> np.ndarray:
        """Knacke's opening-load factor of the run: peak tension over the stage's drag at
        its start, ``q_s CdS_1`` [-], shape (N, K) (:attr:`pflanz_x1` is the closed
        form's)."""
        return self.peak / (self.start_pressure * self.drag_area)

    @property
    def imbalance(self) -> np.ndarray:
        """The cluster's load sharing in each stage: the largest canopy peak over the mean
        of the canopies' peaks [-], shape (K,) (1: shared equally; NaN where a canopy did
        not reach the stage)."""
        return self.peak.max(axis=0) / self.peak.mean(axis=0)

    def to_dict(self, units: str = DEFAULT_UNITS) -> dict:
        """JSON-ready values in unit system ``units``: each quantity ``{"value", "unit"}``
        with per-canopy rows of per-stage values (``start``, ``fill_time``, ``peak``,
        ``opening_load_factor``, ``start_pressure``, ``drag_area``, ``mass_ratio``, ``x1``,
        ``pflanz_x1``), ``steady`` per canopy, ``imbalance`` per stage."""
        return {"start": quantity_entry(self.start, "time", units),
                "fill_time": quantity_entry(self.fill_time, "time", units),
                "peak": quantity_entry(self.peak, "force", units),
                "steady": quantity_entry(self.steady, "force", units),
                "opening_load_factor": quantity_entry(self.opening_load_factor,
                                                      "dimensionless", units),
                "imbalance": quantity_entry(self.imbalance, "dimensionless", units),
                "start_pressure": quantity_entry(self.start_pressure, "pressure", units),
                "drag_area": quantity_entry(self.drag_area, "area", units),
                "mass_ratio": quantity_entry(self.mass_ratio, "dimensionless", units),
                "x1": quantity_entry(self.x1, "dimensionless", units),
                "pflanz_x1": quantity_entry(self.pflanz_x1, "dimensionless", units)}

    def to_pandas(self, units: str = DEFAULT_UNITS):
        """One row per canopy and stage (1-based), in ``"name [unit]"`` columns: start,
        fill time, peak tension, steady tension, opening-load factor, the stage's
        imbalance, its ballistic mass ratio, and ``X_1`` of the run beside Pflanz's."""
        import pandas as pd

        n, k = self.peak.shape
        index = pd.MultiIndex.from_product([range(1, n + 1), range(1, k + 1)],
                                           names=["canopy", "stage"])
        t, f = unit_label("time", units), unit_label("force", units)
        return pd.DataFrame({
            f"start [{t}]": from_si(self.start, "time", units).ravel(),
            f"fill_time [{t}]": from_si(self.fill_time, "time", units).ravel(),
            f"peak_tension [{f}]": from_si(self.peak, "force", units).ravel(),
            f"steady_tension [{f}]": np.repeat(from_si(self.steady, "force", units), k),
            "opening_load_factor [-]": self.opening_load_factor.ravel(),
            "imbalance [-]": np.tile(self.imbalance, n),
            "mass_ratio [-]": self.mass_ratio.ravel(),
            "x1 [-]": self.x1.ravel(),
            "pflanz_x1 [-]": self.pflanz_x1.ravel()}, index=index)


def deployment_loads(P, segments, t, tension, steady) -> DeploymentLoads:
    """The :class:`DeploymentLoads` of a run flown by :func:`fly_schedule`.

    Parameters
    ----------
    P : ndarray
        The run's model parameters (its schedule with the fill times set).
    segments : list of (float, float, ndarray)
        :func:`fly_schedule`'s segments.
    t : ndarray
        Output times [s].
    tension : ndarray, shape (len(t), N)
        Riser tensions at ``t`` [N].
    steady : ndarray, shape (N,)
        Steady tensions [N].
    """
    table = stage_table(P)
    start = table[:, :, ph.S_START].copy()
    n, k = start.shape
    peak = np.full((n, k), np.nan)
    ends = np.concatenate([start[:, 1:], np.full((n, 1), np.inf)], axis=1)
    for i in range(n):
        for s in range(k):
            if not start[i, s] <= t[-1]:
                continue
            inside = (t >= start[i, s]) & (t < ends[i, s])
            values = [tension[inside, i].max()] if inside.any() else []
            values += [p[i] for a, _b, p in segments if start[i, s] <= a < ends[i, s]]
            peak[i, s] = max(values) if values else math.nan
    return DeploymentLoads(start, table[:, :, ph.S_FILL].copy(), peak,
                           np.asarray(steady, dtype=float), *_pflanz(P, table))


def _pflanz(P, table):
    """Each stage's dynamic pressure at its start [Pa], drag area at its end [m^2],
    ballistic mass ratio [-] and Pflanz's ``X_1`` [-] (:class:`DeploymentLoads`; NaN for a
    stage not started or one whose drag area does not grow)."""
    n = int(P[ph.P_N])
    rho, speed, fill = table[:, :, ph.S_RHO], table[:, :, ph.S_SPEED], table[:, :, ph.S_FILL]
    area = table[:, :, ph.S_TO] * P[ph.P_S] * P[ph.P_CA] * P[ph.P_ETA]
    mass = (P[ph.P_ML] + n * P[ph.P_MDRY]) / n
    with np.errstate(divide="ignore"):
        ratio = ballistic_mass_ratio(mass, rho, area, speed, fill)
    x1 = np.full(ratio.shape, np.nan)
    for (i, k), a in np.ndenumerate(ratio):
        row = table[i, k]
        if a > 0.0 and row[ph.S_FROM] < row[ph.S_TO]:  # started, and grows
            x1[i, k] = opening_load_factor(a, row[ph.S_EXP], row[ph.S_FROM] / row[ph.S_TO])[0]
    return 0.5 * rho * speed**2, area, ratio, x1
