"""The deterministic integrator: overdamped rigid clusters, adaptive explicit Heun.

:func:`advance` is the algorithm of docs/engine.md ("The method"), step by step:
rebuild the neighbour list when stale, deposit clusters on the floor, evaluate forces
(external plus pairs), carry out the bonds the pair loop flagged, then either the fused
fixed-step Euler pass, a fixed-step cluster Euler step, or an adaptive Heun step whose dt
is bounded by the pair stiffness, by the displacement bound and by the frame time.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.bonds import apply_captures, deposit
from claysed.engine.clusters import all_single, cluster_geometry, cluster_velocities, member_velocities, move_clusters
from claysed.engine.euler import euler_clusters, euler_singletons
from claysed.engine.faults import (FAULT_BORN_PENETRATION, FAULT_STEP_COLLAPSE, FAULT_STEP_LIMIT, NO_PARTICLE, OK,
                                   WALL_FLOOR, check_domain, check_finite, record)
from claysed.engine.hydro import begin, lubricate
from claysed.engine.neighbours import max_displacement_sq, min_image, neighbour_list
from claysed.engine.pairs import pair_forces
from claysed.engine.state import C_CORRECTOR_REJECTED, C_DISP_LIMITED, C_REBUILDS, C_STEPS, C_STIFF_LIMITED
from claysed.engine.walls import enforce_walls, external_forces

# The corrector's move may exceed the displacement bound by this factor (round-off: when
# start and predicted velocities agree the two bounds are equal to the last bits).
_CORRECTOR_SLACK = 1.0 + 1e-9
# A rejected step is retried with at most this fraction of its dt, so retries end.
_RETRY_SHRINK = 0.9
# displacement_limit skips a pair only if its bounds exceed the cap by this factor (a margin
# far above round-off, so that a skipped pair could never have been the limiting one).
_CAP_MARGIN = 1.001


@numba.njit(cache=True)
def _fastest(vx, vy):
    """(squared speed, index) of the fastest particle."""
    vmax_sq, fastest = 0.0, NO_PARTICLE
    for i in range(vx.size):
        if vx[i] * vx[i] + vy[i] * vy[i] > vmax_sq:
            vmax_sq, fastest = vx[i] * vx[i] + vy[i] * vy[i], i
    return vmax_sq, fastest


@numba.njit(cache=True)
def displacement_limit(b, x, y, nl, vx, vy, p, dt_cap):
    """Largest dt for which no listed pair closes by more than ``displacement_fraction``
    of its gap (normal approach, plus the second-order closing of a tangential slide
    s, s^2 / 2(r_i + r_j)) and, with bonding (a sticky floor), no mobile particle falls by
    more than that fraction of its gap to the floor.  A hard floor (no bonding) is a
    constraint like the walls and bounds nothing.

    Pairs missing from the list are bound too: their gap is at least cutoff + skin minus
    twice the largest displacement since the build (at least the cutoff, since the list is
    rebuilt at half the skin), and they close at most at twice the fastest particle's
    speed.  Without this a particle settling faster than the list's reach per step fell
    through a deposited one it had not listed (issue 20).  That bound names the fastest
    particle (j = faults.NO_PARTICLE) and that smallest possible gap.

    Only dt below ``dt_cap`` matters to the caller: a pair whose gap exceeds what two
    particles at the fastest speed close (or slide past) in dt_cap is skipped before its
    square root.  The result is the same as without the cap whenever it is below dt_cap,
    and at least dt_cap otherwise.

    Returns (dt, i, j, gap) of the limiting pair, j = faults.WALL_FLOOR for the floor."""
    frac, radius, label, start, idx = p.displacement_fraction, b.radius, b.label, nl.start, nl.idx
    vmax_sq, fastest = _fastest(vx, vy)
    reach = _CAP_MARGIN * 2.0 * math.sqrt(vmax_sq) * dt_cap  # the most a pair closes or slides in dt_cap
    dt, li, lj, lgap = np.inf, NO_PARTICLE, NO_PARTICLE, np.inf
    for i in range(y.size):
        for t in range(start[i], start[i + 1]):
            j = idx[t]
            if label[i] == label[j]:
                continue
            dx = min_image(x[j] - x[i], p.box_w, p.periodic)
            dy = y[j] - y[i]
            rsum = radius[i] + radius[j]
            if dx * dx + dy * dy > (rsum + max(reach / frac, reach * reach / (2.0 * frac * rsum))) ** 2:
                continue  # both of its bounds exceed dt_cap (never true for an infinite cap)
            dist = math.sqrt(dx * dx + dy * dy)
            g = max(dist - radius[i] - radius[j], 0.0)  # rounded as before the cap (not dist - rsum)
            ux, uy = dx / dist, dy / dist
            dvx, dvy = vx[j] - vx[i], vy[j] - vy[i]
            closing = -(dvx * ux + dvy * uy)
            tx, ty = dvx + closing * ux, dvy + closing * uy
            slide = math.sqrt(tx * tx + ty * ty)
            bound = min(frac * g / closing if closing > 0.0 else np.inf,
                        math.sqrt(2.0 * frac * g * rsum) / slide if slide > 0.0 else np.inf)
            if bound < dt:
                dt, li, lj, lgap = bound, i, j, g
        if p.bonding and b.mobile[label[i]] and vy[i] < 0.0:
            g = max(y[i] - radius[i], 0.0)
            if frac * g / (-vy[i]) < dt:
                dt, li, lj, lgap = frac * g / (-vy[i]), i, WALL_FLOOR, g
    if vmax_sq > 0.0 and y.size > 1:  # a lone particle has no pair to miss
        unlisted = p.cutoff + p.skin - 2.0 * math.sqrt(max_displacement_sq(x, y, nl.x_ref, nl.y_ref))
        bound = frac * unlisted / (2.0 * math.sqrt(vmax_sq))
        if bound < dt:
            dt, li, lj, lgap = bound, fastest, NO_PARTICLE, unlisted
    return dt, li, lj, lgap


@numba.njit(cache=True)
def choose_step(b, p, nl, r, rate, closest, t, t_end, counters, fault):
    """The adaptive dt: the smallest of max_time_step, the time to t_end, the stiffness
    bound stiffness_factor / rate and the displacement bound; counts which bound won.
    Fills the fault record with what limits the step: the displacement bound's pair (or
    the floor), or for the stiffness bound the closest pair ``closest`` = (i, j, gap)."""
    dt = min(p.dt_max, t_end - t)
    dt_stiff = p.stiffness_factor / rate if rate > 0.0 else np.inf
    dt_disp, di, dj, dgap = displacement_limit(b, b.x, b.y, nl, r.vx, r.vy, p, min(dt, dt_stiff))
    if dt_stiff < dt and dt_stiff <= dt_disp:
        counters[C_STIFF_LIMITED] += 1
        dt = dt_stiff
        record(fault, t, closest[0], closest[1], closest[2])
    elif dt_disp < dt:
        counters[C_DISP_LIMITED] += 1
        dt = dt_disp
        record(fault, t, di, dj, dgap)
    return dt


@numba.njit(cache=True)
def _average_rates(b, r, q):
    """Heun's trapezoidal average of the start (r) and predicted (q) net force and angular
    velocity of each cluster, into q (the torque as T = xi_start omega)."""
    label, rfx, rfy, rtq, rxi, qfx, qfy, qtq, qxi = b.label, r.cfx, r.cfy, r.ctq, r.cxi, q.cfx, q.cfy, q.ctq, q.cxi
    for c in range(label.size):
        if label[c] == c:
            qfx[c] = 0.5 * (rfx[c] + qfx[c])
            qfy[c] = 0.5 * (rfy[c] + qfy[c])
            qtq[c] = 0.5 * (rtq[c] / rxi[c] + qtq[c] / qxi[c]) * rxi[c]


@numba.njit(cache=True)
def _accept_rates(b, r, q):
    label, rfx, rfy, rtq, qfx, qfy, qtq = b.label, r.cfx, r.cfy, r.ctq, q.cfx, q.cfy, q.ctq
    for c in range(label.size):
        if label[c] == c:
            rfx[c] = qfx[c]
            rfy[c] = qfy[c]
            rtq[c] = qtq[c]


@numba.njit(cache=True)
def heun_step(b, p, w, nl, dt, singletons, bounds, counters):
    """Heun (explicit trapezoidal) step of every cluster: an Euler predictor, forces again
    at the predicted positions, then one exact rigid move from the start with the averaged
    V and omega.  w.rig holds the start's geometry and rates.

    The corrector's move obeys the same displacement bound as the predictor's: if the
    averaged velocities would close a pair (or fall to the floor) by more than
    ``displacement_fraction`` of its gap in dt, nothing moves and the bound they allow is
    returned for a retry.  Returns (inf when the step was taken, else that bound, and the
    limiting i, j, gap as :func:`displacement_limit`)."""
    r, q, xp, yp = w.rig, w.rig_p, w.xp, w.yp
    xp[:] = b.x
    yp[:] = b.y
    move_clusters(b, xp, yp, r, dt, singletons)
    enforce_walls(b, xp, yp, p, w.push, singletons)
    cluster_geometry(b, xp, yp, q, singletons)
    external_forces(b, q.fx, q.fy)
    pair_forces(b, xp, yp, q.mobility, nl, p, q.fx, q.fy, nl.capture_p, bounds, True)
    cluster_velocities(b, xp, yp, q, singletons)
    if p.lubrication:
        lubricate(b, xp, yp, q, nl, p, singletons, counters)
    _average_rates(b, r, q)
    member_velocities(b, b.x, b.y, r, q.cfx, q.cfy, q.ctq, q.vx, q.vy, singletons)
    dt_corrector, ci, cj, cgap = displacement_limit(b, b.x, b.y, nl, q.vx, q.vy, p, dt * _CORRECTOR_SLACK)
    if dt > dt_corrector * _CORRECTOR_SLACK:
        return dt_corrector, ci, cj, cgap
    _accept_rates(b, r, q)
    euler_clusters(b, p, r, w.push, dt, singletons)
    return np.inf, ci, cj, cgap


@numba.njit(cache=True)
def cluster_step(b, p, w, nl, rate, closest, t, t_end, singletons, bounds, counters, fault):
    """One step of the rigid clusters from the forces in w.rig: a fixed-step Euler step,
    or an adaptive Heun step (a step collapse below dt_min is a fault naming the closest
    pair ``closest`` = (i, j, gap)).  Returns (dt, status)."""
    status = check_finite(w.rig.fx, w.rig.fy, t, fault)
    if status != OK:
        return 0.0, status
    cluster_velocities(b, b.x, b.y, w.rig, singletons)
    if p.lubrication:  # the lubricated pairs' rates come from the sweep, which knows their closing speeds
        rate = max(rate, lubricate(b, b.x, b.y, w.rig, nl, p, singletons, counters))
        member_velocities(b, b.x, b.y, w.rig, w.rig.cfx, w.rig.cfy, w.rig.ctq, w.rig.vx, w.rig.vy, singletons)
    if p.dt_fixed > 0.0:
        dt = min(p.dt_fixed, t_end - t)
        euler_clusters(b, p, w.rig, w.push, dt, singletons)
        return dt, OK
    dt = choose_step(b, p, nl, w.rig, rate, closest, t, t_end, counters, fault)
    while True:
        if dt < p.dt_min and t + dt < t_end:
            fault[0], fault[4] = t, dt
            return dt, FAULT_STEP_COLLAPSE
        dt_corrector, ci, cj, cgap = heun_step(b, p, w, nl, dt, singletons, bounds, counters)
        if dt_corrector == np.inf:
            return dt, OK
        counters[C_CORRECTOR_REJECTED] += 1
        record(fault, t, ci, cj, cgap)
        dt = min(dt_corrector, _RETRY_SHRINK * dt)


@numba.njit(cache=True)
def advance(b, p, w, t, t_end, max_steps, counters, fault, bounds):
    """Integrate bodies ``b`` from time ``t`` to ``t_end`` (s), or until a fault or
    ``max_steps`` steps.  ``counters`` (state.C_*) accumulates; ``fault`` receives the
    fault record.  ``bounds`` splits the pair-force rows into parallel chunks (one chunk:
    serial); the result does not depend on it.  Returns (status, time reached)."""
    r, fixed, half_skin_sq = w.rig, p.dt_fixed > 0.0, (0.5 * p.skin) ** 2
    singletons = all_single(b.label)  # no bonds yet: the cheap paths of the cluster kernels
    begin(w, p)
    nl = neighbour_list(b, p, b.label, 0)
    counters[C_REBUILDS] += 1
    steps, stale, mobility_ok, moved_sq = 0, False, False, -1.0
    while True:  # bonds and depositions are resolved before returning at t_end
        if steps >= max_steps:
            return FAULT_STEP_LIMIT, t
        if stale or (moved_sq if moved_sq >= 0.0 else max_displacement_sq(b.x, b.y, nl.x_ref, nl.y_ref)) > half_skin_sq:
            nl, stale = neighbour_list(b, p, b.label, 0), False
            counters[C_REBUILDS] += 1
        moved_sq = -1.0
        fused = fixed and singletons and not p.lubrication  # explicit Euler of single particles: one fused pass
        if not (fused and mobility_ok):  # singletons in fixed-step mode: mobility changes only on deposition
            cluster_geometry(b, b.x, b.y, r, singletons)
            mobility_ok = fused
        if deposit(b, p, counters):
            mobility_ok = False
            continue
        external_forces(b, r.fx, r.fy)
        rate, num_capture, min_gap, gi, gj = pair_forces(b, b.x, b.y, r.mobility, nl, p, r.fx, r.fy, nl.capture,
                                                         bounds, not fused)
        if num_capture > 0:
            status = apply_captures(b, nl, p, t, counters, fault)
            if status != OK:
                return status, t
            singletons, stale = False, True  # bonded pairs leave the list, shifted clusters need new images
            continue
        if t >= t_end:
            return OK, t
        if min_gap < p.born_gap - p.max_penetration:
            record(fault, t, gi, gj, min_gap)
            return FAULT_BORN_PENETRATION, t
        if fused:
            dt = min(p.dt_fixed, t_end - t)
            moved_sq, status = euler_singletons(b, p, r, nl, dt, bounds, t, fault)
        else:
            dt, status = cluster_step(b, p, w, nl, rate, (gi, gj, min_gap), t, t_end, singletons, bounds, counters,
                                      fault)
        if status != OK:
            return status, t
        t = t + dt if t + dt < t_end else t_end
        steps += 1
        counters[C_STEPS] += 1
        if not fixed:
            status = check_domain(b.x, b.y, p.box_h, t, fault)
            if status != OK:
                return status, t
