"""The closed-form responses of the paper's Sec. IV.A (Figs. 4-10): cases a-e with the
section's initial conditions."""

from __future__ import annotations

from chutedyn.base.limits import sample_times
from chutedyn.linear.response import closed_form_response
from chutedyn.model.presets import preset

#: Cases of Figs. 4-10.
CASES_IV_A = ("a", "b", "c", "d", "e")

#: Float64 values a sample of one case's closed-form response holds (its columns, with
#: room), for sizing Figs. 4-10 before they are computed.
RESPONSE_COLUMNS = 64


def sec4a_responses(t_end: float = 60.0, dt: float = 0.02) -> dict:
    """Closed-form responses of cases a-e with Sec. IV.A's initial conditions (the
    defaults of :func:`chutedyn.linear.response.closed_form_response`)."""
    t = sample_times("t_end", t_end, dt, RESPONSE_COLUMNS * len(CASES_IV_A))
    return {c: closed_form_response(preset(c), t) for c in CASES_IV_A}
