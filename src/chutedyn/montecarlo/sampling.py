"""Per-sample seeds, input draws and evaluation: the work of one chunk.

Sample ``i`` of a run with seed ``S`` has its own seed
``SeedSequence(S, spawn_key=(i,)).generate_state(1, uint64)[0]``; its inputs are drawn, in
the sorted order of their names, from ``default_rng(SeedSequence(sample_seed,
spawn_key=(0,)))``, and the runner receives ``sample_seed``. Nothing depends on which
other samples a chunk holds, so results are identical for any chunk size, number of
workers or scheduler, and a sample can be recomputed from its recorded seed alone. A chunk
computes its samples' seeds and generator states at once (:mod:`.seeding`), the same
numbers as those NumPy objects (tested).
"""

from __future__ import annotations

import math
import warnings
from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from chutedyn.base.errors import ChutedynError, ChutedynWarning
from chutedyn.base.units import SI_UNITS, pretty_unit
from chutedyn.model.keys import KEYS, apply_values
from chutedyn.montecarlo.seeding import pcg64_states, sample_seeds
from chutedyn.montecarlo.spec import Study
from chutedyn.montecarlo.store import part_table


def sample_seed(seed: int, index: int) -> int:
    """The seed of sample ``index`` of a run with root ``seed`` (an int < 2**64)."""
    ss = np.random.SeedSequence(seed, spawn_key=(index,))
    return int(ss.generate_state(1, dtype=np.uint64)[0])


def draw_inputs(study: Study, seed_of_sample: int) -> dict:
    """SI value of every input of ``study`` for the sample with seed ``seed_of_sample``."""
    return _draws(study, np.random.default_rng(np.random.SeedSequence(seed_of_sample,
                                                                      spawn_key=(0,))))


def _draws(study: Study, rng: np.random.Generator) -> dict:
    """Every input of ``study`` drawn from ``rng``, in the sorted order of their names."""
    return {name: dist.draw(rng) for name, dist in study.spec.inputs.items()}


def column(name: str, kind: str) -> str:
    """The results column of a quantity, in SI: ``"name [unit]"``."""
    return f"{name} [{pretty_unit(SI_UNITS[kind])}]"


class _Layout(NamedTuple):
    """What each sample of a study looks up, worked out once per chunk."""

    inputs: tuple  # (name, column) of each varied input, in draw order
    outputs: tuple  # (name, column) of each runner output
    keys: tuple  # the inputs that are scenario keys, in draw order
    runner_inputs: tuple  # the runner's inputs that the study gives

    @property
    def columns(self) -> list[str]:
        return (["sample", "seed"] + [c for _, c in self.inputs]
                + [c for _, c in self.outputs] + ["status"])


def _layout(study: Study) -> _Layout:
    spec = study.spec
    return _Layout(tuple((n, column(n, spec.kind(n))) for n in spec.varied),
                   tuple((n, column(n, q.kind)) for n, q in spec.runner.outputs.items()),
                   tuple(k for k in spec.inputs if k in KEYS),
                   tuple(n for n in spec.runner.inputs if n in spec.inputs))


def columns(study: Study) -> list[str]:
    """Results columns: sample, seed, varied inputs, runner outputs, status."""
    return _layout(study).columns


def evaluate(study: Study, seed: int, index: int) -> dict:
    """One sample: ``{"sample", "seed", inputs, outputs, "status"}`` (SI, column names).

    A sample whose values are not allowed (e.g. a negative C_A drawn from a normal) or that
    the runner cannot evaluate gets NaN outputs and the reason as its status.
    """
    with quiet():
        return _evaluate(study, _layout(study), seed, index)


def _evaluate(study: Study, layout: _Layout, seed: int, index: int) -> dict:
    """:func:`evaluate` with the study's :class:`_Layout`."""
    s = sample_seed(seed, index)
    return _run(study, layout, draw_inputs(study, s), s, index)


def evaluate_values(study: Study, values, seeds, start: int):
    """Samples at given input values, numbered from ``start``, as a :class:`pyarrow.Table`
    (columns of :func:`columns`; a sample the runner cannot evaluate as in
    :func:`evaluate`).

    Parameters
    ----------
    study : Study
        Scenario, runner and inputs.
    values : sequence of dict
        Per sample, the SI value of every input of the study (``name -> value``).
    seeds : sequence of int
        Per sample, the seed the runner receives (< 2**64), recorded as its ``seed``.
    start : int
        The ``sample`` of the first.
    """
    layout = _layout(study)
    with quiet():
        rows = [_run(study, layout, v, s, start + i)
                for i, (v, s) in enumerate(zip(values, seeds, strict=True))]
    return _table(layout, rows)


@contextmanager
def quiet():
    """The model's warnings about a sample (:class:`~chutedyn.base.errors.ChutedynWarning`:
    a cluster that turns about the vertical, ...) not shown meanwhile: a study of thousands
    of samples would print them by the hundred in this process, and a worker's go nowhere,
    so a sample's result is the same quiet row wherever it is computed. Entered once per
    chunk, not per sample, and once in all around chunks computed by threads of one
    process (:func:`quiet_chunk`): the warnings filters are the process's, and
    :func:`warnings.catch_warnings` entered by two threads at once restores them wrongly."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ChutedynWarning)
        yield


def _run(study: Study, layout: _Layout, values: dict, s: int, index: int) -> dict:
    """The row of the sample ``index`` with seed ``s`` at the input ``values`` [SI]
    (called inside :func:`quiet`)."""
    runner = study.spec.runner
    row = {"sample": index, "seed": s}
    for name, col in layout.inputs:
        row[col] = values[name]
    try:
        scenario = apply_values(study.scenario, {k: values[k] for k in layout.keys})
        result = runner(scenario, {k: study.spec.runner_value(k, values[k])
                                   for k in layout.runner_inputs}, s)
        status = "ok"
    except ChutedynError as exc:
        result = dict.fromkeys(runner.outputs, math.nan)
        status = str(exc)
    for name, col in layout.outputs:
        row[col] = result[name]
    row["status"] = status
    return row


def _table(layout: _Layout, rows):
    """``rows`` as a :class:`pyarrow.Table` of the columns of ``layout``."""
    return part_table(layout.columns, rows)


def evaluate_chunk(study: Study, seed: int, start: int, stop: int):
    """Samples ``start .. stop - 1`` as a :class:`pyarrow.Table` (columns of :func:`columns`)."""
    with quiet():
        return quiet_chunk(study, seed, start, stop)


def quiet_chunk(study: Study, seed: int, start: int, stop: int):
    """:func:`evaluate_chunk` called inside :func:`quiet`, which it leaves to its caller: a
    chunk computed in a thread of a process whose other threads compute others.

    The seeds and the generators' states of all the chunk's samples are computed at once
    (:mod:`.seeding`, NumPy's numbers bit for bit), and each sample draws from one
    generator of the chunk set to its state: what :func:`sample_seed` and
    :func:`draw_inputs` give one sample at a time."""
    layout = _layout(study)
    seeds = sample_seeds(seed, start, stop)
    rng = np.random.Generator(np.random.PCG64(0))  # its state is set for each sample
    rows = []
    for index, s, state in zip(range(start, stop), seeds.tolist(), pcg64_states(seeds),
                               strict=True):
        rng.bit_generator.state = state
        rows.append(_run(study, layout, _draws(study, rng), s, index))
    return _table(layout, rows)
