"""Status codes of the integrators and the checks that raise them.

An integrator returns a status; on a fault it fills the fault record (float64[5]) with
(time s, particle i, particle j or a WALL_* code or -1, the offending value, dt s), which
:func:`claysed.engine.run._raise_fault` turns into a message naming quantity and unit.
"""

from __future__ import annotations

import math

import numba
import numpy as np

OK = 0
FAULT_NONFINITE_FORCE = 1
FAULT_BORN_PENETRATION = 2
FAULT_STEP_COLLAPSE = 3
FAULT_LEFT_DOMAIN = 4
FAULT_STEP_LIMIT = 5

# fault[2] when the other party of a fault is a boundary, not a particle
NO_PARTICLE = -1
WALL_FLOOR = -2


@numba.njit(cache=True)
def record(fault, t, i, j, value):
    fault[0], fault[1], fault[2], fault[3] = t, i, j, value


@numba.njit(cache=True)
def nonfinite_force(fx, fy, i, t, fault):
    """Record particle i's non-finite force component; returns FAULT_NONFINITE_FORCE."""
    record(fault, t, i, NO_PARTICLE, fx[i] if not math.isfinite(fx[i]) else fy[i])
    return FAULT_NONFINITE_FORCE


@numba.njit(cache=True)
def _first_nonfinite(lo, hi, fx, fy):
    """The first particle of lo..hi-1 with a non-finite force component, or -1."""
    for i in range(lo, hi):
        if not (math.isfinite(fx[i]) and math.isfinite(fy[i])):
            return i
    return -1


@numba.njit(cache=True, parallel=True)
def _first_nonfinite_chunked(bounds, fx, fy):
    chunks = bounds.size - 1
    bad = np.empty(chunks, np.int64)
    for c in numba.prange(chunks):
        bad[c] = _first_nonfinite(bounds[c], bounds[c + 1], fx, fy)
    for c in range(chunks):  # the first chunk that found one holds the first particle
        if bad[c] >= 0:
            return bad[c]
    return -1


@numba.njit(cache=True)
def check_finite(fx, fy, t, fault, bounds=None):
    """OK, or FAULT_NONFINITE_FORCE for the first particle with a non-finite force.
    ``bounds``: row chunks searched in parallel when there is more than one (the same
    particle)."""
    bad = -1
    if bounds is not None:
        if bounds.size > 2:
            bad = _first_nonfinite_chunked(bounds, fx, fy)
        else:
            bad = _first_nonfinite(0, fx.size, fx, fy)
    else:
        bad = _first_nonfinite(0, fx.size, fx, fy)
    return nonfinite_force(fx, fy, bad, t, fault) if bad >= 0 else OK


@numba.njit(cache=True)
def check_domain(x, y, box_h, t, fault):
    """OK, or FAULT_LEFT_DOMAIN for the first particle above 100 box heights or at a
    non-finite position."""
    for i in range(x.size):
        if y[i] > 100.0 * box_h or not math.isfinite(x[i] + y[i]):
            record(fault, t, i, NO_PARTICLE, y[i])
            return FAULT_LEFT_DOMAIN
    return OK
