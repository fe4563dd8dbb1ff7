"""The inner zone's quadratures (barrier.capture_probability, barrier.log_zone_integral,
traps.well_of) against a high-resolution reference over the study's chemistry.

Reference, computed here with NumPy and the public ``claysed.forces`` energy (not the
engine's kernels): the integrals of g = exp(U/kT)/(r1 + r2 + h) by the trapezoid rule in
s = log(gap) on 2^16 and 2^17 equal intervals per segment, Richardson-extrapolated (error
O(ds^4)), over the range where the integrand is within e^-60 of its largest value; wells
on 2^15 nodes (the deepest minimum below the inner gap behind >= 1 kT on both sides, its
bottom refined by a parabola through three nodes); the mean exit time as
tests/test_traps.py's _Radial, by the trapezoid rule on 3 x 2^14 nodes.  The grid: 1 mM
to 1 M, 50 to 250 mV, 0.05 to 1 um pairs, inner gaps of 20 and 92 nm: probabilities from
~0.96 down to far below 1e-100 (and below the smallest double, where the logs are
compared).  With lubrication (the Honig factor in g), eight cases at 0.1-1 M against
the same trapezoid rule on 2^16 and 2^15 intervals of the whole range.
"""

from __future__ import annotations

import numpy as np
import pytest

from claysed import forces
from claysed.engine import barrier, load_config, traps
from claysed.engine import state as engine_state

STRENGTHS, POTENTIALS, INNER_GAPS = (1e-3, 1e-2, 1e-1, 1.0), (0.05, 0.1, 0.25), (20e-9, 92e-9)
DIAMETERS = ((0.05e-6, 0.05e-6), (0.05e-6, 1e-6), (0.3e-6, 0.3e-6), (1e-6, 1e-6))


def _phi(s, r1, r2, psi, p):
    """log of g dh/ds at s = log(gap), the public energy."""
    h = np.exp(s)
    return forces.net_energy(h, r1, r2, psi, psi, 1.0 / p.kappa, p.hamaker) / p.kT + s - np.log(r1 + r2 + h)


def _log_trapezoid(lo, hi, r1, r2, psi, p, n):
    s = np.linspace(np.log(lo), np.log(hi), n + 1)
    phi = _phi(s, r1, r2, psi, p)
    top = phi.max()
    f = np.exp(phi - top)
    return top + np.log((f.sum() - 0.5 * (f[0] + f[-1])) * (s[1] - s[0]))


def _log_reference(lo, hi, r1, r2, psi, p, n=2**16):
    """log int_lo^hi g dh: Richardson extrapolation of the trapezoid rule on n and 2n
    intervals of the range where log g dh/ds lies within 60 of its largest value on 2^14
    nodes (widened by one of those intervals each side; the rest weighs < e^-50)."""
    s = np.linspace(np.log(lo), np.log(hi), 2**14 + 1)
    keep = np.nonzero(_phi(s, r1, r2, psi, p) >= _phi(s, r1, r2, psi, p).max() - 60.0)[0]
    lo, hi = np.exp(s[max(keep[0] - 1, 0)]), np.exp(s[min(keep[-1] + 1, s.size - 1)])
    coarse, fine = _log_trapezoid(lo, hi, r1, r2, psi, p, n), _log_trapezoid(lo, hi, r1, r2, psi, p, 2 * n)
    return fine + np.log1p((1.0 - np.exp(coarse - fine)) / 3.0)


def _reference_well(r1, r2, psi, p, n=2**15):
    """(h_w, U(h_w)/kT) of the zone's well on fine nodes, or None."""
    s = np.concatenate([np.linspace(np.log(p.capture_gap), np.log(p.inner_gap), n + 1),
                        np.linspace(np.log(p.inner_gap), np.log(p.release_gap), n // 8 + 1)[1:]])
    h = np.exp(s)
    u = forces.net_energy(h, r1, r2, psi, psi, 1.0 / p.kappa, p.hamaker) / p.kT
    best = None
    for k in np.nonzero((u[1:n] < u[:n - 1]) & (u[1:n] <= u[2:n + 1]))[0] + 1:
        if u[:k].max() - u[k] >= traps.WELL_MIN_BARRIER and u[k + 1:].max() - u[k] >= traps.WELL_MIN_BARRIER:
            if best is None or u[k] < u[best]:
                best = k
    if best is None:
        return None
    a, b, c = u[best - 1], u[best], u[best + 1]  # parabola through three equally spaced s
    shift = 0.5 * (a - c) / (a - 2 * b + c)
    return float(np.exp(s[best] + shift * (s[1] - s[0]))), float(b - 0.125 * (a - c) * shift)


def _reference_log_exit_time_d(r1, r2, psi, p, h_w, n=2**14):
    """log of the mean first passage time from h_w to h_a or h_out, times D (tests/test_traps.py's _Radial
    by the trapezoid rule: T = int_{h_w}^{h_out} g (P - C), P(s) = int_{h_w}^s r e^-U)."""
    h = np.unique(np.concatenate([np.geomspace(a, b, n + 1) for a, b in
                                  ((p.capture_gap, h_w), (h_w, p.inner_gap), (p.inner_gap, p.release_gap))]))
    u = forces.net_energy(h, r1, r2, psi, psi, 1.0 / p.kappa, p.hamaker) / p.kT
    w, top = int(np.searchsorted(h, h_w)), u.max()
    g = np.exp(u - top) / (r1 + r2 + h)
    weight = (r1 + r2 + h) * np.exp(np.minimum(u[w] - u, 700.0))
    step = 0.5 * (weight[1:] + weight[:-1]) * np.diff(h)
    big_p = np.concatenate([[0.0], np.cumsum(step)])
    big_p -= big_p[w]

    def trap(f):
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(h)))

    c = trap(g * big_p) / trap(g)
    top_out = u[w:].max()  # the outer integral scaled by its own largest value
    g_out = np.exp(u[w:] - top_out) / (r1 + r2 + h[w:])
    return np.log(float(np.sum(0.5 * (g_out[1:] * (big_p[w + 1:] - c) + g_out[:-1] * (big_p[w:-1] - c))
                               * np.diff(h[w:])))) + top_out - u[w]


def _cases():
    for strength in STRENGTHS:
        for psi in POTENTIALS:
            cfg = load_config({"physics": {"brownian": True, "ionic_strength": strength, "surface_potential": psi}})
            for h_q in INNER_GAPS:
                p = engine_state.make_params(cfg, 1e-4, 1e-4, inner_gap=h_q)
                for d1, d2 in DIAMETERS:
                    yield p, 0.5 * d1, 0.5 * d2, psi


def test_capture_probability_matches_the_high_resolution_quadrature():
    probabilities, worst = [], 0.0
    for p, r1, r2, psi in _cases():
        ref_in = _log_reference(p.capture_gap, p.inner_gap, r1, r2, psi, p)
        ref_out = _log_reference(p.inner_gap, p.release_gap, r1, r2, psi, p)
        log_in = barrier.log_zone_integral(p.capture_gap, p.inner_gap, r1, r2, psi, psi, p)
        log_out = barrier.log_zone_integral(p.inner_gap, p.release_gap, r1, r2, psi, psi, p)
        worst = max(worst, abs(log_in - ref_in), abs(log_out - ref_out))
        ref = 1.0 / (1.0 + np.exp(ref_in - ref_out)) if ref_in - ref_out < 700 else np.exp(ref_out - ref_in)
        got = barrier.capture_probability(r1, r2, psi, psi, p.capture_gap, p.inner_gap, p.release_gap, p)
        assert got == pytest.approx(ref, rel=1e-6, abs=1e-300), (p.kappa, psi, r1, r2, p.inner_gap)
        probabilities.append(ref_out - np.logaddexp(ref_in, ref_out))  # log P
    print(f"largest |log integral - reference|: {worst:.2e}")
    assert worst < 1e-7  # each integral to a relative 1e-7
    assert max(probabilities) > np.log(0.9) and min(probabilities) < np.log(1e-100)  # W ~ 1 to > 1e100


def test_well_of_matches_the_high_resolution_quadrature():
    wells = times = 0
    for p, r1, r2, psi in _cases():
        got, ref = traps.well_of(r1, r2, psi, psi, p), _reference_well(r1, r2, psi, p)
        assert (got[0] > 0) == (ref is not None), (p.kappa, psi, r1, r2, p.inner_gap)
        if ref is None:
            continue
        wells += 1
        h_w = got[0]
        assert h_w == pytest.approx(ref[0], rel=1e-6)
        log_in = _log_reference(p.capture_gap, h_w, r1, r2, psi, p)
        log_q = _log_reference(p.inner_gap, p.release_gap, r1, r2, psi, p)
        log_out = np.logaddexp(_log_reference(h_w, p.inner_gap, r1, r2, psi, p), log_q)
        assert got[1] == pytest.approx(np.exp(log_q - log_out), rel=1e-6)
        p_fall = 1.0 / (1.0 + np.exp(log_in - log_out)) if log_in - log_out < 700 else np.exp(log_out - log_in)
        assert got[3] == pytest.approx(p_fall, rel=1e-6, abs=1e-300)
        log_tau_d = _reference_log_exit_time_d(r1, r2, psi, p, h_w)
        if log_tau_d < 680.0:  # the engine caps tau D at e^690 m^2
            assert np.log(got[2]) == pytest.approx(log_tau_d, abs=1e-3)  # the exit time: trapezoid on 2 x 800 nodes
            times += 1
    print(f"{wells} wells, {times} exit times compared")
    assert wells >= 20 and times >= 20  # secondary wells of 10 mM to 1 M


def test_lubricated_zone_integral_matches_the_high_resolution_quadrature():
    # physics.lubrication: honig puts the Honig factor beta(h) in g (D(h) = D / beta(h)); the
    # reference takes beta from the engine's hydro.lubrication_beta node by node (that
    # factor is checked against Honig et al. in tests/test_lubrication.py; here only the
    # quadrature is).  0.1 M and 1 M, 50 and 100 mV, a 0.05/1 um and a 0.3/0.3 um pair,
    # both segments (on 2^14 intervals the reference itself was off by 1.2e-7).
    from claysed.engine.hydro import lubrication_beta

    beta = np.vectorize(lubrication_beta, excluded={1, 2, 3})
    worst = 0.0
    for strength in (0.1, 1.0):
        for psi in (0.05, 0.1):
            cfg = load_config({"physics": {"brownian": True, "ionic_strength": strength, "surface_potential": psi,
                                           "lubrication": "honig"}})
            p = engine_state.make_params(cfg, 1e-4, 1e-4, inner_gap=40e-9)
            assert p.lubrication
            for r1, r2 in ((0.025e-6, 0.5e-6), (0.15e-6, 0.15e-6)):
                for lo, hi in ((p.capture_gap, p.inner_gap), (p.inner_gap, p.release_gap)):
                    s = np.linspace(np.log(lo), np.log(hi), 2**16 + 1)
                    phi = _phi(s, r1, r2, psi, p) + np.log(beta(np.exp(s), r1, r2, p.cutoff))
                    top = phi.max()
                    f = np.exp(phi - top)
                    ref = top + np.log((f.sum() - 0.5 * (f[0] + f[-1])) * (s[1] - s[0]))
                    half = top + np.log((f[::2].sum() - 0.5 * (f[0] + f[-1])) * (s[2] - s[0]))
                    ref += np.log1p((1.0 - np.exp(half - ref)) / 3.0)  # Richardson
                    got = barrier.log_zone_integral(lo, hi, r1, r2, psi, psi, p)
                    worst = max(worst, abs(got - ref))
    print(f"largest |log integral - reference| with lubrication: {worst:.2e}")
    assert worst < 1e-7
