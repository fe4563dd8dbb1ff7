"""Brownian mode's per-pair cache: a bounded, set-associative table of the values that a
pair's barrier decision needs and that depend only on the pair (its two radii and
potentials): the capture (splitting) probability and the well inside the inner gap.

Computing them takes adaptive quadratures (:mod:`claysed.engine.barrier`,
:func:`claysed.engine.traps.well_of`), so each is computed once and kept.  A long run meets
many more distinct pairs than it keeps meeting (~6 per particle in 3.5 s of the large
preset, docs/engine.md "Scale"), so the table has a fixed number of slots: a pair's key
``i n + j`` hashes to a bucket of :data:`WAYS` slots, and a new pair in a full bucket takes
the slot used least recently.  A pair that comes back after its slot was taken is computed
again, to the same bits: the cache changes the time of a run, never a result.

Memory: 56 B a slot (key, five values, last use); ``Params.pair_cache`` slots, by default
:data:`SLOTS_PER_PARTICLE` per particle (:func:`default_slots`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

WAYS = 8  # slots per bucket
SLOTS_PER_PARTICLE = 4
MIN_SLOTS = 4096
# value columns: the capture probability, then the well (traps.well_of: h_w, p_visit, tau D, p_fall);
# NaN: not computed yet
V_PROBABILITY, V_WELL = 0, 1
COLUMNS = V_WELL + 4
# stats: computed probabilities, computed wells, pairs evicted from a full bucket
S_PROBABILITIES, S_WELLS, S_EVICTIONS = 0, 1, 2


class PairCache(NamedTuple):
    """The table: slot s of bucket k is index k * WAYS + s."""

    key: np.ndarray  # int64[slots], i n + j of the pair held (-1: empty)
    value: np.ndarray  # float64[slots, COLUMNS], see V_PROBABILITY, V_WELL
    used: np.ndarray  # int64[slots], the clock at the slot's last lookup
    clock: np.ndarray  # int64[1], lookups so far
    stats: np.ndarray  # int64[3], see S_PROBABILITIES


def default_slots(n: int) -> int:
    """The table's size for n particles when Params.pair_cache is 0."""
    return max(SLOTS_PER_PARTICLE * n, MIN_SLOTS)


def new_pair_cache(slots: int) -> PairCache:
    """An empty table of at least ``slots`` slots (rounded up to whole buckets)."""
    buckets = max(1, -(-int(slots) // WAYS))
    size = buckets * WAYS
    return PairCache(np.full(size, -1, np.int64), np.full((size, COLUMNS), np.nan), np.zeros(size, np.int64),
                     np.zeros(1, np.int64), np.zeros(3, np.int64))


@numba.njit(cache=True)
def slot_of(c, key):
    """The slot holding ``key``, claimed (key set, values NaN) if it held none: an empty
    slot of the key's bucket, else the one used least recently."""
    buckets = c.key.size // WAYS
    h = (np.uint64(key) * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(32)  # Fibonacci hashing, top bits
    first = int((h * np.uint64(buckets)) >> np.uint64(32)) * WAYS  # (range reduction, no modulo)
    c.clock[0] += 1
    oldest = first
    for s in range(first, first + WAYS):
        if c.key[s] == key:
            c.used[s] = c.clock[0]
            return s
        if c.used[s] < c.used[oldest]:
            oldest = s
    if c.key[oldest] >= 0:
        c.stats[S_EVICTIONS] += 1
    c.key[oldest] = key
    c.used[oldest] = c.clock[0]
    for v in range(COLUMNS):
        c.value[oldest, v] = math.nan
    return oldest
