"""Kernels compile on first use; their interpreted twins run the same source without numba."""

import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np

import chutedyn
from chutedyn.base.compiled import Kernel, interpreted, kernel
from chutedyn.simulation.multibody.physics import evaluate

SRC = str(Path(chutedyn.__file__).parents[1])


@kernel()
def _square(x):
    return x * x


@kernel()
def _sum_of_squares(a):
    total = 0.0
    for v in a:
        total += _square(v)
    return total


def test_a_kernel_compiles_on_first_call_and_calls_kernels():
    k = Kernel(_sum_of_squares.py_func, {})
    assert k._dispatcher is None  # nothing compiled at decoration
    a = np.array([1.0, 2.0, 3.5])
    assert k(a) == 1.0 + 4.0 + 12.25
    assert k._dispatcher is not None and len(k.signatures) == 1  # numba's, read through
    assert interpreted(k)(a) == k(a)


def test_an_interpreted_twin_calls_interpreted_kernels():
    twin = interpreted(_sum_of_squares)
    assert twin.__globals__["_square"] is not _square  # the callee is a twin too
    assert twin(np.array([3.0])) == 9.0
    kept = interpreted(_sum_of_squares, {_square: _square})
    assert kept.__globals__["_square"] is _square


def test_kernels_pickle_by_name():
    assert pickle.loads(pickle.dumps(evaluate)) is evaluate
    assert repr(evaluate) == "<kernel chutedyn.simulation.multibody.physics.evaluate>"


def test_a_linearisation_runs_without_numba_and_matches_the_compiled_one():
    """The multibody model linearised interpreted (the default: a few dozen evaluations)
    loads no numba, and gives the compiled linearisation's eigenvalues. (The linear curve,
    the paper's and ``chutedyn modes``'; building the bounded cubic compiles its tail.)"""
    code = ("import sys\n"
            "from chutedyn import ModelOptions, preset\n"
            "from chutedyn.simulation.multibody.linear import linearise\n"
            "from chutedyn.simulation.multibody.model import build_model\n"
            "model = build_model(preset('a'), ModelOptions(aero='linear'))\n"
            "lam = linearise(model, 1371.6).pendulum\n"
            "print('numba' in sys.modules)\n"
            "other = linearise(model, 1371.6, compiled=True).pendulum\n"
            "print('numba' in sys.modules, abs(lam - other) / abs(other) < 1e-9)\n")
    out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": SRC},
                         check=True, capture_output=True, text=True).stdout
    assert out.split() == ["False", "True", "True"]


def test_threads_that_first_call_a_kernel_together_share_its_dispatcher():
    import threading

    k = Kernel(_square.py_func, {})
    barrier = threading.Barrier(4)
    seen = []

    def first_call():
        barrier.wait()
        seen.append(k.dispatcher)
        k(2.0)

    threads = [threading.Thread(target=first_call) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len({id(d) for d in seen}) == 1 and k(3.0) == 9.0
