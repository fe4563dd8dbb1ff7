"""Brownian mode (physics.brownian: true) against classical results computed outside the
engine (../shared/BROWNIAN.md; docs/engine.md, "Brownian mode").

Every statistical test states its expected standard error, fixes its seed, and allows a
few standard errors.  References are closed forms (Stokes-Einstein, the barometric
profile) or quadratures done here with scipy and the public ``claysed.forces`` API, not
with the engine's kernels.
"""

from __future__ import annotations

import numba
import numpy as np
import pandas as pd
import pytest
from scipy import integrate
from scipy.stats import norm

from claysed import constants, electrolyte, forces
from claysed.engine import load_config, pairs, rng, run, simulate
from claysed.errors import ConfigError
from engine_helpers import killed_and_resumed

KT = constants.BOLTZMANN * constants.TEMPERATURE
MU = constants.WATER_VISCOSITY
NO_FORCES = {"brownian": True, "double_layer_model": "none", "van_der_waals_model": "none"}


def _csv(tmp_path, x, y, d, name="initial.csv"):
    path = tmp_path / name
    pd.DataFrame({"x": x, "y": y, "diameter": d}).to_csv(path, index=False)
    return str(path)


def _unwrap(x, width):
    dx = np.diff(x, axis=0)
    dx -= width * np.round(dx / width)
    return x[0] + np.concatenate([np.zeros((1, x.shape[1])), np.cumsum(dx, axis=0)])


def test_philox_block_is_numpys_philox():
    # numpy.random.Philox (4x64, 10 rounds) increments its counter before each block
    # (so its first block is that of counter + 1; these counters do not borrow)
    for counter, key in [((1, 0, 0, 0), (0, 0)), ((5, 7, 11, 13), (123, 456)), ((2**64 - 1, 1, 2, 3), (2**63, 9))]:
        ours = rng.philox4x64(*[np.uint64(v) for v in counter + key])
        start = np.array([counter[0] - 1, *counter[1:]], dtype=np.uint64)
        ref = np.random.Philox(key=np.array(key, dtype=np.uint64), counter=start).random_raw(4)
        assert [int(v) for v in ours] == ref.tolist()


def test_normals_are_standard_and_independent():
    # 4 x 50,000 draws: mean and variance within 4 standard errors (sem of the mean
    # 1/sqrt(2e5) = 0.0022, of the variance sqrt(2/2e5) = 0.0032), lag correlation too
    z = np.array([rng.normals4(7, step, 3, rng.STREAM_MOTION) for step in range(50_000)]).ravel()
    assert abs(z.mean()) < 4 * 0.0022
    assert abs(z.var() - 1) < 4 * 0.0032
    assert abs(np.corrcoef(z[:-1], z[1:])[0, 1]) < 4 * 0.0022
    # the fourth moment of a normal is 3 (sem sqrt(96/2e5) = 0.022)
    assert abs((z**4).mean() - 3) < 4 * 0.022


@numba.njit(cache=True)
def _normal_counts(blocks, index, edges, tail):
    """Counts of 4 x ``blocks`` normals (seed 11) in the bins ``edges``, and beyond +-tail."""
    counts, beyond = np.zeros(edges.size - 1, np.int64), 0
    for k in range(blocks):
        for z in rng.normals4(11, k, index, rng.STREAM_MOTION):
            counts[np.searchsorted(edges, z) - 1] += 1
            beyond += abs(z) > tail
    return counts, beyond


def test_ziggurat_layers_have_equal_area():
    # the recursion X[i+1] = sqrt(-2 ln(V / X[i] + f(X[i]))) closes: every layer's area
    # X[i] (f(X[i+1]) - f(X[i])) and the base X[0] f(R) equal V, and the layers cover the
    # area under f (sqrt(pi / 2)) with their wedges
    x, f = rng._ZX, rng._ZF
    areas = np.concatenate([[x[0] * f[1]], x[1:-1] * (f[2:] - f[1:-1])])
    assert np.allclose(areas, rng._V, rtol=1e-11, atol=0)
    assert x[-1] == 0 and 256 * rng._V > np.sqrt(np.pi / 2)


def test_ziggurat_normals_follow_the_normal_law():
    # 4e7 normals: the count in each of 200 equiprobable bins of N(0, 1) (chi-square, 199
    # degrees of freedom: mean 199, sd 20; the bound 300 is 5 sd), and the count beyond the
    # ziggurat's R = 3.654, which only its tail method draws: expected 2 sf(R) n = 10,321,
    # sd 102, bound 5 sd (a tail method that lost its 7 % of rejected tries would be 7 sd
    # low).  normal_pair is each half of the block normals4 draws, slow path included.
    blocks = 10_000_000
    n = 4 * blocks
    edges = norm.ppf(np.linspace(0, 1, 201))
    edges[0], edges[-1] = -np.inf, np.inf
    counts, beyond = _normal_counts(blocks, 3, edges, rng._R)
    chi2 = ((counts - n / 200) ** 2 / (n / 200)).sum()
    assert chi2 < 300, chi2
    expected = 2 * norm.sf(rng._R) * n
    assert abs(beyond - expected) < 5 * np.sqrt(expected), (beyond, expected)
    for k in range(2000):
        quad = rng.normals4(11, k, 3, rng.STREAM_MOTION)
        assert rng.normal_pair(11, k, 6, rng.STREAM_MOTION) == quad[:2]
        assert rng.normal_pair(11, k, 7, rng.STREAM_MOTION) == quad[2:]
        # the paired draw of the lubricated pairs' forces: the first normal of each index
        assert rng.normal_of_two(11, k, 6, 7, rng.STREAM_MOTION) == (quad[0], quad[2])
        assert rng.normal_of_two(11, k, 7, 6, rng.STREAM_MOTION) == (quad[2], quad[0])
    # normals4_pair (two blocks' rounds interleaved) is normals4 of both indices, bit for
    # bit, over 10^5 blocks, including the words that miss their layer's rectangle (the
    # wedge and tail path: about 1 % of them)
    slow = 0
    for k in range(50_000):
        eight = rng.normals4_pair(11, k, 3, rng.STREAM_MOTION)
        assert eight == rng.normals4(11, k, 3, rng.STREAM_MOTION) + rng.normals4(11, k, 4, rng.STREAM_MOTION), k
        for index in (3, 4):
            words = rng._block(11, k, index, rng.STREAM_MOTION, 0)
            slow += sum(not rng._candidate(np.uint64(word))[2] for word in words)
    assert slow > 1000, slow


def test_free_diffusion_msd_is_4Dt():
    # 1,000 particles of 0.5 um, dilute (area fraction 0.002), no forces, no gravity
    n, d, dt = 1000, 0.5e-6, 1e-4
    cfg = load_config({"physics": {**NO_FORCES, "gravity": 0.0},
                       "particles": {"num_particles": n, "diameter_min": d, "diameter_max": d},
                       "domain": {"area_fraction": 0.002, "aspect_ratio": 1.0},
                       "numerics": {"bonding": False, "brownian_time_step": dt, "duration": 0.4,
                                    "frame_interval": 1e-3}})
    traj = simulate(cfg, progress=False)
    x, y = _unwrap(traj.x, traj.initial.box_width), traj.y
    D = KT / (3 * np.pi * MU * d)  # Stokes-Einstein, 9.8e-13 m^2/s
    for lag in (1, 4, 10):  # 1, 4 and 10 ms, every time origin of 0.4 s
        sq = (x[lag:] - x[:-lag]) ** 2 + (y[lag:] - y[:-lag]) ** 2
        per_particle = sq.mean(axis=0) / (4 * D * lag * 1e-3)
        ratio, sem = per_particle.mean(), per_particle.std() / np.sqrt(n)
        assert sem < 0.006  # so the test sees a 2 % error at > 3 standard errors
        assert abs(ratio - 1) < 0.02, (lag, ratio, sem)


def test_doublet_rotates_with_its_rotational_drag(tmp_path):
    # 200 touching 1 um doublets, far apart, bonded at the first step (a strong van der
    # Waals attraction, A = 1e-18 J: capture probability 0.99998 from the inner gap, held
    # by a Born wall of 1e4 N/m);
    # the orientation angle diffuses with D_r = kT / xi, xi = 2 (zeta a^2 + pi mu d^3)
    # about the drag centre (free draining, the engine's own drag model)
    d, k = 1e-6, 200
    width = 400e-6
    xc = (np.arange(k) % 20 + 0.5) * width / 20
    yc = 20e-6 + (np.arange(k) // 20) * 20e-6
    x = np.column_stack([xc - 0.50035e-6, xc + 0.50035e-6]).ravel()  # 0.7 nm apart: inside the Born gap
    # but above the deepest gap a run may start at (born_gap - max_born_penetration = 0.5 nm)
    y = np.repeat(yc, 2)
    cfg = load_config({"physics": {"brownian": True, "double_layer_model": "none", "gravity": 0.0,
                                   "hamaker_constant": 1e-18, "born_stiffness": 1e4},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d,
                                     "min_initial_gap": 0.0, "initial_state_csv": _csv(tmp_path, x, y, np.full(2 * k, d))},
                       "domain": {"box_width": width, "box_height": 300e-6},
                       "numerics": {"brownian_time_step": 1e-5, "duration": 0.2, "frame_interval": 2e-3}})
    traj = simulate(cfg, progress=False)
    assert (traj.aggregate_id[1] == np.repeat(np.arange(0, 2 * k, 2), 2)).all()  # every doublet formed, no more
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    theta = np.unwrap(np.arctan2(traj.y[:, 1::2] - traj.y[:, ::2], dx), axis=0)[1:]  # from the first frame on
    # rho: each member's distance from the drag centre, half the bonded centre distance
    zeta, a = 3 * np.pi * MU * d, 0.5 * float(np.hypot(dx[1], traj.y[1, 1::2] - traj.y[1, ::2]).mean())
    xi = 2 * (zeta * a**2 + np.pi * MU * d**3)
    lag = 10  # 20 ms
    per_doublet = ((theta[lag:] - theta[:-lag]) ** 2).mean(axis=0) / (2 * KT / xi * lag * 2e-3)
    ratio, sem = per_doublet.mean(), per_doublet.std() / np.sqrt(k)
    assert sem < 0.03
    assert abs(ratio - 1) < 4 * sem, (ratio, sem)


def test_sedimentation_equilibrium_is_barometric(tmp_path):
    # 2,000 monodisperse 1 um kaolinite spheres over a hard (reflecting) floor, no pair
    # forces, 0.5 um apart on average horizontally... far apart: a 0.2 m wide box keeps
    # the floor layer dilute (line fraction 0.01).  Start uniform in the lowest 3 um, relax
    # for 5 s (10 relaxation times l^2/D = 0.48 s), sample 5-25 s.
    n, d = 2000, 1e-6
    width = 0.2
    gen = np.random.default_rng(3)
    x = (np.arange(n) + 0.5) * width / n
    y = 0.5e-6 + gen.uniform(0.0, 3e-6, n)
    cfg = load_config({"physics": NO_FORCES,
                       "particles": {"num_particles": n, "diameter_min": d, "diameter_max": d,
                                     "initial_state_csv": _csv(tmp_path, x, y, np.full(n, d))},
                       "domain": {"box_width": width, "box_height": 20e-6},
                       "numerics": {"bonding": False, "brownian_time_step": 1e-3, "duration": 25.0,
                                    "frame_interval": 0.25}})
    traj = simulate(cfg, progress=False)
    drho = constants.KAOLINITE_DENSITY - constants.WATER_DENSITY
    length = KT / (drho * np.pi * d**3 / 6 * constants.STANDARD_GRAVITY)  # kT / (dm g) = 0.485 um
    h = traj.y[traj.times >= 5.0] - 0.5e-6  # height of the lowest point above the floor
    # maximum-likelihood length of an exponential = the mean height; per particle the
    # samples are correlated over ~l^2/D = 0.5 s (2 frames): sem from per-particle means
    per_particle = h.mean(axis=0)
    estimate, sem = per_particle.mean(), per_particle.std() / np.sqrt(n)
    assert sem / length < 0.0075  # so a 3 % error is > 4 standard errors
    assert estimate == pytest.approx(length, rel=0.03)
    # the shape: the fraction above 2 l is exp(-2) = 0.135 (sem ~0.002 for these samples)
    assert (h > 2 * length).mean() == pytest.approx(np.exp(-2), abs=0.01)


def _radial_splitting(r1, r2, psi, ionic_strength, hamaker, h0, h_a, h_b):
    """Probability that a pair at gap h0 reaches h_a before h_b: the 1-D radial
    Smoluchowski problem in a plane (n = 2) with a free-draining (constant) diffusivity,
    P = int_h0^hb g / int_ha^hb g, g = exp(U/kT) / r (../shared/BROWNIAN.md section 2),
    by scipy's adaptive quadrature of the public claysed.forces energy."""
    debye = float(electrolyte.debye_length(ionic_strength))
    grid = np.geomspace(h_a, h_b, 2001)
    shift = float(np.max(forces.net_energy(grid, r1, r2, psi, psi, debye, hamaker))) / KT

    def g(h):
        return np.exp(forces.net_energy(h, r1, r2, psi, psi, debye, hamaker) / KT - shift) / (r1 + r2 + h)

    breaks = list(grid[::100])
    num = sum(integrate.quad(g, lo, hi, limit=200)[0] for lo, hi in zip(breaks[:-1], breaks[1:]) if hi > h0
              for lo in [max(lo, h0)])
    den = sum(integrate.quad(g, lo, hi, limit=200)[0] for lo, hi in zip(breaks[:-1], breaks[1:]))
    return num / den


# 0.2 um spheres at 10 mM with A = 1e-20 J: double-layer barriers of none, 2.1 and 5.8 kT
# near 2-3 nm, 3-D Fuchs W = 0.92, 1.04 and 3.8 (benchmarks/brownian_validation.py), and only
# shallow (<= 0.5 kT) outer wells
SPLITTING_CASES = [0.010, 0.015, 0.018]


@pytest.mark.parametrize("potential", SPLITTING_CASES)
def test_capture_probability_matches_the_radial_quadrature(tmp_path, potential):
    # 1,000 pairs far apart, no gravity, each at a 40 nm gap (the inner gap is 15 nm);
    # a pair escapes when its gap first exceeds 120 nm in a frame (every step: the
    # engine's own first passage), else it is captured (bond_time) or undecided.
    k, d, r, hamaker = 1000, 0.2e-6, 0.1e-6, 1e-20
    h0, hb, dt = 40e-9, 120e-9, 2e-6
    width = 10e-6 * k
    xc = (np.arange(k) + 0.5) * width / k
    x = np.column_stack([xc - (r + h0 / 2), xc + (r + h0 / 2)]).ravel()
    y = np.full(2 * k, 50e-6)
    cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "ionic_strength": 0.01,
                                   "surface_potential": potential, "hamaker_constant": hamaker},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d,
                                     "initial_state_csv": _csv(tmp_path, x, y, np.full(2 * k, d))},
                       "domain": {"box_width": width, "box_height": 100e-6},
                       "numerics": {"brownian_time_step": dt, "duration": 4e-3, "frame_interval": dt}})
    traj = simulate(cfg, progress=False)
    assert traj.inner_gap < h0  # the pairs start where the step resolves their forces
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - d
    escaped_at = np.where((gap > hb).any(axis=0), traj.times[np.argmax(gap > hb, axis=0)], np.inf)
    captured_at = np.nan_to_num(traj.bond_time[::2], nan=np.inf)
    decided = np.isfinite(np.minimum(escaped_at, captured_at))
    assert decided.mean() > 0.97
    p_engine = (captured_at < escaped_at)[decided].mean()
    p_ref = _radial_splitting(r, r, potential, 0.01, hamaker, h0, cfg.numerics.capture_gap, hb)
    sem = np.sqrt(p_ref * (1 - p_ref) / decided.sum())  # binomial
    print(f"psi={potential}: engine {p_engine:.4f}, quadrature {p_ref:.4f}, sem {sem:.4f}, decided {decided.sum()}")
    assert abs(p_engine - p_ref) < 4 * sem, (p_engine, p_ref, sem)


@pytest.mark.parametrize("ionic_strength", [1.0, 0.001])
def test_brownian_run_is_bit_identical_for_any_chunking(monkeypatch, ionic_strength):
    # 300 particles of the paper's sizes with gravity, pair forces and captures; the
    # noise is keyed by (seed, step, cluster), so 1, 2 and 3 row chunks give the same bits
    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": ionic_strength},
                       "particles": {"num_particles": 300},
                       "numerics": {"duration": 0.05, "frame_interval": 0.01}})
    runs = [simulate(cfg, progress=False, threads=t) for t in (1, 2, 3)]
    assert runs[0].counters["barrier_escapes"] + runs[0].counters["barrier_captures"] > 0
    for other in runs[1:]:
        for name in ("x", "y", "aggregate_id", "bond_time"):
            assert np.array_equal(getattr(runs[0], name), getattr(other, name), equal_nan=True), name


def test_brownian_run_above_the_serial_threshold_is_bit_identical_on_two_threads():
    # the real chunking (run.force_chunks, no monkeypatch): 2,500 particles at 1 M run the
    # threaded passes of the Brownian step (noise kicks, moves, walls, barrier candidates,
    # list rebuilds, displacements, drag geometry) on 2 chunks, first with every cluster a
    # single sphere (the fused pass), then with rigid clusters after the first captures
    n = run.PARALLEL_MIN_PARTICLES + 500
    if run.force_chunks(n, 2).size != 3:
        pytest.skip("Numba has fewer than 2 threads")
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 1.0},
                       "particles": {"num_particles": n},
                       "numerics": {"duration": 0.01, "frame_interval": 0.005}})
    serial, threaded = (simulate(cfg, progress=False, threads=t) for t in (1, 2))
    assert serial.counters["barrier_captures"] > 0 and serial.counters["neighbour_rebuilds"] > 1
    assert np.unique(serial.aggregate_id[-1]).size < n
    for name in ("x", "y", "aggregate_id", "bond_time"):
        assert np.array_equal(getattr(serial, name), getattr(threaded, name), equal_nan=True), name
    assert serial.counters == threaded.counters


def test_brownian_refusals_name_the_key():
    base = {"physics": {"brownian": True}, "numerics": {"duration": 0.1, "frame_interval": 0.05}}
    with pytest.raises(ConfigError, match="physics.temperature"):
        load_config({**base, "physics": {"brownian": True, "temperature": 400.0}})
    with pytest.raises(ConfigError, match="physics.van_der_waals_model"):
        load_config({**base, "physics": {"brownian": True, "van_der_waals_model": "paper_eq2"}})
    with pytest.raises(ConfigError, match="numerics.brownian_time_step"):
        load_config({**base, "numerics": {"duration": 0.1, "frame_interval": 0.05, "brownian_time_step": 0.06}})
    # a step too long for the forces outside a given inner gap is refused before the run
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 1.0},
                       "particles": {"num_particles": 50},
                       "numerics": {"duration": 0.1, "frame_interval": 0.05, "brownian_inner_gap": 2e-9}})
    with pytest.raises(ConfigError, match="numerics.brownian_inner_gap .* too small for numerics.brownian_time_step"):
        simulate(cfg, progress=False)
    # a slow well inside the inner zone (1 M, 100 mV: secondary wells of the small pairs)
    # without bonding (no trap bond can hold it) is refused
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 1.0, "surface_potential": 0.1},
                       "particles": {"num_particles": 50},
                       "numerics": {"duration": 1.0, "frame_interval": 0.5, "bonding": False}})
    with pytest.raises(ConfigError, match=r"numerics.brownian_time_step: a potential well .* trapped for"):
        simulate(cfg, progress=False)


@pytest.mark.parametrize("dt", [4e-5, 1e-5])
def test_zero_temperature_limit_is_the_deterministic_approach(tmp_path, dt):
    # The two-body problem of test_engine_two_body (1 um above 0.5 um, 0.4 um apart, 1 M,
    # 50 mV: no barrier) with kT scaled by 1e-12: no noise, and the splitting probability
    # of a downhill inner zone is 1, so the pair bonds when it first reaches the inner gap.
    # Reference: Radau's time to reach that gap; Euler-Maruyama is first order in dt.
    from test_engine_two_body import D_BIG, D_SMALL, GAP0, Y_SMALL0, reference

    r1, r2 = 0.5 * D_BIG, 0.5 * D_SMALL
    csv = _csv(tmp_path, [10e-6, 10e-6], [Y_SMALL0 + r1 + r2 + GAP0, Y_SMALL0], [D_BIG, D_SMALL])
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 1.0, "surface_potential": 0.05},
                       "particles": {"num_particles": 2, "initial_state_csv": csv, "diameter_min": D_SMALL,
                                     "diameter_max": D_BIG},
                       "domain": {"box_width": 20e-6, "box_height": 40e-6},
                       "numerics": {"brownian_time_step": dt, "duration": 0.3, "frame_interval": 0.05}})
    traj = simulate(cfg, progress=False, thermal_energy_scale=1e-12)
    assert traj.counters["barrier_captures"] == 1 and traj.counters["barrier_escapes"] == 0
    h_q = traj.inner_gap

    def reach_inner(_t, s):
        return s[0] - s[1] - r1 - r2 - h_q

    reach_inner.terminal = True
    t_ref = reference(traj, 1.0, events=reach_inner).t_events[0][0]
    # first order: the error of the crossing time is a few steps, and it shrinks with dt
    print(f"dt={dt:g}: bond {traj.bond_time[0]:.6f} s, Radau {t_ref:.6f} s, error {(traj.bond_time[0] - t_ref) / dt:.2f} dt")
    assert abs(traj.bond_time[0] - t_ref) < 5 * dt, (traj.bond_time[0], t_ref)
    # bonded at the primary minimum, as the deterministic engine bonds
    assert np.hypot(traj.x[-1, 1] - traj.x[-1, 0], traj.y[-1, 1] - traj.y[-1, 0]) - r1 - r2 < cfg.physics.born_gap


def test_brownian_resume_after_a_crash_is_bit_identical(tmp_path, monkeypatch):
    # the random stream is keyed by the step count, which the checkpoint carries
    from claysed.engine import brownian

    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 1.0},
                       "particles": {"num_particles": 200},
                       "numerics": {"duration": 0.05, "frame_interval": 0.01, "checkpoint_interval": 1e-6}})
    whole = simulate(cfg, progress=False)
    resumed = killed_and_resumed(cfg, tmp_path / "run.checkpoint.npz", monkeypatch, brownian)
    for name in ("x", "y", "aggregate_id", "bond_time"):
        assert np.array_equal(getattr(whole, name), getattr(resumed, name), equal_nan=True), name
    assert resumed.counters == whole.counters


def _mean_escape_time(r, psi, ionic_strength, hamaker, h0, h_c, h_b):
    """Mean first-passage time (s) from gap h0 to h_b with a reflecting gap h_c < h0: the
    radial problem in a plane with the free-draining relative diffusivity D = 2 kT/zeta,
    T = int_h0^hb e^U(s)/(r(s) D) int_hc^s r e^-U dr ds (../shared/BROWNIAN.md section 2),
    by nested scipy quadrature of the public claysed.forces energy."""
    debye = float(electrolyte.debye_length(ionic_strength))

    def u(h):
        return forces.net_energy(h, r, r, psi, psi, debye, hamaker) / KT

    diffusivity = 2 * KT / (3 * np.pi * MU * 2 * r)

    def inner(s):
        return integrate.quad(lambda h: (2 * r + h) * np.exp(-u(h)), h_c, s, limit=200)[0]

    return integrate.quad(lambda s: np.exp(u(s)) / ((2 * r + s) * diffusivity) * inner(s), h0, h_b, limit=200)[0]


def test_secondary_minimum_escape_time_matches_the_first_passage_quadrature(tmp_path):
    # 500 pairs of 0.5 um spheres at 1 mM, 30 mV, A = 1e-19 J: a 2.9 kT secondary well at
    # a 49.7 nm gap, resolved by the step (dt = 0.5 us: inner gap 26 nm, where U is 7 kT
    # above the well bottom, so the zone acts as the reflecting inner wall).  Each pair
    # starts at the well bottom; its escape time is the first frame with a gap > 100 nm.
    k, d, r, hamaker, psi = 500, 0.5e-6, 0.25e-6, 1e-19, 0.03
    debye = float(electrolyte.debye_length(0.001))
    grid = np.geomspace(20e-9, 200e-9, 4001)
    h0 = float(grid[np.argmin(forces.net_energy(grid, r, r, psi, psi, debye, hamaker))])
    hb, dt, frame = 100e-9, 5e-7, 4e-6
    width = 10e-6 * k
    xc = (np.arange(k) + 0.5) * width / k
    x = np.column_stack([xc - (r + h0 / 2), xc + (r + h0 / 2)]).ravel()
    cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "ionic_strength": 0.001,
                                   "surface_potential": psi, "hamaker_constant": hamaker},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d,
                                     "initial_state_csv": _csv(tmp_path, x, np.full(2 * k, 50e-6), np.full(2 * k, d))},
                       "domain": {"box_width": width, "box_height": 100e-6},
                       "numerics": {"brownian_time_step": dt, "duration": 0.02, "frame_interval": frame}})
    traj = simulate(cfg, progress=False)
    assert traj.inner_gap < 30e-9 and traj.counters["barrier_captures"] == 0
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - d
    out = (gap > hb).any(axis=0)
    assert out.mean() > 0.99  # 20 ms is 10 mean escape times
    times = traj.times[np.argmax(gap > hb, axis=0)][out]
    t_ref = _mean_escape_time(r, psi, 0.001, hamaker, h0, traj.inner_gap, hb)
    sem = times.std() / np.sqrt(times.size)
    print(f"escape: engine {times.mean() * 1e3:.3f} ms, quadrature {t_ref * 1e3:.3f} ms, sem {sem * 1e3:.3f} ms")
    # frames every 4 us bias the first passage late by at most a frame
    assert abs(times.mean() - t_ref) < 4 * sem + frame, (times.mean(), t_ref, sem)


def test_bounded_pair_cache_changes_no_bit():
    # Brownian mode's per-pair cache (capture probabilities, wells: engine.paircache) has
    # Params.pair_cache slots and evicts the least recently used pair of a full bucket; its
    # values are pure functions of the pair, so a run with one bucket of 8 slots, evicting
    # many times, has the bits of one whose table never fills
    from claysed.engine import brownian, paircache, state as engine_state
    from claysed.engine.initial import make_initial_state

    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 0.01},  # wells and trap bonds
                       "particles": {"num_particles": 300}, "numerics": {"duration": 0.05, "frame_interval": 0.05}})
    initial = make_initial_state(cfg)
    n = initial.radius.size
    results = []
    for slots in (1 << 16, 8):
        x, y = initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy()
        p, b, _, _ = run._setup(cfg, initial, x, y, np.arange(n, dtype=np.int64), np.ones(n, np.bool_),
                                np.full(n, np.nan))
        p = p._replace(pair_cache=slots)
        w = engine_state.new_work(b.label, p)
        assert w.pairs.key.size == slots
        counters, fault = np.zeros(engine_state.NUM_COUNTERS, np.int64), np.zeros(5)
        status, _ = brownian.advance(b, p, w, 0.0, 0.05, 10**9, counters, fault, run.force_chunks(n, 1))
        assert status == 0
        results.append((b, w, counters))
    (b0, w0, c0), (b1, w1, c1) = results
    s0, s1 = w0.pairs.stats, w1.pairs.stats
    assert s0[paircache.S_EVICTIONS] == 0 and s0[paircache.S_WELLS] > 32
    assert c0[engine_state.COUNTER_NAMES.index("trap_bonds")] > 0
    # the large table computed each pair's well once: as many as it holds
    assert s0[paircache.S_WELLS] == np.count_nonzero(w0.pairs.key >= 0)
    assert s1[paircache.S_EVICTIONS] > 100 and s1[paircache.S_WELLS] > s0[paircache.S_WELLS]  # computed again
    assert np.array_equal(c0, c1)
    for name in ("x", "y", "label", "mobile", "bond_time"):
        assert np.array_equal(getattr(b0, name), getattr(b1, name), equal_nan=True), name
    for name in ("core", "i", "j", "release", "fate", "count"):
        assert np.array_equal(getattr(w0.traps, name), getattr(w1.traps, name)), name


def test_singleton_geometry_between_depositions_is_the_recomputed_one():
    # While every cluster is one sphere, brownian.advance moves only the drag centres
    # (clusters.singleton_centres) and recomputes the drags and mobilities after a
    # deposition: at the end of a run of singletons that deposit, the work record holds
    # what cluster_geometry computes from the final state on a fresh record
    from claysed.engine import brownian, clusters, state as engine_state
    from claysed.engine.initial import make_initial_state

    cfg = load_config({"physics": {"brownian": True, "ionic_strength": 0.001},  # no captures at 1 mM
                       "particles": {"num_particles": 200}, "numerics": {"duration": 0.02, "frame_interval": 0.02}})
    initial = make_initial_state(cfg)
    n = initial.radius.size
    x, y = initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy()
    low = np.argsort(y)[:12]  # the lowest spheres, put within a few capture gaps of the floor
    y[low] = initial.radius[low] + 3.0 * cfg.numerics.capture_gap
    p, b, w, _ = run._setup(cfg, initial, x, y, np.arange(n, dtype=np.int64), np.ones(n, np.bool_),
                            np.full(n, np.nan))
    counters, fault = np.zeros(engine_state.NUM_COUNTERS, np.int64), np.zeros(5)
    status, _ = brownian.advance(b, p, w, 0.0, 0.02, 10**9, counters, fault, run.force_chunks(n, 1))
    assert status == 0 and clusters.all_single(b.label)
    deposited = counters[engine_state.C_DEPOSITIONS]
    assert 3 <= deposited == np.count_nonzero(~b.mobile), deposited
    fresh = engine_state.new_rigid(n, False)
    clusters.cluster_geometry(b, b.x, b.y, fresh, True)
    for name in ("czeta", "cx", "cy", "cxi", "mobility"):
        assert np.array_equal(getattr(w.rig, name), getattr(fresh, name)), name
    assert (w.rig.mobility[~b.mobile] == 0.0).all()


def test_pair_cache_keeps_the_recently_used_pairs():
    # engine.paircache.slot_of against its definition: a key is found where it was put;
    # a new key takes an empty slot of its bucket first, then the least recently used one
    from claysed.engine import paircache

    c = paircache.new_pair_cache(paircache.WAYS)  # one bucket
    slots = [paircache.slot_of(c, k) for k in range(paircache.WAYS)]
    assert sorted(slots) == list(range(paircache.WAYS)) and (c.key >= 0).all()
    assert np.isnan(c.value).all() and c.stats[paircache.S_EVICTIONS] == 0
    c.value[slots[3], 0] = 0.25
    for k in range(paircache.WAYS):  # touch every key but 5, in order: 5 becomes the oldest
        if k != 5:
            assert paircache.slot_of(c, k) == slots[k]
    assert paircache.slot_of(c, 3) == slots[3] and c.value[slots[3], 0] == 0.25  # kept
    s = paircache.slot_of(c, 100)
    assert s == slots[5] and c.key[s] == 100 and np.isnan(c.value[s]).all()
    assert c.stats[paircache.S_EVICTIONS] == 1
    big = paircache.new_pair_cache(1000)
    assert big.key.size == 1000 and big.value.shape == (1000, 5)
    keys = np.arange(0, 10**9, 10**9 // 900)
    for k in keys:
        paircache.slot_of(big, k)
    # a few full buckets evict (hashing is not perfect), but nearly every key is still held
    held = np.isin(keys, big.key).mean()
    assert held > 0.9, held
