"""Fixed-step explicit Euler (``numerics.fixed_time_step``): the diagnostic mode that is
comparable with other codes (docs/engine.md).  No adaptivity: dt is fixed.

While every cluster is a single particle, one fused pass per step gathers the column
forces, checks them, moves and applies the walls (:func:`euler_singletons`), in parallel
row chunks when asked; otherwise the rigid-cluster kernels move the clusters."""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.clusters import move_clusters
from claysed.engine.faults import OK, nonfinite_force
from claysed.engine.walls import enforce_walls


@numba.njit(cache=True)
def _euler_rows(lo, hi, b, p, r, nl, dt):
    """Particles lo..hi-1, all single: add their column forces (left by the pair loop
    with ``gather`` False), check them, move by F/zeta dt and apply the walls.  Returns
    (largest squared displacement since the list was built, first particle with a
    non-finite force or -1)."""
    x, y, radius, zeta, mobile, fx, fy = b.x, b.y, b.radius, b.zeta, b.mobile, r.fx, r.fy
    tstart, tpair, pfx, pfy, x_ref, y_ref = nl.tstart, nl.tpair, nl.pfx, nl.pfy, nl.x_ref, nl.y_ref
    side, top, floor, box_w, box_h = not p.periodic, p.top_wall, not p.bonding, p.box_w, p.box_h
    moved_sq, bad = 0.0, -1
    for i in range(lo, hi):
        for s in range(tstart[i], tstart[i + 1]):
            fx[i] += pfx[tpair[s]]
            fy[i] += pfy[tpair[s]]
        if not (math.isfinite(fx[i]) and math.isfinite(fy[i])):
            bad = i if bad < 0 else bad
            continue
        if mobile[i]:
            x[i] = x[i] + fx[i] / zeta[i] * dt
            y[i] = y[i] + fy[i] / zeta[i] * dt
            # the walls of walls.enforce_walls written out: a shared njit helper here
            # (even inline="always") made this pass 1.8x slower
            if side:
                x[i] += max(radius[i] - x[i], 0.0) - max(x[i] + radius[i] - box_w, 0.0)
            if floor or top:
                low = max(radius[i] - y[i], 0.0) if floor else 0.0
                high = max(y[i] + radius[i] - box_h, 0.0) if top else 0.0
                y[i] += low - high
        dx, dy = x[i] - x_ref[i], y[i] - y_ref[i]
        moved_sq = max(moved_sq, dx * dx + dy * dy)
    return moved_sq, bad


@numba.njit(cache=True, parallel=True)
def _euler_chunked(bounds, b, p, r, nl, dt):
    nchunks = bounds.size - 1
    moved = np.zeros(nchunks)
    bad = np.empty(nchunks, np.int64)
    for c in numba.prange(nchunks):
        moved[c], bad[c] = _euler_rows(bounds[c], bounds[c + 1], b, p, r, nl, dt)
    first = -1
    for c in range(nchunks):
        if first < 0 and bad[c] >= 0:
            first = bad[c]
    return moved.max(), first


@numba.njit(cache=True)
def euler_singletons(b, p, r, nl, dt, bounds, t, fault):
    """One fused Euler step of single particles over all rows, in parallel chunks when
    ``bounds`` has more than one (bit-identical either way).  Returns (largest squared
    displacement since the list was built, status)."""
    if bounds.size > 2:
        moved_sq, bad = _euler_chunked(bounds, b, p, r, nl, dt)
    else:
        moved_sq, bad = _euler_rows(0, b.x.size, b, p, r, nl, dt)
    if bad >= 0:
        return moved_sq, nonfinite_force(r.fx, r.fy, bad, t, fault)
    return moved_sq, OK


@numba.njit(cache=True)
def euler_clusters(b, p, r, push, dt, singletons):
    """One Euler step of rigid clusters from the velocities in r, then the walls."""
    move_clusters(b, b.x, b.y, r, dt, singletons)
    enforce_walls(b, b.x, b.y, p, push, singletons)
