"""How the numeric kernels are compiled: numba's ``njit`` with the package's options, once.

Every compiled function of the package is decorated with :func:`kernel`, so the options
live in one place:

- ``cache=True``: compiled code is cached on disk next to the sources, so only the first
  run on a machine compiles (docs/multibody.md, start-up);
- ``error_model="numpy"``: a floating-point division by zero gives ``inf`` or ``nan`` as
  in NumPy instead of raising ``ZeroDivisionError`` from compiled code. A degenerate
  state (a canopy at its riser's attachment point, two canopies at one point) then makes
  the state's derivative non-finite, which the integrator reports with the time
  (:data:`chutedyn.simulation.multibody.integrator.STATUS`), and the right-hand side runs without a
  zero test before each division (about 20 % of its time). Results are otherwise
  bit-identical to the default error model.

A kernel is compiled when it is first called compiled, not when its module is imported
(:class:`Kernel`). numba itself is imported then: importing it costs about 0.2 s and its
first use (loading its typing registries, even when every kernel comes from the cache)
about 0.3 s, which a command that needs no compiled code -- ``chutedyn modes``, whose
few evaluations run interpreted (:func:`interpreted`) -- does not pay.
"""

from __future__ import annotations

import functools
import threading
import types

#: The package's ``njit`` options (module docstring).
OPTIONS = {"cache": True, "error_model": "numpy"}

#: Held while a kernel's dispatcher is created: threads that first call a kernel together
#: share one.
_CREATING = threading.Lock()


class Kernel:
    """A function of the numeric core, compiled by numba with :data:`OPTIONS` on first use.

    Calling it calls the compiled function (compiling it, or loading it from numba's
    cache, on the first call). Inside another kernel numba sees it as that compiled
    function (``_numba_type_``), so kernels call kernels as numba dispatchers do. Other
    attributes of numba's dispatcher (``signatures``, ``stats`` ...) are read through.

    Attributes
    ----------
    py_func : function
        The Python source function.
    """

    def __init__(self, func, options: dict):
        functools.update_wrapper(self, func)
        self.py_func = func
        self._options = {**OPTIONS, **options}
        self._dispatcher = None

    @property
    def dispatcher(self):
        """numba's dispatcher of the function (created, not compiled, on first use)."""
        if self._dispatcher is None:
            with _CREATING:
                if self._dispatcher is None:
                    from numba import njit

                    self._dispatcher = njit(**self._options)(self.py_func)
        return self._dispatcher

    @property
    def _numba_type_(self):
        """numba's type of the kernel: that of its dispatcher (numba's ``typeof``)."""
        return self.dispatcher._numba_type_

    def __call__(self, *args):
        dispatcher = self._dispatcher
        if dispatcher is None:
            dispatcher = self.dispatcher
        return dispatcher(*args)

    def __getattr__(self, name):
        if name.startswith("__") or name in ("_dispatcher", "py_func", "_options"):
            raise AttributeError(name)
        return getattr(self.dispatcher, name)

    def __reduce__(self):
        return _find_kernel, (self.__module__, self.__qualname__)

    def __repr__(self) -> str:
        return f"<kernel {self.__module__}.{self.__qualname__}>"


def _find_kernel(module: str, qualname: str) -> Kernel:
    """The kernel ``module.qualname`` (how a kernel is unpickled: by name, as functions)."""
    obj = __import__(module, fromlist=["_"])
    for part in qualname.split("."):
        obj = getattr(obj, part)
    return obj


def kernel(**options):
    """The decorator that makes a function a :class:`Kernel`: ``numba.njit`` with the
    package's options (module docstring) and ``options`` added, compiled on first use.

    Parameters
    ----------
    **options
        Further ``njit`` options, e.g. ``inline="always"``.

    Returns
    -------
    callable
        The decorator.
    """
    return lambda func: Kernel(func, options)


def interpreted(compiled: Kernel, _memo=None):
    """The interpreted twin of a kernel: its Python source run by Python, with every
    kernel it calls interpreted too (unless ``_memo`` maps that kernel to what to call).

    The twin runs the *same code* as the compiled kernel, so there is no second copy of
    the physics to drift. For a few evaluations it is the faster of the two: it needs
    neither numba nor its first-use cost (module docstring).

    Parameters
    ----------
    compiled : Kernel
        The kernel.

    Returns
    -------
    function
        The twin.
    """
    memo = {} if _memo is None else _memo
    if compiled in memo:
        return memo[compiled]
    func = compiled.py_func
    globs = dict(func.__globals__)
    twin = types.FunctionType(func.__code__, globs, func.__name__, func.__defaults__,
                              func.__closure__)
    memo[compiled] = twin
    for name in func.__code__.co_names:
        obj = globs.get(name)
        if isinstance(obj, Kernel):
            globs[name] = interpreted(obj, memo)
    return twin
