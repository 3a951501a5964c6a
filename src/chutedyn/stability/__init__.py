"""Analyses of a flown model about its trim: coupled modes, limit cycles, the damping budget.
Imports :mod:`chutedyn.simulation` and everything below it.
"""
