"""Numba kernels of the DEM engine: neighbour lists, pair forces, rigid-cluster motion.

Every function here takes arrays and scalars only and writes into preallocated arrays;
allocation, output cadence, logging and progress live in :mod:`claysed.engine.run`.
The numerical method is described in docs/engine.md:

* overdamped (inertia-free) motion: each rigid cluster moves with velocity F/zeta and
  angular velocity T/xi, zeta and xi the summed Stokes translational and rotational drag
  of its members (free draining: no hydrodynamic interaction between particles);
* a pair of particles from different clusters bonds irreversibly (the clusters merge
  into one rigid body) when its surface gap is below ``capture_gap`` and the net pair
  force is attractive at every sampled gap between the Born wall and the current gap,
  i.e. nothing can stop the pair falling into the primary minimum; the two clusters are
  then moved along the line of centres (by their shares of mobility) to the primary
  minimum's gap, where the Born wall balances the attraction;
* a pair that sits at a stable zero of its net force outside the capture gap (the
  secondary minimum: dF/dgap < 0, |F| < 0.005 |dF/dgap| gap) and relaxes there faster than
  ``secondary_bond_rate`` also bonds rigidly, at its current gap: such a well holds with
  pN against fN loads, and resolving it explicitly would need ~1e-8 s steps;
* a mobile cluster whose lowest point comes within ``capture_gap`` of the floor deposits
  on the sediment bed and stops;
* an adaptive explicit second-order Heun (trapezoidal predictor-corrector) step,
  applied to each cluster's V and omega, bounded by (a) ``stiffness_factor`` over the largest
  pair relaxation rate |dF/dgap| x (mobility_i + mobility_j), (b) a relative approach of
  at most ``displacement_fraction`` of each listed pair's gap (and of the floor gap), and
  (c) ``max_time_step`` and the next frame time;
* side and top walls (and, without bonding, the floor) are hard frictionless
  constraints: a cluster that crossed one is translated back onto it after the move;
* exact rigid rotation of each cluster about its drag centre, so bonded gaps never drift.

Particle x coordinates are kept unwrapped: members of one cluster are contiguous in x
even across the periodic seam; neighbour search wraps them.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.forces.kernels import pair_force

# fault codes returned by ``advance``
OK = 0
FAULT_NONFINITE_FORCE = 1
FAULT_BORN_PENETRATION = 2
FAULT_STEP_COLLAPSE = 3
FAULT_LEFT_DOMAIN = 4
FAULT_STEP_LIMIT = 5

# index of each slot in the ``params`` float array handed to the kernels
P_BOX_W, P_BOX_H, P_KAPPA, P_EPS_DL, P_VT, P_HAMAKER = 0, 1, 2, 3, 4, 5
P_BORN_GAP, P_BORN_K, P_CUTOFF, P_SKIN, P_CAPTURE = 6, 7, 8, 9, 10
P_STIFF, P_DISP, P_DT_MAX, P_DT_MIN, P_MAX_PEN = 11, 12, 13, 14, 15
P_SECONDARY_RATE, P_DT_FIXED = 16, 17
NUM_PARAMS = 18
# index of each slot in the ``flags`` int array
F_PERIODIC, F_TOP_WALL, F_DL_MODEL, F_VDW_MODEL, F_BONDING = 0, 1, 2, 3, 4
NUM_FLAGS = 5

_CAPTURE_SAMPLES = 8  # gaps sampled between the Born wall and the pair's gap on capture
# A pair is at a force zero when its linearised distance to it, |F| / |dF/dgap|, is below
# this fraction of the gap.  On a purely exponential repulsive flank that distance is the
# decay length itself, so a pair merely resting on a flank under load never qualifies.
_ZERO_TOLERANCE = 0.005
CAPTURE_NONE, CAPTURE_PRIMARY, CAPTURE_SECONDARY = 0, 1, 2


@numba.njit(cache=True)
def min_image(dx, box_w, periodic):
    if periodic:  # 1 / box_w is hoisted out of the callers' loops; a division is not
        return dx - box_w * math.floor(dx * (1.0 / box_w) + 0.5)
    return dx


@numba.njit(cache=True)
def build_neighbours(x, y, radius, label, box_w, periodic, reach):
    """Half Verlet list (j > i, sorted) of pairs from different clusters whose surface gap
    is below ``reach``; returns CSR arrays (start[n+1], idx)."""
    n = x.size
    rmax = 0.0
    ymin, ymax = y[0], y[0]
    for i in range(n):
        rmax = max(rmax, radius[i])
        ymin = min(ymin, y[i])
        ymax = max(ymax, y[i])
    cell = 2.0 * rmax + reach
    ncx = max(1, int(box_w // cell)) if periodic else max(1, int((box_w + 2 * cell) // cell))
    ncy = max(1, int((ymax - ymin) // cell) + 1)
    cw = box_w / ncx if periodic else cell
    ncell = ncx * ncy
    cell_of = np.empty(n, np.int64)
    count = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        xw = x[i] - box_w * math.floor(x[i] / box_w) if periodic else x[i] + cell
        cx = min(max(int(xw / cw), 0), ncx - 1)
        cy = min(max(int((y[i] - ymin) / cell), 0), ncy - 1)
        c = cy * ncx + cx
        cell_of[i] = c
        count[c + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        c = cell_of[i]
        items[fill[c]] = i
        fill[c] += 1
    # neighbour cell columns: three distinct ones at most
    offsets = np.array([-1, 0, 1]) if ncx >= 3 or not periodic else (np.array([0]) if ncx == 1 else np.array([0, 1]))
    start = np.zeros(n + 1, np.int64)
    for sweep in range(2):  # 0: count, 1: fill
        if sweep == 1:
            for i in range(n):
                start[i + 1] += start[i]
            idx = np.empty(start[n], np.int64)
            pos = start[:-1].copy()
        for i in range(n):
            c = cell_of[i]
            cx, cy = c % ncx, c // ncx
            for oy in range(-1, 2):
                ky = cy + oy
                if ky < 0 or ky >= ncy:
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
                        dy = y[j] - y[i]
                        gap = math.sqrt(dx * dx + dy * dy) - radius[i] - radius[j]
                        if gap < reach:
                            if sweep == 0:
                                start[i + 1] += 1
                            else:
                                idx[pos[i]] = j
                                pos[i] += 1
    for i in range(n):  # sort each row so force sums never depend on the build time
        lo, hi = start[i], start[i + 1]
        for a in range(lo + 1, hi):
            v = idx[a]
            b = a - 1
            while b >= lo and idx[b] > v:
                idx[b + 1] = idx[b]
                b -= 1
            idx[b + 1] = v
    return start, idx


@numba.njit(cache=True)
def cluster_geometry(x, y, zeta, rot_drag, label, mobile, czeta, cx, cy, cxi, mobility, singletons):
    """Per cluster (indexed by its label): drag sum, drag centre, rotational drag; per
    particle: the mobility bound 1/zeta_c + rho^2/xi_c of its contact points (0 if the
    cluster is deposited).  ``singletons``: every cluster is one particle (no bonds yet),
    whose drag centre is its own centre."""
    n = x.size
    if singletons:
        for i in range(n):
            czeta[i] = zeta[i]
            cx[i] = x[i]
            cy[i] = y[i]
            cxi[i] = rot_drag[i]
            mobility[i] = 1.0 / zeta[i] if mobile[i] else 0.0
        return
    for i in range(n):
        czeta[i] = 0.0
        cx[i] = 0.0
        cy[i] = 0.0
        cxi[i] = 0.0
    for i in range(n):
        c = label[i]
        czeta[c] += zeta[i]
        cx[c] += zeta[i] * x[i]
        cy[c] += zeta[i] * y[i]
    for i in range(n):
        if label[i] == i:
            cx[i] /= czeta[i]
            cy[i] /= czeta[i]
    for i in range(n):
        c = label[i]
        rx, ry = x[i] - cx[c], y[i] - cy[c]
        cxi[c] += zeta[i] * (rx * rx + ry * ry) + rot_drag[i]
    for i in range(n):
        c = label[i]
        if mobile[c]:
            # pair forces act along lines of centres through member i's centre, so the
            # lever arm of any of them about the drag centre is at most |rho_i|
            rx, ry = x[i] - cx[c], y[i] - cy[c]
            mobility[i] = 1.0 / czeta[c] + (rx * rx + ry * ry) / cxi[c]
        else:
            mobility[i] = 0.0


@numba.njit(cache=True)
def _no_barrier_inside(gap, r1, r2, psi1, psi2, params, flags):
    """True if the net pair force is attractive at every sampled gap in [born_gap, gap]."""
    born_gap = params[P_BORN_GAP]
    for s in range(_CAPTURE_SAMPLES + 1):
        h = born_gap + (gap - born_gap) * s / _CAPTURE_SAMPLES
        f = pair_force(h, r1, r2, psi1, psi2, params[P_KAPPA], params[P_EPS_DL], params[P_VT],
                       params[P_HAMAKER], born_gap, params[P_BORN_K], flags[F_DL_MODEL], flags[F_VDW_MODEL])
        if not f < 0.0:
            return False
    return True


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
def _pair_rows(lo, hi, x, y, radius, psi, label, mobility, start, idx, params, flags,
               fx, fy, capture, pfx, pfy):
    """Rows lo..hi-1 of the half list: add the force on i of each listed pair (i, j) to
    fx[i], fy[i] and store the force on j in pfx[t], pfy[t] (gathered by
    :func:`_gather_rows`).  Returns (largest relaxation rate, captures, smallest gap, its
    pair index or -1)."""
    box_w = params[P_BOX_W]
    periodic = flags[F_PERIODIC] == 1
    cutoff = params[P_CUTOFF]
    capture_gap = params[P_CAPTURE]
    bonding = flags[F_BONDING] == 1
    need_slope = bonding or params[P_DT_FIXED] == 0.0
    # locals, not params[] reads: the stores into fx, fy would otherwise force a reload per pair
    kappa, eps_dl, vt, hamaker = params[P_KAPPA], params[P_EPS_DL], params[P_VT], params[P_HAMAKER]
    born_gap, born_k, secondary_rate = params[P_BORN_GAP], params[P_BORN_K], params[P_SECONDARY_RATE]
    dl_model, vdw_model = flags[F_DL_MODEL], flags[F_VDW_MODEL]
    max_rate = 0.0
    num_capture = 0
    min_gap = np.inf
    min_t = -1
    for i in range(lo, hi):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            capture[t] = 0
            pfx[t] = 0.0
            pfy[t] = 0.0
            if label[i] == label[j] or mobility[i] + mobility[j] == 0.0:
                continue
            dx = min_image(x[j] - x[i], box_w, periodic)
            dy = y[j] - y[i]
            dist_sq = dx * dx + dy * dy
            outer = radius[i] + radius[j] + cutoff
            if dist_sq > outer * outer * (1.0 + 1e-12):  # clearly outside: skip the square root
                continue
            dist = math.sqrt(dist_sq)
            gap = dist - radius[i] - radius[j]
            if gap >= cutoff:
                continue
            if gap < min_gap:
                min_gap, min_t = gap, t
            f = pair_force(gap, radius[i], radius[j], psi[i], psi[j], kappa, eps_dl, vt, hamaker, born_gap, born_k,
                           dl_model, vdw_model)
            # f > 0 repels: pushes j away from i along the line of centres
            f_over_dist = f / dist
            fx_ij, fy_ij = f_over_dist * dx, f_over_dist * dy
            fx[i] -= fx_ij
            fy[i] -= fy_ij
            pfx[t] = fx_ij
            pfy[t] = fy_ij
            if not need_slope:  # fixed-step mode without bonding: no step control to feed
                continue
            # stiffness |dF/dgap| by a central difference of the same law
            h = 1e-3 * max(gap, 1e-10)
            fp = pair_force(gap + h, radius[i], radius[j], psi[i], psi[j], kappa, eps_dl, vt, hamaker, born_gap,
                            born_k, dl_model, vdw_model)
            fm = pair_force(gap - h, radius[i], radius[j], psi[i], psi[j], kappa, eps_dl, vt, hamaker, born_gap,
                            born_k, dl_model, vdw_model)
            slope = (fp - fm) / (2.0 * h)
            rate = abs(slope) * (mobility[i] + mobility[j])
            if (bonding and gap >= capture_gap and slope < 0.0 and rate > secondary_rate
                    and abs(f) < -_ZERO_TOLERANCE * slope * gap):
                capture[t] = CAPTURE_SECONDARY
                num_capture += 1
                continue
            if rate > max_rate:
                max_rate = rate
            if (bonding and gap < capture_gap
                    and _no_barrier_inside(gap, radius[i], radius[j], psi[i], psi[j], params, flags)):
                capture[t] = CAPTURE_PRIMARY
                num_capture += 1
    return max_rate, num_capture, min_gap, min_t


@numba.njit(cache=True)
def _gather_rows(lo, hi, tstart, tpair, pfx, pfy, fx, fy):
    """Add to fx[j], fy[j] (j in lo..hi-1) the forces stored by :func:`_pair_rows` for
    the pairs (i, j), i < j, in increasing i."""
    for j in range(lo, hi):
        for s in range(tstart[j], tstart[j + 1]):
            t = tpair[s]
            fx[j] += pfx[t]
            fy[j] += pfy[t]


@numba.njit(cache=True, parallel=True)
def _pair_forces_chunked(bounds, x, y, radius, psi, label, mobility, start, idx, tstart, tpair, params, flags,
                         fx, fy, capture, pfx, pfy, gather):
    """:func:`_pair_rows` then :func:`_gather_rows` over the row ranges ``bounds[c]..bounds[c+1]``
    in parallel; per-chunk results reduced in chunk order."""
    nchunks = bounds.size - 1
    rates = np.zeros(nchunks)
    counts = np.zeros(nchunks, np.int64)
    gaps = np.empty(nchunks)
    where = np.empty(nchunks, np.int64)
    for c in numba.prange(nchunks):
        rates[c], counts[c], gaps[c], where[c] = _pair_rows(bounds[c], bounds[c + 1], x, y, radius, psi, label,
                                                            mobility, start, idx, params, flags, fx, fy,
                                                            capture, pfx, pfy)
    if gather:
        for c in numba.prange(nchunks):
            _gather_rows(bounds[c], bounds[c + 1], tstart, tpair, pfx, pfy, fx, fy)
    max_rate, num_capture, min_gap, min_t = 0.0, 0, np.inf, -1
    for c in range(nchunks):
        max_rate = max(max_rate, rates[c])
        num_capture += counts[c]
        if gaps[c] < min_gap:
            min_gap, min_t = gaps[c], where[c]
    return max_rate, num_capture, min_gap, min_t


@numba.njit(cache=True)
def pair_forces(x, y, radius, psi, label, mobility, start, idx, tstart, tpair, params, flags,
                fx, fy, capture, pfx, pfy, bounds, gather):
    """Accumulate pair forces into fx, fy (which must hold the external forces already).

    Flags pairs that bond now in ``capture`` (CAPTURE_PRIMARY or CAPTURE_SECONDARY).
    ``pfx``, ``pfy`` (one per pair) hold each pair's force on j; with ``gather`` False they
    are left for the caller to add (:func:`euler_singletons` does, in its own pass, which
    saves a parallel region per step).  ``bounds`` (int64[chunks+1], from 0 to n) splits the rows into chunks that run
    in parallel when there is more than one.  Each particle's force is summed by one
    thread in a fixed order (its own row, then its column in increasing i), so the result
    is bit-identical for any chunking and thread count.  Returns (largest relaxation rate,
    number of captures, smallest gap, i, j of that gap)."""
    n = x.size
    if bounds.size > 2:
        max_rate, num_capture, min_gap, min_t = _pair_forces_chunked(
            bounds, x, y, radius, psi, label, mobility, start, idx, tstart, tpair, params, flags,
            fx, fy, capture, pfx, pfy, gather)
    else:
        max_rate, num_capture, min_gap, min_t = _pair_rows(0, n, x, y, radius, psi, label, mobility, start, idx,
                                                           params, flags, fx, fy, capture, pfx, pfy)
        if gather:
            _gather_rows(0, n, tstart, tpair, pfx, pfy, fx, fy)
    min_i, min_j = -1, -1
    if min_t >= 0:
        min_i = np.searchsorted(start, min_t, side="right") - 1
        min_j = idx[min_t]
    return max_rate, num_capture, min_gap, min_i, min_j


def chunk_bounds(n: int, chunks: int) -> np.ndarray:
    """Row ranges of ``chunks`` nearly equal parts of 0..n (int64[chunks+1])."""
    return np.linspace(0, n, max(1, min(chunks, n)) + 1).round().astype(np.int64)


@numba.njit(cache=True)
def external_forces(weight, fx, fy):
    """Set fx, fy to gravity minus buoyancy (walls are constraints: :func:`enforce_walls`)."""
    for i in range(weight.size):
        fx[i] = 0.0
        fy[i] = -weight[i]


@numba.njit(cache=True)
def enforce_walls(x, y, radius, label, mobile, params, flags, push, singletons):
    """Hard, frictionless walls: translate every mobile cluster that crossed a side wall
    (``side_boundary: wall``), the top wall (``top_boundary: wall``) or, without bonding,
    the floor, back until its outermost member touches the wall.  A wall held as a
    constraint adds no stiffness to the step control, unlike a penalty spring."""
    n = x.size
    side = flags[F_PERIODIC] == 0
    top = flags[F_TOP_WALL] == 1
    floor = flags[F_BONDING] == 0
    if not (side or top or floor):
        return
    box_w, box_h = params[P_BOX_W], params[P_BOX_H]
    if singletons:
        for i in range(n):
            if mobile[i]:
                if side:
                    x[i] += max(radius[i] - x[i], 0.0) - max(x[i] + radius[i] - box_w, 0.0)
                if floor or top:
                    low = max(radius[i] - y[i], 0.0) if floor else 0.0
                    high = max(y[i] + radius[i] - box_h, 0.0) if top else 0.0
                    y[i] += low - high
        return
    for i in range(4 * n):
        push[i] = 0.0
    for i in range(n):  # push[4c..4c+3]: largest overlap with left, right, floor, top wall
        c = label[i]
        if side:
            push[4 * c] = max(push[4 * c], radius[i] - x[i])
            push[4 * c + 1] = max(push[4 * c + 1], x[i] + radius[i] - box_w)
        if floor:
            push[4 * c + 2] = max(push[4 * c + 2], radius[i] - y[i])
        if top:
            push[4 * c + 3] = max(push[4 * c + 3], y[i] + radius[i] - box_h)
    for i in range(n):
        c = label[i]
        if mobile[c]:
            x[i] += push[4 * c] - push[4 * c + 1]
            y[i] += push[4 * c + 2] - push[4 * c + 3]


@numba.njit(cache=True)
def cluster_velocities(x, y, label, mobile, cx, cy, czeta, cxi, fx, fy, cfx, cfy, ctq, vx, vy, singletons):
    """Rigid-body velocities: V_c = F_c / zeta_c, omega_c = T_c / xi_c, and each
    particle's velocity V_c + omega_c x rho_i (zero for deposited clusters)."""
    n = x.size
    if singletons:  # no lever arms: no torque
        for i in range(n):
            cfx[i] = fx[i]
            cfy[i] = fy[i]
            ctq[i] = 0.0
            vx[i] = fx[i] / czeta[i] if mobile[i] else 0.0
            vy[i] = fy[i] / czeta[i] if mobile[i] else 0.0
        return
    for i in range(n):
        cfx[i] = 0.0
        cfy[i] = 0.0
        ctq[i] = 0.0
    for i in range(n):
        c = label[i]
        cfx[c] += fx[i]
        cfy[c] += fy[i]
        ctq[c] += (x[i] - cx[c]) * fy[i] - (y[i] - cy[c]) * fx[i]
    for i in range(n):
        c = label[i]
        if mobile[c]:
            w = ctq[c] / cxi[c]
            vx[i] = cfx[c] / czeta[c] - w * (y[i] - cy[c])
            vy[i] = cfy[c] / czeta[c] + w * (x[i] - cx[c])
        else:
            vx[i] = 0.0
            vy[i] = 0.0


@numba.njit(cache=True)
def displacement_limit(x, y, radius, label, mobile, start, idx, vx, vy, params, flags):
    """Largest dt for which no listed pair closes by more than ``displacement_fraction``
    of its gap (normal approach, plus the second-order closing of a tangential slide
    s, s^2 / 2(r_i + r_j)), and no mobile particle falls by more than that fraction of
    its gap to the floor."""
    n = y.size
    frac = params[P_DISP]
    box_w = params[P_BOX_W]
    periodic = flags[F_PERIODIC] == 1
    dt = np.inf
    for i in range(n):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            if label[i] == label[j]:
                continue
            dx = min_image(x[j] - x[i], box_w, periodic)
            dy = y[j] - y[i]
            dist = math.sqrt(dx * dx + dy * dy)
            g = max(dist - radius[i] - radius[j], 0.0)
            ux, uy = dx / dist, dy / dist
            dvx, dvy = vx[j] - vx[i], vy[j] - vy[i]
            closing = -(dvx * ux + dvy * uy)
            if closing > 0.0:
                dt = min(dt, frac * g / closing)
            tx, ty = dvx + closing * ux, dvy + closing * uy
            slide = math.sqrt(tx * tx + ty * ty)
            if slide > 0.0:
                dt = min(dt, math.sqrt(2.0 * frac * g * (radius[i] + radius[j])) / slide)
        if mobile[label[i]] and vy[i] < 0.0:
            dt = min(dt, frac * max(y[i] - radius[i], 0.0) / (-vy[i]))
    return dt


@numba.njit(cache=True)
def move_clusters(x, y, label, mobile, cx, cy, cfx, cfy, ctq, czeta, cxi, dt, singletons):
    """Rotate each mobile cluster about its drag centre by omega dt, translate it by V dt."""
    n = x.size
    if singletons:  # a particle turning about its own centre stays put
        for i in range(n):
            if mobile[i]:
                x[i] = cx[i] + cfx[i] / czeta[i] * dt
                y[i] = cy[i] + cfy[i] / czeta[i] * dt
        return
    for i in range(n):
        c = label[i]
        if not mobile[c]:
            continue
        theta = ctq[c] / cxi[c] * dt
        ct, st = math.cos(theta), math.sin(theta)
        rx, ry = x[i] - cx[c], y[i] - cy[c]
        x[i] = cx[c] + cfx[c] / czeta[c] * dt + ct * rx - st * ry
        y[i] = cy[c] + cfy[c] / czeta[c] * dt + st * rx + ct * ry


@numba.njit(cache=True)
def primary_minimum_gap(gap, r1, r2, psi1, psi2, params, flags):
    """Gap (m) of the primary minimum inside ``gap``: the first zero of the net force
    (attractive outside, Born-repulsive inside) found stepping inward from ``born_gap``
    by 0.1 Angstrom, refined by bisection to 1e-15 m.  Returns -1 if the Born wall cannot
    hold the pair within ``max_born_penetration`` (van der Waals beats the linear wall)."""
    born_gap = params[P_BORN_GAP]
    lowest = born_gap - params[P_MAX_PEN]
    hi = min(gap, born_gap)
    lo = hi
    while True:
        lo = hi - 1e-11
        if lo < lowest:
            return -1.0
        f = pair_force(lo, r1, r2, psi1, psi2, params[P_KAPPA], params[P_EPS_DL], params[P_VT],
                       params[P_HAMAKER], born_gap, params[P_BORN_K], flags[F_DL_MODEL], flags[F_VDW_MODEL])
        if f >= 0.0:
            break
        hi = lo
    while hi - lo > 1e-15:
        mid = 0.5 * (lo + hi)
        f = pair_force(mid, r1, r2, psi1, psi2, params[P_KAPPA], params[P_EPS_DL], params[P_VT],
                       params[P_HAMAKER], born_gap, params[P_BORN_K], flags[F_DL_MODEL], flags[F_VDW_MODEL])
        if f >= 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def close_to_gap(x, y, radius, label, mobile, zeta, i, j, target, box_w, periodic):
    """Translate the clusters of i and j along their line of centres, each by its share
    of translational mobility (1/zeta_c), until the pair's gap is ``target``: the
    nanosecond fall from the capture gap into the primary minimum, done in one move."""
    dx = min_image(x[j] - x[i], box_w, periodic)
    dy = y[j] - y[i]
    dist = math.sqrt(dx * dx + dy * dy)
    delta = dist - radius[i] - radius[j] - target
    ci, cj = label[i], label[j]
    zi, zj = 0.0, 0.0
    for k in range(x.size):
        if label[k] == ci:
            zi += zeta[k]
        elif label[k] == cj:
            zj += zeta[k]
    mi = 1.0 / zi if mobile[ci] else 0.0
    mj = 1.0 / zj if mobile[cj] else 0.0
    if mi + mj == 0.0:
        return
    ux, uy = dx / dist, dy / dist
    si, sj = delta * mi / (mi + mj), delta * mj / (mi + mj)
    for k in range(x.size):
        if label[k] == ci:
            x[k] += si * ux
            y[k] += si * uy
        elif label[k] == cj:
            x[k] -= sj * ux
            y[k] -= sj * uy


@numba.njit(cache=True)
def merge_clusters(x, label, mobile, a_particle, b_particle, box_w, periodic):
    """Bond particle a's cluster and particle b's cluster into one rigid cluster labelled
    by the smaller root.  Across the periodic seam, the absorbed cluster is shifted by a
    whole box width so that the bonded pair is contiguous in unwrapped x."""
    la, lb = label[a_particle], label[b_particle]
    if la == lb:
        return
    keep, gone = (la, lb) if la < lb else (lb, la)
    # the member of the absorbed cluster, and its partner in the kept one
    p_keep, p_gone = (a_particle, b_particle) if keep == la else (b_particle, a_particle)
    shift = 0.0
    if periodic:
        dx = x[p_gone] - x[p_keep]
        shift = min_image(dx, box_w, True) - dx
    mobile[keep] = mobile[keep] and mobile[gone]
    for i in range(x.size):
        if label[i] == gone:
            label[i] = keep
            x[i] += shift


@numba.njit(cache=True)
def _euler_rows(lo, hi, x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy, x_ref, y_ref, params, flags,
                dt):
    """Particles lo..hi-1 when every cluster is a single particle, in one pass: add the
    pair forces left by :func:`pair_forces` with ``gather`` False (as :func:`_gather_rows`),
    check the force is finite, move by F/zeta dt (explicit Euler) and enforce the walls, as
    :func:`cluster_velocities`, :func:`move_clusters` and :func:`enforce_walls` do for
    singletons.  Returns (largest squared displacement since (x_ref, y_ref),
    first particle with a non-finite force or -1)."""
    side = flags[F_PERIODIC] == 0
    top = flags[F_TOP_WALL] == 1
    floor = flags[F_BONDING] == 0
    box_w, box_h = params[P_BOX_W], params[P_BOX_H]
    moved_sq = 0.0
    bad = -1
    for i in range(lo, hi):
        for s in range(tstart[i], tstart[i + 1]):
            t = tpair[s]
            fx[i] += pfx[t]
            fy[i] += pfy[t]
        if not (math.isfinite(fx[i]) and math.isfinite(fy[i])):
            if bad < 0:
                bad = i
            continue
        if mobile[i]:
            x[i] = x[i] + fx[i] / zeta[i] * dt
            y[i] = y[i] + fy[i] / zeta[i] * dt
            # the walls of enforce_walls' single-particle path, written out: a shared njit
            # helper here (even inline="always") made this pass 1.8x slower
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
def _euler_chunked(bounds, x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy, x_ref, y_ref, params, flags,
                   dt):
    nchunks = bounds.size - 1
    moved = np.zeros(nchunks)
    bad = np.empty(nchunks, np.int64)
    for c in numba.prange(nchunks):
        moved[c], bad[c] = _euler_rows(bounds[c], bounds[c + 1], x, y, radius, zeta, mobile, fx, fy,
                                       tstart, tpair, pfx, pfy, x_ref, y_ref, params, flags, dt)
    first = -1
    for c in range(nchunks):
        if first < 0 and bad[c] >= 0:
            first = bad[c]
    return moved.max(), first


@numba.njit(cache=True)
def euler_singletons(x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy, x_ref, y_ref, params, flags, dt,
                     bounds):
    """:func:`_euler_rows` over all particles, in parallel chunks when ``bounds`` has more
    than one (bit-identical either way)."""
    if bounds.size > 2:
        return _euler_chunked(bounds, x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy, x_ref, y_ref,
                              params, flags, dt)
    return _euler_rows(0, x.size, x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy, x_ref, y_ref, params,
                       flags, dt)


@numba.njit(cache=True)
def max_displacement_sq(x, y, x_ref, y_ref):
    m = 0.0
    for i in range(x.size):
        dx, dy = x[i] - x_ref[i], y[i] - y_ref[i]
        m = max(m, dx * dx + dy * dy)
    return m


@numba.njit(cache=True)
def advance(x, y, radius, psi, zeta, rot_drag, weight, label, mobile, bond_time, params, flags,
            t, t_end, max_steps, counters, fault, bounds):
    """Integrate from time ``t`` to ``t_end`` (or until a fault or ``max_steps`` steps).

    ``counters`` (int64[7]) accumulates steps, neighbour rebuilds, primary bonds, floor
    depositions, secondary-minimum bonds, and the steps limited by stiffness and by
    displacement; ``fault`` (float64[5]) receives (time, i, j, value, dt-limit) on a fault.
    ``bond_time`` (float64[n], NaN until then) receives the time at which each particle
    first becomes part of a multi-particle cluster.  ``bounds`` splits the pair-force rows
    into parallel chunks (:func:`chunk_bounds`; one chunk: serial); the result does not
    depend on it.  Returns (status, time reached)."""
    n = x.size
    box_w = params[P_BOX_W]
    periodic = flags[F_PERIODIC] == 1
    reach = params[P_CUTOFF] + params[P_SKIN]
    half_skin_sq = (0.5 * params[P_SKIN]) ** 2
    capture_gap = params[P_CAPTURE]
    czeta = np.empty(n)
    cx = np.empty(n)
    cy = np.empty(n)
    cxi = np.empty(n)
    mobility = np.empty(n)
    fx = np.empty(n)
    fy = np.empty(n)
    cfx = np.empty(n)
    cfy = np.empty(n)
    ctq = np.empty(n)
    vx = np.empty(n)
    vy = np.empty(n)
    push = np.empty(4 * n)
    xp = np.empty(n)  # Heun predictor state
    yp = np.empty(n)
    cxp = np.empty(n)
    cyp = np.empty(n)
    cxip = np.empty(n)
    cfxp = np.empty(n)
    cfyp = np.empty(n)
    ctqp = np.empty(n)
    x_ref = x.copy()
    y_ref = y.copy()
    singletons = True  # no cluster has two members: the cheap paths of the cluster kernels
    for i in range(n):
        if label[i] != i:
            singletons = False
    start, idx = build_neighbours(x, y, radius, label, box_w, periodic, reach)
    tstart, tpair = transpose_neighbours(start, idx)
    counters[1] += 1
    capture = np.zeros(idx.size, np.uint8)
    capture_p = np.zeros(idx.size, np.uint8)
    pfx = np.empty(idx.size)
    pfy = np.empty(idx.size)
    steps = 0
    stale = False  # set after bonds: bonded pairs leave the list, shifted clusters need new images
    fixed = params[P_DT_FIXED] > 0.0
    mobility_ok = False  # singletons in fixed-step mode: mobility changes only on deposition
    moved_sq = -1.0  # largest displacement^2 since the list was built, if the last step knows it
    while True:  # bonds and depositions are resolved before returning at t_end
        if steps >= max_steps:
            return FAULT_STEP_LIMIT, t
        if moved_sq < 0.0:
            moved_sq = max_displacement_sq(x, y, x_ref, y_ref)
        if stale or moved_sq > half_skin_sq:
            stale = False
            start, idx = build_neighbours(x, y, radius, label, box_w, periodic, reach)
            tstart, tpair = transpose_neighbours(start, idx)
            x_ref[:] = x
            y_ref[:] = y
            capture = np.zeros(idx.size, np.uint8)
            capture_p = np.zeros(idx.size, np.uint8)
            pfx = np.empty(idx.size)
            pfy = np.empty(idx.size)
            counters[1] += 1
        moved_sq = -1.0
        fused = fixed and singletons  # explicit Euler of single particles: one fused pass
        if not (fused and mobility_ok):
            cluster_geometry(x, y, zeta, rot_drag, label, mobile, czeta, cx, cy, cxi, mobility, singletons)
            mobility_ok = fused
        # deposition on the sediment bed
        deposited = False
        for i in range(n):
            if flags[F_BONDING] == 1 and mobile[label[i]] and y[i] - radius[i] < capture_gap:
                mobile[label[i]] = False
                counters[3] += 1
                deposited = True
        if deposited:
            mobility_ok = False
            continue
        external_forces(weight, fx, fy)
        rate, num_capture, min_gap, gi, gj = pair_forces(x, y, radius, psi, label, mobility, start, idx,
                                                         tstart, tpair, params, flags, fx, fy, capture,
                                                         pfx, pfy, bounds, not fused)
        if num_capture > 0:
            for i in range(n):
                for k in range(start[i], start[i + 1]):
                    j = idx[k]
                    if capture[k] == CAPTURE_NONE or label[i] == label[j]:
                        continue
                    if capture[k] == CAPTURE_PRIMARY:
                        target = primary_minimum_gap(capture_gap, radius[i], radius[j], psi[i], psi[j], params, flags)
                        if target < 0.0:
                            fault[0], fault[1], fault[2], fault[3] = t, i, j, params[P_BORN_GAP] - params[P_MAX_PEN]
                            return FAULT_BORN_PENETRATION, t
                        close_to_gap(x, y, radius, label, mobile, zeta, i, j, target, box_w, periodic)
                        counters[2] += 1
                    else:
                        counters[4] += 1
                    for k2 in range(n):
                        if (label[k2] == label[i] or label[k2] == label[j]) and math.isnan(bond_time[k2]):
                            bond_time[k2] = t
                    merge_clusters(x, label, mobile, i, j, box_w, periodic)
            singletons = False
            stale = True
            continue
        if t >= t_end:
            return OK, t
        if min_gap < params[P_BORN_GAP] - params[P_MAX_PEN]:
            fault[0], fault[1], fault[2], fault[3] = t, gi, gj, min_gap
            return FAULT_BORN_PENETRATION, t
        if fused:
            dt = min(params[P_DT_FIXED], t_end - t)
            moved_sq, bad = euler_singletons(x, y, radius, zeta, mobile, fx, fy, tstart, tpair, pfx, pfy,
                                             x_ref, y_ref, params, flags, dt, bounds)
            if bad >= 0:
                fault[0], fault[1], fault[2], fault[3] = t, bad, -1, fx[bad] if not math.isfinite(fx[bad]) else fy[bad]
                return FAULT_NONFINITE_FORCE, t
            t = t + dt if t + dt < t_end else t_end
            steps += 1
            counters[0] += 1
            continue
        for i in range(n):
            if not (math.isfinite(fx[i]) and math.isfinite(fy[i])):
                fault[0], fault[1], fault[2], fault[3] = t, i, -1, fx[i] if not math.isfinite(fx[i]) else fy[i]
                return FAULT_NONFINITE_FORCE, t
        cluster_velocities(x, y, label, mobile, cx, cy, czeta, cxi, fx, fy, cfx, cfy, ctq, vx, vy, singletons)
        if fixed:  # fixed-step mode: explicit Euler, no adaptivity
            dt = min(params[P_DT_FIXED], t_end - t)
            move_clusters(x, y, label, mobile, cx, cy, cfx, cfy, ctq, czeta, cxi, dt, singletons)
            enforce_walls(x, y, radius, label, mobile, params, flags, push, singletons)
            t = t + dt if t + dt < t_end else t_end
            steps += 1
            counters[0] += 1
            continue
        dt = min(params[P_DT_MAX], t_end - t)
        dt_stiff = params[P_STIFF] / rate if rate > 0.0 else np.inf
        dt_disp = displacement_limit(x, y, radius, label, mobile, start, idx, vx, vy, params, flags)
        if dt_stiff < dt and dt_stiff <= dt_disp:
            counters[5] += 1
            dt = dt_stiff
        elif dt_disp < dt:
            counters[6] += 1
            dt = dt_disp
        if dt < params[P_DT_MIN] and t + dt < t_end:
            fault[0], fault[1], fault[2], fault[3], fault[4] = t, gi, gj, min_gap, dt
            return FAULT_STEP_COLLAPSE, t
        # Heun (explicit trapezoidal) corrector: forces again at the Euler-predicted
        # positions, then one rigid move from the start with the averaged V and omega.
        xp[:] = x
        yp[:] = y
        move_clusters(xp, yp, label, mobile, cx, cy, cfx, cfy, ctq, czeta, cxi, dt, singletons)
        enforce_walls(xp, yp, radius, label, mobile, params, flags, push, singletons)
        cluster_geometry(xp, yp, zeta, rot_drag, label, mobile, czeta, cxp, cyp, cxip, mobility, singletons)
        external_forces(weight, fx, fy)
        pair_forces(xp, yp, radius, psi, label, mobility, start, idx, tstart, tpair, params, flags, fx, fy,
                    capture_p, pfx, pfy, bounds, True)
        cluster_velocities(xp, yp, label, mobile, cxp, cyp, czeta, cxip, fx, fy, cfxp, cfyp, ctqp, vx, vy,
                           singletons)
        for c in range(n):
            if label[c] == c:
                cfx[c] = 0.5 * (cfx[c] + cfxp[c])
                cfy[c] = 0.5 * (cfy[c] + cfyp[c])
                ctq[c] = 0.5 * (ctq[c] / cxi[c] + ctqp[c] / cxip[c]) * cxi[c]
        move_clusters(x, y, label, mobile, cx, cy, cfx, cfy, ctq, czeta, cxi, dt, singletons)
        enforce_walls(x, y, radius, label, mobile, params, flags, push, singletons)
        t = t + dt if t + dt < t_end else t_end
        steps += 1
        counters[0] += 1
        for i in range(n):
            if y[i] > 100.0 * params[P_BOX_H] or not math.isfinite(x[i] + y[i]):
                fault[0], fault[1], fault[2], fault[3] = t, i, -1, y[i]
                return FAULT_LEFT_DOMAIN, t
