"""Property tests: whatever bytes or TOML values arrive, the readers answer with a result or
a :class:`~chutedyn.base.errors.ChutedynError`, never another exception."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from chutedyn.base.errors import ChutedynError
from chutedyn.flight.identify.reading import read_trajectory
from chutedyn.model.config import load_scenario, scenario_from_dict
from chutedyn.model.params import Scenario

DATA = Path(__file__).resolve().parents[2] / "src" / "chutedyn" / "data"
BASE = tomllib.loads((DATA / "drop_test.toml").read_text())
DROP = (DATA / "drop_test.csv").read_bytes()

SETTINGS = settings(max_examples=150, derandomize=True, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])

#: Scalars a TOML file can hold, the awkward ones included.
scalars = st.one_of(
    st.booleans(), st.integers(min_value=-2**63, max_value=2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=30),
    st.sampled_from(["235 ft", "9**9**9 ft", "1e999 ft", "nan ft", "-0 ft", "10 deg",
                     "0.85 1/rad", "ft", "1 ft**9**9**9", "2^2^2^2^2 m", "inf", "(1 m",
                     "1 m / 0", "0x10 ft"]),
)
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=8), inner, max_size=3)),
    max_leaves=6)


def _answers(call):
    """Call; a result or a ChutedynError is an answer, anything else fails the test."""
    try:
        return call()
    except ChutedynError as exc:
        assert str(exc)
        return exc


@SETTINGS
@given(section=st.sampled_from(sorted(BASE)), data=st.data(), value=values)
def test_any_value_of_a_scenario_key(section, data, value):
    key = data.draw(st.sampled_from([*sorted(BASE[section]), "unknown_key"]))
    doc = {s: dict(t) for s, t in BASE.items()}
    doc[section][key] = value
    out = _answers(lambda: scenario_from_dict(doc, source="random.toml"))
    assert isinstance(out, Scenario | ChutedynError)


@SETTINGS
@given(value=values, name=st.sampled_from(["environment", "flight", "riser", "nonsense"]))
def test_any_value_of_a_section(value, name):
    doc = {s: dict(t) for s, t in BASE.items()}
    doc[name] = value
    out = _answers(lambda: scenario_from_dict(doc, source="random.toml"))
    assert isinstance(out, Scenario | ChutedynError)


@SETTINGS
@given(blob=st.binary(max_size=400), keep=st.integers(0, 600))
def test_any_bytes_as_a_scenario_file(tmp_path, blob, keep):
    text = (DATA / "drop_test.toml").read_bytes()
    path = tmp_path / "random.toml"
    path.write_bytes(text[:keep] + blob)
    out = _answers(lambda: load_scenario(path))
    assert isinstance(out, Scenario | ChutedynError)


@SETTINGS
@given(blob=st.binary(max_size=400), keep=st.integers(0, 3000),
       suffix=st.sampled_from([".csv", ".parquet"]))
def test_any_bytes_as_a_trajectory_file(tmp_path, blob, keep, suffix):
    path = tmp_path / f"random{suffix}"
    path.write_bytes(DROP[:keep] + blob)
    out = _answers(lambda: read_trajectory(path))
    if not isinstance(out, ChutedynError):
        assert np.all(np.isfinite(out.t)) and np.all(np.diff(out.t) > 0)
