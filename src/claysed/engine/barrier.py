"""Crossing the barrier in Brownian mode: the splitting probability of the radial problem.

Below the inner gap h_q the pair potential (barrier, primary minimum) varies over
angstroms to nanometres, far below what a Brownian step resolves.  A pair whose gap falls
below h_q in a step has, at that moment, first reached h_q (the step's own end point
inside is not trusted: its force was not resolved).  From h_q the radial coordinate r of
the pair diffuses in its potential U with relative diffusivity D along the line of
centres, and by the strong Markov property its fate is the splitting probability of the
1-D Smoluchowski problem (docs/engine.md, "Brownian mode"; ../shared/BROWNIAN.md section 2)

    P_capture = int_{h_q}^{h_out} g dh / int_{h_a}^{h_out} g dh,
    g(h) = exp(U(h)/kT) / (r^(n-1) D),  r = r_i + r_j + h,  n = 2 (motion in a plane),

of reaching the capture gap h_a (the primary minimum) before the release gap h_out.  A
captured pair falls into its primary minimum and bonds; an escaped one is put at h_out
(state.RELEASE_FACTOR h_q).
D is constant in free draining and cancels; with lubrication D(h) = (D1 + D2)/beta(h) and
g carries beta(h) (the same factor the Brownian step uses, :mod:`claysed.engine.hydro`).  Exact when the step resolves the motion
outside h_q and the excursion inside is short against the step (no well inside h_q:
:func:`check_inner_zone` refuses a run otherwise).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from claysed.engine.hydro import lubrication_beta
from claysed.engine.laws import net_pair_energy, net_pair_force
from claysed.engine.state import RELEASE_FACTOR

# Adaptive Gauss-Kronrod (7/15 points, QUADPACK's nodes) on s = log(gap).  The integrand
# exp(U/kT) of a barrier of hundreds of kT is a peak a tenth of a unit of s wide; elsewhere it
# is smooth or negligible.  A first look (_COARSE + 1 nodes) finds where the log-integrand is
# within _RELEVANT of its largest value; the first-pass panels are _PANELS equal ones over that
# range (widened by a coarse cell each side) and one panel for each remainder.  A panel is
# accepted when |K15 - G7| <= QUAD_RTOL times the first pass's estimate of the whole integral
# (K15's own error is far smaller than that difference for a smooth integrand), else halved,
# down to _MIN_WIDTH in s.
QUAD_RTOL = 1e-8
_PANELS = 4  # first-pass panels over the relevant range
_COARSE = 24  # intervals of the first look
_RELEVANT = 40.0  # the first look's range: log-integrand within this of its largest node
_SMOOTH = 0.5  # an integral over less than this (in s) starts from one panel, no first look
_MIN_WIDTH = 1e-6  # in s = log(gap): a panel is not halved further
_STACK = 64  # pending panels (depth-first halving: at most a few dozen)
_XGK = np.array([0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                 0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                 0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                 0.207784955007898467600689403773245, 0.0])
_WGK = np.array([0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                 0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                 0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                 0.204432940075298892414161999234649, 0.209482141084727828012999174891714])
_WG = np.array([0.0, 0.129484966168869693270611432679082, 0.0, 0.279705391489276667901467771423780,
                0.0, 0.381830050505118944950369775488975, 0.0, 0.417959183673469387755102040816327])


@numba.njit(cache=True, inline="always")
def log_g(s, r1, r2, psi1, psi2, p):
    """log of g(h) dh/ds = exp(U/kT) beta(h) h / (r1 + r2 + h) at h = exp(s) (beta = 1
    without lubrication: D(h) = (D1 + D2) / beta(h), so g carries beta)."""
    h = math.exp(s)
    v = net_pair_energy(h, r1, r2, psi1, psi2, p) / p.kT + s - math.log(r1 + r2 + h)
    if p.lubrication:
        v += math.log(lubrication_beta(h, r1, r2, p.cutoff))
    return v


@numba.njit(cache=True)
def _panel(a, b, r1, r2, psi1, psi2, p, vals):
    """One Gauss-Kronrod panel [a, b] in s: (m, K15, |K15 - G7|), both scaled by exp(-m),
    m the largest log-integrand on its nodes (``vals``: scratch of 15)."""
    c, half = 0.5 * (a + b), 0.5 * (b - a)
    for k in range(7):
        vals[2 * k] = log_g(c - half * _XGK[k], r1, r2, psi1, psi2, p)
        vals[2 * k + 1] = log_g(c + half * _XGK[k], r1, r2, psi1, psi2, p)
    vals[14] = log_g(c, r1, r2, psi1, psi2, p)
    m = vals.max()
    kron, gauss = _WGK[7] * math.exp(vals[14] - m), _WG[7] * math.exp(vals[14] - m)
    for k in range(7):
        pair = math.exp(vals[2 * k] - m) + math.exp(vals[2 * k + 1] - m)
        kron += _WGK[k] * pair
        gauss += _WG[k] * pair
    return m, kron * half, abs(kron - gauss) * half


@numba.njit(cache=True, inline="always")
def log_add(x, y):
    """log(exp(x) + exp(y)) without overflow."""
    if x == -np.inf:
        return y
    hi = max(x, y)
    return hi + math.log(math.exp(x - hi) + math.exp(y - hi))


@numba.njit(cache=True)
def _first_edges(a, b, r1, r2, psi1, psi2, p):
    """Edges (in s) of the first-pass panels on [a, b] (module notes)."""
    if b - a <= _SMOOTH:
        return np.array([a, b])
    ds = (b - a) / _COARSE
    phi = np.empty(_COARSE + 1)
    for k in range(_COARSE + 1):
        phi[k] = log_g(a + k * ds, r1, r2, psi1, psi2, p)
    keep = np.nonzero(phi >= phi.max() - _RELEVANT)[0]
    first, last = max(keep[0] - 1, 0), min(keep[-1] + 1, _COARSE)  # coarse nodes bounding the range
    lo, hi = a + first * ds, (a + last * ds) if last < _COARSE else b
    edges = [a, lo] if first > 0 else [a]
    for k in range(1, _PANELS):
        edges.append(lo + (hi - lo) * k / _PANELS)
    edges.append(hi)
    if last < _COARSE:
        edges.append(b)
    return np.array(edges)


@numba.njit(cache=True)
def log_zone_integral(lo, hi, r1, r2, psi1, psi2, p):
    """log of int_lo^hi exp(U/kT) beta(h) / (r1 + r2 + h) dh (0 < lo < hi, m) by adaptive
    Gauss-Kronrod on the log-gap (module notes): relative error well below QUAD_RTOL."""
    edges = _first_edges(math.log(lo), math.log(hi), r1, r2, psi1, psi2, p)
    n, vals = edges.size - 1, np.empty(15)
    first = np.empty((n, 3))
    estimate = -np.inf
    for k in range(n):
        first[k, 0], first[k, 1], first[k, 2] = _panel(edges[k], edges[k + 1], r1, r2, psi1, psi2, p, vals)
        estimate = log_add(estimate, first[k, 0] + math.log(first[k, 1]))
    bound = estimate + math.log(QUAD_RTOL)
    total = -np.inf
    sa, sb = np.empty(_STACK), np.empty(_STACK)
    for k in range(n):
        a, b = edges[k], edges[k + 1]
        m, kron, err = first[k, 0], first[k, 1], first[k, 2]
        top = 0
        while True:
            if err == 0.0 or m + math.log(err) <= bound or b - a < _MIN_WIDTH or top + 2 > _STACK:
                total = log_add(total, m + math.log(kron))
            else:  # halve: the right half waits, the left half is next
                sa[top], sb[top] = 0.5 * (a + b), b
                top += 1
                b = 0.5 * (a + b)
                m, kron, err = _panel(a, b, r1, r2, psi1, psi2, p, vals)
                continue
            if top == 0:
                break
            top -= 1
            a, b = sa[top], sb[top]
            m, kron, err = _panel(a, b, r1, r2, psi1, psi2, p, vals)
    return total


@numba.njit(cache=True)
def capture_probability(r1, r2, psi1, psi2, h_a, h_q, h_out, p):
    """Splitting probability of reaching gap h_a before h_out from h_q (h_a < h_q < h_out,
    m) for spheres of radii r1, r2 in the run's potential, in a plane (n = 2)."""
    inner = log_zone_integral(h_a, h_q, r1, r2, psi1, psi2, p)
    outer = log_zone_integral(h_q, h_out, r1, r2, psi1, psi2, p)
    if outer == -np.inf:
        return 0.0
    return 1.0 / (1.0 + math.exp(min(inner - outer, 745.0)))


# ----------------------------------------------------------------------------------------
# Setup (plain Python around two small kernels): the inner gap, and the method's limits.

_CLASS_DIAMETERS = 6  # pair classes: geometric grid of diameters over the run's size range
_GAP_NODES = 400
# A well inside the inner zone must empty (Kramers, over its lower barrier) within this
# fraction of the run: the zone's crossings are decided at once, so a pair's time in such a
# well is not represented.
TRAP_FRACTION = 0.01


@numba.njit(cache=True)
def _profile(gaps, r1, r2, psi1, psi2, mobility, p):
    """(relaxation rate |dF/dgap| mobility in 1/s, U/kT) of a pair at each gap."""
    rate, energy = np.empty(gaps.size), np.empty(gaps.size)
    for k in range(gaps.size):
        h = 1e-3 * gaps[k]
        slope = (net_pair_force(gaps[k] + h, r1, r2, psi1, psi2, p)
                 - net_pair_force(gaps[k] - h, r1, r2, psi1, psi2, p)) / (2.0 * h)
        rate[k] = abs(slope) * mobility
        energy[k] = net_pair_energy(gaps[k], r1, r2, psi1, psi2, p) / p.kT
    return rate, energy


def _pair_classes(radius: np.ndarray, psi: np.ndarray):
    """Representative (r1, r2, psi1, psi2) of the pairs a run can hold."""
    lo, hi = float(radius.min()), float(radius.max())
    grid = np.unique(np.geomspace(lo, hi, _CLASS_DIAMETERS)) if hi > lo else np.array([lo])
    psis = np.unique([float(psi.min()), float(psi.max())])
    return [(a, b, p1, p2) for k, a in enumerate(grid) for b in grid[k:] for p1 in psis for p2 in psis if p1 <= p2]


def _wells(gaps: np.ndarray, energy: np.ndarray, diffusivity: float) -> list[tuple[float, ...]]:
    """The wells of the energy profile (U/kT on ``gaps``): interior minima behind barriers
    of 1 kT or more on both sides, each as (gap in m, Kramers exit time in s over the lower
    of its two barriers, that barrier in kT, the higher one in kT, U/kT at the bottom).  Kramers: t = 2 pi /
    (D sqrt(u''_min |u''_max|)) exp(du), curvatures by finite differences on the grid."""
    wells = []
    curv = np.gradient(np.gradient(energy, gaps), gaps)
    for k in range(1, energy.size - 1):
        if not (energy[k] < energy[k - 1] and energy[k] <= energy[k + 1]):
            continue
        inner, outer = int(np.argmax(energy[:k])), k + 1 + int(np.argmax(energy[k + 1:]))
        barriers = sorted((energy[inner] - energy[k], energy[outer] - energy[k]))
        if barriers[0] < 1.0:  # no trap: left by plain diffusion (and Kramers does not apply)
            continue
        top = inner if energy[inner] - energy[k] == barriers[0] else outer
        prefactor = 2 * np.pi / (diffusivity * np.sqrt(max(curv[k], 1e-300) * max(abs(curv[top]), 1e-300)))
        wells.append((float(gaps[k]), float(prefactor * np.exp(min(barriers[0], 700.0))), float(barriers[0]),
                      float(barriers[1]), float(energy[k])))
    return wells


def inner_gap(config, radius: np.ndarray, psi: np.ndarray, p) -> float:
    """The inner gap h_q (m) of a Brownian run, checked against the method's limits.

    Automatic (``numerics.brownian_inner_gap`` null): the smallest gap outside which every
    pair class relaxes slower than ``stiffness_factor / brownian_time_step``, i.e. the step
    resolves the pair force there, and at least 1.25 capture gaps.  A given value is
    checked the same way.  Refused (ConfigError naming the key) when the step cannot
    resolve the forces outside h_q, when the release gap 1.25 h_q reaches the interaction
    cutoff, or when a well in the zone (up to the release gap) holds a pair longer than
    TRAP_FRACTION of the run and is not the one a trap bond holds (:mod:`traps`: the
    deepest well below h_q, with bonding on): the decision there is instantaneous, so only
    the outcome, not the time spent there, would be right."""
    from claysed import constants, forces
    from claysed.errors import ConfigError

    nu = config.numerics
    dt, bound = nu.brownian_time_step, nu.stiffness_factor
    gaps = np.geomspace(1.25 * nu.capture_gap, nu.interaction_cutoff, _GAP_NODES)
    need = gaps[0]
    for r1, r2, psi1, psi2 in _pair_classes(radius, psi):
        mobility = float(1 / forces.stokes_drag_coefficient(2 * r1, config.physics.viscosity)
                         + 1 / forces.stokes_drag_coefficient(2 * r2, config.physics.viscosity))
        rate, _ = _profile(gaps, r1, r2, psi1, psi2, mobility, p)
        stiff = np.nonzero(rate * dt > bound)[0]
        if stiff.size:
            need = max(need, gaps[min(stiff[-1] + 1, gaps.size - 1)])
    h_q = need if nu.brownian_inner_gap is None else nu.brownian_inner_gap
    key = "numerics.brownian_inner_gap" if nu.brownian_inner_gap is not None else "numerics.brownian_time_step"
    if h_q < need:
        raise ConfigError(f"numerics.brownian_inner_gap = {h_q:g} m is too small for numerics.brownian_time_step = "
                          f"{dt:g} s: pair forces outside it relax faster than stiffness_factor / dt; "
                          f"use at least {need:.3g} m, or a shorter step")
    release = RELEASE_FACTOR * h_q
    if release >= nu.interaction_cutoff or h_q <= nu.capture_gap:
        raise ConfigError(f"{key}: the inner gap {h_q:.3g} m must lie between numerics.capture_gap = "
                          f"{nu.capture_gap:g} m and numerics.interaction_cutoff = {nu.interaction_cutoff:g} m / {RELEASE_FACTOR}; "
                          "use a shorter numerics.brownian_time_step")
    zone = np.geomspace(nu.capture_gap, release, 4 * _GAP_NODES)
    kT = constants.BOLTZMANN * config.physics.temperature
    for r1, r2, psi1, psi2 in _pair_classes(radius, psi):
        mobility = float(1 / forces.stokes_drag_coefficient(2 * r1, config.physics.viscosity)
                         + 1 / forces.stokes_drag_coefficient(2 * r2, config.physics.viscosity))
        _, energy = _profile(zone, r1, r2, psi1, psi2, 1.0, p)
        slow = [w for w in _wells(zone, energy, kT * mobility) if w[1] > TRAP_FRACTION * nu.duration]
        # a trap bond holds the deepest well below h_q (numerics.bonding); any other slow well is refused
        held = [w for w in slow if w[0] < h_q] if nu.bonding else []
        deepest = min(held, key=lambda w: w[4]) if held else None  # as traps.well_of
        refused = [w for w in slow if w is not deepest]
        if refused:
            gap, time, low, high, _ = refused[0]
            pair = f"{2 * r1 * 1e6:.3g}/{2 * r2 * 1e6:.3g} um pair"
            where = ("between the inner gap and the release gap" if gap >= h_q else
                     "inside the inner gap beside a deeper one" if nu.bonding else "inside the inner gap")
            raise ConfigError(
                f"{key}: a potential well of a {pair} at a {gap:.3g} m gap lies {where} ({h_q:.3g} m; release "
                f"{release:.3g} m), behind barriers of {low:.1f} and {high:.1f} kT: a pair there is trapped for "
                f"~{time:.2g} s (Kramers), not short against numerics.duration = {nu.duration:g} s, and "
                "Brownian mode holds only one well per pair by a trap bond, below the inner gap and with "
                "numerics.bonding; use a shorter numerics.brownian_time_step (a smaller inner gap) or "
                "physics.brownian: false")
    return float(h_q)
