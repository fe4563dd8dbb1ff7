"""The pair-force loop over the half neighbour list, serial or in parallel row chunks.

Each listed pair's force comes from :func:`claysed.forces.kernels.pair_force` (the one
place the pair laws live).  The loop also measures what the step control and the bond
rules need: the largest pair relaxation rate |dF/dgap| (M_i + M_j), the smallest gap, and
which pairs bond now (:mod:`claysed.engine.bonds`).

Determinism: the first pass adds each pair's force on i to i's sum and stores its force
on j per pair; the second pass adds each j's column of stored forces in increasing i.  So
every particle's force is summed by one chunk in a fixed order, and the result is
bit-identical for any chunking and thread count.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.bonds import CAPTURE_NONE, CAPTURE_SECONDARY, capture_kind
from claysed.engine.hydro import lubricated_rate
from claysed.engine.laws import net_pair_force
from claysed.engine.neighbours import LUB_BETA, LUB_DBETA, LUB_DIST, LUB_RATE, min_image, pair_of


@numba.njit(cache=True)
def _pair_rows(lo, hi, b, x, y, mobility, nl, p, fx, fy, capture):
    """Rows lo..hi-1 of the half list at positions (x, y): add the force on i of each
    listed pair (i, j) to fx[i], fy[i], store the force on j in nl.pfx[t], nl.pfy[t] and
    the pair's capture code in capture[t] (only where a pair can bond here: with the step
    control, not in Brownian mode or fixed steps without bonding, where every code is the
    CAPTURE_NONE a new list starts with).  Returns (largest relaxation rate, captures,
    smallest gap, its pair index or -1)."""
    radius, psi, label, start, idx, pfx, pfy, gaps = b.radius, b.psi, b.label, nl.start, nl.idx, nl.pfx, nl.pfy, nl.gap
    # no step control to feed: fixed-step mode without bonding, and Brownian mode
    need_slope = not p.brownian and (p.bonding or p.dt_fixed == 0.0)
    max_rate, num_capture, min_gap, min_t = 0.0, 0, np.inf, -1
    for i in range(lo, hi):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            if need_slope:  # (only then can a pair's code be other than CAPTURE_NONE, which a new
                capture[t] = CAPTURE_NONE  # list holds: Brownian mode skips the store, 1 of 21 us at N = 700)
            pfx[t] = 0.0
            pfy[t] = 0.0
            gaps[t] = np.inf
            if label[i] == label[j] or mobility[i] + mobility[j] == 0.0:
                continue
            dx = min_image(x[j] - x[i], p.box_w, p.periodic)
            dy = min_image(y[j] - y[i], p.box_h, p.periodic_y)
            dist_sq = dx * dx + dy * dy
            outer = radius[i] + radius[j] + p.cutoff
            if dist_sq > outer * outer * (1.0 + 1e-12):  # clearly outside: skip the square root
                continue
            dist = math.sqrt(dist_sq)
            gap = dist - radius[i] - radius[j]
            gaps[t] = gap
            if gap >= p.cutoff:
                continue
            if gap < min_gap:
                min_gap, min_t = gap, t
            if gap < p.inner_gap:  # Brownian mode: the inner zone is crossed by claysed.engine.barrier
                continue
            f = net_pair_force(gap, radius[i], radius[j], psi[i], psi[j], p)
            # f > 0 repels: pushes j away from i along the line of centres
            f_over_dist = f / dist
            fx_ij, fy_ij = f_over_dist * dx, f_over_dist * dy
            fx[i] -= fx_ij
            fy[i] -= fy_ij
            pfx[t] = fx_ij
            pfy[t] = fy_ij
            if not need_slope:
                continue
            # stiffness |dF/dgap| by a central difference of the same law
            h = 1e-3 * max(gap, 1e-10)
            slope = (net_pair_force(gap + h, radius[i], radius[j], psi[i], psi[j], p)
                     - net_pair_force(gap - h, radius[i], radius[j], psi[i], psi[j], p)) / (2.0 * h)
            rate = abs(slope) * (mobility[i] + mobility[j])
            step_rate = rate
            if p.lubrication:  # the pair relaxes through its Honig factor (claysed.engine.hydro)
                rate, step_rate, beta, inverse_slope = lubricated_rate(gap, f, slope, radius[i], radius[j],
                                                                       mobility[i] + mobility[j], p.cutoff)
                # its step rate needs the pair's closing speed, which the lubrication sweep
                # finds (hydro.lubricate): keep the own-force part, signed, for it, with the
                # geometry the sweep would compute again at these positions
                lub = nl.lub
                lub[t, LUB_RATE] = step_rate if slope >= 0.0 else -step_rate
                lub[t, LUB_BETA], lub[t, LUB_DBETA], lub[t, LUB_DIST] = beta, inverse_slope, dist
                step_rate = 0.0
            kind = CAPTURE_NONE  # the cheap tests here: capture_kind only for a pair that may bond
            if p.bonding and (gap < p.capture_gap or (slope < 0.0 and rate > p.secondary_rate)):
                kind = capture_kind(gap, f, slope, rate, radius[i], radius[j], psi[i], psi[j], p)
            capture[t] = kind
            num_capture += kind != CAPTURE_NONE
            if step_rate > max_rate and kind != CAPTURE_SECONDARY:  # a secondary bond leaves the step control
                max_rate = step_rate
    return max_rate, num_capture, min_gap, min_t


@numba.njit(cache=True)
def _gather_rows(lo, hi, nl, fx, fy):
    """Add to fx[j], fy[j] (j in lo..hi-1) the forces stored by :func:`_pair_rows` for
    the pairs (i, j), i < j, in increasing i.  (One flat loop over the columns' entries,
    nl.towner naming each entry's j: a loop per column mispredicted its exit at most of a
    large system's short columns, 8.0 against 3.4 ns a particle at N = 70,000; the sums
    are added in the same order.)"""
    tstart, tpair, towner, pfx, pfy = nl.tstart, nl.tpair, nl.towner, nl.pfx, nl.pfy
    for s in range(tstart[lo], tstart[hi]):
        j = towner[s]
        t = tpair[s]
        fx[j] += pfx[t]
        fy[j] += pfy[t]


@numba.njit(cache=True, parallel=True)
def _pair_forces_chunked(bounds, b, x, y, mobility, nl, p, fx, fy, capture, gather):
    """:func:`_pair_rows` then :func:`_gather_rows` over the row ranges
    ``bounds[c]..bounds[c+1]`` in parallel; per-chunk results reduced in chunk order."""
    nchunks = bounds.size - 1
    rates = np.zeros(nchunks)
    counts = np.zeros(nchunks, np.int64)
    gaps = np.empty(nchunks)
    where = np.empty(nchunks, np.int64)
    for c in numba.prange(nchunks):
        rates[c], counts[c], gaps[c], where[c] = _pair_rows(bounds[c], bounds[c + 1], b, x, y, mobility, nl, p,
                                                            fx, fy, capture)
    if gather:
        for c in numba.prange(nchunks):
            _gather_rows(bounds[c], bounds[c + 1], nl, fx, fy)
    max_rate, num_capture, min_gap, min_t = 0.0, 0, np.inf, -1
    for c in range(nchunks):
        max_rate = max(max_rate, rates[c])
        num_capture += counts[c]
        if gaps[c] < min_gap:
            min_gap, min_t = gaps[c], where[c]
    return max_rate, num_capture, min_gap, min_t


@numba.njit(cache=True)
def pair_forces(b, x, y, mobility, nl, p, fx, fy, capture, bounds, gather):
    """Add the pair forces at positions (x, y) to fx, fy (which hold the external forces).

    Flags the pairs that bond now in ``capture``.  With ``gather`` False the column pass
    is left to the caller (:func:`claysed.engine.euler.euler_singletons` fuses it into its
    move).  ``bounds`` (int64[chunks+1], 0 to n) splits the rows into chunks run in
    parallel when there is more than one.  Returns (largest relaxation rate, number of
    captures, smallest gap, i, j of that gap)."""
    if bounds.size > 2:
        max_rate, num_capture, min_gap, min_t = _pair_forces_chunked(bounds, b, x, y, mobility, nl, p, fx, fy,
                                                                     capture, gather)
    else:
        max_rate, num_capture, min_gap, min_t = _pair_rows(0, x.size, b, x, y, mobility, nl, p, fx, fy, capture)
        if gather:
            _gather_rows(0, x.size, nl, fx, fy)
    min_i, min_j = pair_of(nl.start, nl.idx, min_t)
    return max_rate, num_capture, min_gap, min_i, min_j


def chunk_bounds(n: int, chunks: int) -> np.ndarray:
    """Row ranges of ``chunks`` nearly equal parts of 0..n (int64[chunks+1])."""
    return np.linspace(0, n, max(1, min(chunks, n)) + 1).round().astype(np.int64)
