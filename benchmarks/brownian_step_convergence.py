"""Brownian mode: convergence of the aggregation statistics with the step (issue 14).

    .venv/bin/python benchmarks/brownian_step_convergence.py                 # 1 mM, 10 mM, 1 M; 2 s; 4 seeds
    .venv/bin/python benchmarks/brownian_step_convergence.py --strengths 0.01 --duration 1 --seeds 2
    .venv/bin/python benchmarks/brownian_step_convergence.py --inner-gap 1e-7 --seeds 8 --jobs 2

The paper run with Brownian motion (700 particles of 0.05-1 um, 50 mV, gravity, the
default config with ``physics.brownian: true``; the inner gap chosen automatically for each
step, so it grows with dt: 71 to 92 nm at 1 mM, 38 to 81 nm at 10 mM and 1 M) for a fixed
physical time at dt = 1e-5, 2e-5, 5e-5 and 1e-4 s, one run per seed (seeds 1..n, the same
initial state for a seed at every dt).  Printed per (ionic strength, dt), as the mean over
seeds +- its standard error (sample s.d. / sqrt(seeds)), all at the final time:

* ``clustered``: fraction of the particles in an engine cluster of >= 2 (the engine's rigid
  clusters: permanent primary bonds and trap bonds; not the 10 A gap rule);
* ``size``: mean engine-cluster size, number-weighted over the clusters of >= 2;
* ``captures/p``: primary captures (barrier captures + trap falls) per particle;
* ``traps/p``: trap bonds formed per particle (each later breaks or holds);
* ``settled``: fraction of the particles whose cluster rests on the floor;
* ``height``: mean height of the particles' centres above the floor (um);
* ``close/p``: pairs of particles of different clusters within 200 nm (gap), per particle;
* ``near150``: fraction of the particles with another particle (of any cluster) within a
  150 nm gap: a definition that does not move with the step (every release gap here is
  <= 115 nm), unlike the engine's clusters, whose trap bonds hold the pairs that have not
  yet left the zone [h_a, h_out], and h_out = 1.25 h_q grows with dt.

With ``--inner-gap H`` every run uses the same inner gap ``numerics.brownian_inner_gap = H``
(m) instead of the automatic one, so the engine's clusters have the same definition at every
step and the columns test the convergence of the method at fixed h_q, the limit in which it
is exact (docs/engine.md, "When this is exact"). H must be at least the automatic gap of the
longest step, or the run is refused.  ``--jobs 2`` runs two seeds at a time (CPU time per run
is still printed).

Then a line per (ionic strength, dt > 1e-5 s) with each statistic's difference from
dt = 1e-5 s in units of the combined standard error (sqrt(se1^2 + se2^2); the seeds are
shared, so this ignores their correlation and overstates the error of a difference).
Prints the load (1-minute average) and CPU time of each run.  Never asserts.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

STEPS = (1e-5, 2e-5, 5e-5, 1e-4)
NAMES = ("clustered", "size", "captures/p", "traps/p", "settled", "height", "close/p", "near150")


def _statistics(traj) -> dict[str, float]:
    n = traj.x.shape[1]
    label = traj.aggregate_id[-1]
    _, inverse, counts = np.unique(label, return_inverse=True, return_counts=True)
    member = counts[inverse] >= 2
    c = traj.counters
    radius = traj.initial.radius
    x, y = traj.x[-1], traj.y[-1]
    width = traj.initial.box_width
    dx = x[:, None] - x[None, :]
    dx -= width * np.round(dx / width)  # periodic sides
    gap = np.hypot(dx, y[:, None] - y[None, :]) - radius[:, None] - radius[None, :]
    close = (gap < 200e-9) & (label[:, None] != label[None, :])
    np.fill_diagonal(gap, np.inf)
    near = (gap < 150e-9).any(axis=1)
    return {"clustered": member.mean(), "size": counts[counts >= 2].mean() if (counts >= 2).any() else 0.0,
            "captures/p": (c["barrier_captures"] + c["trap_falls"]) / n, "traps/p": c["trap_bonds"] / n,
            "settled": (traj.deposited[-1] != 0).mean(),
            "height": float(np.mean(y - radius)) * 1e6, "close/p": np.triu(close, 1).sum() / n,
            "near150": near.mean()}


def run(strength: float, dt: float, seed: int, duration: float,
        inner_gap: float | None = None) -> tuple[dict[str, float], float, float]:
    from claysed.engine import load_config, simulate

    numerics = {"brownian_time_step": dt, "duration": duration, "frame_interval": duration}
    if inner_gap is not None:
        numerics["brownian_inner_gap"] = inner_gap
    cfg = load_config({"seed": seed, "physics": {"brownian": True, "ionic_strength": strength},
                       "numerics": numerics})
    cpu = time.process_time()
    traj = simulate(cfg, progress=False)
    return _statistics(traj), time.process_time() - cpu, traj.inner_gap


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--strengths", type=float, nargs="+", default=[0.001, 0.01, 1.0])
    parser.add_argument("--steps", type=float, nargs="+", default=list(STEPS))
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--duration", type=float, default=2.0, help="physical time of each run [s]")
    parser.add_argument("--inner-gap", type=float, default=None,
                        help="fixed numerics.brownian_inner_gap for every run [m] (default: automatic per step)")
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time (processes)")
    args = parser.parse_args()
    run(0.001, 1e-5, 1, 1e-4)  # compile
    gap = "automatic inner gap" if args.inner_gap is None else f"inner gap fixed at {args.inner_gap * 1e9:g} nm"
    print(f"700 particles, 50 mV, {args.duration:g} s, seeds 1..{args.seeds}, {gap}; "
          "mean +- standard error over seeds")
    print(f"{'I (M)':>6} {'dt (s)':>7} {'h_q nm':>6} " + " ".join(f"{n:>17}" for n in NAMES) + "  CPU s/run  load")
    table = {}
    for strength in args.strengths:
        for dt in args.steps:
            load, rows, cpus = os.getloadavg()[0], [], []
            seeds = range(1, args.seeds + 1)
            with ProcessPoolExecutor(args.jobs) as pool:
                done = pool.map(run, *zip(*[(strength, dt, seed, args.duration, args.inner_gap) for seed in seeds]))
                for stats, cpu, h_q in done:
                    rows.append([stats[n] for n in NAMES])
                    cpus.append(cpu)
            a = np.array(rows)
            mean, se = a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(len(rows))
            table[strength, dt] = mean, se
            cells = " ".join(f"{m:>8.4g} +-{s:<7.2g}" for m, s in zip(mean, se))
            print(f"{strength:>6g} {dt:>7.0e} {h_q * 1e9:>6.1f} {cells}  {np.mean(cpus):>8.1f}  {load:>4.2f}",
                  flush=True)
    print("difference from the smallest step in combined standard errors (0: both exactly equal)")
    for strength in args.strengths:
        ref, ref_se = table[strength, args.steps[0]]
        for dt in args.steps[1:]:
            mean, se = table[strength, dt]
            err = np.hypot(se, ref_se)
            z = np.where(err > 0, (mean - ref) / np.where(err > 0, err, 1.0), 0.0)
            print(f"{strength:>6g} {dt:>7.0e}        " + " ".join(f"{v:>17.1f}" for v in z))


if __name__ == "__main__":
    main()
