"""The Brownian integrator: overdamped Euler-Maruyama of rigid clusters at temperature T.

Each mobile cluster c moves, in a step dt, by

    dr = F_c dt / zeta_c + sqrt(2 kT dt / zeta_c) (N1, N2),
    dtheta = T_c dt / xi_c + sqrt(2 kT dt / xi_c) N3,

about its drag centre, with the same free-draining drags zeta_c, xi_c as the deterministic
motion (fluctuation-dissipation; about the drag centre translation and rotation decouple).
The normals are Philox draws keyed by (seed, step, cluster label), so a trajectory is the
same for any thread count and across checkpoint/resume.  Walls and a hard floor reflect.
Pair forces act outside the inner gap; a pair that falls inside it is captured into its
primary minimum or released at the release gap by the splitting probability
(:mod:`claysed.engine.barrier`); a well inside the inner gap holds it by a reversible trap
bond (:mod:`claysed.engine.traps`).  There is no secondary-bond rule: outside the inner gap
forces alone hold a pair in a secondary well.  docs/engine.md, "Brownian mode", derives the method and its limits.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.barrier import capture_probability
from claysed.engine.bonds import _mark_bonded, deposit, primary_minimum_gap
from claysed.engine.clusters import (all_single, close_to_gap, cluster_geometry, cluster_rates, merge_clusters,
                                     singleton_centres)
from claysed.engine.faults import FAULT_BORN_PENETRATION, FAULT_STEP_LIMIT, OK, check_domain, check_finite, record
from claysed.engine.hydro import begin, kirkwood_riseman_noise, lubricate_kicks, lubrication_beta
from claysed.engine.neighbours import largest_closing, max_displacement_sq, min_image, neighbour_list
from claysed.engine.paircache import S_PROBABILITIES, S_WELLS, V_PROBABILITY, V_WELL, slot_of
from claysed.engine.pairs import pair_forces
from claysed.engine.rng import (STREAM_DECISION, STREAM_MOTION, STREAM_ROTATION, normal_pair, normals4, normals4_pair,
                                uniforms4)
from claysed.engine.state import (C_BARRIER_CAPTURES, C_BARRIER_ESCAPES, C_PRIMARY, C_REBUILDS, C_STEPS,
                                  C_TRAP_BONDS, C_TRAP_ESCAPES, C_TRAP_FALLS)
from claysed.engine.traps import FATE_ESCAPE, FATE_FALL, NO_WELL, add_trap, merge_cores, split, well_of
from claysed.engine.walls import enforce_walls, external_forces, singleton_walls


@numba.njit(cache=True, inline="always")
def _motion_normals(seed, step, k, needs, g):
    """The translation normals of clusters 2k..2k+3 flagged in the bits of ``needs`` into
    g[0:8] (cluster 2k + m gets g[2m], g[2m + 1]): the Philox blocks k and k + 1 of the
    motion stream, both computed together when all four clusters need them
    (rng.normals4_pair), else each block, or the half of it that is needed, alone.  Every
    cluster gets the bits of its own normal_pair call either way."""
    if needs == 15:
        g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7] = normals4_pair(seed, step, k, STREAM_MOTION)
        return
    for h in range(2):
        half = (needs >> (2 * h)) & 3
        if half == 3:
            g[4 * h], g[4 * h + 1], g[4 * h + 2], g[4 * h + 3] = normals4(seed, step, k + h, STREAM_MOTION)
        elif half != 0:
            m = 2 * h + (half >> 1)  # the one cluster of the block that needs it
            g[2 * m], g[2 * m + 1] = normal_pair(seed, step, 2 * k + m, STREAM_MOTION)


@numba.njit(cache=True)
def _single_kicks(k_lo, k_hi, mobile, fx, fy, zeta, amplitude, sx, sy, turn, seed, step, dt, g):
    """:func:`_cluster_kicks` while every cluster is one sphere and the step is dt_brownian
    (zeta: the spheres' drags, amplitude: their kicks' rms), with its bits: four spheres
    at a time when all four are mobile, else each as :func:`_motion_normals` draws it."""
    n = mobile.size
    for k in range(k_lo, k_hi, 2):
        c0 = 2 * k
        count = min(4 if k + 1 < k_hi else 2, n - c0)
        if count == 4 and mobile[c0] and mobile[c0 + 1] and mobile[c0 + 2] and mobile[c0 + 3]:
            four = normals4_pair(seed, step, k, STREAM_MOTION)  # (a tuple: through g this loop took 25 % longer)
            for m in range(4):
                c = c0 + m
                sx[c] = fx[c] / zeta[c] * dt + amplitude[c] * four[2 * m]
                sy[c] = fy[c] / zeta[c] * dt + amplitude[c] * four[2 * m + 1]
                turn[c] = 0.0
            continue
        needs = 0
        for m in range(count):
            if mobile[c0 + m]:
                needs |= 1 << m
        _motion_normals(seed, step, k, needs, g)
        for m in range(count):
            if (needs >> m) & 1:
                c = c0 + m
                sx[c] = fx[c] / zeta[c] * dt + amplitude[c] * g[2 * m]
                sy[c] = fy[c] / zeta[c] * dt + amplitude[c] * g[2 * m + 1]
                turn[c] = 0.0


@numba.njit(cache=True)
def _cluster_kicks(k_lo, k_hi, b, p, r, q, dt, step, singletons, amplitude, members):
    """Per mobile cluster root c = 2k, 2k + 1 for the blocks k_lo <= k < k_hi: translation
    (q.cfx, q.cfy, m) and rotation q.ctq (rad) of one Euler-Maruyama step from the net
    force and torque in r.  Clusters 2k and 2k + 1 share the Philox block k of the motion
    stream (rng.normal_pair), drawn two blocks at a time (:func:`_motion_normals`), with
    the same bits as a normal_pair call per cluster.  ``amplitude`` holds each sphere's
    sqrt(2 kT dt / zeta) for dt = dt_brownian (:func:`noise_amplitudes`), used for the
    clusters of one sphere (members[c] == 1, or all of them while ``singletons``) when the
    step is dt_brownian.  A cluster of one sphere draws no rotation: its own turn moves
    nothing (:func:`brownian_move`).  Each block writes only its own two clusters, so any
    split of the blocks gives the same bits."""
    full = dt == p.dt_brownian
    n, label, mobile, hon, hsig, hlab = b.x.size, b.label, b.mobile, r.hon[0], r.hsig, r.hlab
    fx, fy, torque, czeta, cxi = r.cfx, r.cfy, r.ctq, r.czeta, r.cxi  # (out of the records once:
    sx, sy, turn = q.cfx, q.cfy, q.ctq  # ARCHITECTURE.md, "Hot loops")
    if singletons:  # each cluster's net force is its sphere's (advance skips cluster_rates)
        fx, fy = r.fx, r.fy
    g = np.empty(8)
    if singletons and full:
        _single_kicks(k_lo, k_hi, mobile, fx, fy, czeta, amplitude, sx, sy, turn, p.seed, step, dt, g)
        return
    for k in range(k_lo, k_hi, 2):
        c0 = 2 * k
        count = min(4 if k + 1 < k_hi else 2, n - c0)  # clusters c0..c0+count-1: blocks k (and k + 1)
        needs = 0
        for m in range(count):
            if label[c0 + m] == c0 + m and mobile[c0 + m]:
                needs |= 1 << m
        if needs == 0:
            continue
        _motion_normals(p.seed, step, k, needs, g)
        for m in range(count):
            if not (needs >> m) & 1:
                continue
            c, n1, n2 = c0 + m, g[2 * m], g[2 * m + 1]
            if hon and not singletons and hsig[c, 0] >= 2:  # Kirkwood-Riseman: 2 kT dt M
                ex, ey, eth = kirkwood_riseman_noise(hlab[c, 0], hlab[c, 1], hlab[c, 2], hlab[c, 3], p.kT, dt, n1, n2,
                                                     normal_pair(p.seed, step, c, STREAM_ROTATION)[0])
                sx[c] = fx[c] / czeta[c] * dt + ex
                sy[c] = fy[c] / czeta[c] * dt + ey
                turn[c] = torque[c] / cxi[c] * dt + eth
                continue
            alone = singletons or members[c] == 1
            s = amplitude[c] if alone and full else math.sqrt(2.0 * p.kT * dt / czeta[c])
            sx[c] = fx[c] / czeta[c] * dt + s * n1
            sy[c] = fy[c] / czeta[c] * dt + s * n2
            turn[c] = 0.0
            if not alone:
                n3 = normal_pair(p.seed, step, c, STREAM_ROTATION)[0]
                turn[c] = torque[c] / cxi[c] * dt + math.sqrt(2.0 * p.kT * dt / cxi[c]) * n3


@numba.njit(cache=True)
def noise_amplitudes(b, p):
    """sqrt(2 kT dt_brownian / zeta_i) of each sphere: its rms kick per axis in a full
    step (a sphere's cluster drag is its own, r.czeta[i] = zeta[i], so the bits are those
    of the expression in :func:`_cluster_kicks`)."""
    out = np.empty(b.x.size)
    for i in range(b.x.size):
        out[i] = math.sqrt(2.0 * p.kT * p.dt_brownian / b.zeta[i])
    return out


@numba.njit(cache=True)
def count_members(label, members):
    """members[c]: the number of particles labelled c."""
    members[:] = 0
    for i in range(label.size):
        members[label[i]] += 1


@numba.njit(cache=True)
def _turns(lo, hi, label, mobile, members, q):
    """The cosine and sine of the turn q.ctq[c] of every mobile cluster c in lo..hi-1 of
    two or more members (members: count per label) into q.turn_cos, q.turn_sin, once per
    cluster for :func:`_move_rows`, which moves its members (computed per member, they were
    half of that pass at 684 members in 109 clusters: 10.7 against 5.1 us; the same bits)."""
    turn, cs, sn = q.ctq, q.turn_cos, q.turn_sin
    for c in range(lo, hi):
        if label[c] == c and mobile[c] and members[c] > 1:
            cs[c] = math.cos(turn[c])
            sn[c] = math.sin(turn[c])


@numba.njit(cache=True)
def _move_rows(lo, hi, b, r, q, singletons, members):
    """Particles lo..hi-1: move each member of a mobile cluster rigidly by its cluster's
    kick in q (turn about the drag centre in r by the angle whose cosine and sine
    :func:`_turns` left in q, then translate).  (The arrays are read from local names:
    through the records, this loop ran six times slower.)"""
    x, y, label, mobile, cx, cy, sx, sy = b.x, b.y, b.label, b.mobile, r.cx, r.cy, q.cfx, q.cfy
    cs, sn = q.turn_cos, q.turn_sin
    for i in range(lo, hi):
        c = label[i]
        if not mobile[c]:
            continue
        if singletons or members[c] == 1:
            x[i] += sx[c]
            y[i] += sy[c]
            continue
        ct, st = cs[c], sn[c]
        rx, ry = x[i] - cx[c], y[i] - cy[c]
        x[i] = cx[c] + sx[c] + ct * rx - st * ry
        y[i] = cy[c] + sy[c] + st * rx + ct * ry


@numba.njit(cache=True, parallel=True)
def _move_chunked(bounds, b, p, r, q, w, nl, dt, step, singletons, amplitude, members, counters):
    """:func:`brownian_move` in parallel chunks of ``bounds``, with the same bits.  While
    every cluster is one sphere (and without lubrication, which corrects the kicks pair by
    pair in between) each chunk draws its blocks' kicks, moves their particles and
    reflects them at the walls in one pass; otherwise the kicks, then the moves run in
    parallel, and the lubrication and the walls of rigid clusters (a maximum over each
    cluster's members) serially between them."""
    n, chunks = b.x.size, bounds.size - 1
    side, top, floor = not p.periodic, p.top_wall, not (p.bonding or p.periodic_y)
    fused = singletons and not p.lubrication
    for c in numba.prange(chunks):
        # blocks k (clusters 2k, 2k + 1) of this chunk: the chunks' blocks split
        # 0..(n + 1) // 2, and the particles they cover, 2 k_lo..2 k_hi, split 0..n
        k_lo, k_hi = (bounds[c] + 1) // 2, (bounds[c + 1] + 1) // 2
        _cluster_kicks(k_lo, k_hi, b, p, r, q, dt, step, singletons, amplitude, members)
        if fused:
            _move_rows(2 * k_lo, min(2 * k_hi, n), b, r, q, True, members)
            singleton_walls(2 * k_lo, min(2 * k_hi, n), b, b.x, b.y, p, side, floor, top, 2.0)
        elif not singletons and not p.lubrication:  # (the clusters whose kicks this chunk wrote)
            _turns(2 * k_lo, min(2 * k_hi, n), b.label, b.mobile, members, q)
    if fused:
        return
    if p.lubrication:
        lubricate_kicks(b, p, w, nl, dt, step, singletons, counters)
        if not singletons:
            _turns(0, n, b.label, b.mobile, members, q)
    for c in numba.prange(chunks):
        _move_rows(bounds[c], bounds[c + 1], b, r, q, singletons, members)
        if singletons:
            singleton_walls(bounds[c], bounds[c + 1], b, b.x, b.y, p, side, floor, top, 2.0)
    if not singletons:
        enforce_walls(b, b.x, b.y, p, w.push, False, 2.0)


@numba.njit(cache=True)
def brownian_move(b, p, w, nl, dt, step, singletons, amplitude, members, bounds, counters):
    """Move every mobile cluster rigidly by its kick (with lubrication, corrected pair by
    pair: :func:`claysed.engine.hydro.lubricate_kicks`), then reflect the clusters that
    crossed a wall.  A cluster of one sphere (``members``: count per label; unused while
    ``singletons``) only translates: its own turn moves nothing.  ``bounds``: the row
    chunks of :func:`claysed.engine.run.force_chunks`, run in parallel when there is more
    than one (bit-identical: each cluster's kick and each particle's move is written by
    one chunk, from the same inputs)."""
    if bounds.size > 2:
        _move_chunked(bounds, b, p, w.rig, w.rig_p, w, nl, dt, step, singletons, amplitude, members, counters)
        return
    r, q = w.rig, w.rig_p
    _cluster_kicks(0, (b.x.size + 1) // 2, b, p, r, q, dt, step, singletons, amplitude, members)
    if p.lubrication:
        lubricate_kicks(b, p, w, nl, dt, step, singletons, counters)
    if not singletons:
        _turns(0, b.x.size, b.label, b.mobile, members, q)
    _move_rows(0, b.x.size, b, r, q, singletons, members)
    enforce_walls(b, b.x, b.y, p, w.push, singletons, 2.0)


@numba.njit(cache=True, inline="always")  # (a call passing arrays costs ~45 ns: see _entered)
def _gap(x, y, radius, i, j, p):
    dx = min_image(x[j] - x[i], p.box_w, p.periodic)
    dy = min_image(y[j] - y[i], p.box_h, p.periodic_y)
    return math.sqrt(dx * dx + dy * dy) - radius[i] - radius[j]


@numba.njit(cache=True, inline="always")
def _entered(x, y, x0, y0, g0, radius, mobility, i, j, dt, step, p):
    """Did the pair reach the inner gap during the step (from x0, y0 to x, y)?  Yes if its
    gap ends inside; if it starts and ends outside, with the Brownian-bridge probability
    exp(-(g0 - h_q)(g1 - h_q) / (D dt)) that the path dipped inside between (D: the pair's
    relative diffusivity along the line of centres, kT times the summed mobilities, over
    the Honig factor at the inner gap with lubrication).
    ``g0``: its gap at x0, y0 as the step's force pass left it (nl.gap, the same bits), or
    inf where that pass skipped the pair, and the gap is computed here.
    Random numbers are drawn only for pairs that may have entered.  (Arrays, not the
    records, and inlined: this runs for every candidate pair of every step, and a call
    that passes arrays costs ~45 ns of reference counting, more than the test itself.)"""
    g1 = _gap(x, y, radius, i, j, p)
    if g1 < p.inner_gap:
        return True
    if g0 == np.inf:
        g0 = _gap(x0, y0, radius, i, j, p)
    if g0 < p.inner_gap:  # left the zone during the step (after a release): no entry
        return False
    diffusion = p.kT * (mobility[i] + mobility[j]) * dt
    if p.lubrication:  # the diffusivity where the path crosses: D(h_q) = (D_i + D_j) / beta(h_q)
        diffusion /= lubrication_beta(p.inner_gap, radius[i], radius[j], p.cutoff)
    exponent = (g0 - p.inner_gap) * (g1 - p.inner_gap) / diffusion if diffusion > 0.0 else np.inf
    return exponent < 40.0 and uniforms4(p.seed, step, i * x.size + j, STREAM_DECISION)[1] < math.exp(-exponent)


@numba.njit(cache=True, inline="always")
def _capture_probability(b, p, w, i, j):
    """The pair's splitting probability, computed once per particle pair and kept in
    w.pairs (it depends only on the two radii and potentials)."""
    c = w.pairs
    s = slot_of(c, i * b.x.size + j)
    if math.isnan(c.value[s, V_PROBABILITY]):
        c.value[s, V_PROBABILITY] = capture_probability(b.radius[i], b.radius[j], b.psi[i], b.psi[j], p.capture_gap,
                                                        p.inner_gap, p.release_gap, p)
        c.stats[S_PROBABILITIES] += 1
    return c.value[s, V_PROBABILITY]


@numba.njit(cache=True, inline="always")
def _well(b, p, w, i, j):
    """The pair's well inside the inner gap (traps.well_of), computed once per particle pair
    and kept in w.pairs."""
    c = w.pairs
    s = slot_of(c, i * b.x.size + j)
    if math.isnan(c.value[s, V_WELL]):
        well = well_of(b.radius[i], b.radius[j], b.psi[i], b.psi[j], p)
        for k in range(4):
            c.value[s, V_WELL + k] = well[k]
        c.stats[S_WELLS] += 1
    v = c.value[s]
    return (v[V_WELL], v[V_WELL + 1], v[V_WELL + 2], v[V_WELL + 3])


@numba.njit(cache=True)
def _capture(b, p, w, i, j, t, counters, fault, lone):
    """Put the pair in its primary minimum and bond it permanently; FAULT_BORN_PENETRATION
    if the Born wall cannot hold it.  ``lone``: both clusters are known to be single
    spheres (clusters.close_to_gap)."""
    target = primary_minimum_gap(p.capture_gap, b.radius[i], b.radius[j], b.psi[i], b.psi[j], p)
    if target < 0.0:
        record(fault, t, i, j, p.born_gap - p.max_penetration)
        return FAULT_BORN_PENETRATION
    close_to_gap(b, i, j, target, p, lone)
    counters[C_PRIMARY] += 1
    counters[C_BARRIER_CAPTURES] += 1
    _mark_bonded(b, i, j, t)
    merge_clusters(b, i, j, p)
    merge_cores(w.traps, i, j)
    return OK


@numba.njit(cache=True)
def _trap(b, p, w, i, j, t, well, hold, u_fate, counters, lone):
    """Hold the pair at its well bottom by a trap bond for ``hold`` seconds."""
    close_to_gap(b, i, j, well[0], p, lone)
    release = t + hold if hold < 1e300 else np.inf
    add_trap(w.traps, i, j, release, FATE_FALL if u_fate < well[3] else FATE_ESCAPE)
    counters[C_TRAP_BONDS] += 1
    _mark_bonded(b, i, j, t)
    merge_clusters(b, i, j, p)


@numba.njit(cache=True, inline="always")
def _escape(b, p, i, j, counter, counters, lone):
    """The pair reached the release gap first: put it there unless it is further out."""
    if _gap(b.x, b.y, b.radius, i, j, p) < p.release_gap:
        close_to_gap(b, i, j, p.release_gap, p, lone)
    counters[counter] += 1


@numba.njit(cache=True)
def release_traps(b, p, w, t, counters, fault):
    """Break every trap bond due by time t, in storage order: split its cluster, then the
    pair falls into its primary minimum or escapes to the release gap (its fate, drawn at
    the bond's formation).  Returns (status, any bond broken)."""
    traps, e, broken = w.traps, 0, False
    while e < traps.count[0]:
        if traps.release[e] > t:
            e += 1
            continue
        i, j, fate = traps.i[e], traps.j[e], traps.fate[e]
        split(b, traps, e)  # bond e is gone; the last bond now sits at e
        broken = True
        if fate == FATE_FALL:
            counters[C_TRAP_FALLS] += 1
            status = _capture(b, p, w, i, j, t, counters, fault, False)
            if status != OK:
                return status, broken
        else:
            _escape(b, p, i, j, C_TRAP_ESCAPES, counters, False)
    return OK, broken


@numba.njit(cache=True)
def _candidate_rows(lo, hi, out, x, y, radius, label, mobile, start, idx, reach, box_w, periodic, box_h, periodic_y,
                    gap0, moved):
    """The candidates of rows lo..hi-1 (:func:`_candidates`), written in list order from
    out[start[lo]] on (the rows' own pair slots, so chunks never overlap), each as its pair
    index and row; returns their count.
    (One flat loop over the rows' pairs, the row i of a pair found only for the few that
    pass the gap0 test: a loop per row mispredicted its exit at most of a large system's
    short rows, 7.2 against 1.9 ns a particle at N = 70,000.)"""
    count = start[lo]
    limit = reach + moved
    i = lo
    for t in range(start[lo], start[hi]):
        if gap0[t] >= limit:
            continue
        while start[i + 1] <= t:  # the row of pair t (rows in order; i only grows)
            i += 1
        j = idx[t]
        if label[i] == label[j] or not (mobile[label[i]] or mobile[label[j]]):
            continue
        dx = min_image(x[j] - x[i], box_w, periodic)
        dy = min_image(y[j] - y[i], box_h, periodic_y)
        dist_sq, outer = dx * dx + dy * dy, radius[i] + radius[j] + reach
        if dist_sq > outer * outer * (1.0 + 1e-12):  # clearly outside: skip the square root
            continue
        if math.sqrt(dist_sq) - radius[i] - radius[j] < reach:
            out[count, 0], out[count, 1] = t, i
            count += 1
    return count - start[lo]


@numba.njit(cache=True, parallel=True)
def _candidates_chunked(bounds, out, x, y, radius, label, mobile, start, idx, reach, box_w, periodic, box_h,
                        periodic_y, gap0, moved):
    """:func:`_candidate_rows` over the row chunks of ``bounds`` in parallel, then the
    chunks' candidates moved together in chunk order: the list order, as serially."""
    chunks = bounds.size - 1
    counts = np.zeros(chunks, np.int64)
    for c in numba.prange(chunks):
        counts[c] = _candidate_rows(bounds[c], bounds[c + 1], out, x, y, radius, label, mobile, start, idx, reach,
                                    box_w, periodic, box_h, periodic_y, gap0, moved)
    total = counts[0]
    for c in range(1, chunks):
        first = start[bounds[c]]
        for k in range(counts[c]):  # forward: the target never lies past the source
            out[total + k, 0], out[total + k, 1] = out[first + k, 0], out[first + k, 1]
        total += counts[c]
    return total


@numba.njit(cache=True)
def _candidates(x, y, radius, label, mobile, start, idx, reach, box_w, periodic, box_h, periodic_y, gap0, moved,
                bounds):
    """Rows (t, i): the pair index t and row i of the listed pairs of two clusters, not
    both deposited, whose gap ends below ``reach`` (the row carried, not searched for again
    in ``start``): the only pairs that may have reached the inner gap (one pass
    over plain arrays; the decisions then look at these few).  ``gap0`` holds each pair's
    gap at the step's start and ``moved`` bounds how much a gap can have shrunk since (twice
    the largest displacement): a pair with gap0 >= reach + moved is skipped unread.  Rows
    run in the parallel chunks of ``bounds`` when there is more than one; the candidates
    come in list order either way."""
    out = np.empty((idx.size, 2), np.int64)
    if bounds.size > 2:
        count = _candidates_chunked(bounds, out, x, y, radius, label, mobile, start, idx, reach, box_w, periodic,
                                    box_h, periodic_y, gap0, moved)
    else:
        count = _candidate_rows(0, x.size, out, x, y, radius, label, mobile, start, idx, reach, box_w, periodic,
                                box_h, periodic_y, gap0, moved)
    return out[:count]


@numba.njit(cache=True)
def _decide(b, p, w, i, j, t, dt, step, counters, fault, lone):
    """The fate of a pair that reached the inner gap: held in its well by a trap bond (if
    the zone holds a well it empties slower than a step), captured, or escaped, with the
    probabilities of :mod:`claysed.engine.barrier` and :mod:`claysed.engine.traps`.
    ``lone``: both clusters are known to be single spheres.  Returns (status, bonded)."""
    u = uniforms4(p.seed, step, i * b.x.size + j, STREAM_DECISION)
    well = _well(b, p, w, i, j) if p.bonding and not p.stick_at_contact else NO_WELL
    diffusion = p.kT * (w.rig.mobility[i] + w.rig.mobility[j])
    if well[0] > 0.0 and well[2] > dt * diffusion:
        if u[0] < well[1]:
            _trap(b, p, w, i, j, t, well, -well[2] / diffusion * math.log(u[2]), u[3], counters, lone)
            return OK, True
    elif u[0] < (0.0 if not p.bonding else 1.0 if p.stick_at_contact else _capture_probability(b, p, w, i, j)):
        # (physics.sticking: contact is diffusion-limited: every pair that reaches h_q bonds)
        return _capture(b, p, w, i, j, t, counters, fault, lone), True
    _escape(b, p, i, j, C_BARRIER_ESCAPES, counters, lone)
    return OK, False


@numba.njit(cache=True)
def barrier_decisions(b, p, w, nl, t, dt, step, counters, fault, singletons, members, bounds):
    """Every listed pair of two clusters (not both deposited) that reached the inner gap
    in the step (:func:`_entered`) is decided by :func:`_decide`, in list order.  nl.gap
    must hold the gaps at the step's start w.xp, w.yp (the step's force pass), and
    ``members`` the clusters' sizes (unless ``singletons``): until the step's first bond,
    a pair of two single spheres is moved without scanning the others.  ``bounds``: the
    row chunks of the candidate pass (:func:`_candidates`).  Returns (status, any bond made)."""
    bonded = False
    reach = p.inner_gap + p.release_gap
    moved = 2.0 * math.sqrt(max_displacement_sq(b.x, b.y, w.xp, w.yp, bounds)) * (1.0 + 1e-9)
    if reach + moved >= p.cutoff:  # gap0 is inf beyond the cutoff: no bound there
        moved = np.inf
    near = _candidates(b.x, b.y, b.radius, b.label, b.mobile, nl.start, nl.idx, reach, p.box_w, p.periodic,
                       p.box_h, p.periodic_y, nl.gap, moved, bounds)
    for c in range(near.shape[0]):
        k, i = near[c, 0], near[c, 1]
        j = nl.idx[k]
        if b.label[i] == b.label[j]:  # merged by an earlier decision of this step
            continue
        if not _entered(b.x, b.y, w.xp, w.yp, nl.gap[k], b.radius, w.rig.mobility, i, j, dt, step, p):
            continue
        lone = not bonded and (singletons or (members[b.label[i]] == 1 and members[b.label[j]] == 1))
        status, made = _decide(b, p, w, i, j, t, dt, step, counters, fault, lone)
        if status != OK:
            return status, bonded
        bonded = bonded or made
    return OK, bonded


@numba.njit(cache=True)
def step_size(b, p, r, t, t_end):
    """The step (s): ``dt_brownian``, or with ``brownian_displacement`` the step in which
    the most mobile cluster (smallest summed drag) moves that far rms per axis, at most
    ``dt_brownian``; cut to end exactly at ``t_end``."""
    dt = p.dt_brownian
    if p.brownian_displacement > 0.0:
        zeta_min = np.inf
        for c in range(b.x.size):
            if b.label[c] == c and b.mobile[c]:
                zeta_min = min(zeta_min, r.czeta[c])
        dt = min(dt, p.brownian_displacement**2 * zeta_min / (2.0 * p.kT))
    return dt if t_end - t > 1.000001 * dt else t_end - t


@numba.njit(cache=True)
def advance(b, p, w, t, t_end, max_steps, counters, fault, bounds):
    """Integrate bodies ``b`` from ``t`` to ``t_end`` (s) with Brownian motion, or until a
    fault or ``max_steps`` steps; arguments as :func:`claysed.engine.heun.advance`.
    The step index of the random numbers is counters[C_STEPS], carried by checkpoints."""
    r = w.rig
    singletons = all_single(b.label)
    amplitude, members = noise_amplitudes(b, p), np.zeros(b.x.size, np.int64)
    begin(w, p)
    nl = neighbour_list(b, p, w.traps.core, 0)
    counters[C_REBUILDS] += 1
    steps = 0
    fresh = True  # while singletons: the drags and mobilities of cluster_geometry are to be computed
    while True:
        if steps >= max_steps:
            return FAULT_STEP_LIMIT, t
        if largest_closing(b.x, b.y, nl.x_ref, nl.y_ref, bounds) >= p.skin:
            nl = neighbour_list(b, p, w.traps.core, nl.idx.size + nl.idx.size // 4 + 64, bounds)  # one pass
            counters[C_REBUILDS] += 1
        if singletons and not fresh:  # (only the centres move: the same values; 2.67 -> 0.71 us at N = 700)
            singleton_centres(b, r, bounds)
        else:
            cluster_geometry(b, b.x, b.y, r, singletons, bounds)
            fresh = False
        if deposit(b, p, counters):
            fresh = True
            continue
        if t >= t_end:
            return OK, t
        external_forces(b, r.fx, r.fy)
        pair_forces(b, b.x, b.y, r.mobility, nl, p, r.fx, r.fy, nl.capture, bounds, True)
        status = check_finite(r.fx, r.fy, t, fault, bounds)
        if status != OK:
            return status, t
        if not singletons:  # (singletons: the kicks read each sphere's force, r.fx, r.fy)
            cluster_rates(b, b.x, b.y, r, singletons, bounds)
        dt = step_size(b, p, r, t, t_end)
        step = counters[C_STEPS]
        w.xp[:] = b.x  # the step's start, for the bridge test of barrier_decisions
        w.yp[:] = b.y
        if not singletons:
            count_members(b.label, members)
        brownian_move(b, p, w, nl, dt, step, singletons, amplitude, members, bounds, counters)
        t = t + dt if dt < t_end - t else t_end
        steps += 1
        counters[C_STEPS] += 1
        status, captured = barrier_decisions(b, p, w, nl, t, dt, step, counters, fault, singletons, members, bounds)
        if status == OK and w.traps.count[0] > 0:
            status, broken = release_traps(b, p, w, t, counters, fault)
            captured = captured or broken
        if status != OK:
            return status, t
        if captured:
            singletons = False
        status = check_domain(b.x, b.y, np.inf if p.periodic_y else p.box_h, t, fault)
        if status != OK:
            return status, t
