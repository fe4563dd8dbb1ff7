"""Hydrodynamics beyond free draining: Honig pair lubrication and Kirkwood-Riseman clusters.

Two options, both off by default (docs/engine.md, "Hydrodynamics beyond free draining"):

* ``physics.lubrication: honig`` (``p.lubrication``).  The relative mobility of two
  clusters along the line of centres of a listed pair (i, j) is divided by the Honig factor
  beta(h) of :func:`claysed.hydrodynamics.honig_beta`, tapered to 1 over the last
  ``1 - TAPER_START`` of the interaction cutoff (:func:`lubrication_beta`); the tangential
  motion stays free draining.  Each pair is a dashpot along its line of centres of
  coefficient (beta - 1) / m (m its normal mobility): exact for two bodies, and for more
  the pairwise-additive resistance R + sum_p (beta_p - 1) / m_p g_p g_p^T, whose system is
  solved by Gauss-Seidel sweeps over the pairs.  Deterministic mode: :func:`lubricate`
  after the rigid-body velocities.  Brownian mode: :func:`lubricate_kicks` adds each
  pair's Brownian force to the free kick and solves the same system, so drift and noise
  have the lubricated mobility and its covariance, and adds the pairs' divergence drift
  kT dM/dr, so that a pair diffuses with D(h) = (D1 + D2)/beta along its line of centres
  and its equilibrium stays Boltzmann.
* ``physics.cluster_hydrodynamics: kirkwood_riseman`` (``r.hon[0]``).  A rigid cluster's
  3x3 in-plane mobility (translation x, y; rotation z) from the Rotne-Prager-Yamakawa
  interactions of its members (:func:`cluster_mobility`), computed when the cluster's
  membership changes and at the start of every integrator call, stored in the frame of that
  moment and rotated with the cluster.  Its reference point is the cluster's centre of
  mobility, where translation and rotation decouple, so the rigid-body kernels of
  :mod:`claysed.engine.clusters` keep working with the velocities it gives.

Rates are kept in the engine's "effective force" form: a cluster's velocity is
``(cfx / czeta, cfy / czeta)`` and its angular velocity ``ctq / cxi`` (free-draining czeta,
cxi as scales), so every kernel downstream reads the corrected rates unchanged.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.neighbours import CAPTURE_SECONDARY, LUB_BETA, LUB_DBETA, LUB_DIST, LUB_FORCE, LUB_RATE, min_image
from claysed.engine.rng import STREAM_LUBRICATION, normal_of_two
from claysed.engine.state import C_LUB_SWEEPS, C_LUB_UNCONVERGED
from claysed.hydrodynamics import GAP_FLOOR, honig_beta

# Deterministic lubrication's dashpot system (lubricate): a solve ends when no pair's
# relative normal velocity changes by more than this fraction of itself in a sweep; a
# solve that has not converged after SWEEP_LIMIT sweeps is counted, and its last sweep kept.
SWEEP_TOLERANCE = 1e-6
SWEEP_LIMIT = 1000
# Brownian mode's solve (lubricate_kicks), whose right-hand side is random each step: it
# ends when no pair's relative normal displacement changes in a sweep by more than this
# fraction of the larger of itself and its thermal rms sqrt(2 kT dt m / beta) (D_FLOOR: a
# displacement near zero, which the noise makes common, has no relative accuracy to reach).
# The solved displacements are then within ~1e-3 of that rms of the exact solve (1e-4 to
# 1e-3 measured: docs/engine.md), far below any statistical test and the step's own error.
KICK_TOLERANCE = 1e-3

# The Honig factor goes smoothly (C1 smoothstep) to free draining between this fraction of
# the interaction cutoff and the cutoff: beyond the cutoff no pair is listed, and a jump of
# the mobility there would put a delta function into the divergence drift kT dM/dr.
TAPER_START = 0.8


@numba.njit(cache=True)
def lubrication_beta(gap, r1, r2, cutoff):
    """The engine's Honig factor (>= 1): honig_beta(gap, r1, r2) up to TAPER_START cutoff,
    then tapered to 1 at the cutoff."""
    beta = honig_beta(gap, r1, r2)
    s = (gap - TAPER_START * cutoff) / ((1.0 - TAPER_START) * cutoff)
    if s <= 0.0:
        return beta
    if s >= 1.0:
        return 1.0
    return 1.0 + (beta - 1.0) * (1.0 - s * s * (3.0 - 2.0 * s))


# ----------------------------------------------------------------------------------------
# Kirkwood-Riseman mobility of a rigid cluster with Rotne-Prager-Yamakawa interactions


@numba.njit(cache=True)
def _rpy_block(ai, aj, rx, ry, mu):
    """In-plane 2x2 block (xx, xy, yy) of the Rotne-Prager-Yamakawa mobility of spheres
    of radii ai, aj whose centres are (rx, ry) apart (Rotne & Prager 1969; unequal radii:
    Zuk, Wajnryb, Mizerski & Szymczak, J. Fluid Mech. 741, R5, 2014, Eq. 2.3).  Closer than
    contact, the touching value (the engine's bonded pairs sit nanometres apart)."""
    dist = math.sqrt(rx * rx + ry * ry)
    r = max(dist, ai + aj)
    c = 1.0 / (8.0 * math.pi * mu * r)
    s = (ai * ai + aj * aj) / (3.0 * r * r)
    iso, along = c * (1.0 + s), c * (1.0 - 3.0 * s)
    ux, uy = rx / dist, ry / dist
    return iso + along * ux * ux, along * ux * uy, iso + along * uy * uy


@numba.njit(cache=True)
def _cholesky_solve(a, rhs):
    """Solve a X = rhs for symmetric positive definite a (Cholesky, in place on a copy;
    serial loops, so the bits do not depend on any BLAS threading)."""
    n = a.shape[0]
    low = np.zeros((n, n))
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= low[j, k] * low[j, k]
        low[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= low[i, k] * low[j, k]
            low[i, j] = s / low[j, j]
    x = rhs.copy()
    for c in range(x.shape[1]):
        for i in range(n):
            s = x[i, c]
            for k in range(i):
                s -= low[i, k] * x[k, c]
            x[i, c] = s / low[i, i]
        for i in range(n - 1, -1, -1):
            s = x[i, c]
            for k in range(i + 1, n):
                s -= low[k, i] * x[k, c]
            x[i, c] = s / low[i, i]
    return x


@numba.njit(cache=True)
def cluster_resistance(px, py, radius, mu, ox, oy):
    """3x3 in-plane resistance (force x, y and torque z against velocity x, y and angular
    velocity z) about (ox, oy) of a rigid cluster of spheres at (px, py), viscosity mu.

    Kirkwood-Riseman: the members' forces F solve mu_RPY F = u with u_k = U + Omega z x
    rho_k, so R = A^T mu_RPY^-1 A; plus each sphere's own rotational drag 8 pi mu a^3 (as
    in free draining).  The spheres' centres lie in a plane and the forces too: the
    in-plane blocks of the 3-D tensor are the exact restriction (z decouples)."""
    n = px.size
    mob = np.empty((2 * n, 2 * n))
    amat = np.zeros((2 * n, 3))
    for k in range(n):
        self_mobility = 1.0 / (6.0 * math.pi * mu * radius[k])
        mob[2 * k, 2 * k], mob[2 * k, 2 * k + 1] = self_mobility, 0.0
        mob[2 * k + 1, 2 * k], mob[2 * k + 1, 2 * k + 1] = 0.0, self_mobility
        for m in range(k + 1, n):
            bxx, bxy, byy = _rpy_block(radius[k], radius[m], px[m] - px[k], py[m] - py[k], mu)
            mob[2 * k, 2 * m], mob[2 * k, 2 * m + 1], mob[2 * k + 1, 2 * m], mob[2 * k + 1, 2 * m + 1] = bxx, bxy, bxy, byy
            mob[2 * m, 2 * k], mob[2 * m, 2 * k + 1], mob[2 * m + 1, 2 * k], mob[2 * m + 1, 2 * k + 1] = bxx, bxy, bxy, byy
        amat[2 * k, 0], amat[2 * k, 2] = 1.0, -(py[k] - oy)
        amat[2 * k + 1, 1], amat[2 * k + 1, 2] = 1.0, px[k] - ox
    forces = _cholesky_solve(mob, amat)
    res = np.zeros((3, 3))
    for a in range(3):
        for c in range(3):
            for k in range(2 * n):
                res[a, c] += amat[k, a] * forces[k, c]
    for k in range(n):
        res[2, 2] += 8.0 * math.pi * mu * radius[k] ** 3
    for a in range(3):
        for c in range(a + 1, 3):
            res[a, c] = res[c, a] = 0.5 * (res[a, c] + res[c, a])
    return res


@numba.njit(cache=True)
def _inverse3(a):
    """Inverse of a 3x3 matrix by cofactors."""
    inv = np.empty((3, 3))
    inv[0, 0] = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    inv[0, 1] = a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]
    inv[0, 2] = a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]
    inv[1, 0] = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    inv[1, 1] = a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]
    inv[1, 2] = a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]
    inv[2, 0] = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    inv[2, 1] = a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]
    inv[2, 2] = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    det = a[0, 0] * inv[0, 0] + a[0, 1] * inv[1, 0] + a[0, 2] * inv[2, 0]
    return inv / det


@numba.njit(cache=True)
def cluster_mobility(px, py, radius, mu):
    """(Mxx, Mxy, Myy, Mrr, cx, cy): the in-plane mobility of a rigid cluster about its
    centre of mobility (cx, cy), where the translation-rotation coupling vanishes (one
    exists for any planar body); translation in m/(N s), rotation in 1/(N m s)."""
    ox, oy = px.mean(), py.mean()
    mob = _inverse3(cluster_resistance(px - ox, py - oy, radius, mu, 0.0, 0.0))
    m = mob[2, 2]
    dx, dy = -mob[1, 2] / m, mob[0, 2] / m  # z x d = -c / m
    # about P = O + d: M_P = S M S^T with S = [[1, 0, -dy], [0, 1, dx], [0, 0, 1]]
    mxx = mob[0, 0] - 2.0 * dy * mob[0, 2] + dy * dy * m
    myy = mob[1, 1] + 2.0 * dx * mob[1, 2] + dx * dx * m
    mxy = 0.5 * (mob[0, 1] + mob[1, 0]) + dx * mob[0, 2] - dy * mob[1, 2] - dx * dy * m
    return mxx, mxy, myy, m, ox + dx, oy + dy


# ----------------------------------------------------------------------------------------
# Per-cluster store (in claysed.engine.state.Rigid): computed in the body frame, rotated


@numba.njit(cache=True)
def begin(w, p):
    """At the start of an integrator call: switch the cluster mobility on or off and forget
    every stored tensor, so that they are computed from the positions of this moment (a
    run resumed at a frame then has the same tensors as one that never stopped)."""
    for r in (w.rig, w.rig_p):
        if (p.cluster_hydro or p.lubrication) and r.hsig.shape[0] != w.xp.size:
            raise ValueError("hydrodynamics on, but the Work record was made without its arrays (state.new_work)")
        r.hon[0] = p.cluster_hydro
        r.hsig[:, 0] = -1
        r.hlabel[:] = -1


@numba.njit(cache=True)
def _members(label, r):
    """Members grouped by cluster label: (order, first) with the members of cluster c at
    order[first[c]:first[c + 1]], in increasing index.  Kept in r (horder, hfirst) and
    regrouped only when the labels differ from those they were grouped for (r.hlabel):
    the labels change on bonds and splits, not on most steps."""
    n, order, first, kept = label.size, r.horder, r.hfirst, r.hlabel
    same = True
    for i in range(n):
        if label[i] != kept[i]:
            same = False
            break
    if same:
        return order, first
    first[:] = 0
    for i in range(n):
        first[label[i] + 1] += 1
    for c in range(n):
        first[c + 1] += first[c]
    for i in range(n):  # first[c] is the fill pointer of c; afterwards it is the end of c
        order[first[label[i]]] = i
        first[label[i]] += 1
    for c in range(n, 0, -1):
        first[c] = first[c - 1]
    first[0] = 0
    kept[:] = label
    return order, first


@numba.njit(cache=True, inline="always")
def _contact_bound(mxx, mxy, myy, mrr, rx, ry):
    """Largest mobility of a member's centre at rho = (rx, ry) from the centre of mobility
    along any in-plane direction n: g^T M g, g = (n, rho x n), the top eigenvalue of
    M_tt + Mrr [rho_y^2, -rho_x rho_y; -rho_x rho_y, rho_x^2].  A rigid rotation turns M_tt
    and rho together, so the bound is the same in every frame."""
    a, off, d = mxx + mrr * ry * ry, mxy - mrr * rx * ry, myy + mrr * rx * rx
    return 0.5 * (a + d) + math.sqrt(0.25 * (a - d) ** 2 + off * off)


@numba.njit(cache=True)
def _store(b, x, y, r, c, members, mu):
    """Compute cluster c's mobility at the members' positions and keep it in the frame of
    this moment: tensor, centre of mobility and reference member offsets from member c."""
    mxx, mxy, myy, mrr, px, py = cluster_mobility(x[members], y[members], b.radius[members], mu)
    far, far_sq = members[0], -1.0
    for k in members:
        d_sq = (x[k] - x[c]) ** 2 + (y[k] - y[c]) ** 2
        if d_sq > far_sq:
            far, far_sq = k, d_sq
    r.hbody[c, 0], r.hbody[c, 1], r.hbody[c, 2], r.hbody[c, 3] = mxx, mxy, myy, mrr
    r.hbody[c, 4], r.hbody[c, 5] = px - x[c], py - y[c]
    r.hbody[c, 6], r.hbody[c, 7] = x[far] - x[c], y[far] - y[c]
    r.href[c] = far
    for k in members:  # the members' mobility bounds, which rotate with the body unchanged
        r.hbound[k] = _contact_bound(mxx, mxy, myy, mrr, x[k] - px, y[k] - py)


@numba.njit(cache=True, inline="always")
def _lab_frame(mxx, mxy, myy, mrr, ex, ey, fx, fy):
    """A cluster's stored tensor (mxx, mxy, myy, mrr) rotated from its stored reference
    direction (ex, ey) to the present one (fx, fy): lab (Mxx, Mxy, Myy, Mrr) and the
    rotation's (cos, sin)."""
    norm = math.sqrt((ex * ex + ey * ey) * (fx * fx + fy * fy))
    cs, sn = (ex * fx + ey * fy) / norm, (ex * fy - ey * fx) / norm
    # R M R^T, R = [[cs, -sn], [sn, cs]]
    lxx = cs * cs * mxx - 2.0 * cs * sn * mxy + sn * sn * myy
    lxy = cs * sn * (mxx - myy) + (cs * cs - sn * sn) * mxy
    lyy = sn * sn * mxx + 2.0 * cs * sn * mxy + cs * cs * myy
    return lxx, lxy, lyy, mrr, cs, sn


@numba.njit(cache=True)
def kirkwood_riseman_geometry(b, x, y, r):
    """After the free-draining geometry (:func:`claysed.engine.clusters.cluster_geometry`):
    for every mobile cluster of two or more members, its Kirkwood-Riseman mobility in the
    lab frame (recomputed when its membership changed; the stored one rotated from its
    reference member's present direction), its centre of mobility as the drag centre, and
    the members' contact-point mobility bounds from that tensor."""
    label, mobile, zeta, radius = b.label, b.mobile, b.zeta, b.radius  # (out of the records once:
    hsig, hbody, hlab, href, cx, cy, mobility = r.hsig, r.hbody, r.hlab, r.href, r.cx, r.cy, r.mobility  # ARCHITECTURE.md)
    hbound = r.hbound
    order, first = _members(label, r)
    for c in range(x.size):
        count = first[c + 1] - first[c]
        if label[c] != c or count < 2 or not mobile[c]:
            hsig[c, 0] = 0 if count < 2 else hsig[c, 0]
            continue
        lo, hi = first[c], first[c + 1]  # (indices, not a slice: a view per cluster costs a reference count)
        total, squares = 0, 0
        for m in range(lo, hi):
            total += order[m]
            squares += order[m] * order[m]
        if hsig[c, 0] != count or hsig[c, 1] != total or hsig[c, 2] != squares:
            _store(b, x, y, r, c, order[lo:hi], zeta[c] / (6.0 * math.pi * radius[c]))
            hsig[c, 0], hsig[c, 1], hsig[c, 2] = count, total, squares
        mxx, mxy, myy, mrr, cs, sn = _lab_frame(hbody[c, 0], hbody[c, 1], hbody[c, 2], hbody[c, 3], hbody[c, 6],
                                                hbody[c, 7], x[href[c]] - x[c], y[href[c]] - y[c])
        hlab[c, 0], hlab[c, 1], hlab[c, 2], hlab[c, 3] = mxx, mxy, myy, mrr
        ox, oy = hbody[c, 4], hbody[c, 5]  # the centre of mobility, from the label member
        cx[c] = x[c] + cs * ox - sn * oy
        cy[c] = y[c] + sn * ox + cs * oy
        for m in range(lo, hi):  # (each member's, from the stored frame: _contact_bound)
            mobility[order[m]] = hbound[order[m]]


@numba.njit(cache=True)
def kirkwood_riseman_rates(b, r):
    """Net force and torque (r.cfx, r.cfy, r.ctq about the centre of mobility) of every
    cluster with a stored tensor turned into its rates, kept in effective-force form."""
    label, mobile, hsig, hlab, czeta, cxi = b.label, b.mobile, r.hsig, r.hlab, r.czeta, r.cxi
    cfx, cfy, ctq = r.cfx, r.cfy, r.ctq
    for c in range(label.size):
        if label[c] != c or hsig[c, 0] < 2 or not mobile[c]:
            continue
        fx, fy = cfx[c], cfy[c]
        cfx[c] = czeta[c] * (hlab[c, 0] * fx + hlab[c, 1] * fy)
        cfy[c] = czeta[c] * (hlab[c, 1] * fx + hlab[c, 2] * fy)
        ctq[c] = cxi[c] * hlab[c, 3] * ctq[c]


@numba.njit(cache=True, inline="always")
def kirkwood_riseman_noise(mxx, mxy, myy, mrr, kT, dt, n1, n2, n3):
    """Brownian displacement (x, y, angle) of a cluster's centre of mobility with
    covariance 2 kT dt M, M its lab-frame tensor (r.hlab[c]): the Cholesky factor of the
    2x2 translation block times (n1, n2), and sqrt(2 kT dt Mrr) n3 (no coupling about the
    centre of mobility)."""
    s = math.sqrt(2.0 * kT * dt)
    l11 = math.sqrt(mxx)
    l21 = mxy / l11
    l22 = math.sqrt(max(myy - l21 * l21, 0.0))
    return s * l11 * n1, s * (l21 * n1 + l22 * n2), s * math.sqrt(mrr) * n3


# ----------------------------------------------------------------------------------------
# Honig lubrication of listed pairs: the pair dashpot system, gathered, then swept
#
# Cost (docs/engine.md, "Cost"): the per-pair helpers take plain floats only.  A Numba call
# that receives a record of arrays (Bodies, Rigid, Params) or arrays pays reference-count
# updates of every array in it, and in the pair loop that was 0.4 us a pair.  So the system
# is gathered once per solve into flat rows (Neighbours.dash: each pair's normal, lever
# arms, the clusters' velocity responses, m, beta), and each Gauss-Seidel sweep
# (:func:`_dashpot_pass`) reads only those rows and the clusters' rates.

# Mobility kinds per cluster root in the table of :func:`_mobilities`
_DEPOSITED, _FREE, _TENSOR = -1.0, 0.0, 1.0


@numba.njit(cache=True, inline="always")
def _beta_terms(gap, r1, r2, cutoff):
    """(beta, d(1/beta)/dgap (1/m), 1/beta) of :func:`lubrication_beta`, the slope in
    closed form: below the taper -(N' D - N D') (du/dh) / N^2 for the Honig fit
    beta(u) = N / D, in the taper the fit's derivative times the taper's plus the taper's
    own slope; 0 below the gap floor, where beta is held constant.  beta has the bits of
    lubrication_beta.  (Inlined, with four divisions below the taper: the Brownian gather
    calls it for every lubricated pair of every step.)"""
    h = max(gap, GAP_FLOOR)
    u = h * (r1 + r2) / (2.0 * r1 * r2)  # h / a_h, as honig_beta
    num, den = 6.0 * u * u + 13.0 * u + 2.0, 6.0 * u * u + 4.0 * u
    beta = num / den
    # N' D - N D' with N' = 12 u + 13, D' = 12 u + 4; du/dh = (r1 + r2) / (2 r1 r2)
    dnum = ((12.0 * u + 13.0) * den - num * (12.0 * u + 4.0)) * (r1 + r2) if gap > GAP_FLOOR else 0.0
    if gap <= TAPER_START * cutoff:  # (s <= 0 below, without its division)
        return beta, -dnum / (2.0 * r1 * r2 * num * num), 1.0 / beta
    s = (gap - TAPER_START * cutoff) / ((1.0 - TAPER_START) * cutoff)
    if s >= 1.0:
        return 1.0, 0.0, 1.0
    dbeta = dnum / (2.0 * r1 * r2 * den * den)
    keep = 1.0 - s * s * (3.0 - 2.0 * s)
    tapered = 1.0 + (beta - 1.0) * keep
    dtapered = dbeta * keep - (beta - 1.0) * 6.0 * s * (1.0 - s) / ((1.0 - TAPER_START) * cutoff)
    inverse = 1.0 / tapered
    return tapered, -dtapered * inverse * inverse, inverse


@numba.njit(cache=True)
def beta_and_slope(gap, r1, r2, cutoff):
    """(beta, d(1/beta)/dgap (1/m)) of :func:`lubrication_beta` (:func:`_beta_terms`)."""
    beta, slope, _ = _beta_terms(gap, r1, r2, cutoff)
    return beta, slope


@numba.njit(cache=True)
def _mobilities(b, r):
    """Per cluster root c, a row (kind, a, b, c, d) of r.hmob (returned): _DEPOSITED (zeros);
    _FREE with the free-draining mobility (1/czeta, 0, 1/czeta, 1/cxi); _TENSOR with its
    Kirkwood-Riseman tensor (Mxx, Mxy, Myy, Mrr) in the lab frame.  Rows of particles that
    are not roots are left as they are: the sweep reads roots only."""
    n, label, mobile, hon, hsig, hlab, czeta, cxi = b.x.size, b.label, b.mobile, r.hon[0], r.hsig, r.hlab, r.czeta, r.cxi
    mob = r.hmob
    for c in range(n):
        if label[c] != c:
            continue
        if not mobile[c]:
            mob[c, 0], mob[c, 1], mob[c, 2], mob[c, 3], mob[c, 4] = _DEPOSITED, 0.0, 0.0, 0.0, 0.0
        elif hon and hsig[c, 0] >= 2:
            mob[c, 0], mob[c, 1], mob[c, 2], mob[c, 3], mob[c, 4] = _TENSOR, hlab[c, 0], hlab[c, 1], hlab[c, 2], hlab[c, 3]
        else:
            mob[c, 0], mob[c, 1], mob[c, 2], mob[c, 3], mob[c, 4] = _FREE, 1.0 / czeta[c], 0.0, 1.0 / czeta[c], 1.0 / cxi[c]
    return mob


@numba.njit(cache=True, inline="always")
def _times(m1, m2, m3, m4, fx, fy, tq):
    """A cluster's rates (vx, vy, omega) under force (fx, fy) and torque tq about its drag
    centre, from its row's m1..m4 of :func:`_mobilities`: a symmetric tensor times (fx, fy)
    and m4 tq for every kind (a deposited row is zeros; a free one has m2 = 0)."""
    return m1 * fx + m2 * fy, m2 * fx + m3 * fy, m4 * tq


@numba.njit(cache=True, inline="always")
def _responses(xi, yi, ci_x, ci_y, xj, yj, cj_x, cj_y, nx, ny, i1, i2, i3, i4, j1, j2, j3, j4):
    """A pair's normal Jacobian and responses, from floats only: the lever arms' n
    components ai, aj (rho x n) of member i at (xi, yi) and j about their clusters' drag
    centres, the velocity responses (vx, vy, omega) of i's and j's cluster (mobility rows
    m1..m4 of :func:`_mobilities`) to a unit force along n at the member, and the
    pair's normal mobility m.  Returns (ai, aj, vix, viy, wi, vjx, vjy, wj, m)."""
    ai, aj = (xi - ci_x) * ny - (yi - ci_y) * nx, (xj - cj_x) * ny - (yj - cj_y) * nx
    vix, viy, wi = _times(i1, i2, i3, i4, nx, ny, ai)
    vjx, vjy, wj = _times(j1, j2, j3, j4, nx, ny, aj)
    return ai, aj, vix, viy, wi, vjx, vjy, wj, vix * nx + viy * ny + wi * ai + vjx * nx + vjy * ny + wj * aj


# columns of Neighbours.dash, one row per pair of the dashpot system (_dashpot_system,
# _kick_system): the unit normal, the lever arms' n components (rho x n) of i and j, the
# velocity responses (vx, vy, omega) of i's and j's cluster to a unit force along n at the
# member, the pair's normal mobility m, (1 - 1/beta) / m, 1/beta, d(1/beta)/dgap (in
# Brownian mode: the pair's divergence drift impulse), its own-force rate term (nl.lub
# LUB_RATE; NaN for a secondary bond, which leaves the step control) and its dashpot force f
# (on j along n)
D_NX, D_NY, D_AI, D_AJ, D_RI, D_RJ, D_M, D_GAIN, D_KEEP, D_SLOPE, D_RATE, D_F = 0, 1, 2, 3, 4, 7, 10, 11, 12, 13, 14, 15
D_FLOOR = D_RATE  # Brownian mode (no step control): the pair's thermal rms relative normal displacement
# column of Neighbours.dashc after a pair's clusters (of i, of j) and its list index: in
# Brownian mode, the key i n + j of its Brownian force's draw (_kick_system)
DC_KEY = 3


@numba.njit(cache=True)
def _kick_system(b, x, y, r, nl, p, mob, ux, uy, om, kT_dt, step):
    """Brownian mode: the dashpot system of :func:`lubricate_kicks` into nl.dash rows
    0..count-1 and nl.dashc, in list order, as :func:`_dashpot_system` (D_* columns; forces
    from 0), over the listed pairs of two clusters, not both deposited, with
    inner_gap <= gap < cutoff and beta > 1, geometry computed at (x, y).  Each pair's
    Brownian force impulse sqrt(2 kT_dt (beta - 1) / m) N(0, 1) along n (stream
    rng.STREAM_LUBRICATION of pair i n + j at ``step``, dashc DC_KEY; drawn two pairs at a
    time) is applied to the displacements (ux, uy, om), its thermal rms relative normal
    displacement sqrt(2 kT_dt m / beta) goes in column D_FLOOR, for the sweeps' stopping
    rule, and its divergence drift kT_dt (d(1/beta)/dgap + (1/beta - 1)/dist) in column
    D_SLOPE, for :func:`_kick_divergence`.  Returns count."""
    start, idx, label, radius, cx, cy, gaps, dash, dashc = (nl.start, nl.idx, b.label, b.radius, r.cx, r.cy, nl.gap,
                                                            nl.dash, nl.dashc)
    count = 0
    for i in range(x.size):
        for t in range(start[i], start[i + 1]):
            if gaps[t] >= p.cutoff:
                continue
            j = idx[t]
            ci, cj = label[i], label[j]
            if ci == cj or (mob[ci, 0] == _DEPOSITED and mob[cj, 0] == _DEPOSITED):
                continue
            dx, dy = min_image(x[j] - x[i], p.box_w, p.periodic), min_image(y[j] - y[i], p.box_h, p.periodic_y)
            dist = math.sqrt(dx * dx + dy * dy)
            gap = dist - radius[i] - radius[j]
            if gap >= p.cutoff or gap < p.inner_gap:
                continue
            beta, slope, keep = _beta_terms(gap, radius[i], radius[j], p.cutoff)
            if beta == 1.0:  # (rounded to free draining at the taper's end)
                continue
            inverse_dist = 1.0 / dist
            nx, ny = dx * inverse_dist, dy * inverse_dist
            ai, aj, vix, viy, wi, vjx, vjy, wj, m = _responses(
                x[i], y[i], cx[ci], cy[ci], x[j], y[j], cx[cj], cy[cj], nx, ny,
                mob[ci, 1], mob[ci, 2], mob[ci, 3], mob[ci, 4], mob[cj, 1], mob[cj, 2], mob[cj, 3], mob[cj, 4])
            if m == 0.0:
                continue
            k, inverse_m = count, 1.0 / m
            dash[k, D_NX], dash[k, D_NY], dash[k, D_AI], dash[k, D_AJ], dash[k, D_M] = nx, ny, ai, aj, m
            dash[k, D_RI], dash[k, D_RI + 1], dash[k, D_RI + 2] = vix, viy, wi
            dash[k, D_RJ], dash[k, D_RJ + 1], dash[k, D_RJ + 2] = vjx, vjy, wj
            dash[k, D_GAIN], dash[k, D_KEEP], dash[k, D_FLOOR] = (1.0 - keep) * inverse_m, keep, math.sqrt(
                2.0 * kT_dt * m * keep)
            dash[k, D_SLOPE] = kT_dt * (slope + (keep - 1.0) * inverse_dist)
            dash[k, D_F] = math.sqrt(2.0 * kT_dt * (beta - 1.0) * inverse_m)  # (the force's amplitude, until drawn)
            dashc[k, 0], dashc[k, 1], dashc[k, 2], dashc[k, DC_KEY] = ci, cj, t, i * x.size + j
            count += 1
    for k in range(0, count, 2):  # the forces, two pairs' Philox blocks at a time (the last maybe twice)
        last = min(k + 1, count - 1)
        g0, g1 = normal_of_two(p.seed, step, dashc[k, DC_KEY], dashc[last, DC_KEY], STREAM_LUBRICATION)
        for kk in range(k, last + 1):
            ci, cj, f = dashc[kk, 0], dashc[kk, 1], dash[kk, D_F] * (g0 if kk == k else g1)
            dash[kk, D_F] = 0.0
            ux[cj], uy[cj], om[cj] = ux[cj] + dash[kk, D_RJ] * f, uy[cj] + dash[kk, D_RJ + 1] * f, om[cj] + dash[kk, D_RJ + 2] * f
            ux[ci], uy[ci], om[ci] = ux[ci] - dash[kk, D_RI] * f, uy[ci] - dash[kk, D_RI + 1] * f, om[ci] - dash[kk, D_RI + 2] * f
    return count


@numba.njit(cache=True)
def _kick_divergence(dash, dashc, count, ux, uy, om):
    """Each pair of the solved :func:`_kick_system` gets its divergence drift: a force
    impulse D_SLOPE along n on j (minus on i), which changes its relative normal
    displacement by m D_SLOPE."""
    for k in range(count):
        ci, cj, f = dashc[k, 0], dashc[k, 1], dash[k, D_SLOPE]
        ux[cj], uy[cj], om[cj] = ux[cj] + dash[k, D_RJ] * f, uy[cj] + dash[k, D_RJ + 1] * f, om[cj] + dash[k, D_RJ + 2] * f
        ux[ci], uy[ci], om[ci] = ux[ci] - dash[k, D_RI] * f, uy[ci] - dash[k, D_RI + 1] * f, om[ci] - dash[k, D_RI + 2] * f


@numba.njit(cache=True)
def _dashpot_system(b, x, y, r, nl, p, mob, ux, uy, om):
    """Deterministic mode: the pairs of the dashpot system of :func:`lubricate` into
    nl.dash rows 0..count-1 (D_* columns) and nl.dashc (cluster of i, of j, list index t),
    in list order: the listed pairs of two clusters, not both deposited, with gap < cutoff
    and beta > 1, geometry from the pair pass at (x, y) (nl.lub).  Each starts from the
    force it had when the list last solved (nl.lub LUB_FORCE, 0 after a build), applied to
    the rates (ux, uy, om).  Returns (count, the largest |LUB_RATE| of the pairs at beta = 1,
    which have no dashpot)."""
    start, idx, label, cx, cy, gaps, capture, lub, dash, dashc = (nl.start, nl.idx, b.label, r.cx, r.cy, nl.gap,
                                                                  nl.capture, nl.lub, nl.dash, nl.dashc)
    count, largest = 0, 0.0
    for i in range(x.size):
        for t in range(start[i], start[i + 1]):
            if gaps[t] >= p.cutoff:
                continue
            j = idx[t]
            ci, cj = label[i], label[j]
            if ci == cj or (mob[ci, 0] == _DEPOSITED and mob[cj, 0] == _DEPOSITED):
                continue
            rated = capture[t] != CAPTURE_SECONDARY
            if lub[t, LUB_BETA] == 1.0:  # (rounded to free draining at the taper's end)
                largest = max(largest, abs(lub[t, LUB_RATE])) if rated else largest
                continue
            dist = lub[t, LUB_DIST]
            nx, ny = min_image(x[j] - x[i], p.box_w, p.periodic) / dist, min_image(y[j] - y[i], p.box_h, p.periodic_y) / dist
            ai, aj, vix, viy, wi, vjx, vjy, wj, m = _responses(
                x[i], y[i], cx[ci], cy[ci], x[j], y[j], cx[cj], cy[cj], nx, ny,
                mob[ci, 1], mob[ci, 2], mob[ci, 3], mob[ci, 4], mob[cj, 1], mob[cj, 2], mob[cj, 3], mob[cj, 4])
            if m == 0.0:
                continue
            k, f, keep = count, lub[t, LUB_FORCE], 1.0 / lub[t, LUB_BETA]
            dash[k, D_NX], dash[k, D_NY], dash[k, D_AI], dash[k, D_AJ], dash[k, D_M] = nx, ny, ai, aj, m
            dash[k, D_RI], dash[k, D_RI + 1], dash[k, D_RI + 2] = vix, viy, wi
            dash[k, D_RJ], dash[k, D_RJ + 1], dash[k, D_RJ + 2] = vjx, vjy, wj
            dash[k, D_GAIN], dash[k, D_KEEP], dash[k, D_SLOPE], dash[k, D_F] = (1.0 - keep) / m, keep, lub[t, LUB_DBETA], f
            dash[k, D_RATE] = lub[t, LUB_RATE] if rated else np.nan
            dashc[count, 0], dashc[count, 1], dashc[count, 2] = ci, cj, t
            ux[cj], uy[cj], om[cj] = ux[cj] + vjx * f, uy[cj] + vjy * f, om[cj] + wj * f
            ux[ci], uy[ci], om[ci] = ux[ci] - vix * f, uy[ci] - viy * f, om[ci] - wi * f
            count += 1
    return count, largest


@numba.njit(cache=True)
def _dashpot_pass(dash, dashc, count, ux, uy, om, tolerance, floored):
    """One Gauss-Seidel sweep of rows 0..count-1 (of :func:`_dashpot_system` or
    :func:`_kick_system`) over the rates (ux, uy, om): each pair's force becomes the one
    that leaves it w_own / beta, w_own its relative normal velocity without its own
    dashpot, given the other pairs' current forces.  The rows are taken from the two halves
    in turn (k = 0, h, 1, h + 1, ...): pairs of one row of the list share a cluster, and
    each waits for the last one's update, while two halves give two independent chains.
    Returns whether some pair's relative normal velocity changed by more than ``tolerance``
    of its new value |w_own| / beta (``floored``: of at least the pair's D_FLOOR), |m df|."""
    moving, half = False, (count + 1) >> 1
    for kk in range(count):
        k = (kk >> 1) + (kk & 1) * half
        ci, cj = dashc[k, 0], dashc[k, 1]
        nx, ny, m, old = dash[k, D_NX], dash[k, D_NY], dash[k, D_M], dash[k, D_F]
        w = (ux[cj] * nx + uy[cj] * ny + om[cj] * dash[k, D_AJ]) - (ux[ci] * nx + uy[ci] * ny + om[ci] * dash[k, D_AI])
        own = w - m * old
        df = -dash[k, D_GAIN] * own - old
        dash[k, D_F] = old + df
        ux[cj], uy[cj], om[cj] = ux[cj] + dash[k, D_RJ] * df, uy[cj] + dash[k, D_RJ + 1] * df, om[cj] + dash[k, D_RJ + 2] * df
        ux[ci], uy[ci], om[ci] = ux[ci] - dash[k, D_RI] * df, uy[ci] - dash[k, D_RI + 1] * df, om[ci] - dash[k, D_RI + 2] * df
        speed = abs(own) * dash[k, D_KEEP]  # the pair's new |w|
        if floored:
            speed = max(speed, dash[k, D_FLOOR])
        moving = moving or abs(m * df) > tolerance * speed
    return moving


@numba.njit(cache=True)
def _solve(nl, count, ux, uy, om, tolerance, floored, counters):
    """Gauss-Seidel sweeps of the dashpot system's rows 0..count-1 over the rates
    (ux, uy, om) until no pair changes by more than ``tolerance`` in a sweep, or
    SWEEP_LIMIT sweeps; counters C_LUB_SWEEPS and C_LUB_UNCONVERGED count them."""
    sweeps, moving = 0, count > 0
    while moving and sweeps < SWEEP_LIMIT:
        moving = _dashpot_pass(nl.dash, nl.dashc, count, ux, uy, om, tolerance, floored)
        sweeps += 1
    counters[C_LUB_SWEEPS] += sweeps
    counters[C_LUB_UNCONVERGED] += moving


@numba.njit(cache=True)
def _dashpot_rates(dash, dashc, count, lub, ux, uy, om):
    """The largest step rate |LUB_RATE + w_own d(1/beta)/dgap| of the solved system's pairs
    not bonded secondarily (w_own: the pair's relative normal velocity without its own
    dashpot); each pair's force is kept in nl.lub (LUB_FORCE) as the next solve's start."""
    largest = 0.0
    for k in range(count):
        ci, cj, nx, ny = dashc[k, 0], dashc[k, 1], dash[k, D_NX], dash[k, D_NY]
        w = (ux[cj] * nx + uy[cj] * ny + om[cj] * dash[k, D_AJ]) - (ux[ci] * nx + uy[ci] * ny + om[ci] * dash[k, D_AI])
        lub[dashc[k, 2], LUB_FORCE] = dash[k, D_F]
        rate = dash[k, D_RATE]
        if rate == rate:  # d(w / beta)/dgap: the own force through M F' / beta, beta's change through w
            largest = max(largest, abs(rate + (w - dash[k, D_M] * dash[k, D_F]) * dash[k, D_SLOPE]))
    return largest


@numba.njit(cache=True)
def _rates(b, r, singletons):
    """Per cluster root: (vx, vy, omega) from the effective-force rates (zero when
    deposited), in the rows of r.hrate (returned).  Entries of particles that are not roots
    are left as they are: the sweeps read roots only."""
    n, label, mobile, cfx, cfy, ctq, czeta, cxi = b.x.size, b.label, b.mobile, r.cfx, r.cfy, r.ctq, r.czeta, r.cxi
    ux, uy, om = r.hrate[0], r.hrate[1], r.hrate[2]
    for c in range(n):
        if label[c] != c:
            continue
        if mobile[c]:
            ux[c] = cfx[c] / czeta[c]
            uy[c] = cfy[c] / czeta[c]
            om[c] = 0.0 if singletons else ctq[c] / cxi[c]
        else:
            ux[c], uy[c], om[c] = 0.0, 0.0, 0.0
    return ux, uy, om


@numba.njit(cache=True)
def lubricate(b, x, y, r, nl, p, singletons, counters):
    """Deterministic mode: the rates in r (effective-force form) become those of the
    clusters with a dashpot on every listed pair of two clusters, not both deposited, with
    gap < cutoff: an equal and opposite force along the pair's line of centres of
    coefficient (beta - 1) / m, m the pair's normal mobility (for two bodies exactly the
    Honig relative mobility, w -> w / beta).  The dashpot system
    (R + sum_p (beta_p - 1) / m_p g_p g_p^T) U = F is solved by Gauss-Seidel sweeps over the
    pairs, each from the forces of the list's last solve, until no pair's relative normal
    velocity changes by more than SWEEP_TOLERANCE of itself in a sweep (at most SWEEP_LIMIT
    sweeps; counters C_LUB_SWEEPS and C_LUB_UNCONVERGED count them).  Returns the largest
    step rate of a lubricated pair, secondary bonds left out: |d(w / beta)/dgap| =
    |m dF/dgap / beta + w d(1/beta)/dgap|, the derivative of its lubricated closing speed with
    respect to its gap, with w its relative normal velocity without its own dashpot (the
    first term is nl.lub[t, LUB_RATE], left by the pair-force pass at these positions, which
    leaves these pairs out of its own largest rate).  A single sweep (until session 11) is
    not the solution: a far pair swept before a near-contact one took a large share of the
    contact's force-driven velocity, and could stop or reverse the near pair's approach."""
    ux, uy, om = _rates(b, r, singletons)
    mob = _mobilities(b, r)
    count, largest = _dashpot_system(b, x, y, r, nl, p, mob, ux, uy, om)
    _solve(nl, count, ux, uy, om, SWEEP_TOLERANCE, False, counters)
    largest = max(largest, _dashpot_rates(nl.dash, nl.dashc, count, nl.lub, ux, uy, om))
    label, mobile, cfx, cfy, ctq, czeta, cxi = b.label, b.mobile, r.cfx, r.cfy, r.ctq, r.czeta, r.cxi
    for c in range(x.size):
        if label[c] == c and mobile[c]:
            cfx[c] = czeta[c] * ux[c]
            cfy[c] = czeta[c] * uy[c]
            ctq[c] = 0.0 if singletons else cxi[c] * om[c]
    return largest


@numba.njit(cache=True)
def lubricate_kicks(b, p, w, nl, dt, step, singletons, counters):
    """Brownian mode: the step's displacements (w.rig_p.cfx, cfy, ctq per cluster: the
    free-draining drift from the rates in w.rig plus its noise) become those of the
    clusters with the dashpots of :func:`lubricate` on every listed pair with
    inner_gap <= gap < cutoff.  To the free kick X0 each pair adds its Brownian force
    impulse, of variance 2 kT dt c_p (c_p = (beta_p - 1) / m_p, along n), and the dashpot
    system (R + sum_p c_p g_p g_p^T) X = R X0 is solved by the Gauss-Seidel sweeps of
    :func:`lubricate` (from zero forces) until no pair's relative normal displacement changes
    by more than KICK_TOLERANCE of the larger of itself and its thermal rms.  The drift is
    then M_lub F dt and the noise has covariance 2 kT dt M_lub,
    M_lub = (R + sum_p c_p g_p g_p^T)^-1, with no square root of it to take (Ball & Melrose
    1997).  Each pair then adds the divergence drift
    kT dt m [d(1/beta)/dr + (1/beta - 1)/r] along n (exact for two bodies, superposed for
    more).  For two bodies this is the Euler-Maruyama step of the Honig relative mobility:
    relative normal drift / beta, noise variance 2 (D_i + D_j) dt / beta."""
    r, q = w.rig, w.rig_p
    n, label, mobile, sx, sy, turn = b.x.size, b.label, b.mobile, q.cfx, q.cfy, q.ctq
    ux, uy, om = r.hrate[0], r.hrate[1], r.hrate[2]
    for c in range(n):
        if label[c] == c:
            ux[c], uy[c], om[c] = (sx[c], sy[c], 0.0 if singletons else turn[c]) if mobile[c] else (0.0, 0.0, 0.0)
    mob = _mobilities(b, r)
    count = _kick_system(b, b.x, b.y, r, nl, p, mob, ux, uy, om, p.kT * dt, step)
    _solve(nl, count, ux, uy, om, KICK_TOLERANCE, True, counters)
    _kick_divergence(nl.dash, nl.dashc, count, ux, uy, om)
    for c in range(n):
        if label[c] == c and mobile[c]:
            sx[c], sy[c] = ux[c], uy[c]
            turn[c] = 0.0 if singletons else om[c]


@numba.njit(cache=True)
def lubricated_rate(gap, f, slope, r1, r2, mobility, cutoff):
    """(bond rate, step rate (1/s), beta, d(1/beta)/dgap (1/m)) of a lubricated pair at
    ``gap`` with pair force ``f``, its slope ``slope`` = dF/dgap and summed mobility bound
    ``mobility``.  Its gap moves at w/beta, w = mobility F + the rest (gravity, other
    pairs), so its relaxation rate is
    d(w/beta)/dgap = mobility dF/dgap / beta + w d(1/beta)/dgap.  The step rate is the
    size of the first term: :func:`lubricate` adds the second, signed, from the pair's
    actual w.  The bond rate, which the secondary-bond rule compares with
    secondary_bond_rate, bounds both by the pair's own force: mobility (|dF/dgap|/beta +
    |F| |d(1/beta)/dgap|)."""
    beta, inverse_slope = beta_and_slope(gap, r1, r2, cutoff)
    step = mobility * abs(slope) / beta
    return mobility * (abs(slope) / beta + abs(f) * abs(inverse_slope)), step, beta, inverse_slope
