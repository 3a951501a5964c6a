"""The paper's linear analysis (Sec. III.B-G), its closed-form response (Sec. IV.A) and the
damped-sinusoid fit of that form to a swing (Eqs. 30, 33-34).
Sits below the simulations: the dumbbell's Eq. 25 needs L_L.
Imports :mod:`chutedyn.model`, :mod:`chutedyn.core` and :mod:`chutedyn.base`.
"""
