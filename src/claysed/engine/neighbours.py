"""Neighbour search: a cell list, a sorted half Verlet list of pairs from different
clusters, and its transpose (each particle's column), as one :class:`Neighbours` record.

Rows are sorted, so a force sum never depends on when the list was built: this is what
makes a resumed run, and any thread count, bit-identical to an uninterrupted serial one.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np


#: Capture codes of a listed pair (Neighbours.capture), set by the pair-force pass
#: (claysed.engine.bonds.capture_kind decides them).
CAPTURE_NONE, CAPTURE_PRIMARY, CAPTURE_SECONDARY = 0, 1, 2
#: Columns of Neighbours.lub, a lubricated pair's row left by the deterministic pair-force
#: pass for the lubrication sweep at the same positions: m dF/dgap / beta (signed, 1/s),
#: beta, d(1/beta)/dgap (1/m) and the centre distance (m); then the pair's dashpot force
#: (N, on j along n), which the lubrication sweeps accumulate (claysed.engine.hydro.lubricate).
LUB_RATE, LUB_BETA, LUB_DBETA, LUB_DIST, LUB_FORCE = 0, 1, 2, 3, 4
#: Columns of Neighbours.dash (claysed.engine.hydro D_* names them).
DASH_COLUMNS = 16


class Neighbours(NamedTuple):
    """Half Verlet list (pairs i < j) in CSR form, its transpose, per-pair work arrays and
    the positions it was built at."""

    start: np.ndarray  # int64[n+1]: row i is idx[start[i]:start[i+1]]
    idx: np.ndarray  # int64[pairs]: j of each listed pair, increasing within a row
    tstart: np.ndarray  # int64[n+1]: column j is tpair[tstart[j]:tstart[j+1]]
    tpair: np.ndarray  # int64[pairs]: pair index (into idx) of each (i, j), increasing i
    towner: np.ndarray  # int64[pairs]: the column j of each entry of tpair (a pass over the entries
    #                     in one flat loop needs no inner loop per column: see pairs._gather_rows)
    pfx: np.ndarray  # N, per pair: force on j (summed by the column pass)
    pfy: np.ndarray  # N
    capture: np.ndarray  # uint8, per pair: capture code of the step's first force pass
    capture_p: np.ndarray  # uint8, per pair: codes of the corrector pass (ignored)
    gap: np.ndarray  # m, per pair: surface gap at the last force pass (inf beyond the cutoff or skipped)
    lub: np.ndarray  # (pairs, 5), per pair in the cutoff: the LUB_* columns of the last force pass
    #                  (deterministic lubrication only; no rows otherwise)
    dash: np.ndarray  # (pairs, hydro.DASH_COLUMNS): the lubrication dashpot system, row k its k-th pair
    #                   (lubrication only, either mode; no rows otherwise)
    dashc: np.ndarray  # int64 (pairs, 4): that pair's clusters (of i, of j), list index and, in Brownian
    #                    mode, its noise key (hydro.DC_KEY)
    x_ref: np.ndarray  # m, positions at the build
    y_ref: np.ndarray  # m


@numba.njit(cache=True)
def min_image(dx, box_w, periodic):
    """Separation ``dx`` folded to the nearest image when the axis is periodic with
    period ``box_w`` (either axis: pass box_h, periodic_y for y)."""
    if periodic:  # 1 / box_w is hoisted out of the callers' loops; a division is not
        t = dx * (1.0 / box_w) + 0.5
        if 0.0 <= t < 1.0:  # the nearest image already: floor(t) = 0, the same bits without
            return dx  # the rounding in the pair loops' dependency chain (~3 ns a pair)
        return dx - box_w * math.floor(t)
    return dx


#: Columns per band: a band is one reach (2 r_max + reach) high and this many columns wide
#: per reach, so a particle's window of candidates covers about 2 + 2 / _COLUMNS reaches in x
#: instead of three, and lies in one contiguous run of the cell order per band.
_COLUMNS = 4


@numba.njit(cache=True)
def _cell_list(x, y, radius, box_w, periodic, reach, box_h, periodic_y):
    """Bin particles into bands (rows) at least 2 r_max + reach high and columns a
    ``_COLUMNS``-th of that wide (columns span the period when periodic, or the box plus a
    band height each side; bands span the period when ``periodic_y``, else the particles'
    heights).  The band height grows so that there are at most about four bands' squares per
    particle: a box far larger than its particles does not allocate (box / cell)^2 empty
    cells (1e11 of them for 10 nm particles in a 1 m box).  Larger cells find the same pairs,
    and rows are sorted, so the list does not depend on them.  Returns (ncx, ncy, the
    columns m a neighbour can lie away, cell of each particle, CSR start of each cell in
    row-major order, particles by cell)."""
    n = x.size
    rmax = 0.0
    ymin, ymax = y[0], y[0]
    for i in range(n):
        rmax = max(rmax, radius[i])
        ymin = min(ymin, y[i])
        ymax = max(ymax, y[i])
    if periodic_y:
        ymin, ymax = 0.0, box_h
    cell = 2.0 * rmax + reach
    cell = max(cell, math.sqrt((box_w + 2.0 * cell) * (ymax - ymin + cell) / (4.0 * n)))
    column = cell / _COLUMNS
    ncx = max(1, int(box_w // column)) if periodic else max(1, int((box_w + 2 * cell) // column))
    ncy = max(1, int(box_h // cell)) if periodic_y else max(1, int((ymax - ymin) // cell) + 1)
    cw = box_w / ncx if periodic else column
    ch = box_h / ncy if periodic_y else cell
    cell_of = np.empty(n, np.int64)
    count = np.zeros(ncx * ncy + 1, np.int64)
    for i in range(n):
        xw = x[i] - box_w * math.floor(x[i] / box_w) if periodic else x[i] + cell
        yw = y[i] - box_h * math.floor(y[i] / box_h) if periodic_y else y[i] - ymin
        cx = min(max(int(xw / cw), 0), ncx - 1)
        cy = min(max(int(yw / ch), 0), ncy - 1)
        cell_of[i] = cy * ncx + cx
        count[cell_of[i] + 1] += 1
    for c in range(ncx * ncy):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        items[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    m = _COLUMNS if cw * _COLUMNS >= cell else int(math.ceil(cell / cw))  # columns within `cell` in x
    return ncx, ncy, m, cell_of, count, items


@numba.njit(cache=True, inline="always")
def _window(count, row, cx, m, ncx, periodic):
    """The cells of band ``row`` (its first cell index) within m columns of column cx, as
    at most two runs [a0, a1), [b0, b1) of the cell order (two where the window wraps
    around a periodic side; the whole band once where it would overlap itself)."""
    if periodic and 2 * m + 1 >= ncx:
        return count[row], count[row + ncx], 0, 0
    if not periodic:
        return count[row + max(cx - m, 0)], count[row + min(cx + m, ncx - 1) + 1], 0, 0
    if cx - m < 0:
        return count[row], count[row + cx + m + 1], count[row + ncx + cx - m], count[row + ncx]
    if cx + m >= ncx:
        return count[row + cx - m], count[row + ncx], count[row], count[row + cx + m + 1 - ncx]
    return count[row + cx - m], count[row + cx + m + 1], 0, 0


@numba.njit(cache=True)
def _scan_pairs(t_lo, t_hi, end, limit, x, y, radius, label, box_w, periodic, reach, ncx, ncy, m, cell_of, count,
                items, lo_out, hi_out, box_h, periodic_y):
    """Find every listed pair (different groups, surface gap below ``reach``) once, from the
    particles at positions t_lo..t_hi-1 of the cell order: each pairs with the particles
    after it in its own band up to m columns to its right, and with those of the next band
    up to m columns either side (a half stencil; minimum image along each periodic axis).
    Appends the pairs (lower index, higher index) at lo_out, hi_out[end:limit] and returns
    the new end, or -1 if they did not fit.  A candidate is written before it is tested and
    kept by advancing ``end``: no branch on the test.  The gap is computed from the lower
    index, as every pass that reads the list computes it.  The test compares squared
    distances, and takes the gap's square root only within 10^-12 of the edge, where
    rounding could tell them apart: the same pairs as the gap test, without a square root
    per candidate (at N = 700 a build took 44-51 against 54-59 us).  (The test is written out
    in the loop: a call passing the arrays cost more than the test.)"""
    # with two periodic bands the next band of the second is the first: each pair of bands once
    next_bands = ncy - 1 if (not periodic_y or ncy <= 2) else ncy
    whole = periodic and 2 * m + 1 >= ncx
    for t in range(t_lo, t_hi):
        i = items[t]
        cy = cell_of[i] // ncx
        cx = cell_of[i] - cy * ncx
        row = cy * ncx
        # four runs of the cell order: the rest of the own band's window and its part
        # wrapped around a periodic side, then the next band's window (two runs likewise)
        r0, r1 = t + 1, count[row + ncx] if (whole or cx + m >= ncx) else count[row + cx + m + 1]
        r2 = count[row]
        r3 = count[row + cx + m + 1 - ncx] if (periodic and not whole and cx + m >= ncx) else r2
        r4, r5, r6, r7 = 0, 0, 0, 0
        if cy < next_bands:
            r4, r5, r6, r7 = _window(count, (cy + 1 if cy + 1 < ncy else 0) * ncx, cx, m, ncx, periodic)
        if end + (r1 - r0) + (r3 - r2) + (r5 - r4) + (r7 - r6) > limit:
            return -1
        for run in range(4):
            u_lo = r0 if run == 0 else (r2 if run == 1 else (r4 if run == 2 else r6))
            u_hi = r1 if run == 0 else (r3 if run == 1 else (r5 if run == 2 else r7))
            for u in range(u_lo, u_hi):
                j = items[u]
                lo, hi = min(i, j), max(i, j)
                dx = min_image(x[hi] - x[lo], box_w, periodic)
                dy = min_image(y[hi] - y[lo], box_h, periodic_y)
                lo_out[end] = lo
                hi_out[end] = hi
                dist_sq, outer = dx * dx + dy * dy, radius[lo] + radius[hi] + reach
                near = dist_sq < outer * outer * (1.0 - 1e-12)
                if not near and dist_sq <= outer * outer * (1.0 + 1e-12):
                    near = math.sqrt(dist_sq) - radius[lo] - radius[hi] < reach  # (at the edge: the gap's own test)
                end += (label[lo] != label[hi]) & near
    return end


@numba.njit(cache=True)
def _count_rows(r_lo, r_hi, lo_out, spans, start):
    """start[i + 1] = the number of found pairs whose lower index is i, for rows r_lo..r_hi-1."""
    for s in range(spans.shape[0]):
        for t in range(spans[s, 0], spans[s, 1]):
            i = lo_out[t]
            if r_lo <= i < r_hi:
                start[i + 1] += 1


@numba.njit(cache=True)
def _fill_rows(r_lo, r_hi, lo_out, hi_out, spans, start, idx):
    """Write the found pairs of rows r_lo..r_hi-1 into their rows of idx, then sort each row."""
    fill = start[r_lo:r_hi].copy()
    for s in range(spans.shape[0]):
        for t in range(spans[s, 0], spans[s, 1]):
            i = lo_out[t]
            if r_lo <= i < r_hi:
                idx[fill[i - r_lo]] = hi_out[t]
                fill[i - r_lo] += 1
    _sort_rows(r_lo, r_hi, start, idx, start[r_hi])


@numba.njit(cache=True)
def _sort_rows(lo, hi, start, idx, last_end):
    """Insertion-sort rows lo..hi-1 (rows are short; row hi - 1 ends at ``last_end``):
    force sums never depend on the build."""
    for i in range(lo, hi):
        row_lo, row_hi = start[i], start[i + 1] if i + 1 < hi else last_end
        for a in range(row_lo + 1, row_hi):
            v = idx[a]
            b = a - 1
            while b >= row_lo and idx[b] > v:
                idx[b + 1] = idx[b]
                b -= 1
            idx[b + 1] = v


@numba.njit(cache=True)
def _shares(bounds, capacity, n):
    """Where each chunk's share of the pair buffer starts (and the end): twice its part of
    ``capacity`` (the bands at the bottom of a settled box hold more pairs), at most all."""
    chunks = bounds.size - 1
    off = np.empty(chunks + 1, np.int64)
    off[0] = 0
    for c in range(chunks):
        off[c + 1] = off[c] + min(capacity, 2 * capacity * (bounds[c + 1] - bounds[c]) // max(n, 1)) + 64
    return off


@numba.njit(cache=True, parallel=True)
def _build_chunked(bounds, scan, capacity, n):
    """:func:`build_neighbours` in the parallel chunks of ``bounds``: each chunk appends the
    pairs it finds from its positions of the cell order into its own share of a buffer
    (:func:`_shares`; all chunks again with twice the capacity if one did not fit), then
    each chunk counts and fills its own rows from all shares.  ``scan``: the arguments of
    :func:`_scan_pairs` from x to items, then box_h, periodic_y."""
    x, y, radius, label, box_w, periodic, reach, ncx, ncy, m, cell_of, count, items, box_h, periodic_y = scan
    chunks = bounds.size - 1
    while True:
        off = _shares(bounds, capacity, n)
        lo_out, hi_out, spans = np.empty(off[chunks], np.int64), np.empty(off[chunks], np.int64), np.empty(
            (chunks, 2), np.int64)
        for c in numba.prange(chunks):
            spans[c, 0] = off[c]
            spans[c, 1] = _scan_pairs(bounds[c], bounds[c + 1], off[c], off[c + 1], x, y, radius, label, box_w,
                                      periodic, reach, ncx, ncy, m, cell_of, count, items, lo_out, hi_out, box_h,
                                      periodic_y)
        if spans[:, 1].min() >= 0:
            break
        capacity = 2 * capacity + 64
    start = np.zeros(n + 1, np.int64)
    for c in numba.prange(chunks):
        _count_rows(bounds[c], bounds[c + 1], lo_out, spans, start)
    for i in range(n):
        start[i + 1] += start[i]
    idx = np.empty(start[n], np.int64)
    for c in numba.prange(chunks):
        _fill_rows(bounds[c], bounds[c + 1], lo_out, hi_out, spans, start, idx)
    return start, idx


@numba.njit(cache=True)
def _build_serial(scan, capacity, n):
    """:func:`_build_chunked` in one chunk, without a parallel region."""
    x, y, radius, label, box_w, periodic, reach, ncx, ncy, m, cell_of, count, items, box_h, periodic_y = scan
    spans = np.zeros((1, 2), np.int64)
    while True:
        lo_out, hi_out = np.empty(capacity + 64, np.int64), np.empty(capacity + 64, np.int64)
        spans[0, 1] = _scan_pairs(0, n, 0, capacity + 64, x, y, radius, label, box_w, periodic, reach, ncx, ncy, m,
                                  cell_of, count, items, lo_out, hi_out, box_h, periodic_y)
        if spans[0, 1] >= 0:
            break
        capacity = 2 * capacity + 64
    start = np.zeros(n + 1, np.int64)
    _count_rows(0, n, lo_out, spans, start)
    for i in range(n):
        start[i + 1] += start[i]
    idx = np.empty(start[n], np.int64)
    _fill_rows(0, n, lo_out, hi_out, spans, start, idx)
    return start, idx


@numba.njit(cache=True)
def build_neighbours(x, y, radius, label, box_w, periodic, reach, box_h=1.0, periodic_y=False, capacity=0,
                     bounds=None):
    """Half Verlet list (j > i, sorted) of pairs from different clusters whose surface gap
    is below ``reach``; returns CSR arrays (start[n+1], idx).  ``box_h`` is the period in y
    when ``periodic_y``.  ``capacity``: a guess of the number of pairs (e.g. from the last
    list; 0: four per particle), doubled until the pairs fit.  ``bounds`` (row chunks,
    :func:`claysed.engine.run.force_chunks`): the scan and the rows run in parallel chunks
    when there is more than one.  The list is the same in every case."""
    n = x.size
    ncx, ncy, m, cell_of, count, items = _cell_list(x, y, radius, box_w, periodic, reach, box_h, periodic_y)
    scan = (x, y, radius, label, box_w, periodic, reach, ncx, ncy, m, cell_of, count, items, box_h, periodic_y)
    capacity = capacity if capacity > 0 else 4 * n
    if bounds is not None:
        if bounds.size > 2:
            return _build_chunked(bounds, scan, capacity, n)
    return _build_serial(scan, capacity, n)


@numba.njit(cache=True)
def transpose_neighbours(start, idx):
    """For each particle j, the listed pairs (i, j) with i < j, as CSR arrays
    (tstart[n+1], tpair) of pair indices into ``idx``, in increasing i, and the column j
    of each entry (towner).  (One loop over the pairs in list order, which is increasing i:
    a loop per row mispredicts its exit at every short row of a large system.)"""
    n = start.size - 1
    tstart = np.zeros(n + 1, np.int64)
    for t in range(idx.size):
        tstart[idx[t] + 1] += 1
    for j in range(n):
        tstart[j + 1] += tstart[j]
    fill = tstart[:-1].copy()
    tpair = np.empty(idx.size, np.int64)
    towner = np.empty(idx.size, np.int64)
    for t in range(idx.size):
        j = idx[t]
        tpair[fill[j]] = t
        towner[fill[j]] = j
        fill[j] += 1
    return tstart, tpair, towner


@numba.njit(cache=True)
def neighbour_list(b, p, group, capacity, bounds=None):
    """A fresh :class:`Neighbours` of bodies ``b`` within cutoff + skin, of the pairs in
    different ``group``s: the cluster labels ``b.label``, or in Brownian mode the permanent
    cores (``Traps.core``, each inside one cluster).  Pairs of one cluster but different
    cores are listed and skipped by every pass that reads the list (they test
    ``b.label``), so forming or breaking a trap bond, or a capture, needs no rebuild.
    ``capacity``, ``bounds``: see :func:`build_neighbours` (0: two passes)."""
    start, idx = build_neighbours(b.x, b.y, b.radius, group, p.box_w, p.periodic, p.cutoff + p.skin, p.box_h,
                                  p.periodic_y, capacity, bounds)
    tstart, tpair, towner = transpose_neighbours(start, idx)
    m = idx.size
    lubricated = p.lubrication and not p.brownian  # (the pair pass's rows of the lubricated pairs)
    solved = p.lubrication  # (the dashpot system's rows, in either mode)
    return Neighbours(start, idx, tstart, tpair, towner, np.empty(m), np.empty(m), np.zeros(m, np.uint8),
                      np.zeros(m, np.uint8), np.full(m, np.inf), np.zeros((m if lubricated else 0, 5)),
                      np.empty((m if solved else 0, DASH_COLUMNS)), np.empty((m if solved else 0, 4), np.int64),
                      b.x.copy(), b.y.copy())


@numba.njit(cache=True)
def _displacement_rows(lo, hi, x, y, x_ref, y_ref):
    """The largest and second largest squared displacement of particles lo..hi-1."""
    first, second = 0.0, 0.0
    for i in range(lo, hi):
        dx, dy = x[i] - x_ref[i], y[i] - y_ref[i]
        d = dx * dx + dy * dy
        if d > first:
            first, second = d, first
        elif d > second:
            second = d
    return first, second


@numba.njit(cache=True, parallel=True)
def _displacements_chunked(bounds, x, y, x_ref, y_ref):
    """:func:`_displacement_rows` over the chunks of ``bounds`` in parallel, merged: the
    two largest of all (a maximum does not depend on the order)."""
    chunks = bounds.size - 1
    top = np.empty((chunks, 2))
    for c in numba.prange(chunks):
        top[c, 0], top[c, 1] = _displacement_rows(bounds[c], bounds[c + 1], x, y, x_ref, y_ref)
    first, second = 0.0, 0.0
    for c in range(chunks):
        for d in (top[c, 0], top[c, 1]):
            if d > first:
                first, second = d, first
            elif d > second:
                second = d
    return first, second


@numba.njit(cache=True)
def _largest_two(x, y, x_ref, y_ref, bounds):
    if bounds is not None:
        if bounds.size > 2:
            return _displacements_chunked(bounds, x, y, x_ref, y_ref)
    return _displacement_rows(0, x.size, x, y, x_ref, y_ref)


@numba.njit(cache=True)
def max_displacement_sq(x, y, x_ref, y_ref, bounds=None):
    """The largest squared displacement since (x_ref, y_ref); ``bounds``: row chunks run
    in parallel when there is more than one (the same value)."""
    return _largest_two(x, y, x_ref, y_ref, bounds)[0]


@numba.njit(cache=True)
def largest_closing(x, y, x_ref, y_ref, bounds=None):
    """The sum of the two largest displacements since (x_ref, y_ref): no pair's gap can
    have shrunk by more, so a list built with skin s holds every pair within the cutoff
    while this stays below s (a sharper test than twice the largest displacement).
    ``bounds``: row chunks run in parallel when there is more than one (the same value)."""
    first, second = _largest_two(x, y, x_ref, y_ref, bounds)
    return math.sqrt(first) + math.sqrt(second)


@numba.njit(cache=True, inline="always")
def pair_of(start, idx, t):
    """(i, j) of listed pair ``t``, or (-1, -1) for t < 0."""
    if t < 0:
        return -1, -1
    return np.searchsorted(start, t, side="right") - 1, idx[t]
