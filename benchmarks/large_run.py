"""The large preset's simulation run end to end: N = 10^5 particles for 7 s (issue 15).

    .venv/bin/python benchmarks/large_run.py                       # the preset as it is, 2 threads
    .venv/bin/python benchmarks/large_run.py --duration 0.1        # a short look first
    .venv/bin/python benchmarks/large_run.py --dt 1e-5 --inner-gap null --duration 0.05

Runs the simulate job of ``config/presets/large.yaml`` (its ``simulation`` section at the
preset's one grid point and seed, exactly what ``snakemake --configfile
config/presets/large.yaml`` gives the simulate rule) with ``--threads`` threads, its frames
streamed to a netCDF file in a temporary directory (removed afterwards), and prints:

* wall time and CPU (process) time of the run, steps, wall and CPU ns per particle-step;
* the peak resident set size of the process minus its RSS after compiling (a run of 2,100
  particles on the same threads first; 50 on one thread), per particle (the one frame a
  streamed run holds is part of it);
* the run's counters and the load (1-minute average) before and after.

``--dt``, ``--inner-gap`` (m, or ``null`` for the automatic gap), ``--duration`` and
``--particles`` override the preset's; ``--pair-cache`` sets the slots of the per-pair cache
(a diagnostic of memory, not a config key: it changes no result).  Progress lines go to stderr.  Never asserts.
"""

from __future__ import annotations

import argparse
import logging
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import yaml
from scale import _rss_kib  # (benchmarks/scale.py: the resident set size now, KiB)

ROOT = Path(__file__).resolve().parents[1]


def preset_run(path: Path) -> dict:
    """The simulate job's run config of a one-point, one-seed preset (as the workflow builds it)."""
    preset = yaml.safe_load(path.read_text())
    run = {section: dict(values) for section, values in preset["simulation"].items()}
    point = preset["sweeps"]["ionic_strength"]
    run.setdefault("physics", {}).update(ionic_strength=point["values"][0],
                                         surface_potential=point["surface_potential"])
    run["seed"] = int(preset["seeds"][0])
    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", type=Path, default=ROOT / "config" / "presets" / "large.yaml")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--dt", type=float, default=None, help="numerics.brownian_time_step [s]")
    parser.add_argument("--inner-gap", default=None, help="numerics.brownian_inner_gap [m] or null")
    parser.add_argument("--duration", type=float, default=None, help="numerics.duration [s]")
    parser.add_argument("--particles", type=int, default=None, help="particles.num_particles")
    parser.add_argument("--pair-cache", type=int, default=None,
                        help="diagnostic: Params.pair_cache, the slots of the per-pair cache "
                             "(engine.paircache; 0: the engine's default, 4 per particle)")
    args = parser.parse_args()
    logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(asctime)s %(message)s")

    from claysed.engine import load_config, simulate

    if args.pair_cache is not None:  # not a config key: it changes no result (tests/test_brownian.py)
        from claysed.engine import run as engine_run

        make_params = engine_run.engine_state.make_params
        engine_run.engine_state.make_params = lambda *a, **k: make_params(*a, **k)._replace(pair_cache=args.pair_cache)

    run = preset_run(args.preset)
    numerics = run.setdefault("numerics", {})
    if args.dt is not None:
        numerics["brownian_time_step"] = args.dt
    if args.inner_gap is not None:
        numerics["brownian_inner_gap"] = None if args.inner_gap == "null" else float(args.inner_gap)
    if args.duration is not None:
        numerics["duration"] = args.duration
        numerics["frame_interval"] = min(numerics.get("frame_interval", 0.1), args.duration)
    if args.particles is not None:
        run.setdefault("particles", {})["num_particles"] = args.particles
    config = load_config(run)
    n = config.particles.num_particles
    from claysed.engine.run import PARALLEL_MIN_PARTICLES

    # compile (and load netCDF4) first, the threaded kernels too: a run above the serial
    # threshold on the same threads (with an empty Numba cache, compiling them inside the
    # measured run would put LLVM's memory into its peak)
    warm = PARALLEL_MIN_PARTICLES + 100 if args.threads > 1 else 50
    dt = config.numerics.brownian_time_step
    with tempfile.TemporaryDirectory() as tmp:
        small = dict(run, particles=dict(run.get("particles", {}), num_particles=warm),
                     numerics=dict(numerics, duration=5 * dt, frame_interval=5 * dt))
        simulate(load_config(small), progress=False, threads=args.threads, output=os.path.join(tmp, "small.nc"))
    baseline = _rss_kib()
    print(f"{args.preset.name}: {n} particles, {config.numerics.duration:g} s, dt = "
          f"{config.numerics.brownian_time_step:g} s, inner gap {numerics.get('brownian_inner_gap')}, "
          f"{config.physics.ionic_strength:g} M, {config.physics.surface_potential * 1e3:g} mV, "
          f"{args.threads} threads, {os.cpu_count()} cores; load {os.getloadavg()[0]:.2f}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        cpu, wall = time.process_time(), time.perf_counter()
        traj = simulate(config, progress=True, threads=args.threads, output=os.path.join(tmp, "large.nc"))
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        size = os.path.getsize(os.path.join(tmp, "large.nc"))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    steps = traj.counters["steps"]
    print(f"wall {wall:.1f} s ({wall / 60:.1f} min), CPU {cpu:.1f} s, {steps} steps, "
          f"{wall / steps / n * 1e9:.1f} ns wall and {cpu / steps / n * 1e9:.1f} ns CPU per particle-step; "
          f"inner gap {traj.inner_gap * 1e9:.1f} nm; peak RSS - RSS after compiling: "
          f"{(peak - baseline) * 1024 / n:.0f} B per particle; file {size / 1e6:.0f} MB; "
          f"load {os.getloadavg()[0]:.2f}")
    print("counters", {k: v for k, v in traj.counters.items() if v})


if __name__ == "__main__":
    main()
