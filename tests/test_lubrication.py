"""Honig lubrication (physics.lubrication: honig) against references computed outside the
engine (docs/engine.md, "Hydrodynamics beyond free draining").

* Deterministic: two spheres on a vertical line close under gravity and their pair force;
  their gap obeys dh/dt = (v_big - v_small)_free draining / beta(h), integrated by
  scipy's Radau with the public force API and claysed.hydrodynamics.honig_beta.
* Brownian: the splitting probability of the radial Smoluchowski problem with
  D(h) = (D1 + D2)/beta(h), g = beta exp(U/kT)/r (../shared/BROWNIAN.md section 2), by
  scipy quadrature; and free pairs that start in equilibrium (uniform in the plane, U = 0)
  stay in it, which needs the divergence drift kT dM/dr.
All start within 0.8 of the interaction cutoff, where the engine's factor is untapered.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import integrate
from scipy.integrate import solve_ivp

from claysed import constants, electrolyte, forces
from claysed.engine import load_config, simulate
from claysed.hydrodynamics import honig_beta

KT = constants.BOLTZMANN * constants.TEMPERATURE
D_BIG, D_SMALL, GAP0, Y_SMALL0 = 1.0e-6, 0.5e-6, 0.4e-6, 10e-6


def _csv(tmp_path, x, y, d):
    path = tmp_path / "initial.csv"
    pd.DataFrame({"x": x, "y": y, "diameter": d}).to_csv(path, index=False)
    return str(path)


def _closure_time(p, capture_gap, lubricated):
    """Time for the vertical pair to close from GAP0 to the capture gap (Radau)."""
    r1, r2 = 0.5 * D_BIG, 0.5 * D_SMALL
    debye = float(electrolyte.debye_length(p.ionic_strength, p.temperature, p.relative_permittivity))
    zb, zs = 3 * np.pi * p.viscosity * D_BIG, 3 * np.pi * p.viscosity * D_SMALL
    wb, ws = [(p.solid_density - p.water_density) * p.gravity * np.pi * d**3 / 6 for d in (D_BIG, D_SMALL)]

    def rhs(_t, s):
        f = float(forces.net_force(max(s[0], 1e-12), r1, r2, p.surface_potential, p.surface_potential,
                                   debye_length=debye, hamaker_constant=p.hamaker_constant,
                                   temperature=p.temperature, relative_permittivity=p.relative_permittivity,
                                   born_gap=p.born_gap, born_stiffness=p.born_stiffness))
        closing = (-wb + f) / zb - (-ws - f) / zs
        return [closing / (honig_beta(s[0], r1, r2) if lubricated else 1.0)]

    def reach(_t, s):
        return s[0] - capture_gap

    reach.terminal = True
    sol = solve_ivp(rhs, (0.0, 10.0), [GAP0], method="Radau", rtol=1e-10, atol=1e-16, events=reach)
    return sol.t_events[0][0]


def test_lubricated_pair_closes_as_the_ode_with_the_honig_factor(tmp_path):
    # 1 M, 50 mV: no barrier; gravity and van der Waals close the pair from 0.4 um
    r1, r2 = 0.5 * D_BIG, 0.5 * D_SMALL
    x, y = [10e-6, 10e-6], [Y_SMALL0 + r1 + r2 + GAP0, Y_SMALL0]
    times = {}
    for model in ("none", "honig"):
        raw = {"physics": {"ionic_strength": 1.0, "surface_potential": 0.05, "lubrication": model},
               "particles": {"num_particles": 2, "diameter_min": D_SMALL, "diameter_max": D_BIG,
                             "initial_state_csv": _csv(tmp_path, x, y, [D_BIG, D_SMALL])},
               "domain": {"box_width": 20e-6, "box_height": 40e-6},
               "numerics": {"duration": 1.0, "frame_interval": 0.05}}
        traj = simulate(load_config(raw), progress=False)
        assert traj.counters["primary_bonds"] == 1
        ref = _closure_time(traj.config.physics, traj.config.numerics.capture_gap, model == "honig")
        assert traj.bond_time[0] == pytest.approx(ref, rel=0.01), model
        times[model] = traj.bond_time[0]
    assert times["honig"] > 1.5 * times["none"]  # lubrication slows the approach


def _splitting_with_beta(r, psi, ionic_strength, hamaker, h0, h_a, h_b):
    """P(reach h_a before h_b | h0) in a plane with D(h) = 2 D / beta(h):
    int_h0^hb g / int_ha^hb g, g = beta(h) exp(U/kT) / (2 r + h), scipy quad."""
    debye = float(electrolyte.debye_length(ionic_strength))
    grid = np.geomspace(h_a, h_b, 2001)
    shift = float(np.max(forces.net_energy(grid, r, r, psi, psi, debye, hamaker))) / KT

    def g(h):
        return honig_beta(h, r, r) * np.exp(forces.net_energy(h, r, r, psi, psi, debye, hamaker) / KT - shift) / (2 * r + h)

    breaks = list(grid[::100])
    pieces = [(lo, hi) for lo, hi in zip(breaks[:-1], breaks[1:])]
    num = sum(integrate.quad(g, max(lo, h0), hi, limit=200)[0] for lo, hi in pieces if hi > h0)
    den = sum(integrate.quad(g, lo, hi, limit=200)[0] for lo, hi in pieces)
    return num / den


def test_lubricated_capture_probability_matches_the_radial_quadrature_with_beta(tmp_path):
    # tests/test_brownian.py's splitting set-up (0.2 um spheres, 10 mM, 15 mV, A = 1e-20 J:
    # a 2.1 kT barrier near 2-3 nm) with lubrication: 1,000 pairs at a 40 nm gap, escape
    # when the gap first exceeds 120 nm; the quadrature carries beta(h): 0.207, against
    # 0.547 without it (tests/test_brownian.py's free-draining quadrature)
    k, d, r, hamaker, psi = 1000, 0.2e-6, 0.1e-6, 1e-20, 0.015
    h0, hb, dt = 40e-9, 120e-9, 2e-6
    width = 10e-6 * k
    xc = (np.arange(k) + 0.5) * width / k
    x = np.column_stack([xc - (r + h0 / 2), xc + (r + h0 / 2)]).ravel()
    cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "ionic_strength": 0.01, "surface_potential": psi,
                                   "hamaker_constant": hamaker, "lubrication": "honig"},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d,
                                     "initial_state_csv": _csv(tmp_path, x, np.full(2 * k, 50e-6), np.full(2 * k, d))},
                       "domain": {"box_width": width, "box_height": 100e-6},
                       "numerics": {"brownian_time_step": dt, "duration": 8e-3, "frame_interval": dt}})
    traj = simulate(cfg, progress=False)
    assert traj.inner_gap < h0
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - d
    escaped_at = np.where((gap > hb).any(axis=0), traj.times[np.argmax(gap > hb, axis=0)], np.inf)
    captured_at = np.nan_to_num(traj.bond_time[::2], nan=np.inf)
    decided = np.isfinite(np.minimum(escaped_at, captured_at))
    assert decided.mean() > 0.97
    p_engine = (captured_at < escaped_at)[decided].mean()
    p_ref = _splitting_with_beta(r, psi, 0.01, hamaker, h0, cfg.numerics.capture_gap, hb)
    sem = np.sqrt(p_ref * (1 - p_ref) / decided.sum())  # binomial
    print(f"lubricated: engine {p_engine:.4f}, quadrature {p_ref:.4f}, sem {sem:.4f}, decided {decided.sum()}")
    assert abs(p_engine - p_ref) < 4 * sem, (p_engine, p_ref, sem)


@pytest.mark.parametrize("model", ["none", "honig"])
def test_free_pairs_in_equilibrium_stay_in_it(tmp_path, model):
    # 20,000 pairs of 0.2 um spheres, no forces, no gravity, 3 um apart (free space), start
    # uniform in the plane over gaps 2-400 nm: the U = 0 equilibrium (density ~ r).  Near
    # contact, where beta varies most, the pairs relax within ~1 ms, and the edge at
    # 400 nm, eroding inwards by ~200 nm in the 2 ms run, is as far from 5 nm as from
    # 30 nm: so the share of gaps 5-10 nm among 5-30 nm, over 1-2 ms, keeps its uniform
    # value.  Without the divergence drift kT dM/dr the Honig mobility piles pairs up at
    # contact: with that term removed the share came out 0.244, 7 standard errors off.
    k, d = 20_000, 0.2e-6
    gen = np.random.default_rng(5)
    r = np.sqrt(gen.uniform((d + 2e-9) ** 2, (d + 400e-9) ** 2, k))
    angle = gen.uniform(0, 2 * np.pi, k)
    cols, spacing = 200, 3e-6
    xc, yc = (np.arange(k) % cols + 0.5) * spacing, (np.arange(k) // cols + 1.5) * spacing
    x = np.column_stack([xc - 0.5 * r * np.cos(angle), xc + 0.5 * r * np.cos(angle)]).ravel()
    y = np.column_stack([yc - 0.5 * r * np.sin(angle), yc + 0.5 * r * np.sin(angle)]).ravel()
    cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "double_layer_model": "none",
                                   "van_der_waals_model": "none", "lubrication": model},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d, "min_initial_gap": 0.0,
                                     "initial_state_csv": _csv(tmp_path, x, y, np.full(2 * k, d))},
                       "domain": {"box_width": cols * spacing, "box_height": (k // cols + 3) * spacing},
                       "numerics": {"bonding": False, "brownian_time_step": 5e-6, "duration": 2e-3,
                                    "frame_interval": 2.5e-4}})
    traj = simulate(cfg, progress=False)
    width = cols * spacing
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - d
    lo, mid, hi = 5e-9, 10e-9, 30e-9
    expected = ((d + mid) ** 2 - (d + lo) ** 2) / ((d + hi) ** 2 - (d + lo) ** 2)  # uniform in the plane
    late = gap[traj.times >= 1e-3]
    near = ((late > lo) & (late < mid)).sum(axis=0)  # per pair, over the late frames
    inside = ((late > lo) & (late < hi)).sum(axis=0)
    share = near.sum() / inside.sum()
    # pairs are independent, a pair's frames are not: the ratio estimator's standard error
    # over pairs (delta method)
    sem = np.sqrt(np.var(near - share * inside) / k) / inside.mean()
    print(f"{model}: share {share:.4f}, expected {expected:.4f}, sem {sem:.4f}, pair-frames {inside.sum()}")
    assert abs(share - expected) < 4 * sem, (share, expected, sem)


def test_pair_across_the_y_seam_is_lubricated_as_inside_the_box(tmp_path):
    # Two 0.2 um spheres 20 nm apart (beta ~ 4.6), no forces, no bonding, Brownian, in a
    # box periodic in x and y: once across the y seam, once in the middle of the box.  The
    # noise is keyed by (seed, step, label), so the two runs draw the same numbers, and the
    # physics is invariant under a shift by the period: the gaps must agree to rounding.
    # (The lubrication sweep used to take the y separation without the minimum image: across
    # the seam the pair saw no Honig factor, and its gap moved sqrt(beta) ~ 2x as far.)
    d, gap0, h = 0.2e-6, 20e-9, 2e-5
    gaps = []
    for y_low in (h / 2 - 0.5 * (d + gap0), h - 0.5 * (d + gap0)):
        y_high = (y_low + d + gap0) % h
        path = _csv(tmp_path, [1e-5, 1e-5], [y_low, y_high], [d, d])
        cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "double_layer_model": "none",
                                       "van_der_waals_model": "none", "lubrication": "honig"},
                           "particles": {"num_particles": 2, "diameter_min": d, "diameter_max": d,
                                         "min_initial_gap": 0.0, "initial_state_csv": path},
                           "domain": {"box_width": 2e-5, "box_height": h, "top_boundary": "periodic"},
                           "numerics": {"bonding": False, "brownian_time_step": 1e-6, "duration": 2e-4,
                                        "frame_interval": 2e-5}})
        traj = simulate(cfg, progress=False)
        dy = traj.y[:, 1] - traj.y[:, 0]
        dy -= h * np.round(dy / h)
        dx = traj.x[:, 1] - traj.x[:, 0]
        dx -= 2e-5 * np.round(dx / 2e-5)
        gaps.append(np.hypot(dx, dy) - d)
    inside, seam = gaps
    assert inside.min() > 2e-9 and np.ptp(inside) > 2e-9  # the pair moved, and stayed apart
    # rounding: positions near h carry ~h * 2^-52 ~ 4e-21 m per step, 200 steps
    np.testing.assert_allclose(seam, inside, rtol=0, atol=1e-15)


@pytest.mark.parametrize("gap", [5e-9, 50e-9, 300e-9])
def test_step_rate_of_a_lubricated_pair_is_the_derivative_of_its_closing_speed(tmp_path, gap):
    # Deterministic mode's step control bounds dt by stiffness_factor / rate, rate the pair's
    # relaxation rate d(hdot)/dgap.  A lone pair of free spheres (no gravity) closing under
    # van der Waals at 1 M: hdot = M F(h) / beta(h), M = 1/zeta1 + 1/zeta2.  The reference is
    # a central difference of that, from the public force API and honig_beta.  (All three
    # gaps lie below 0.8 of the 1 um cutoff, where the engine's factor is untapered.)
    from claysed.engine import clusters, heun, run, state as engine_state
    from claysed.engine.initial import make_initial_state

    r1, r2 = 0.5 * D_BIG, 0.5 * D_SMALL
    x, y = [10e-6, 10e-6], [Y_SMALL0 + r1 + r2 + gap, Y_SMALL0]
    cfg = load_config({"physics": {"ionic_strength": 1.0, "gravity": 0.0, "lubrication": "honig"},
                       "particles": {"num_particles": 2, "diameter_min": D_SMALL, "diameter_max": D_BIG,
                                     "initial_state_csv": _csv(tmp_path, x, y, [D_BIG, D_SMALL])},
                       "domain": {"box_width": 20e-6, "box_height": 40e-6}})
    initial = make_initial_state(cfg)
    xs, ys = initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy()
    p, b, w, _ = run._setup(cfg, initial, xs, ys, np.arange(2, dtype=np.int64), np.ones(2, np.bool_),
                            np.full(2, np.nan))
    assert p.cutoff > gap / 0.8
    nl = heun.neighbour_list(b, p, b.label, 0)
    clusters.cluster_geometry(b, b.x, b.y, w.rig, True)
    w.rig.fx[:], w.rig.fy[:] = 0.0, 0.0
    pair_rate = heun.pair_forces(b, b.x, b.y, w.rig.mobility, nl, p, w.rig.fx, w.rig.fy, nl.capture,
                                 run.force_chunks(2, 1), True)[0]
    clusters.cluster_velocities(b, b.x, b.y, w.rig, True)
    counters = np.zeros(engine_state.NUM_COUNTERS, np.int64)
    rate = max(pair_rate, heun.lubricate(b, b.x, b.y, w.rig, nl, p, True, counters))  # as heun.cluster_step

    ph = cfg.physics
    debye = float(electrolyte.debye_length(ph.ionic_strength, ph.temperature, ph.relative_permittivity))
    mobility = 1 / (6 * np.pi * ph.viscosity * r1) + 1 / (6 * np.pi * ph.viscosity * r2)

    def force(h):
        return float(forces.net_force(h, r1, r2, ph.surface_potential, ph.surface_potential, debye_length=debye,
                                      hamaker_constant=ph.hamaker_constant, temperature=ph.temperature,
                                      relative_permittivity=ph.relative_permittivity, born_gap=ph.born_gap,
                                      born_stiffness=ph.born_stiffness))

    def closing_speed(h):
        return mobility * force(h) / honig_beta(h, r1, r2)

    step = 1e-4 * gap
    reference = abs(closing_speed(gap + step) - closing_speed(gap - step)) / (2 * step)
    assert pair_rate == 0.0  # the pair loop leaves a lubricated pair's rate to the sweep
    assert rate == pytest.approx(reference, rel=1e-4), (rate, reference)
    # the two terms' sizes added, the step control before session 10: 1.3-2.7x larger here
    d_beta = (1 / honig_beta(gap + step, r1, r2) - 1 / honig_beta(gap - step, r1, r2)) / (2 * step)
    d_force = (force(gap + step) - force(gap - step)) / (2 * step)
    bound = mobility * (abs(d_force) / honig_beta(gap, r1, r2) + abs(force(gap)) * abs(d_beta))
    assert bound > 1.25 * reference
    print(f"gap {gap * 1e9:g} nm: rate {rate:.6e} 1/s, reference {reference:.6e}, sum of sizes {bound / reference:.2f}x")


def test_many_body_dashpots_solve_the_pairwise_resistance_problem(tmp_path):
    # Deterministic lubrication adds, for every pair of clusters inside the cutoff, a dashpot
    # of coefficient (beta - 1) / m_p along its line of centres (m_p the pair's normal
    # mobility): for two bodies exactly the Honig relative mobility.  For many bodies the
    # engine's rates must solve (R + sum_p c_p G_p G_p^T) U = R U_free, R the clusters'
    # free-draining resistance, G_p the pair's normal Jacobian.  Here that system is
    # assembled densely over all pairs in numpy (honig_beta, the clusters' drag, drag centre
    # and rotational drag from the engine's geometry pass) and solved by numpy.linalg.
    # The configuration holds what a single Gauss-Seidel sweep got wrong (session 11): a
    # near-contact pair (1.6 nm, beta ~ 45) whose members also have far pairs listed before it.
    from claysed.engine import clusters, heun, run, walls
    from claysed.engine import state as engine_state
    from claysed.engine.initial import make_initial_state

    def at(k, gap, direction, radius):  # a centre at ``gap`` from sphere k along ``direction``
        u = np.asarray(direction, float) / np.hypot(*direction)
        return np.array(centres[k]) + (radii[k] + radius + gap) * u

    radii, centres = [86e-9], [np.array([10e-6, 10e-6])]
    for k, gap, direction, radius in [(0, 1.6e-9, (0.747, 0.665), 393e-9), (0, 120e-9, (-1.0, 0.2), 250e-9),
                                      (1, 300e-9, (0.3, 1.0), 300e-9), (0, 25e-9, (0.1, -1.0), 150e-9),
                                      (4, 0.8e-9, (1.0, -1.0), 200e-9)]:
        centres.append(at(k, gap, direction, radius))
        radii.append(radius)
    n = len(radii)
    xy = np.array(centres)
    cfg = load_config({"physics": {"ionic_strength": 1.0, "lubrication": "honig"},
                       "particles": {"num_particles": n, "diameter_min": 2 * min(radii), "diameter_max": 2 * max(radii),
                                     "initial_state_csv": _csv(tmp_path, xy[:, 0], xy[:, 1], 2 * np.array(radii))},
                       "domain": {"box_width": 40e-6, "box_height": 40e-6}})
    initial = make_initial_state(cfg)
    label = np.arange(n, dtype=np.int64)
    label[5] = 4  # particles 4 and 5: one rigid doublet
    p, b, w, _ = run._setup(cfg, initial, initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy(),
                            label, np.ones(n, np.bool_), np.full(n, np.nan))
    r = w.rig
    nl = heun.neighbour_list(b, p, b.label, 0)
    clusters.cluster_geometry(b, b.x, b.y, r, False)
    walls.external_forces(b, r.fx, r.fy)
    heun.pair_forces(b, b.x, b.y, r.mobility, nl, p, r.fx, r.fy, nl.capture, run.force_chunks(n, 1), True)
    clusters.cluster_velocities(b, b.x, b.y, r, False)
    roots = np.flatnonzero(b.label == np.arange(n))
    free = np.concatenate([[r.cfx[c] / r.czeta[c], r.cfy[c] / r.czeta[c], r.ctq[c] / r.cxi[c]] for c in roots])
    counters = np.zeros(engine_state.NUM_COUNTERS, np.int64)
    heun.lubricate(b, b.x, b.y, r, nl, p, False, counters)
    assert counters[engine_state.C_LUB_UNCONVERGED] == 0
    engine = np.concatenate([[r.cfx[c] / r.czeta[c], r.cfy[c] / r.czeta[c], r.ctq[c] / r.cxi[c]] for c in roots])

    # the dense system, every pair of particles in different clusters within the cutoff
    block = {c: 3 * k for k, c in enumerate(roots)}
    resistance = np.diag(np.concatenate([[r.czeta[c], r.czeta[c], r.cxi[c]] for c in roots]))
    total, pairs = resistance.copy(), 0
    for i in range(n):
        for j in range(i + 1, n):
            ci, cj = b.label[i], b.label[j]
            d = np.array([b.x[j] - b.x[i], b.y[j] - b.y[i]])
            gap = np.hypot(*d) - b.radius[i] - b.radius[j]
            if ci == cj or gap >= p.cutoff:
                continue
            assert gap < 0.8 * p.cutoff  # untapered: beta is honig_beta
            nx, ny = d / np.hypot(*d)
            g = np.zeros(resistance.shape[0])
            for c, k, sign in ((ci, i, -1.0), (cj, j, 1.0)):
                arm = (b.x[k] - r.cx[c]) * ny - (b.y[k] - r.cy[c]) * nx
                g[block[c]:block[c] + 3] += sign * np.array([nx, ny, arm])
            m_p = g @ np.linalg.solve(resistance, g)
            total += (honig_beta(gap, b.radius[i], b.radius[j]) - 1.0) / m_p * np.outer(g, g)
            pairs += 1
    assert pairs >= 6
    dense = np.linalg.solve(total, resistance @ free)
    scale = np.abs(dense).reshape(-1, 3).max(axis=0)  # per rate kind: translation and rotation
    error = np.abs(engine - dense).reshape(-1, 3) / scale
    assert error.max() < 1e-6, error
    # the near-contact pair (0, 1) closes at about its two-body speed / beta, not reversed
    def normal(u, c0, c1):
        e = (xy[1] - xy[0]) / np.hypot(*(xy[1] - xy[0]))
        return (u[block[c1]:block[c1] + 2] - u[block[c0]:block[c0] + 2]) @ e
    assert normal(dense, 0, 1) < 0.0 and normal(engine, 0, 1) < 0.0
    print(f"{pairs} pairs, {counters[engine_state.C_LUB_SWEEPS]} sweeps; largest error {error.max():.2e} of the largest rate of its kind; the near pair "
          f"closes at {normal(engine, 0, 1):.4e} m/s (free draining {normal(free, 0, 1):.4e})")


def test_brownian_lubricated_kicks_have_the_many_body_mobility_covariance(tmp_path):
    # Brownian mode draws each lubricated pair's Brownian force (variance 2 kT dt c_p along n,
    # c_p = (beta_p - 1) / m_p), adds it to the free-draining kick and solves the dashpot
    # system, so the kicks' covariance must be 2 kT dt M_lub with
    # M_lub = (R + sum_p c_p g_p g_p^T)^-1 for any number of bodies.  Four free spheres (no
    # pair forces, no gravity) with a near-contact pair and three farther ones; the free
    # kicks are drawn here, N(0, 2 kT dt / zeta), and the engine's lubricated kicks of
    # 20,000 steps are compared with M_lub assembled and inverted densely in numpy.  A
    # covariance element's standard error is sqrt((C_aa C_bb + C_ab^2) / N): every element
    # must lie within 5 of them (fixed seeds).  The mean is the pairs' divergence drift,
    # kT dt m_p [d(1/beta)/dr + (1/beta - 1)/r] along n superposed, with d(1/beta)/dr here
    # by a central difference of honig_beta.
    from claysed.engine import clusters, heun, hydro, run
    from claysed.engine import rng as engine_rng
    from claysed.engine import state as engine_state
    from claysed.engine.initial import make_initial_state

    radii, centres = [86e-9], [np.array([10e-6, 10e-6])]
    for k, gap, direction, radius in [(0, 3e-9, (0.747, 0.665), 393e-9), (0, 120e-9, (-1.0, 0.2), 250e-9),
                                      (0, 25e-9, (0.1, -1.0), 150e-9)]:
        u = np.asarray(direction, float) / np.hypot(*direction)
        centres.append(centres[k] + (radii[k] + radius + gap) * u)
        radii.append(radius)
    n, xy = len(radii), np.array(centres)
    cfg = load_config({"physics": {"ionic_strength": 1.0, "brownian": True, "lubrication": "honig", "gravity": 0.0,
                                   "double_layer_model": "none", "van_der_waals_model": "none"},
                       "particles": {"num_particles": n, "diameter_min": 2 * min(radii), "diameter_max": 2 * max(radii),
                                     "initial_state_csv": _csv(tmp_path, xy[:, 0], xy[:, 1], 2 * np.array(radii))},
                       "domain": {"box_width": 40e-6, "box_height": 40e-6}})
    initial = make_initial_state(cfg)
    p, b, w, _ = run._setup(cfg, initial, initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy(),
                            np.arange(n, dtype=np.int64), np.ones(n, np.bool_), np.full(n, np.nan))
    assert p.inner_gap < 3e-9
    r, q, dt = w.rig, w.rig_p, p.dt_brownian
    hydro.begin(w, p)
    nl = heun.neighbour_list(b, p, b.label, 0)
    clusters.cluster_geometry(b, b.x, b.y, r, True)
    r.fx[:], r.fy[:] = 0.0, 0.0
    heun.pair_forces(b, b.x, b.y, r.mobility, nl, p, r.fx, r.fy, nl.capture, run.force_chunks(n, 1), True)
    zeta = 6 * np.pi * cfg.physics.viscosity * np.array(radii)
    np.testing.assert_allclose(r.czeta, zeta, rtol=1e-12)

    samples, counters, draw = 20_000, np.zeros(engine_state.NUM_COUNTERS, np.int64), np.random.default_rng(11)
    kicks, checked = np.empty((samples, 2 * n)), 200
    frees = np.empty((checked, 2 * n))
    amplitude = np.sqrt(2 * p.kT * dt / zeta)
    for s in range(samples):
        free = draw.standard_normal((2, n)) * amplitude
        if s < checked:
            frees[s] = free.ravel()
        q.cfx[:], q.cfy[:], q.ctq[:] = free[0], free[1], 0.0
        hydro.lubricate_kicks(b, p, w, nl, dt, s, True, counters)
        kicks[s, :n], kicks[s, n:] = q.cfx, q.cfy
    assert counters[engine_state.C_LUB_UNCONVERGED] == 0

    resistance, pairs, mean = np.diag(np.concatenate([zeta, zeta])), 0, np.zeros(2 * n)
    total, forcing, normals, rms = resistance.copy(), np.zeros((checked, 2 * n)), [], []
    for i in range(n):
        for j in range(i + 1, n):
            d = xy[j] - xy[i]
            dist = np.hypot(*d)
            gap = dist - radii[i] - radii[j]
            assert gap < 0.8 * p.cutoff
            g = np.zeros(2 * n)
            g[[j, n + j]], g[[i, n + i]] = d / dist, -d / dist
            m_p = 1 / zeta[i] + 1 / zeta[j]
            beta = honig_beta(gap, radii[i], radii[j])
            total += (beta - 1) / m_p * np.outer(g, g)
            h = 1e-4 * gap
            slope = (1 / honig_beta(gap + h, radii[i], radii[j]) - 1 / honig_beta(gap - h, radii[i], radii[j])) / (2 * h)
            mean += g / np.concatenate([zeta, zeta]) * p.kT * dt * (slope + (1 / beta - 1) / dist)
            # the pair's Brownian force impulse of each checked step, the engine's draw
            impulse = np.sqrt(2 * p.kT * dt * (beta - 1) / m_p)
            forcing += np.outer([impulse * engine_rng.normal_pair(p.seed, s, i * n + j, engine_rng.STREAM_LUBRICATION)[0]
                                 for s in range(checked)], g)
            normals.append(g)
            rms.append(np.sqrt(2 * p.kT * dt * m_p / beta))
            pairs += 1
    assert pairs == 6
    expected = 2 * p.kT * dt * np.linalg.inv(total)
    # each kick against the dense solve of its own system, M_lub (R X0 + sum_p g_p f_p) plus
    # the divergence drift: every pair's relative normal displacement to a small fraction of
    # its thermal rms sqrt(2 kT dt m_p / beta_p).  The sweeps stop when a sweep changes no
    # pair by more than hydro.KICK_TOLERANCE (1e-3) of that, and the error left is about one
    # to two such changes (1.1e-3 here, session 12); the bound is 5 of them, where a solve
    # stopped after one sweep is off by order one.  Deterministic: fixed seeds, no tolerance
    # for chance.
    exact = np.linalg.solve(total, (frees @ resistance + forcing).T).T + mean
    solve_error = np.abs((kicks[:checked] - exact) @ np.array(normals).T) / np.array(rms)
    assert solve_error.max() < 5 * hydro.KICK_TOLERANCE, solve_error.max()
    sample = np.cov(kicks, rowvar=False)
    diagonal = np.diag(expected)
    error = np.abs(sample - expected) / np.sqrt((np.outer(diagonal, diagonal) + expected**2) / samples)
    assert error.max() < 5.0, error.max()
    mean_error = np.abs(kicks.mean(axis=0) - mean) / np.sqrt(diagonal / samples)
    assert mean_error.max() < 5.0, mean_error.max()
    # the near pair's relative normal variance is 2 kT dt m / beta_eff, far below free draining
    e = np.zeros(2 * n)
    e[[1, n + 1]], e[[0, n]] = (xy[1] - xy[0]) / np.hypot(*(xy[1] - xy[0])), -(xy[1] - xy[0]) / np.hypot(*(xy[1] - xy[0]))
    print(f"{counters[engine_state.C_LUB_SWEEPS] / samples:.1f} sweeps a step; solve error {solve_error.max():.1e} "
          f"of a pair's thermal rms; largest covariance error "
          f"{error.max():.2f} SE, mean {mean_error.max():.2f} SE; near pair's normal variance "
          f"{e @ sample @ e:.3e} (M_lub {e @ expected @ e:.3e}, free {2 * p.kT * dt * (1 / zeta[0] + 1 / zeta[1]):.3e}) m^2")
