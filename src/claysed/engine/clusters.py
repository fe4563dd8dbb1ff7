"""Rigid clusters: drag geometry, rigid-body velocities, exact rigid moves, merges.

Free draining (the paper's Eqs. 3-5): a cluster's translational drag is the sum of its
members' Stokes drags, its rotational drag about the drag centre is
sum(zeta_i rho_i^2 + pi mu d_i^3).  A cluster is indexed by its label (lowest member);
``singletons`` (no bonds yet) selects the cheap paths, which give the same bits as the
general formulas with each particle its own drag centre.

With ``physics.cluster_hydrodynamics: kirkwood_riseman`` a cluster of two or more members
moves with its Kirkwood-Riseman mobility instead (:mod:`claysed.engine.hydro`): its drag
centre is then its centre of mobility, and its rates are turned from force and torque by
that tensor, kept in the same effective-force form (velocity cfx / czeta, angular velocity
ctq / cxi), so the moves below are unchanged.
"""

from __future__ import annotations

import math

import numba

from claysed.engine.hydro import kirkwood_riseman_geometry, kirkwood_riseman_rates
from claysed.engine.neighbours import min_image


@numba.njit(cache=True)
def all_single(label):
    """True while no two particles are bonded (every cluster is its own particle)."""
    for i in range(label.size):
        if label[i] != i:
            return False
    return True


@numba.njit(cache=True)
def _singleton_geometry(lo, hi, b, r):
    x, y, zeta, rot_drag, mobile = b.x, b.y, b.zeta, b.rot_drag, b.mobile
    czeta, cx, cy, cxi, mobility = r.czeta, r.cx, r.cy, r.cxi, r.mobility
    for i in range(lo, hi):
        czeta[i] = zeta[i]
        cx[i] = x[i]
        cy[i] = y[i]
        cxi[i] = rot_drag[i]
        mobility[i] = 1.0 / zeta[i] if mobile[i] else 0.0


@numba.njit(cache=True, parallel=True)
def _singleton_geometry_chunked(bounds, b, r):
    for c in numba.prange(bounds.size - 1):
        _singleton_geometry(bounds[c], bounds[c + 1], b, r)


@numba.njit(cache=True)
def _singleton_centres(lo, hi, b, r):
    x, y, cx, cy = b.x, b.y, r.cx, r.cy
    for i in range(lo, hi):
        cx[i] = x[i]
        cy[i] = y[i]


@numba.njit(cache=True, parallel=True)
def _singleton_centres_chunked(bounds, b, r):
    for c in numba.prange(bounds.size - 1):
        _singleton_centres(bounds[c], bounds[c + 1], b, r)


@numba.njit(cache=True)
def singleton_centres(b, r, bounds):
    """While every cluster is one sphere, the part of :func:`cluster_geometry` that moves
    with the particles: each drag centre r.cx, r.cy is its sphere's centre.  The rest
    (r.czeta, r.cxi, r.mobility) stays what cluster_geometry last left while neither the
    drags nor ``b.mobile`` have changed since (the Brownian integrator calls it between
    depositions: :func:`claysed.engine.brownian.advance`).  ``bounds``: as cluster_geometry."""
    if bounds.size > 2:
        _singleton_centres_chunked(bounds, b, r)
        return
    _singleton_centres(0, b.x.size, b, r)


@numba.njit(cache=True)
def cluster_geometry(b, x, y, r, singletons, bounds=None):
    """Per cluster (at its label): drag sum, drag centre and rotational drag of the
    members at positions (x, y); per particle: the mobility bound 1/zeta_c + rho^2/xi_c
    of its contact points (0 if the cluster is deposited).  ``bounds``: while
    ``singletons``, row chunks run in parallel when there is more than one (each
    particle's own values: the same bits); the sums over rigid clusters stay serial."""
    if singletons:
        if bounds is not None:
            if bounds.size > 2:
                _singleton_geometry_chunked(bounds, b, r)
                return
        _singleton_geometry(0, b.x.size, b, r)
        return
    n, label, zeta, rot_drag, mobile = x.size, b.label, b.zeta, b.rot_drag, b.mobile
    czeta, cx, cy, cxi, mobility = r.czeta, r.cx, r.cy, r.cxi, r.mobility
    czeta[:] = 0.0
    cx[:] = 0.0
    cy[:] = 0.0
    cxi[:] = 0.0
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
        # pair forces act along lines of centres through member i's centre, so the lever
        # arm of any of them about the drag centre is at most |rho_i|
        rx, ry = x[i] - cx[c], y[i] - cy[c]
        mobility[i] = 1.0 / czeta[c] + (rx * rx + ry * ry) / cxi[c] if mobile[c] else 0.0
    if r.hon[0]:
        kirkwood_riseman_geometry(b, x, y, r)


@numba.njit(cache=True)
def cluster_velocities(b, x, y, r, singletons):
    """Rigid-body rates from the per-particle forces r.fx, r.fy: net force F_c and torque
    T_c of each cluster (:func:`cluster_rates`), and each particle's velocity
    (:func:`member_velocities`)."""
    cluster_rates(b, x, y, r, singletons)
    member_velocities(b, x, y, r, r.cfx, r.cfy, r.ctq, r.vx, r.vy, singletons)


@numba.njit(cache=True)
def _singleton_rates(lo, hi, r):
    fx, fy, cfx, cfy, ctq = r.fx, r.fy, r.cfx, r.cfy, r.ctq
    for i in range(lo, hi):  # no lever arms: no torque
        cfx[i] = fx[i]
        cfy[i] = fy[i]
        ctq[i] = 0.0


@numba.njit(cache=True, parallel=True)
def _singleton_rates_chunked(bounds, r):
    for c in numba.prange(bounds.size - 1):
        _singleton_rates(bounds[c], bounds[c + 1], r)


@numba.njit(cache=True)
def cluster_rates(b, x, y, r, singletons, bounds=None):
    """Net force F_c and torque T_c of each cluster from the per-particle forces r.fx, r.fy
    (r.cfx, r.cfy, r.ctq); what the Brownian step needs, without the member velocities.
    ``bounds``: as :func:`cluster_geometry` (parallel while ``singletons``)."""
    n, label = x.size, b.label
    fx, fy, cfx, cfy, ctq, cx, cy = r.fx, r.fy, r.cfx, r.cfy, r.ctq, r.cx, r.cy
    if singletons:
        if bounds is not None:
            if bounds.size > 2:
                _singleton_rates_chunked(bounds, r)
                return
        _singleton_rates(0, n, r)
    else:
        cfx[:] = 0.0
        cfy[:] = 0.0
        ctq[:] = 0.0
        for i in range(n):
            c = label[i]
            cfx[c] += fx[i]
            cfy[c] += fy[i]
            ctq[c] += (x[i] - cx[c]) * fy[i] - (y[i] - cy[c]) * fx[i]
        if r.hon[0]:
            kirkwood_riseman_rates(b, r)


@numba.njit(cache=True)
def member_velocities(b, x, y, g, cfx, cfy, ctq, vx, vy, singletons):
    """Each particle's velocity V_c + omega_c x rho_i, V_c = F_c / zeta_c and
    omega_c = T_c / xi_c, with the drag geometry of g and the net force and torque
    (cfx, cfy, ctq); zero for deposited clusters."""
    label, mobile, cx, cy, czeta, cxi = b.label, b.mobile, g.cx, g.cy, g.czeta, g.cxi
    if singletons:
        for i in range(x.size):
            vx[i] = cfx[i] / czeta[i] if mobile[i] else 0.0
            vy[i] = cfy[i] / czeta[i] if mobile[i] else 0.0
        return
    for i in range(x.size):
        c = label[i]
        w = ctq[c] / cxi[c] if mobile[c] else 0.0
        vx[i] = cfx[c] / czeta[c] - w * (y[i] - cy[c]) if mobile[c] else 0.0
        vy[i] = cfy[c] / czeta[c] + w * (x[i] - cx[c]) if mobile[c] else 0.0


@numba.njit(cache=True)
def move_clusters(b, x, y, r, dt, singletons):
    """Rotate each mobile cluster about its drag centre by omega dt and translate it by
    V dt, from the net force and torque in r; positions (x, y) are updated in place."""
    label, mobile, cx, cy, czeta, cxi, cfx, cfy, ctq = b.label, b.mobile, r.cx, r.cy, r.czeta, r.cxi, r.cfx, r.cfy, r.ctq
    if singletons:  # a particle turning about its own centre stays put
        for i in range(x.size):
            if mobile[i]:
                x[i] = cx[i] + cfx[i] / czeta[i] * dt
                y[i] = cy[i] + cfy[i] / czeta[i] * dt
        return
    for i in range(x.size):
        c = label[i]
        if not mobile[c]:
            continue
        theta = ctq[c] / cxi[c] * dt
        ct, st = math.cos(theta), math.sin(theta)
        rx, ry = x[i] - cx[c], y[i] - cy[c]
        x[i] = cx[c] + cfx[c] / czeta[c] * dt + ct * rx - st * ry
        y[i] = cy[c] + cfy[c] / czeta[c] * dt + st * rx + ct * ry


@numba.njit(cache=True, inline="always")
def _translate(b, c, sx, sy):
    x, y, label = b.x, b.y, b.label
    for k in range(x.size):
        if label[k] == c:
            x[k] += sx
            y[k] += sy


@numba.njit(cache=True)
def close_to_gap(b, i, j, target, p, lone):
    """Translate the clusters of i and j along their line of centres, each by its share
    of translational mobility (1/zeta_c), until the pair's gap is ``target``: the
    nanosecond fall from the capture gap into the primary minimum, done in one move.
    ``lone``: the caller knows both clusters are single spheres, so nothing else is
    scanned (the same bits as the scan over all N particles, which a run of 10^5 spheres
    cannot afford at every escape)."""
    dx = min_image(b.x[j] - b.x[i], p.box_w, p.periodic)
    dy = min_image(b.y[j] - b.y[i], p.box_h, p.periodic_y)
    dist = math.sqrt(dx * dx + dy * dy)
    delta = dist - b.radius[i] - b.radius[j] - target
    ci, cj = b.label[i], b.label[j]
    zi, zj = (b.zeta[i], b.zeta[j]) if lone else _drags(b, ci, cj)
    mi = 1.0 / zi if b.mobile[ci] else 0.0
    mj = 1.0 / zj if b.mobile[cj] else 0.0
    if mi + mj == 0.0:
        return
    ux, uy = dx / dist, dy / dist
    si, sj = delta * mi / (mi + mj), delta * mj / (mi + mj)
    if lone:
        b.x[i] += si * ux
        b.y[i] += si * uy
        b.x[j] += -(sj * ux)
        b.y[j] += -(sj * uy)
        return
    _translate(b, ci, si * ux, si * uy)
    _translate(b, cj, -(sj * ux), -(sj * uy))


@numba.njit(cache=True, inline="always")
def _drags(b, ci, cj):
    """Summed Stokes drags of clusters ci and cj (kg/s)."""
    zi, zj, label, zeta = 0.0, 0.0, b.label, b.zeta
    for k in range(label.size):
        if label[k] == ci:
            zi += zeta[k]
        elif label[k] == cj:
            zj += zeta[k]
    return zi, zj


@numba.njit(cache=True)
def merge_clusters(b, a_particle, b_particle, p):
    """Bond particle a's cluster and particle b's cluster into one rigid cluster labelled
    by the smaller root.  Across the periodic seam, the absorbed cluster is shifted by a
    whole box width (and, periodic in y, a whole box height) so that the bonded pair is
    contiguous in unwrapped coordinates."""
    label, x, y = b.label, b.x, b.y
    la, lb = label[a_particle], label[b_particle]
    if la == lb:
        return
    keep, gone = (la, lb) if la < lb else (lb, la)
    # the member of the absorbed cluster, and its partner in the kept one
    p_keep, p_gone = (a_particle, b_particle) if keep == la else (b_particle, a_particle)
    shift = 0.0
    if p.periodic:
        dx = x[p_gone] - x[p_keep]
        shift = min_image(dx, p.box_w, True) - dx
    shift_y = 0.0
    if p.periodic_y:
        dy = y[p_gone] - y[p_keep]
        shift_y = min_image(dy, p.box_h, True) - dy
    b.mobile[keep] = b.mobile[keep] and b.mobile[gone]
    for i in range(x.size):
        if label[i] == gone:
            label[i] = keep
            x[i] += shift
            y[i] += shift_y
