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


class Neighbours(NamedTuple):
    """Half Verlet list (pairs i < j) in CSR form, its transpose, per-pair work arrays and
    the positions it was built at."""

    start: np.ndarray  # int64[n+1]: row i is idx[start[i]:start[i+1]]
    idx: np.ndarray  # int64[pairs]: j of each listed pair, increasing within a row
    tstart: np.ndarray  # int64[n+1]: column j is tpair[tstart[j]:tstart[j+1]]
    tpair: np.ndarray  # int64[pairs]: pair index (into idx) of each (i, j), increasing i
    pfx: np.ndarray  # N, per pair: force on j (summed by the column pass)
    pfy: np.ndarray  # N
    capture: np.ndarray  # uint8, per pair: capture code of the step's first force pass
    capture_p: np.ndarray  # uint8, per pair: codes of the corrector pass (ignored)
    gap: np.ndarray  # m, per pair: surface gap at the last force pass (inf beyond the cutoff or skipped)
    x_ref: np.ndarray  # m, positions at the build
    y_ref: np.ndarray  # m


@numba.njit(cache=True)
def min_image(dx, box_w, periodic):
    """Separation ``dx`` folded to the nearest image when the axis is periodic with
    period ``box_w`` (either axis: pass box_h, periodic_y for y)."""
    if periodic:  # 1 / box_w is hoisted out of the callers' loops; a division is not
        return dx - box_w * math.floor(dx * (1.0 / box_w) + 0.5)
    return dx


@numba.njit(cache=True)
def _cell_list(x, y, radius, box_w, periodic, reach, box_h, periodic_y):
    """Bin particles into square cells of side 2 r_max + reach (columns span the period
    when periodic, or the box plus a cell each side; rows span the period when
    ``periodic_y``, else the particles' heights), or larger: at most about four cells
    per particle, so that a box far larger than its particles does not allocate (box /
    cell)^2 empty cells (1e11 of them for 10 nm particles in a 1 m box).  A larger cell
    finds the same pairs, and rows are sorted, so the list does not depend on it.
    Returns (ncx, ncy, cell of each particle, CSR start of each cell, particles by cell)."""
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
    ncx = max(1, int(box_w // cell)) if periodic else max(1, int((box_w + 2 * cell) // cell))
    ncy = max(1, int(box_h // cell)) if periodic_y else max(1, int((ymax - ymin) // cell) + 1)
    cw = box_w / ncx if periodic else cell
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
    return ncx, ncy, cell_of, count, items


@numba.njit(cache=True)
def _offsets(ncells, periodic):
    """Neighbour cell offsets along one axis: three distinct cells at most (a period of
    one or two cells has fewer)."""
    if ncells >= 3 or not periodic:
        return np.array([-1, 0, 1])
    return np.array([0]) if ncells == 1 else np.array([0, 1])


@numba.njit(cache=True)
def _scan_pairs(lo, hi, end, limit, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count, items,
                start, idx, mode, box_h, periodic_y):
    """Visit the pairs (i, j > i), i in lo..hi-1, of different clusters in neighbouring
    cells within ``reach`` of surface gap (minimum image along each periodic axis): count
    them per row into start[i + 1] (``mode`` _COUNT), write j at idx[start[i]...] (_FILL),
    or append them row after row into idx[end:limit], setting start[i] (_APPEND).  Returns
    the end of what _APPEND wrote, or -1 if it ran out of room (0 in the other modes)."""
    offsets, offsets_y = _offsets(ncx, periodic), _offsets(ncy, periodic_y)
    for i in range(lo, hi):
        if mode == _APPEND:
            start[i] = end
        pos = start[i]
        cx, cy = cell_of[i] % ncx, cell_of[i] // ncx
        for oy in offsets_y:
            ky = cy + oy
            if periodic_y:
                ky = ky % ncy
            elif ky < 0 or ky >= ncy:
                continue
            for ox in offsets:
                kx = cx + ox
                if periodic:
                    kx = kx % ncx
                elif kx < 0 or kx >= ncx:
                    continue
                k = ky * ncx + kx
                for t in range(count[k], count[k + 1]):
                    j = items[t]
                    if j <= i or label[j] == label[i]:
                        continue
                    dx = min_image(x[j] - x[i], box_w, periodic)
                    dy = min_image(y[j] - y[i], box_h, periodic_y)
                    dist_sq, outer = dx * dx + dy * dy, radius[i] + radius[j] + reach
                    if dist_sq > outer * outer * (1.0 + 1e-12):  # clearly outside: no square root
                        continue
                    if math.sqrt(dist_sq) - radius[i] - radius[j] < reach:
                        if mode == _APPEND:
                            if end == limit:
                                return -1
                            idx[end] = j
                            end += 1
                        elif mode == _FILL:
                            idx[pos] = j
                            pos += 1
                        else:
                            start[i + 1] += 1
    return end if mode == _APPEND else 0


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


_COUNT, _FILL, _APPEND = 0, 1, 2


@numba.njit(cache=True, parallel=True)
def _build_chunked(bounds, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count, items, start,
                   capacity, box_h, periodic_y):
    """:func:`build_neighbours`'s scan and sort in the parallel row chunks of ``bounds``,
    the same list: each chunk appends its rows into its own share of a buffer (twice its
    rows' part of ``capacity``, at most all of it) and sorts them there, then the shares
    are joined in chunk order; if one does not fit, each chunk counts its rows, then
    fills them."""
    n, chunks = x.size, bounds.size - 1
    off = np.empty(chunks + 1, np.int64)
    off[0] = 0
    for c in range(chunks):  # each chunk's share: twice its rows' part (rows differ in length), at most all
        off[c + 1] = off[c] + min(capacity, 2 * capacity * (bounds[c + 1] - bounds[c]) // max(n, 1)) + 64
    buffer = np.empty(off[chunks], np.int64)
    ends = np.full(chunks, -1, np.int64)
    if capacity > 0:
        for c in numba.prange(chunks):
            ends[c] = _scan_pairs(bounds[c], bounds[c + 1], off[c], off[c + 1], x, y, radius, label, box_w,
                                  periodic, reach, ncx, ncy, cell_of, count, items, start, buffer, _APPEND, box_h,
                                  periodic_y)
            if ends[c] >= 0:
                _sort_rows(bounds[c], bounds[c + 1], start, buffer, ends[c])
    fits = True
    final = np.empty(chunks + 1, np.int64)
    final[0] = 0
    for c in range(chunks):
        fits = fits and ends[c] >= 0
        final[c + 1] = final[c] + ends[c] - off[c]
    if fits:
        idx = np.empty(final[chunks], np.int64)
        for c in numba.prange(chunks):
            shift = final[c] - off[c]
            for i in range(bounds[c], bounds[c + 1]):
                start[i] += shift
            for t in range(off[c], ends[c]):
                idx[t + shift] = buffer[t]
        start[n] = final[chunks]
        return start, idx
    for i in range(n + 1):
        start[i] = 0
    for c in numba.prange(chunks):
        _scan_pairs(bounds[c], bounds[c + 1], 0, 0, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of,
                    count, items, start, buffer, _COUNT, box_h, periodic_y)
    for i in range(n):
        start[i + 1] += start[i]
    idx = np.empty(start[n], np.int64)
    for c in numba.prange(chunks):
        _scan_pairs(bounds[c], bounds[c + 1], 0, 0, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of,
                    count, items, start, idx, _FILL, box_h, periodic_y)
        _sort_rows(bounds[c], bounds[c + 1], start, idx, start[bounds[c + 1]])
    return start, idx


@numba.njit(cache=True)
def build_neighbours(x, y, radius, label, box_w, periodic, reach, box_h=1.0, periodic_y=False, capacity=0,
                     bounds=None):
    """Half Verlet list (j > i, sorted) of pairs from different clusters whose surface gap
    is below ``reach``; returns CSR arrays (start[n+1], idx).  ``box_h`` is the period in y
    when ``periodic_y``.  With ``capacity`` (a guess of the number of pairs, e.g. from the
    last list) one pass appends the rows into a buffer that large; if they do not fit, or
    without it, one pass counts the rows and a second fills them.  ``bounds`` (row chunks,
    :func:`claysed.engine.run.force_chunks`): the scan and sort run in parallel chunks when
    there is more than one.  The list is the same in every case."""
    n = x.size
    ncx, ncy, cell_of, count, items = _cell_list(x, y, radius, box_w, periodic, reach, box_h, periodic_y)
    start = np.zeros(n + 1, np.int64)
    if bounds is not None:
        if bounds.size > 2:
            return _build_chunked(bounds, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count,
                                  items, start, capacity, box_h, periodic_y)
    if capacity > 0:
        idx = np.empty(capacity, np.int64)
        end = _scan_pairs(0, n, 0, capacity, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count,
                          items, start, idx, _APPEND, box_h, periodic_y)
        if end >= 0:
            start[n] = end
            idx = idx[:end]
            _sort_rows(0, n, start, idx, end)
            return start, idx
        start[:] = 0
    idx = np.empty(0, np.int64)
    _scan_pairs(0, n, 0, 0, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count, items, start, idx,
                _COUNT, box_h, periodic_y)
    for i in range(n):
        start[i + 1] += start[i]
    idx = np.empty(start[n], np.int64)
    _scan_pairs(0, n, 0, 0, x, y, radius, label, box_w, periodic, reach, ncx, ncy, cell_of, count, items, start, idx,
                _FILL, box_h, periodic_y)
    _sort_rows(0, n, start, idx, start[n])
    return start, idx


@numba.njit(cache=True)
def transpose_neighbours(start, idx):
    """For each particle j, the listed pairs (i, j) with i < j, as CSR arrays
    (tstart[n+1], tpair) of pair indices into ``idx``, in increasing i."""
    n = start.size - 1
    tstart = np.zeros(n + 1, np.int64)
    for t in range(idx.size):
        tstart[idx[t] + 1] += 1
    for j in range(n):
        tstart[j + 1] += tstart[j]
    fill = tstart[:-1].copy()
    tpair = np.empty(idx.size, np.int64)
    for i in range(n):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            tpair[fill[j]] = t
            fill[j] += 1
    return tstart, tpair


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
    tstart, tpair = transpose_neighbours(start, idx)
    m = idx.size
    return Neighbours(start, idx, tstart, tpair, np.empty(m), np.empty(m), np.zeros(m, np.uint8),
                      np.zeros(m, np.uint8), np.full(m, np.inf), b.x.copy(), b.y.copy())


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
