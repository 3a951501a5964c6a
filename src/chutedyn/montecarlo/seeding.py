"""A chunk's seeds and input generators, computed for all its samples at once.

:mod:`.sampling` defines the seeds with NumPy's :class:`numpy.random.SeedSequence`: sample
``i`` of a run with root ``S`` has the seed
``SeedSequence(S, spawn_key=(i,)).generate_state(1, uint64)[0]`` and draws its inputs
from ``default_rng(SeedSequence(seed, spawn_key=(0,)))``. Built one sample at a time,
those objects cost about 30 µs a sample, a tenth of a multibody sample's Python. This
module computes the same numbers for a whole chunk with array operations: SeedSequence's
entropy mixing and ``generate_state`` (Melissa O'Neill's ``seed_seq`` hash as NumPy
implements it, ``numpy/random/bit_generator.pyx``), and PCG64's seeding from the four
words a SeedSequence gives it (``pcg64_set_seed``: the PCG ``setseq`` initialisation).
The sample then sets the state of one reused :class:`numpy.random.Generator`. NumPy keeps
SeedSequence's and PCG64's streams fixed across versions (NEP 19), and the tests compare
every number here with NumPy's own objects, so the results stay NumPy's bit for bit.
"""

from __future__ import annotations

import numpy as np

#: SeedSequence's hash constants (``bit_generator.pyx``).
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_L, _MIX_R = 0xCA01F9DD, 0x4973F715
_MASK32 = 0xFFFFFFFF
_POOL = 4

#: PCG64's 128-bit LCG multiplier (``PCG_DEFAULT_MULTIPLIER_128``).
_PCG_MULT = (2549297995355413924 << 64) + 4865540595714422341
_MASK128 = (1 << 128) - 1


def _words(n: int) -> list[int]:
    """The 32-bit words of ``n`` >= 0, lowest first (``[0]`` for 0), as SeedSequence
    splits an integer."""
    out = [n & _MASK32]
    n >>= 32
    while n:
        out.append(n & _MASK32)
        n >>= 32
    return out


class _Hash:
    """SeedSequence's running hash constant: it does not depend on the data, so one
    sequence of constants serves every row."""

    def __init__(self):
        self.value = _INIT_A

    def mix(self, words: np.ndarray) -> np.ndarray:
        """``hashmix`` of each uint32 in ``words`` with the same constant, then the next."""
        out = words ^ np.uint32(self.value)
        self.value = (self.value * _MULT_A) & _MASK32
        out = out * np.uint32(self.value)
        return out ^ (out >> np.uint32(16))


def _mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """SeedSequence's ``mix`` of two uint32 arrays."""
    out = np.uint32(_MIX_L) * x - np.uint32(_MIX_R) * y
    return out ^ (out >> np.uint32(16))


def _pools(entropy: np.ndarray) -> np.ndarray:
    """The 4-word pools, shape ``(k, 4)`` uint32, of the SeedSequences whose assembled
    entropy is each row of ``entropy`` (shape ``(k, L)`` uint32, ``L`` >= 4):
    ``SeedSequence.mix_entropy``."""
    h = _Hash()
    pool = [h.mix(entropy[:, i]) for i in range(_POOL)]
    for src in range(_POOL):
        for dst in range(_POOL):
            if src != dst:
                pool[dst] = _mix(pool[dst], h.mix(pool[src]))
    for src in range(_POOL, entropy.shape[1]):
        for dst in range(_POOL):
            pool[dst] = _mix(pool[dst], h.mix(entropy[:, src]))
    return np.stack(pool, axis=1)


def _state(pools: np.ndarray, n_words: int) -> np.ndarray:
    """``SeedSequence.generate_state(n_words, uint64)`` of each pool, shape
    ``(k, n_words)`` uint64."""
    h = _INIT_B
    words = np.empty((pools.shape[0], 2 * n_words), dtype=np.uint32)
    for i in range(2 * n_words):
        w = pools[:, i % _POOL] ^ np.uint32(h)
        h = (h * _MULT_B) & _MASK32
        w = w * np.uint32(h)
        words[:, i] = w ^ (w >> np.uint32(16))
    low, high = words[:, 0::2].astype(np.uint64), words[:, 1::2].astype(np.uint64)
    return low | (high << np.uint64(32))


def _spawned_pools(root: int, keys: np.ndarray) -> np.ndarray:
    """The pools of ``SeedSequence(root, spawn_key=(key,))``, ``root`` < 2**128, for each
    ``key`` in ``keys`` (uint64): the assembled entropy is ``root``'s words padded with
    zeros to the pool size, then the key's one word (two from 2**32 on)."""
    keys = np.asarray(keys, dtype=np.uint64)
    pools = np.empty((keys.size, _POOL), dtype=np.uint32)
    head = _words(root)
    head += [0] * (_POOL - len(head))
    for wide in (False, True):
        rows = (keys > np.uint64(_MASK32)) == wide
        if rows.any():
            entropy = np.empty((int(rows.sum()), _POOL + 1 + wide), dtype=np.uint32)
            entropy[:, :_POOL] = head
            entropy[:, _POOL] = (keys[rows] & np.uint64(_MASK32)).astype(np.uint32)
            if wide:
                entropy[:, _POOL + 1] = (keys[rows] >> np.uint64(32)).astype(np.uint32)
            pools[rows] = _pools(entropy)
    return pools


def sample_seeds(seed: int, start: int, stop: int) -> np.ndarray:
    """The seeds (uint64) of samples ``start .. stop - 1`` of a run with root ``seed``
    (< 2**128): each ``SeedSequence(seed, spawn_key=(i,)).generate_state(1, uint64)[0]``."""
    return _state(_spawned_pools(seed, np.arange(start, stop, dtype=np.uint64)), 1)[:, 0]


def pcg64_states(seeds: np.ndarray) -> list[dict]:
    """The PCG64 state (:attr:`numpy.random.PCG64.state`) of
    ``PCG64(SeedSequence(s, spawn_key=(0,)))`` for each seed ``s`` in ``seeds`` (uint64)."""
    seeds = np.asarray(seeds, dtype=np.uint64)
    entropy = np.zeros((seeds.size, _POOL + 1), dtype=np.uint32)
    entropy[:, 0] = (seeds & np.uint64(_MASK32)).astype(np.uint32)
    entropy[:, 1] = (seeds >> np.uint64(32)).astype(np.uint32)  # then zeros, then key 0
    out = []
    for v0, v1, v2, v3 in _state(_pools(entropy), 4).tolist():
        initstate, initseq = (v0 << 64) | v1, (v2 << 64) | v3
        inc = ((initseq << 1) | 1) & _MASK128
        state = ((inc + initstate) * _PCG_MULT + inc) & _MASK128  # two steps from 0
        out.append({"bit_generator": "PCG64", "state": {"state": state, "inc": inc},
                    "has_uint32": 0, "uinteger": 0})
    return out
