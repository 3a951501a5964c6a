"""A chunk's seeds and generator states computed at once equal NumPy's own objects."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from chutedyn.montecarlo import load_study
from chutedyn.montecarlo.sampling import draw_inputs, evaluate, evaluate_chunk, sample_seed
from chutedyn.montecarlo.seeding import pcg64_states, sample_seeds
from mc_helpers import write_config

#: Sample indices across the one-word / two-word boundary of a spawn key.
WIDE = 2**32


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**128 - 1),
       start=st.one_of(st.integers(0, 10**6), st.integers(WIDE - 4, WIDE + 4),
                       st.integers(0, 2**64 - 9)),
       count=st.integers(1, 8))
def test_sample_seeds_are_numpys(seed, start, count):
    got = sample_seeds(seed, start, start + count)
    assert got.dtype == np.uint64
    assert got.tolist() == [sample_seed(seed, i) for i in range(start, start + count)]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 2**64 - 1), min_size=1, max_size=6))
def test_generator_states_are_numpys_and_draw_the_same_numbers(seeds):
    states = pcg64_states(np.array(seeds, dtype=np.uint64))
    reused = np.random.Generator(np.random.PCG64(0))
    for s, state in zip(seeds, states, strict=True):
        ref = np.random.default_rng(np.random.SeedSequence(s, spawn_key=(0,)))
        assert state == ref.bit_generator.state
        reused.bit_generator.state = state
        assert np.array_equal(reused.normal(size=3), ref.normal(size=3))
        assert reused.integers(2**62) == ref.integers(2**62)
        assert reused.random() == ref.random()


def test_the_edge_seeds():
    for s in (0, 1, 2**32 - 1, 2**32, 2**64 - 1):
        ref = np.random.default_rng(np.random.SeedSequence(s, spawn_key=(0,)))
        assert pcg64_states(np.array([s], dtype=np.uint64))[0] == ref.bit_generator.state
    assert sample_seeds(0, WIDE - 1, WIDE + 1).tolist() == [sample_seed(0, WIDE - 1),
                                                            sample_seed(0, WIDE)]


def test_a_chunk_draws_what_each_sample_draws_alone(tmp_path):
    """The chunk's rows (seeds and generators computed at once) are the rows of the
    samples evaluated one at a time from their seeds (NumPy's objects)."""
    study = load_study(write_config(tmp_path))
    rows = evaluate_chunk(study, 99, 40, 52).to_pandas()
    for k, i in enumerate(range(40, 52)):
        alone = evaluate(study, 99, i)
        assert {c: rows[c].iloc[k] for c in rows.columns} == alone
        drawn = draw_inputs(study, sample_seed(99, i))
        assert rows["wind_speed [m/s]"].iloc[k] == drawn["wind_speed"]
