"""The unit systems of the package's outputs: their names and the default.

:mod:`chutedyn.base.units` reads them from here (and re-exports them), and so does the
command line's parser; the module imports nothing, so building the parser stays light.
"""

#: The output unit systems: ``"us"`` (US customary, the paper's: ft, slug, lbf, s) and
#: ``"si"`` (m, kg, N, s); angles in degrees in both.
UNIT_SYSTEMS = ("us", "si")

#: The unit system of every output that names none: the paper's US customary units (ft,
#: slug, lbf; angles in degrees, as in SI output). Every ``units`` argument of the package
#: defaults to it; SI values are the attributes of each result.
DEFAULT_UNITS = "us"
