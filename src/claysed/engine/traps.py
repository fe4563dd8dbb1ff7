"""Reversible bonds for a potential well inside the inner zone (Brownian mode).

The inner zone [capture gap h_a, inner gap h_q] is where the step cannot resolve the pair
force (:mod:`claysed.engine.barrier`).  When it holds a well, a secondary minimum behind a
barrier of at least ``WELL_MIN_BARRIER`` kT on each side (at high ionic strength the
secondary minimum lies a few nanometres out), a pair that reaches it stays there for a
time the run must represent.  The radial problem (docs/engine.md, "Brownian mode";
../shared/BROWNIAN.md section 2) with g = exp(U/kT) / (r D) and G(x, y) = int_x^y g gives,
for a pair that has just reached h_q, with its well bottom at h_w < h_q:

* it reaches h_w before the release gap h_out with p_visit = G(h_q, h_out) / G(h_w, h_out);
  otherwise it escapes (put at h_out, as without a well);
* from h_w it leaves after a time with mean tau (the mean first-passage time to h_a or
  h_out), into the primary minimum with p_fall = G(h_w, h_out) / G(h_a, h_out), else out.

p_visit * p_fall is the zone's capture probability from h_q, so the outcome is the same as
the instantaneous decision.  What the well adds is the time: the pair is held rigidly at
h_w by a **trap bond** (its two clusters move as one) for an exponential time of mean tau,
drawn when it forms; then the bond breaks, the cluster splits, and the pair falls into its
primary minimum (a permanent bond) or is put at h_out.  Exact in the limit of a deep well
(barrier >> kT: the exit is memoryless and independent of the residence time), with the
well's width small against the particles and with the pair's relative diffusivity D at the
bond's formation.  A well with tau below one step is not worth holding: the decision is then
instantaneous.

Clusters: ``core`` labels the permanently bonded groups (primary bonds); a cluster is a set
of cores joined by trap bonds, which is what a split needs (the cores reachable from one
side of the broken bond).  The trap bonds and the cores travel in checkpoints.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from claysed.engine.barrier import log_add, log_zone_integral
from claysed.engine.hydro import lubrication_beta
from claysed.engine.laws import net_pair_energy

WELL_MIN_BARRIER = 1.0  # kT: a minimum behind less on either side is not a well (plain diffusion leaves it)
_COARSE = 96  # geometric nodes on [h_a, h_q] that look for a well (then refined: _extremum)
_COARSE_OUT = 8  # and on [h_q, h_out] (the outer barrier's side)
_SLACK = 0.05  # kT: coarse barriers this much below WELL_MIN_BARRIER are still refined
_GOLDEN = 60  # golden-section steps: the bracket of two coarse cells shrinks by 0.618^60 ~ 3e-13
_NODES = 800  # geometric nodes on each of [h_a, h_w] and [h_w, h_out] for the exit time
NO_WELL = (-1.0, 0.0, 0.0, 0.0)
FATE_ESCAPE, FATE_FALL = 0, 1


class Traps(NamedTuple):
    """Trap bonds (at most N - 1 at a time) and the permanently bonded groups."""

    core: np.ndarray  # int64[N]: permanent group label (lowest member)
    i: np.ndarray  # int64[N]: trap bond k joins particles i[k] and j[k]
    j: np.ndarray
    release: np.ndarray  # float64[N], s: when bond k breaks (inf: never within any run)
    fate: np.ndarray  # int8[N]: FATE_FALL (into the primary minimum) or FATE_ESCAPE
    count: np.ndarray  # int64[1]: number of trap bonds


def new_traps(label: np.ndarray) -> Traps:
    n = label.size
    return Traps(label.astype(np.int64).copy(), np.zeros(n, np.int64), np.zeros(n, np.int64), np.full(n, np.inf),
                 np.zeros(n, np.int8), np.zeros(1, np.int64))


@numba.njit(cache=True)
def _energies(r1, r2, psi1, psi2, p, lo, mid, hi, n_in, n_out):
    """Gap nodes, geometric on [lo, mid] (n_in intervals) and on [mid, hi] (n_out; mid is
    node n_in), and U/kT at them."""
    h, u = np.empty(n_in + n_out + 1), np.empty(n_in + n_out + 1)
    for k in range(n_in + n_out + 1):
        a, b, m, n = (lo, mid, k, n_in) if k <= n_in else (mid, hi, k - n_in, n_out)
        h[k] = a * (b / a) ** (m / n) if m < n else b
        u[k] = net_pair_energy(h[k], r1, r2, psi1, psi2, p) / p.kT
    return h, u


@numba.njit(cache=True)
def _well_node(h, u, q, barrier):
    """Node of the deepest minimum below node q (the inner gap) with ``barrier`` kT on
    both sides within the zone (-1: none)."""
    best = -1
    for k in range(1, q):
        if not (u[k] < u[k - 1] and u[k] <= u[k + 1]):
            continue
        if u[:k].max() - u[k] >= barrier and u[k + 1:].max() - u[k] >= barrier:
            if best < 0 or u[k] < u[best]:
                best = k
    return best


@numba.njit(cache=True)
def _extremum(lo, hi, sign, r1, r2, psi1, psi2, p):
    """(gap, U/kT) of the minimum of sign U on [lo, hi] (sign -1: the maximum) by golden
    section on the log-gap; the bracket must hold a single extremum."""
    a, b, g = math.log(lo), math.log(hi), 0.5 * (math.sqrt(5.0) - 1.0)
    c, d = b - g * (b - a), a + g * (b - a)
    fc = sign * net_pair_energy(math.exp(c), r1, r2, psi1, psi2, p)
    fd = sign * net_pair_energy(math.exp(d), r1, r2, psi1, psi2, p)
    for _ in range(_GOLDEN):
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = sign * net_pair_energy(math.exp(c), r1, r2, psi1, psi2, p)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = sign * net_pair_energy(math.exp(d), r1, r2, psi1, psi2, p)
    s = c if fc <= fd else d
    return math.exp(s), sign * min(fc, fd) / p.kT


@numba.njit(cache=True)
def _top(h, u, lo, hi, r1, r2, psi1, psi2, p):
    """Largest U/kT over the gaps of nodes lo..hi, refined between the neighbours of the
    largest node unless it is an end of the range."""
    k = lo + int(np.argmax(u[lo:hi + 1]))
    if k == lo or k == hi:
        return u[k]
    return max(u[k], _extremum(h[k - 1], h[k + 1], -1.0, r1, r2, psi1, psi2, p)[1])


@numba.njit(cache=True)
def _log_integral(h, f, lo, hi):
    """log of the trapezoid integral of exp(f) over nodes lo..hi (shifted: no overflow)."""
    m, total = f[lo:hi + 1].max(), 0.0
    for k in range(lo + 1, hi + 1):
        total += 0.5 * (math.exp(f[k] - m) + math.exp(f[k - 1] - m)) * (h[k] - h[k - 1])
    return m + math.log(total)


@numba.njit(cache=True)
def _mean(h, f, value, lo, hi):
    """Mean of ``value`` over nodes lo..hi weighted by exp(f) (trapezoid)."""
    m, num, den = f[lo:hi + 1].max(), 0.0, 0.0
    for k in range(lo + 1, hi + 1):
        a, b, dh = math.exp(f[k - 1] - m), math.exp(f[k] - m), h[k] - h[k - 1]
        num += 0.5 * (a * value[k - 1] + b * value[k]) * dh
        den += 0.5 * (a + b) * dh
    return num / den


@numba.njit(cache=True)
def _well_mass(h, u, rsum, w):
    """P(s) exp(U(h_w)/kT) at each node, P(s) = int_{h_w}^s r exp(-U/kT) (negative below h_w);
    exponents capped at 700 where the g weight makes the region irrelevant."""
    big_p = np.zeros(h.size)
    for k in range(w + 1, h.size):
        big_p[k] = big_p[k - 1] + 0.5 * ((rsum + h[k]) * math.exp(min(u[w] - u[k], 700.0))
                                         + (rsum + h[k - 1]) * math.exp(min(u[w] - u[k - 1], 700.0))) * (h[k] - h[k - 1])
    for k in range(w - 1, -1, -1):
        big_p[k] = big_p[k + 1] - 0.5 * ((rsum + h[k]) * math.exp(min(u[w] - u[k], 700.0))
                                         + (rsum + h[k + 1]) * math.exp(min(u[w] - u[k + 1], 700.0))) * (h[k + 1] - h[k])
    return big_p


@numba.njit(cache=True)
def _find_well(r1, r2, psi1, psi2, p):
    """(h_w, U(h_w)/kT) of the deepest minimum inside the inner gap behind
    WELL_MIN_BARRIER on both sides within the zone, or (-1, 0): coarse nodes find the
    candidate, golden section refines its bottom and the two barrier tops."""
    h, u = _energies(r1, r2, psi1, psi2, p, p.capture_gap, p.inner_gap, p.release_gap, _COARSE, _COARSE_OUT)
    k = _well_node(h, u, _COARSE, WELL_MIN_BARRIER - _SLACK)
    if k < 0:
        return -1.0, 0.0
    h_w, u_w = _extremum(h[k - 1], h[k + 1], 1.0, r1, r2, psi1, psi2, p)
    inner, outer = _top(h, u, 0, k - 1, r1, r2, psi1, psi2, p), _top(h, u, k + 1, h.size - 1, r1, r2, psi1, psi2, p)
    if min(inner, outer) - u_w < WELL_MIN_BARRIER:
        return -1.0, 0.0
    return h_w, u_w


@numba.njit(cache=True)
def well_of(r1, r2, psi1, psi2, p):
    """(h_w, p_visit, tau * D, p_fall) of a pair of radii r1, r2 and potentials psi1, psi2
    (m, 1, m^2, 1); NO_WELL (h_w < 0) without a well inside the inner gap.  tau * D: the
    mean exit time from h_w times the free-draining relative diffusivity D (divide by D
    for seconds; with physics.lubrication g carries the Honig factor, as in
    barrier.capture_probability), at most e^690 m^2.

    With g = exp(U/kT)/r, F = int_{h_a}^{h_w} g, R = int_{h_w}^{h_out} g and
    P(s) = int_{h_a}^s r exp(-U/kT), the exit time from h_w with both ends absorbing,
    T = int_{h_w}^{h_out} g (P - C) / D, C = int g P / (F + R), is rearranged to
    T D = F R / (F + R) (<P>_out - <P>_in), the g-weighted means of P outside and inside
    the well: each factor is computed in logs or as a ratio, so neither a barrier of
    hundreds of kT nor the cancellation of two near-equal integrals loses it.  P is
    counted from h_w (T does not depend on where P starts), so <P>_in < 0 < <P>_out and the
    primary side's huge exp(-U/kT) at h_a never meets the well's.  F, R and the
    probabilities by barrier.log_zone_integral (adaptive); the two means by the trapezoid
    rule on _NODES geometric nodes each side of h_w."""
    h_w, u_w = _find_well(r1, r2, psi1, psi2, p)
    if h_w < 0.0:
        return NO_WELL
    log_in = log_zone_integral(p.capture_gap, h_w, r1, r2, psi1, psi2, p)
    log_q = log_zone_integral(p.inner_gap, p.release_gap, r1, r2, psi1, psi2, p)
    log_out = log_add(log_zone_integral(h_w, p.inner_gap, r1, r2, psi1, psi2, p), log_q)
    p_visit = math.exp(log_q - log_out)
    p_fall = 1.0 / (1.0 + math.exp(min(log_in - log_out, 745.0)))
    h, u = _energies(r1, r2, psi1, psi2, p, p.capture_gap, h_w, p.release_gap, _NODES, _NODES)
    f = u - np.log(r1 + r2 + h)  # log g; with lubrication D(h) = D / beta(h), so g carries beta
    if p.lubrication:
        for k in range(h.size):
            f[k] += math.log(lubrication_beta(h[k], r1, r2, p.cutoff))
    big_p = _well_mass(h, u, r1 + r2, _NODES)
    spread = _mean(h, f, big_p, _NODES, h.size - 1) - _mean(h, f, big_p, 0, _NODES)  # > 0: P < 0 inside, > 0 outside
    log_harmonic = -max(-log_in, -log_out) - math.log1p(math.exp(-abs(log_in - log_out)))  # log F R / (F + R)
    log_tau_d = log_harmonic + math.log(max(spread, 1e-300)) - u[_NODES]
    return (h_w, p_visit, math.exp(min(log_tau_d, 690.0)), p_fall)


@numba.njit(cache=True)
def add_trap(t, i, j, release, fate):
    """Record a trap bond between particles i and j."""
    k = t.count[0]
    t.i[k], t.j[k], t.release[k], t.fate[k] = i, j, release, fate
    t.count[0] = k + 1


@numba.njit(cache=True)
def merge_cores(t, i, j):
    """Particles i and j are now permanently bonded: one core, labelled by the lower root."""
    core = t.core
    a, b = core[i], core[j]
    keep, gone = min(a, b), max(a, b)
    for k in range(core.size):
        if core[k] == gone:
            core[k] = keep


@numba.njit(cache=True)
def _side(label, t, start, c):
    """Members of cluster c reachable from particle ``start`` through its core and the
    remaining trap bonds (bool mask)."""
    core, n, ti, tj, count = t.core, label.size, t.i, t.j, t.count[0]
    side = np.zeros(n, np.bool_)
    for k in range(n):
        side[k] = core[k] == core[start]
    grown = True
    while grown:
        grown = False
        for e in range(count):
            a, b = ti[e], tj[e]
            if label[a] != c or side[a] == side[b]:
                continue
            new = core[b] if side[a] else core[a]
            for k in range(n):
                if core[k] == new:
                    side[k] = True
            grown = True
    return side


@numba.njit(cache=True)
def split(b, t, e):
    """Remove trap bond e and split its cluster in two: the part still joined to i[e]
    and the rest, each labelled by its lowest member, both mobile (a part resting on the
    floor deposits again at the next step)."""
    i, c = t.i[e], b.label[t.i[e]]
    last = t.count[0] - 1
    t.i[e], t.j[e], t.release[e], t.fate[e] = t.i[last], t.j[last], t.release[last], t.fate[last]
    t.count[0] = last
    label = b.label
    side = _side(label, t, i, c)
    low_in, low_out = -1, -1
    for k in range(label.size):
        if label[k] == c:
            if side[k] and low_in < 0:
                low_in = k
            elif not side[k] and low_out < 0:
                low_out = k
    for k in range(label.size):
        if label[k] == c:
            label[k] = low_in if side[k] else low_out
    b.mobile[low_in] = True
    b.mobile[low_out] = True
