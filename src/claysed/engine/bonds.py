"""Bond and capture rules of the deterministic model (docs/engine.md, "The method").

* **Primary capture.** A pair of different clusters closer than ``capture_gap``, with an
  attractive net force at every sampled gap between the Born wall and its gap, falls into
  the primary minimum: the two clusters are moved there along the line of centres (the
  nanosecond fall done in one move) and merged into one rigid cluster.
* **Secondary bond.** A pair at a stable zero of its net force outside the capture gap
  that relaxes there faster than ``secondary_rate`` is merged rigidly at its current gap.
* **Deposition.** A mobile cluster whose lowest member comes within ``capture_gap`` of the
  floor stops there (a perfectly sticky bed).

The pair loop (:mod:`claysed.engine.pairs`) classifies pairs with :func:`capture_kind`;
:func:`apply_captures` then carries the bonds out between force evaluations.
"""

from __future__ import annotations

import math

import numba

from claysed.engine.clusters import close_to_gap, merge_clusters
from claysed.engine.faults import FAULT_BORN_PENETRATION, OK
from claysed.engine.state import C_DEPOSITIONS, C_PRIMARY, C_SECONDARY
from claysed.engine.laws import net_pair_force as _force
from claysed.engine.neighbours import CAPTURE_NONE, CAPTURE_PRIMARY, CAPTURE_SECONDARY

_CAPTURE_SAMPLES = 8  # gaps sampled between the Born wall and the pair's gap on capture
# A pair is at a force zero when its linearised distance to it, |F| / |dF/dgap|, is below
# this fraction of the gap.  On a purely exponential repulsive flank that distance is the
# decay length itself, so a pair merely resting on a flank under load never qualifies.
_ZERO_TOLERANCE = 0.005


@numba.njit(cache=True)
def no_barrier_inside(gap, r1, r2, psi1, psi2, p):
    """True if the net pair force is attractive at every sampled gap in [born_gap, gap]."""
    for s in range(_CAPTURE_SAMPLES + 1):
        h = p.born_gap + (gap - p.born_gap) * s / _CAPTURE_SAMPLES
        if not _force(h, r1, r2, psi1, psi2, p) < 0.0:
            return False
    return True


@numba.njit(cache=True)
def capture_kind(gap, f, slope, rate, r1, r2, psi1, psi2, p):
    """CAPTURE_SECONDARY, CAPTURE_PRIMARY or CAPTURE_NONE for a pair at ``gap`` with net
    force ``f``, slope ``slope`` = dF/dgap and relaxation rate ``rate`` (1/s)."""
    if not p.bonding:
        return CAPTURE_NONE
    if (gap >= p.capture_gap and slope < 0.0 and rate > p.secondary_rate
            and abs(f) < -_ZERO_TOLERANCE * slope * gap):
        return CAPTURE_SECONDARY
    if gap < p.capture_gap and no_barrier_inside(gap, r1, r2, psi1, psi2, p):
        return CAPTURE_PRIMARY
    return CAPTURE_NONE


@numba.njit(cache=True)
def primary_minimum_gap(gap, r1, r2, psi1, psi2, p):
    """Gap (m) of the primary minimum inside ``gap``: the first zero of the net force
    (attractive outside, Born-repulsive inside) found stepping inward from ``born_gap``
    by 0.1 Angstrom (the last step ends at the deepest allowed gap), refined by bisection
    to 1e-15 m.  Returns -1 if the Born wall cannot hold the pair within
    ``max_penetration`` (van der Waals beats the linear wall); never when the net force at
    ``born_gap - max_penetration`` is repulsive, which ``config.load_config`` checks for
    the largest pair before the run."""
    lowest = p.born_gap - p.max_penetration
    hi = min(gap, p.born_gap)
    lo = hi
    while True:
        lo = max(hi - 1e-11, lowest)
        if _force(lo, r1, r2, psi1, psi2, p) >= 0.0:
            break
        if lo <= lowest:
            return -1.0
        hi = lo
    while hi - lo > 1e-15:
        mid = 0.5 * (lo + hi)
        if _force(mid, r1, r2, psi1, psi2, p) >= 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def _mark_bonded(b, i, j, t):
    """Record time t as the bond time of every member of i's and j's clusters not yet bonded."""
    label, bond_time, li, lj = b.label, b.bond_time, b.label[i], b.label[j]
    for k in range(label.size):
        if (label[k] == li or label[k] == lj) and math.isnan(bond_time[k]):
            bond_time[k] = t


@numba.njit(cache=True)
def apply_captures(b, nl, p, t, counters, fault):
    """Carry out the bonds flagged in nl.capture, in list order: a primary capture first
    closes the pair to its primary minimum; each bond merges the two clusters.  Returns
    OK, or FAULT_BORN_PENETRATION (fault record filled) if a Born wall cannot hold."""
    for i in range(b.x.size):
        for k in range(nl.start[i], nl.start[i + 1]):
            j = nl.idx[k]
            if nl.capture[k] == CAPTURE_NONE or b.label[i] == b.label[j]:
                continue
            if nl.capture[k] == CAPTURE_PRIMARY:
                target = primary_minimum_gap(p.capture_gap, b.radius[i], b.radius[j], b.psi[i], b.psi[j], p)
                if target < 0.0:
                    fault[0], fault[1], fault[2], fault[3] = t, i, j, p.born_gap - p.max_penetration
                    return FAULT_BORN_PENETRATION
                close_to_gap(b, i, j, target, p, False)
                counters[C_PRIMARY] += 1
            else:
                counters[C_SECONDARY] += 1
            _mark_bonded(b, i, j, t)
            merge_clusters(b, i, j, p)
    return OK


@numba.njit(cache=True)
def deposit(b, p, counters):
    """Stop every mobile cluster with a member within capture_gap of the floor (bonding
    mode only).  Returns True if any cluster deposited."""
    deposited = False
    if not p.bonding or p.periodic_y:  # periodic in y: no floor
        return deposited
    label, mobile, y, radius = b.label, b.mobile, b.y, b.radius
    for i in range(y.size):
        if mobile[label[i]] and y[i] - radius[i] < p.capture_gap:
            mobile[label[i]] = False
            counters[C_DEPOSITIONS] += 1
            deposited = True
    return deposited
