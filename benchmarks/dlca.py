"""2-D diffusion-limited cluster-cluster aggregation at scale: the fractal dimension.

    .venv/bin/python benchmarks/dlca.py                      # 10,000 particles
    .venv/bin/python benchmarks/dlca.py --particles 20000 --duration 20

Monodisperse discs (0.2 um) at area fraction 0.05 in a box periodic in x and y, no
gravity, no pair forces, sticking at contact (physics.sticking: contact), every cluster
diffusing with its own free-draining drag, the step set by the most mobile cluster
(numerics.brownian_displacement = 0.05 d).  Prints the cluster statistics of each frame and
the fractal dimension from R_g against cluster mass (clusters of >= 20 members, the last
frames), with its fit range and standard error, against 1.42 ± 0.03 (Jullien, Kolb &
Botet 1984) and ≈ 1.45 (Meakin 1983).  Never asserts.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from claysed.analysis import fractal
from claysed.engine import load_config, simulate


def config(n: int, duration: float, frames: int, step: float, seed: int, d: float = 2e-7):
    return load_config({
        "physics": {"brownian": True, "sticking": "contact", "double_layer_model": "none",
                    "van_der_waals_model": "none", "gravity": 0.0},
        "particles": {"num_particles": n, "diameter_min": d, "diameter_max": d, "placement": "random",
                      "min_initial_gap": 1e-9},
        "domain": {"area_fraction": 0.05, "aspect_ratio": 1.0, "top_boundary": "periodic"},
        "numerics": {"duration": duration, "frame_interval": duration / frames,
                     "brownian_time_step": min(1e-2, duration / frames), "brownian_displacement": step * d,
                     "interaction_cutoff": 2e-9, "neighbour_skin": 2 * d},
        "seed": seed})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=10_000)
    parser.add_argument("--duration", type=float, default=12.0, help="s (diffusion time d^2/D = 0.016 s)")
    parser.add_argument("--frames", type=int, default=12)
    parser.add_argument("--step", type=float, default=0.05, help="rms step of the fastest cluster, in diameters")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--min-size", type=int, default=20)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    cfg = config(args.particles, args.duration, args.frames, args.step, args.seed)
    print(f"DLCA: {args.particles} discs of 0.2 um, area fraction 0.05, periodic x and y, {args.duration} s, "
          f"step {args.step} d rms of the fastest cluster, seed {args.seed}, threads {args.threads}; "
          f"load {os.getloadavg()[0]:.2f}")
    cpu, wall = time.process_time(), time.perf_counter()
    traj = simulate(cfg, progress=False, threads=args.threads)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    c = traj.counters
    print(f"CPU {cpu:.1f} s, wall {wall:.1f} s, steps {c['steps']}, rebuilds {c['neighbour_rebuilds']}, "
          f"bonds {c['barrier_captures']}; load after {os.getloadavg()[0]:.2f}")
    print(f"{'t [s]':>7} {'clusters':>8} {'mean N':>7} {'max N':>6} {'N>=20':>6} {'D_f':>6} {'SE':>5} {'fit N range':>12}")
    for k in range(1, traj.times.size):
        x = traj.x[k] + traj.image_x[k] * traj.initial.box_width
        y = traj.y[k] + traj.image_y[k] * traj.initial.box_height
        _, sizes, rg = fractal.cluster_gyration(x, y, traj.initial.radius, traj.aggregate_id[k])
        try:
            fit = fractal.fractal_dimension(sizes, rg, args.min_size)
            text = f"{fit.dimension:6.3f} {fit.standard_error:5.3f} {fit.min_size:>5d}-{fit.max_size:<6d}"
        except ValueError:
            text = "   (too few clusters)"
        print(f"{traj.times[k]:7.2f} {sizes.size:8d} {sizes.mean():7.2f} {sizes.max():6d} "
              f"{(sizes >= args.min_size).sum():6d} {text}")
    # pooled over the last third of the frames: each cluster once per frame (frames are
    # correlated, so the pooled SE is a lower bound; the last frame's own fit is above)
    last = range(traj.times.size - max(1, (traj.times.size - 1) // 3), traj.times.size)
    pooled_n, pooled_rg = [], []
    for k in last:
        x = traj.x[k] + traj.image_x[k] * traj.initial.box_width
        y = traj.y[k] + traj.image_y[k] * traj.initial.box_height
        _, sizes, rg = fractal.cluster_gyration(x, y, traj.initial.radius, traj.aggregate_id[k])
        pooled_n.append(sizes)
        pooled_rg.append(rg)
    fit = fractal.fractal_dimension(np.concatenate(pooled_n), np.concatenate(pooled_rg), args.min_size)
    print(f"pooled frames t = {traj.times[last[0]]:.2f}-{traj.times[-1]:.2f} s: D_f = {fit.dimension:.3f} "
          f"± {fit.standard_error:.3f} over {fit.num_clusters} clusters of {fit.min_size}-{fit.max_size} members "
          f"(reference 1.42 ± 0.03, Jullien, Kolb & Botet 1984; ≈ 1.45, Meakin 1983)")


if __name__ == "__main__":
    main()
