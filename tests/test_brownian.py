"""Brownian mode (physics.brownian: true) against classical results computed outside the
engine (../shared/BROWNIAN.md; docs/engine.md, "Brownian mode").

Every statistical test states its expected standard error, fixes its seed, and allows a
few standard errors.  References are closed forms (Stokes-Einstein, the barometric
profile) or quadratures done here with scipy and the public ``claysed.forces`` API, not
with the engine's kernels.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import integrate

from claysed import constants, electrolyte, forces
from claysed.engine import load_config, pairs, rng, run, simulate
from claysed.errors import ConfigError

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
    # Waals attraction, A = 1e-18 J: capture probability 0.9999 from the inner gap, held
    # by a Born wall of 1e4 N/m);
    # the orientation angle diffuses with D_r = kT / xi, xi = 2 (zeta a^2 + pi mu d^3)
    # about the drag centre (free draining, the engine's own drag model)
    d, k = 1e-6, 200
    width = 400e-6
    xc = (np.arange(k) % 20 + 0.5) * width / 20
    yc = 20e-6 + (np.arange(k) // 20) * 20e-6
    x = np.column_stack([xc - 0.50025e-6, xc + 0.50025e-6]).ravel()
    y = np.repeat(yc, 2)
    cfg = load_config({"physics": {"brownian": True, "double_layer_model": "none", "gravity": 0.0,
                                   "hamaker_constant": 1e-18, "born_stiffness": 1e4},
                       "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d,
                                     "min_initial_gap": 0.0, "initial_state_csv": _csv(tmp_path, x, y, np.full(2 * k, d))},
                       "domain": {"box_width": width, "box_height": 300e-6},
                       "numerics": {"brownian_time_step": 1e-4, "duration": 0.2, "frame_interval": 2e-3}})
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
