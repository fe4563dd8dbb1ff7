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
(:mod:`claysed.engine.barrier`).  There is no secondary-bond rule: forces alone hold a pair
in a secondary well.  docs/engine.md, "Brownian mode", derives the method and its limits.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.barrier import capture_probability
from claysed.engine.bonds import _mark_bonded, deposit, primary_minimum_gap
from claysed.engine.clusters import all_single, close_to_gap, cluster_geometry, cluster_velocities, merge_clusters
from claysed.engine.faults import FAULT_BORN_PENETRATION, FAULT_STEP_LIMIT, OK, check_domain, check_finite, record
from claysed.engine.hydro import begin, kirkwood_riseman_noise, lubricate_kicks, lubrication_beta
from claysed.engine.neighbours import max_displacement_sq, min_image, neighbour_list, pair_of
from claysed.engine.pairs import pair_forces
from claysed.engine.rng import STREAM_DECISION, STREAM_MOTION, STREAM_ROTATION, normal_pair, uniforms4
from claysed.engine.state import C_BARRIER_CAPTURES, C_BARRIER_ESCAPES, C_PRIMARY, C_REBUILDS, C_STEPS
from claysed.engine.walls import enforce_walls, external_forces


@numba.njit(cache=True)
def _cluster_kicks(b, p, r, q, dt, step, singletons):
    """Per mobile cluster root c: translation (q.cfx, q.cfy, m) and rotation q.ctq (rad)
    of one Euler-Maruyama step from the net force and torque in r."""
    for c in range(b.x.size):
        if b.label[c] != c or not b.mobile[c]:
            continue
        n1, n2 = normal_pair(p.seed, step, c, STREAM_MOTION)
        if r.hon[0] and not singletons and r.hsig[c, 0] >= 2:  # Kirkwood-Riseman: 2 kT dt M
            ex, ey, eth = kirkwood_riseman_noise(r, c, p.kT, dt, n1, n2, normal_pair(p.seed, step, c, STREAM_ROTATION)[0])
            q.cfx[c] = r.cfx[c] / r.czeta[c] * dt + ex
            q.cfy[c] = r.cfy[c] / r.czeta[c] * dt + ey
            q.ctq[c] = r.ctq[c] / r.cxi[c] * dt + eth
            continue
        s = math.sqrt(2.0 * p.kT * dt / r.czeta[c])
        q.cfx[c] = r.cfx[c] / r.czeta[c] * dt + s * n1
        q.cfy[c] = r.cfy[c] / r.czeta[c] * dt + s * n2
        q.ctq[c] = 0.0
        if not singletons:  # a sphere's own turn moves nothing
            n3 = normal_pair(p.seed, step, c, STREAM_ROTATION)[0]
            q.ctq[c] = r.ctq[c] / r.cxi[c] * dt + math.sqrt(2.0 * p.kT * dt / r.cxi[c]) * n3


@numba.njit(cache=True)
def brownian_move(b, p, w, nl, dt, step, singletons):
    """Move every mobile cluster rigidly by its kick (a sphere's own turn moves nothing;
    with lubrication, corrected pair by pair: :func:`claysed.engine.hydro.lubricate_kicks`),
    then reflect the clusters that crossed a wall."""
    r, q = w.rig, w.rig_p
    _cluster_kicks(b, p, r, q, dt, step, singletons)
    if p.lubrication:
        lubricate_kicks(b, p, w, nl, dt, singletons)
    for i in range(b.x.size):
        c = b.label[i]
        if not b.mobile[c]:
            continue
        if singletons:
            b.x[i] += q.cfx[c]
            b.y[i] += q.cfy[c]
            continue
        ct, st = math.cos(q.ctq[c]), math.sin(q.ctq[c])
        rx, ry = b.x[i] - r.cx[c], b.y[i] - r.cy[c]
        b.x[i] = r.cx[c] + q.cfx[c] + ct * rx - st * ry
        b.y[i] = r.cy[c] + q.cfy[c] + st * rx + ct * ry
    enforce_walls(b, b.x, b.y, p, w.push, singletons, 2.0)


@numba.njit(cache=True)
def _gap(x, y, radius, i, j, p):
    dx = min_image(x[j] - x[i], p.box_w, p.periodic)
    dy = y[j] - y[i]
    return math.sqrt(dx * dx + dy * dy) - radius[i] - radius[j]


@numba.njit(cache=True)
def _entered(x, y, x0, y0, radius, mobility, i, j, dt, step, p):
    """Did the pair reach the inner gap during the step (from x0, y0 to x, y)?  Yes if its
    gap ends inside; if it starts and ends outside, with the Brownian-bridge probability
    exp(-(g0 - h_q)(g1 - h_q) / (D dt)) that the path dipped inside between (D: the pair's
    relative diffusivity along the line of centres, kT times the summed mobilities, over
    the Honig factor at the inner gap with lubrication).
    Random numbers are drawn only for pairs that may have entered.  (Arrays, not the
    records: this runs for every candidate pair of every step.)"""
    g1 = _gap(x, y, radius, i, j, p)
    if g1 < p.inner_gap:
        return True
    g0 = _gap(x0, y0, radius, i, j, p)
    if g0 < p.inner_gap:  # left the zone during the step (after a release): no entry
        return False
    diffusion = p.kT * (mobility[i] + mobility[j]) * dt
    if p.lubrication:  # the diffusivity where the path crosses: D(h_q) = (D_i + D_j) / beta(h_q)
        diffusion /= lubrication_beta(p.inner_gap, radius[i], radius[j], p.cutoff)
    exponent = (g0 - p.inner_gap) * (g1 - p.inner_gap) / diffusion if diffusion > 0.0 else np.inf
    return exponent < 40.0 and uniforms4(p.seed, step, i * x.size + j, STREAM_DECISION)[1] < math.exp(-exponent)


@numba.njit(cache=True)
def _capture_probability(b, p, w, i, j):
    """The pair's splitting probability, computed once per particle pair and kept in
    w.splitting (it depends only on the two radii and potentials)."""
    key = i * b.x.size + j
    if key in w.splitting:
        return w.splitting[key]
    prob = capture_probability(b.radius[i], b.radius[j], b.psi[i], b.psi[j], p.capture_gap, p.inner_gap,
                               p.release_gap, p)
    w.splitting[key] = prob
    return prob


@numba.njit(cache=True)
def _capture(b, p, i, j, t, counters, fault):
    """Put the pair in its primary minimum and bond it; FAULT_BORN_PENETRATION if the
    Born wall cannot hold it."""
    target = primary_minimum_gap(p.capture_gap, b.radius[i], b.radius[j], b.psi[i], b.psi[j], p)
    if target < 0.0:
        record(fault, t, i, j, p.born_gap - p.max_penetration)
        return FAULT_BORN_PENETRATION
    close_to_gap(b, i, j, target, p)
    counters[C_PRIMARY] += 1
    counters[C_BARRIER_CAPTURES] += 1
    _mark_bonded(b, i, j, t)
    merge_clusters(b, i, j, p)
    return OK


@numba.njit(cache=True)
def _candidates(x, y, radius, label, mobile, start, idx, reach, box_w, periodic):
    """Pair indices t of the listed pairs of two clusters, not both deposited, whose gap
    ends below ``reach``: the only pairs that may have reached the inner gap (one pass
    over plain arrays; the decisions then look at these few)."""
    out = np.empty(idx.size, np.int64)
    count = 0
    for i in range(x.size):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            if label[i] == label[j] or not (mobile[label[i]] or mobile[label[j]]):
                continue
            dx = min_image(x[j] - x[i], box_w, periodic)
            dy = y[j] - y[i]
            if math.sqrt(dx * dx + dy * dy) - radius[i] - radius[j] < reach:
                out[count] = t
                count += 1
    return out[:count]


@numba.njit(cache=True)
def barrier_decisions(b, p, w, nl, t, dt, step, counters, fault):
    """Every listed pair of two clusters (not both deposited) that reached the inner gap
    in the step (:func:`_entered`): captured with the splitting probability (bonding
    mode); else it reached the release gap before the capture gap, and is put there if
    it ended closer.  Pairs are taken in list order.  Returns (status, any capture)."""
    captured = False
    near = _candidates(b.x, b.y, b.radius, b.label, b.mobile, nl.start, nl.idx, p.inner_gap + p.release_gap,
                       p.box_w, p.periodic)
    for k in near:
        i, j = pair_of(nl.start, nl.idx, k)
        if b.label[i] == b.label[j]:  # merged by an earlier decision of this step
            continue
        if not _entered(b.x, b.y, w.xp, w.yp, b.radius, w.rig.mobility, i, j, dt, step, p):
            continue
        prob = _capture_probability(b, p, w, i, j) if p.bonding else 0.0
        if uniforms4(p.seed, step, i * b.x.size + j, STREAM_DECISION)[0] < prob:
            status = _capture(b, p, i, j, t, counters, fault)
            if status != OK:
                return status, captured
            captured = True
        else:  # it reached the release gap first: put it there unless it is further out
            if _gap(b.x, b.y, b.radius, i, j, p) < p.release_gap:
                close_to_gap(b, i, j, p.release_gap, p)
            counters[C_BARRIER_ESCAPES] += 1
    return OK, captured


@numba.njit(cache=True)
def advance(b, p, w, t, t_end, max_steps, counters, fault, bounds):
    """Integrate bodies ``b`` from ``t`` to ``t_end`` (s) with Brownian motion, or until a
    fault or ``max_steps`` steps; arguments as :func:`claysed.engine.heun.advance`.
    The step index of the random numbers is counters[C_STEPS], carried by checkpoints."""
    r, half_skin_sq = w.rig, (0.5 * p.skin) ** 2
    singletons = all_single(b.label)
    begin(w, p)
    nl = neighbour_list(b, p)
    counters[C_REBUILDS] += 1
    steps, stale = 0, False
    while True:
        if steps >= max_steps:
            return FAULT_STEP_LIMIT, t
        if stale or max_displacement_sq(b.x, b.y, nl.x_ref, nl.y_ref) > half_skin_sq:
            nl, stale = neighbour_list(b, p), False
            counters[C_REBUILDS] += 1
        cluster_geometry(b, b.x, b.y, r, singletons)
        if deposit(b, p, counters):
            continue
        if t >= t_end:
            return OK, t
        external_forces(b, r.fx, r.fy)
        pair_forces(b, b.x, b.y, r.mobility, nl, p, r.fx, r.fy, nl.capture, bounds, True)
        status = check_finite(r.fx, r.fy, t, fault)
        if status != OK:
            return status, t
        cluster_velocities(b, b.x, b.y, r, singletons)
        dt = p.dt_brownian if t_end - t > 1.000001 * p.dt_brownian else t_end - t
        step = counters[C_STEPS]
        w.xp[:] = b.x  # the step's start, for the bridge test of barrier_decisions
        w.yp[:] = b.y
        brownian_move(b, p, w, nl, dt, step, singletons)
        t = t + dt if dt < t_end - t else t_end
        steps += 1
        counters[C_STEPS] += 1
        status, captured = barrier_decisions(b, p, w, nl, t, dt, step, counters, fault)
        if status != OK:
            return status, t
        if captured:
            singletons, stale = False, True
        status = check_domain(b.x, b.y, p.box_h, t, fault)
        if status != OK:
            return status, t
