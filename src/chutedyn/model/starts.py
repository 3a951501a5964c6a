"""The paper's start of a run as text with units: Sec. IV.B's B* at 4,500 ft, theta_0 = 0,
theta_dot_0 = 0.02 rad/s.

:class:`chutedyn.model.options.InitialCondition` reads its defaults from here, and so does
the command line's help; the module imports nothing, so building the parser stays light.
"""

#: Sec. IV.B's start (its velocity is the printed one of each case, or the trim's).
SEC4B_START = {"altitude": "4500 ft", "theta": "0 deg", "theta_dot": "0.02 rad/s"}
