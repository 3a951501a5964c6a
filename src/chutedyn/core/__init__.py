"""The numeric core: pure functions of floats and NumPy arrays, SI units inside.

One module per part of the paper's Sec. III:

- :mod:`.kinematics` -- Table 1 and Eqs. 1-8 (points fixed on the dumbbell line);
- :mod:`.dynamics` -- Eqs. 3-4 and 9-16 (forces, translation of B*, rotation);
- :mod:`.aerodynamics` -- Eqs. 17-28 (axial and normal force, angle of attack);
- :mod:`.linear` -- Eqs. 29-36 (small-angle equation, its regimes and closed form);
- :mod:`.pivot` -- Eqs. 37-46 (the pivot point Q and its acceleration);

and beside them :mod:`.aero_models` (C_N and C_A curves, Fig. 1), :mod:`.cluster_aero` (the
effective curve of a cluster of flown-out canopies in its swing plane), :mod:`.atmosphere`,
:mod:`.turbulence` (Dryden gusts, MIL-F-8785C), :mod:`.opening_load` (Pflanz's opening
load, Knacke's manual) and :mod:`.dumbbell_rhs`; and the numerics
the layers above share: :mod:`.jacobian` (linearisation), :mod:`.signals` (upward
crossings), :mod:`.periodogram` (Lomb-Scargle), :mod:`.quadrature` (a known acceleration
integrated twice), :mod:`.periodic` (periodic orbits) and :mod:`.harmonic_balance`.

Nothing here knows about units, files or plots; every function broadcasts. The core
imports only its own modules, numerics (NumPy, SciPy, numba, ambiance) and two leaf modules
of the package, by design: :mod:`chutedyn.base.errors` (the exceptions it raises) and
``chutedyn.base.compiled`` (numba's options); neither imports any other chutedyn module.
Reading files -- a coefficient table's CSV, for instance (:mod:`chutedyn.model.aero_tables`) --
belongs to the layers above (tests/package/test_layers.py checks the rule).
"""
