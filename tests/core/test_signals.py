"""Upward crossings of a level (chutedyn.core.signals) against closed forms and at the
edges of the rule ``y[i] <= level < y[i+1]``."""

import math

import numpy as np
import pytest

from chutedyn.core.aero_models import parse_table
from chutedyn.core.signals import upward_crossing_indices, upward_crossings


def test_the_crossings_of_a_sine_are_a_period_apart_at_its_phase():
    t = np.linspace(0.0, 10.0, 10001)
    ups = upward_crossings(t, np.sin(2 * math.pi * t / 2.5 - 0.3))
    assert np.allclose(np.diff(ups), 2.5, rtol=1e-6)
    assert ups[0] == pytest.approx(0.3 * 2.5 / (2 * math.pi), abs=1e-6)


def test_a_level_is_crossed_where_the_line_through_the_pair_meets_it():
    assert upward_crossings([0.0, 2.0], [1.0, 5.0], level=2.0) == pytest.approx([0.5])
    assert upward_crossings([0.0, 1.0, 2.0], [1.0, -1.0, -3.0]).size == 0  # only downwards


def test_a_sample_on_the_level_crosses_once_when_the_next_is_above():
    # on the level then above: one crossing, at the sample; touching from below: none
    assert list(upward_crossing_indices([0.0, 1.0, 0.0, 0.0, -1.0])) == [0]
    assert upward_crossings([0.0, 1.0, 2.0], [-1.0, 0.0, -1.0]).size == 0
    assert upward_crossings([3.0, 4.0], [0.0, 2.0]) == pytest.approx([3.0])


def test_a_table_that_starts_at_its_trim_finds_it():
    model = parse_table("alpha [deg],C_N,C_A\n0,0,0.8\n5,0.05,0.8\n10,0.08,0.8\n")
    assert model.trims() == pytest.approx([0.0])
    # falls from 0 first: the start is not a stable trim, the rise through zero is
    dipped = parse_table("alpha [deg],C_N,C_A\n0,0,0.8\n5,-0.1,0.8\n15,0.1,0.8\n")
    assert dipped.trims() == pytest.approx([math.radians(10.0)])
