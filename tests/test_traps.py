"""Trap bonds: a well inside Brownian mode's inner gap (claysed.engine.traps).

References are quadratures done here with scipy and the public ``claysed.forces`` energy
(../shared/BROWNIAN.md section 2), not with the engine's kernels.  The statistical test
states its standard error, fixes its seed and allows four of them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import integrate

from claysed import constants, electrolyte, forces
from claysed.engine import load_config, pairs, run, simulate
from claysed.engine import state as engine_state
from claysed.engine.traps import well_of
from claysed.errors import ConfigError
from engine_helpers import killed_and_resumed

KT = constants.BOLTZMANN * constants.TEMPERATURE
MU = constants.WATER_VISCOSITY
# 0.5 um spheres at 1 mM, 30 mV, A = 1e-19 J: a 2.9 kT secondary well at a 49.6 nm gap
# (test_brownian's escape test resolves it with dt = 0.5 us); with the inner gap set to
# 80 nm it lies inside the zone and a trap bond holds it.
R, PSI, HAMAKER, STRENGTH, INNER = 0.25e-6, 0.03, 1e-19, 0.001, 80e-9


def _config(tmp_path, x, y, duration, frame, **numerics):
    d = 2 * R
    path = tmp_path / "initial.csv"
    pd.DataFrame({"x": x, "y": y, "diameter": np.full(x.size, d)}).to_csv(path, index=False)
    return load_config({"physics": {"brownian": True, "gravity": 0.0, "ionic_strength": STRENGTH,
                                    "surface_potential": PSI, "hamaker_constant": HAMAKER},
                        "particles": {"num_particles": x.size, "diameter_min": d, "diameter_max": d,
                                      "initial_state_csv": str(path)},
                        "domain": {"box_width": float(x.max() + 5e-6), "box_height": 100e-6},
                        "numerics": {"brownian_time_step": 2e-6, "brownian_inner_gap": INNER, "duration": duration,
                                     "frame_interval": frame, **numerics}})


class _Radial:
    """The radial problem of the pair: g = exp(U/kT)/r, P = int r exp(-U/kT), by scipy's
    composite Simpson rule on 3 x 100,000 geometric nodes split at h_w and h_q (the
    engine uses the trapezoid rule on 1,600 nodes)."""

    def __init__(self, h_a, h_w, h_q, h_out):
        debye = float(electrolyte.debye_length(STRENGTH))
        self.h = np.unique(np.concatenate([np.geomspace(a, b, 100_001) for a, b in ((h_a, h_w), (h_w, h_q), (h_q, h_out))]))
        self.u = forces.net_energy(self.h, R, R, PSI, PSI, debye, HAMAKER) / KT
        self.w, self.q = np.searchsorted(self.h, h_w), np.searchsorted(self.h, h_q)
        self.umax = self.u.max()
        self.g = np.exp(self.u - self.umax) / (2 * R + self.h)

    def big_g(self, lo, hi):
        """int g from node lo to node hi (times exp(-umax))."""
        return integrate.simpson(self.g[lo:hi + 1], x=self.h[lo:hi + 1])

    def p_visit(self):
        return self.big_g(self.q, self.h.size - 1) / self.big_g(self.w, self.h.size - 1)

    def p_fall(self):
        return self.big_g(self.w, self.h.size - 1) / self.big_g(0, self.h.size - 1)

    def exit_time_times_d(self):
        """Mean first passage from h_w to h_a or h_out (both absorbing) times D:
        T(h_w) = int_{h_w}^{h_out} g (P - C), P(s) = int_{h_w}^s r e^-U, C = int g P / int g."""
        weight = (2 * R + self.h) * np.exp(np.minimum(self.u[self.w] - self.u, 700))
        w = self.w  # P from h_w outward and inward: no cancellation against the primary side
        big_p = np.concatenate([-integrate.cumulative_simpson(weight[w::-1], x=-self.h[w::-1], initial=0.0)[::-1],
                                integrate.cumulative_simpson(weight[w:], x=self.h[w:], initial=0.0)[1:]])
        c = integrate.simpson(self.g * big_p, x=self.h) / integrate.simpson(self.g, x=self.h)
        return integrate.simpson((self.g * (big_p - c))[self.w:], x=self.h[self.w:]) * np.exp(self.umax - self.u[self.w])


def test_well_quadratures_match_scipy(tmp_path):
    cfg = _config(tmp_path, np.array([10e-6, 12e-6]), np.array([50e-6, 50e-6]), 0.01, 0.005)
    p = engine_state.make_params(cfg, 1e-3, 1e-3, inner_gap=INNER)
    h_w, p_visit, tau_d, p_fall = well_of(R, R, PSI, PSI, p)
    debye = float(electrolyte.debye_length(STRENGTH))
    grid = np.geomspace(20e-9, INNER, 40001)
    bottom = grid[np.argmin(forces.net_energy(grid, R, R, PSI, PSI, debye, HAMAKER))]
    assert h_w == pytest.approx(bottom, rel=5e-3)  # the engine's node spacing is 0.3 %
    ref = _Radial(p.capture_gap, h_w, INNER, p.release_gap)
    assert p_visit == pytest.approx(ref.p_visit(), rel=1e-3)
    assert p_fall == pytest.approx(ref.p_fall(), rel=1e-3)
    assert tau_d == pytest.approx(ref.exit_time_times_d(), rel=1e-3)
    # the 1.99 ms of test_brownian's resolved escape (there: to 100 nm, reflecting inside)
    assert tau_d / (2 * KT / (6 * np.pi * MU * R)) == pytest.approx(1.99e-3, rel=0.01)


def test_trap_bonds_hold_pairs_for_the_mean_exit_time(tmp_path):
    # 500 pairs far apart, each starting at an 85 nm gap (just outside the inner gap, where
    # the step resolves the force).  Every entry into the inner gap is a Bernoulli trial:
    # trapped with p_visit, else put at the release gap; a trap bond lasts an exponential
    # time of mean tau (exit by the outer barrier: p_fall ~ 1e-15).  Engine statistics
    # against the scipy quadrature: p_visit from the counters (binomial error), tau as the
    # censored-exponential estimate (bonded time over the number of releases, error tau /
    # sqrt(releases)).
    k, h0, frame, duration = 500, 85e-9, 1e-5, 0.02
    xc = (np.arange(k) + 0.5) * 10e-6
    x = np.column_stack([xc - (R + h0 / 2), xc + (R + h0 / 2)]).ravel()
    cfg = _config(tmp_path, x, np.full(2 * k, 50e-6), duration, frame)
    traj = simulate(cfg, progress=False)
    c = traj.counters
    assert c["trap_falls"] == 0 and c["barrier_captures"] == 0
    trials = c["trap_bonds"] + c["barrier_escapes"]
    p = engine_state.make_params(cfg, 1e-3, 1e-3, inner_gap=INNER)
    h_w = well_of(R, R, PSI, PSI, p)[0]
    ref = _Radial(p.capture_gap, h_w, INNER, p.release_gap)
    p_ref = ref.p_visit()
    sem_p = np.sqrt(p_ref * (1 - p_ref) / trials)
    bonded = traj.aggregate_id[:, ::2] == traj.aggregate_id[:, 1::2]
    bonded_time = bonded[1:].sum() * frame
    tau_ref = ref.exit_time_times_d() / (2 * KT / (6 * np.pi * MU * R))
    tau = bonded_time / c["trap_escapes"]
    sem_tau = tau_ref / np.sqrt(c["trap_escapes"])
    print(f"p_visit engine {c['trap_bonds'] / trials:.4f} ref {p_ref:.4f} sem {sem_p:.4f} ({trials} entries); "
          f"tau engine {tau * 1e3:.3f} ms ref {tau_ref * 1e3:.3f} ms sem {sem_tau * 1e3:.3f} ms "
          f"({c['trap_escapes']} releases)")
    assert trials > 1000 and c["trap_escapes"] > 500
    assert abs(c["trap_bonds"] / trials - p_ref) < 4 * sem_p
    assert abs(tau - tau_ref) < 4 * sem_tau
    # while bonded the pair sits at the well bottom, one rigid cluster
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - 2 * R
    assert np.allclose(gap[bonded], h_w, rtol=1e-6, atol=1e-12)


@pytest.mark.parametrize("ionic_strength", [0.1])
def test_trap_bonds_are_bit_identical_for_any_chunking_and_resume(tmp_path, monkeypatch, ionic_strength):
    # 300 particles of the paper's sizes at 0.1 M (secondary wells of a few nm, inside the
    # inner gap): trap bonds form and break; the result is the same for 1 and 2 row chunks
    # and after a kill and resume from the checkpoint, which carries the trap bonds.
    from claysed.engine import brownian

    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = load_config({"physics": {"brownian": True, "ionic_strength": ionic_strength},
                       "particles": {"num_particles": 300},
                       "numerics": {"duration": 0.05, "frame_interval": 0.01, "checkpoint_interval": 1e-6}})
    runs = [simulate(cfg, progress=False, threads=t) for t in (1, 2)]
    c = runs[0].counters
    assert c["trap_bonds"] > 0 and c["trap_escapes"] + c["trap_falls"] > 0, c
    runs.append(killed_and_resumed(cfg, tmp_path / "run.checkpoint.npz", monkeypatch, brownian))
    for other in runs[1:]:
        for name in ("x", "y", "aggregate_id", "bond_time"):
            assert np.array_equal(getattr(runs[0], name), getattr(other, name), equal_nan=True), name
        assert other.counters == runs[0].counters


def test_a_trap_without_bonding_is_refused(tmp_path):
    # without numerics.bonding there is no trap bond: the well's residence would be lost
    x = np.array([10e-6, 12e-6])
    cfg = _config(tmp_path, x, np.array([50e-6, 50e-6]), 1.0, 0.5, bonding=False)
    with pytest.raises(ConfigError, match=r"numerics.brownian_inner_gap: a potential well .* inside the inner gap"):
        simulate(cfg, progress=False)
