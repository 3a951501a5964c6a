"""Flight tests: reconstruction of a drop test (:mod:`.identify`) and comparison of a
flight's swing with the models (:mod:`.comparison`).
Imports :mod:`chutedyn.stability` and everything below it.
"""
