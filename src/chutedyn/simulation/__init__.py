"""The models that are flown: the nonlinear and reduced dumbbell, the multibody model,
the one entry point :func:`chutedyn.simulate`, and Kane's method for the dumbbell.
Imports :mod:`chutedyn.linear` and everything below it.
"""
