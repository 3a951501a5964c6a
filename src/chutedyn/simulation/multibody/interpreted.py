"""The same physics interpreted: plain Python and NumPy, from the compiled functions' source.

:func:`chutedyn.base.compiled.interpreted` rebuilds a compiled function and every
compiled function it calls from their Python source, so the interpreted model runs the
*same code* as the compiled one -- there is no second copy of the physics to drift.
Uses: the benchmark's baseline, :func:`solve_ivp_run`, which integrates it with
``scipy.integrate.solve_ivp`` (RK45, the same Dormand-Prince 5(4) pair) to the ground,
and the tests that check the compiled and interpreted physics agree.
"""

from __future__ import annotations

import numpy as np

from chutedyn.base.compiled import interpreted
from chutedyn.simulation.multibody.physics import ND, P_N, evaluate

#: The interpreted :func:`.physics.evaluate`.
evaluate_py = interpreted(evaluate)


def solve_ivp_run(M, y0, *, rtol, atol, t_end, first_step=0.01):
    """Integrate the interpreted model ``M`` (:class:`.physics.Model`) with ``solve_ivp``
    (RK45) until ground contact.

    Returns
    -------
    scipy.integrate.OdeResult
        With the ground event (capsule altitude 0) terminal.
    """
    from scipy.integrate import solve_ivp

    n = int(M.P[P_N])
    diag = np.empty((n, ND))

    def rhs(t, y):
        dy = np.empty_like(y)
        evaluate_py(y, M, dy, diag)
        return dy

    def ground(t, y):
        return y[2]

    ground.terminal = True
    ground.direction = 1.0
    return solve_ivp(rhs, (0.0, t_end), y0, method="RK45", rtol=rtol, atol=atol,
                     events=ground, first_step=first_step)
