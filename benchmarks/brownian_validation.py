"""Brownian mode: the barrier method against the radial quadrature, its convergence with
the step, and the paper run's cost.  Prints; never asserts.

    .venv/bin/python benchmarks/brownian_validation.py [--pairs 5000] [--skip-paper]

1. Capture probability of 0.2 um pairs at 10 mM (A = 1e-20 J) from a 40 nm gap before a
   120 nm gap, for barriers from none to W ~ 100+ (3-D Fuchs ratio, computed here), at
   brownian_time_step 4, 2 and 1 us, against the 1-D radial Smoluchowski splitting
   probability (tests/test_brownian.py::_radial_splitting, scipy quadrature).
2. The paper run (700 particles of 0.05-1 um, 7 s) with Brownian motion at the study's
   conditions that the method accepts: wall time, steps, step size, barrier decisions.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from test_brownian import _radial_splitting  # noqa: E402

from claysed import constants, electrolyte, forces  # noqa: E402
from claysed.engine import load_config, simulate  # noqa: E402
from claysed.errors import ConfigError  # noqa: E402

KT = constants.BOLTZMANN * constants.TEMPERATURE


def fuchs_w(r, psi, ionic_strength, hamaker, h_a):
    debye = float(electrolyte.debye_length(ionic_strength))
    g = np.geomspace(h_a, 4e-7, 20001)
    u = forces.net_energy(g, r, r, psi, psi, debye, hamaker) / KT
    big = 2 * r
    return big * np.trapezoid(np.exp(u) / (big + g) ** 2, g) + big / (big + g[-1]), float(u.max())


def splitting_run(potential, dt, pairs, seed):
    d, r, hamaker = 0.2e-6, 0.1e-6, 1e-20
    h0, hb = 40e-9, 120e-9
    width = 10e-6 * pairs
    xc = (np.arange(pairs) + 0.5) * width / pairs
    x = np.column_stack([xc - (r + h0 / 2), xc + (r + h0 / 2)]).ravel()
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "pairs.csv"
        pd.DataFrame({"x": x, "y": np.full(2 * pairs, 50e-6), "diameter": np.full(2 * pairs, d)}).to_csv(csv, index=False)
        cfg = load_config({"physics": {"brownian": True, "gravity": 0.0, "ionic_strength": 0.01,
                                       "surface_potential": potential, "hamaker_constant": hamaker},
                           "particles": {"num_particles": 2 * pairs, "diameter_min": d, "diameter_max": d,
                                         "initial_state_csv": str(csv)},
                           "domain": {"box_width": width, "box_height": 100e-6},
                           "numerics": {"brownian_time_step": dt, "duration": 4e-3, "frame_interval": dt}, "seed": seed})
        traj = simulate(cfg, progress=False)
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    gap = np.hypot(dx, traj.y[:, 1::2] - traj.y[:, ::2]) - d
    escaped = np.where((gap > hb).any(axis=0), traj.times[np.argmax(gap > hb, axis=0)], np.inf)
    captured = np.nan_to_num(traj.bond_time[::2], nan=np.inf)
    decided = np.isfinite(np.minimum(escaped, captured))
    ref = _radial_splitting(r, r, potential, 0.01, hamaker, h0, cfg.numerics.capture_gap, hb)
    return (captured < escaped)[decided].mean(), int(decided.sum()), ref, traj.inner_gap


def splitting(pairs: int) -> None:
    print(f"== capture probability from 40 nm before 120 nm, {pairs} pairs of 0.2 um, 10 mM, A = 1e-20 J ==")
    print(f"{'psi [mV]':>8} {'barrier [kT]':>12} {'W (3-D)':>9} {'dt [us]':>7} {'inner gap [nm]':>14} "
          f"{'engine':>8} {'quadrature':>10} {'(e-q)/sem':>9}")
    for psi in (0.010, 0.015, 0.018, 0.0205):
        w, barrier = fuchs_w(0.1e-6, psi, 0.01, 1e-20, 8e-10)
        for dt in (4e-6, 2e-6, 1e-6):
            p, n, ref, h_q = splitting_run(psi, dt, pairs, seed=11)
            sem = np.sqrt(ref * (1 - ref) / n)
            print(f"{psi * 1e3:>8.1f} {barrier:>12.2f} {w:>9.3g} {dt * 1e6:>7.0f} {h_q * 1e9:>14.1f} "
                  f"{p:>8.4f} {ref:>10.4f} {(p - ref) / sem:>9.2f}", flush=True)


def paper_runs() -> None:
    print("\n== the paper run with Brownian motion: 700 particles, 7 s, 50 mV unless stated, one thread ==")
    print(f"{'I [M]':>6} {'psi [mV]':>8} {'dt [s]':>7} {'wall [s]':>9} {'steps':>8} {'inner gap [nm]':>14} "
          f"{'captures':>8} {'escapes':>8} {'clusters':>8}")
    simulate(load_config({"physics": {"brownian": True, "ionic_strength": 1.0}, "particles": {"num_particles": 50},
                          "numerics": {"duration": 0.01, "frame_interval": 0.01}}), progress=False)
    for ionic_strength, psi in ((1.0, 0.05), (0.001, 0.05), (0.001, 0.25), (0.01, 0.25), (0.1, 0.05)):
        cfg = {"physics": {"brownian": True, "ionic_strength": ionic_strength, "surface_potential": psi}}
        try:
            config = load_config(cfg)
            start = time.perf_counter()
            traj = simulate(config, progress=False)
        except ConfigError as error:
            print(f"{ionic_strength:>6g} {psi * 1e3:>8.0f}  refused: {error}")
            continue
        c = traj.counters
        print(f"{ionic_strength:>6g} {psi * 1e3:>8.0f} {config.numerics.brownian_time_step:>7.0e} "
              f"{time.perf_counter() - start:>9.1f} {c['steps']:>8d} {traj.inner_gap * 1e9:>14.1f} "
              f"{c['barrier_captures']:>8d} {c['barrier_escapes']:>8d} {np.unique(traj.aggregate_id[-1]).size:>8d}",
              flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pairs", type=int, default=5000)
    parser.add_argument("--skip-paper", action="store_true")
    parser.add_argument("--skip-splitting", action="store_true")
    args = parser.parse_args()
    print(f"claysed Brownian validation on {os.cpu_count()} cores; load {os.getloadavg()[0]:.1f}")
    if not args.skip_splitting:
        splitting(args.pairs)
    if not args.skip_paper:
        paper_runs()


if __name__ == "__main__":
    main()
