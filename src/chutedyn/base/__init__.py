"""The foundations every layer stands on: the exceptions, units, files, request limits,
optional extras, progress reports, a function run in a second process, the time-series results,
numba's options and the plot style.
Imports nothing else of chutedyn; the numeric core may import :mod:`.errors` and :mod:`.compiled`.
"""
