"""The paper's linear analysis (Sec. III.B-G) and its closed-form response (Sec. IV.A).
Sits below the simulations: the dumbbell's Eq. 25 needs L_L.
Imports :mod:`chutedyn.model`, :mod:`chutedyn.core` and :mod:`chutedyn.base`.
"""
