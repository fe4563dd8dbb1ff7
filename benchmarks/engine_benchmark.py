"""Engine benchmarks: prints wall times and throughputs; never asserts.

    .venv/bin/python benchmarks/engine_benchmark.py            # paper runs + throughput
    .venv/bin/python benchmarks/engine_benchmark.py --large    # also N = 100,000 for 7 s
    .venv/bin/python benchmarks/engine_benchmark.py --large --large-duration 0.5

Measured quantities (docs/engine.md quotes them):
* the paper run (~700 particles, 7 s physical, production method) at each ionic strength
  of the study, wall time after compilation;
* fixed-step throughput (particle-steps per second) at N = 700, 7,000, 70,000 with the
  explicit-Euler fixed-step mode (``numerics.fixed_time_step``), no bonding;
* with --large: N = 100,000 for 7 s, wall time and peak resident memory (in a child
  process, so the figure is the run's own), per particle besides the stored frames.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numba

from claysed.engine import load_config, simulate
from claysed.engine.run import PARALLEL_MIN_PARTICLES


def paper_runs() -> None:
    simulate(load_config({"particles": {"num_particles": 50}, "numerics": {"duration": 0.2}}), progress=False)
    print("\n== paper run: 700 particles, 7 s physical, 50 mV, production method ==")
    print(f"{'I [mol/L]':>10} {'wall [s]':>9} {'steps':>8} {'bonds (prim/sec)':>17} {'clusters':>9}")
    for ionic_strength in (0.001, 0.01, 0.1, 1.0):
        cfg = load_config({"physics": {"ionic_strength": ionic_strength}})
        start = time.perf_counter()
        traj = simulate(cfg, progress=False)
        wall = time.perf_counter() - start
        c = traj.counters
        clusters = len(set(traj.aggregate_id[-1].tolist()))
        print(f"{ionic_strength:>10g} {wall:>9.2f} {c['steps']:>8d} "
              f"{c['primary_bonds']:>8d}/{c['secondary_bonds']:<8d} {clusters:>9d}")


def _fixed_run(n: int, steps: int, threads: int) -> tuple[float, int]:
    dt = 1e-10
    raw = {"physics": {"ionic_strength": 0.1},
           "particles": {"num_particles": n},
           "numerics": {"duration": steps * dt, "frame_interval": steps * dt, "fixed_time_step": dt,
                        "bonding": False, "min_time_step": 1e-16, "max_time_step": 1e-9}}
    cfg = load_config(raw)
    start = time.perf_counter()
    traj = simulate(cfg, progress=False, threads=threads)
    return time.perf_counter() - start, traj.counters["steps"]


def throughput(n: int, steps: int, threads: int = 1) -> tuple[float, float]:
    """(s/step, particle-steps/s) of the stepping alone: the wall time of a run of ``steps``
    steps minus that of a 1-step run (initial state, first neighbour list, output arrays)."""
    wall, done = _fixed_run(n, steps, threads)
    base, one = _fixed_run(n, 1, threads)
    per_step = (wall - base) / (done - one)
    return per_step, n / per_step


def fixed_step() -> None:
    throughput(700, 10)  # compile
    throughput(3000, 2, 2)
    print(f"\n== fixed-step throughput (explicit Euler, dt = 1e-10 s, no bonding), "
          f"{numba.get_num_threads()} Numba threads ({numba.threading_layer()}); best of 3 ==")
    print("stepping alone (a 1-step run's wall time subtracted); threads: row chunks of the pair-force loop and "
          "of the Euler pass; the trajectory is bit-identical "
          f"for any count; simulate() runs serially below {PARALLEL_MIN_PARTICLES} particles")
    print(f"{'N':>8} {'threads':>7} {'s/step':>10} {'particle-steps/s':>17} {'speed-up':>8}")
    # enough steps that setup (initial state, first neighbour list), included, is a few %
    for n, steps in ((700, 20000), (7000, 2000), (70000, 200)):
        serial = None
        for threads in (1, 2):
            if threads > numba.get_num_threads():
                continue
            best = min(throughput(n, steps, threads) for _ in range(3))
            serial = serial or best[0]
            print(f"{n:>8d} {threads:>7d} {best[0]:>10.3e} {best[1]:>17.3e} {serial / best[0]:>8.2f}")


def _large_child(duration: float) -> None:
    simulate(load_config({"particles": {"num_particles": 50}, "numerics": {"duration": 0.2}}), progress=False)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    cfg = load_config({"particles": {"num_particles": 100_000}, "physics": {"ionic_strength": 0.1},
                       "numerics": {"duration": duration, "frame_interval": min(0.1, duration)}})
    start = time.perf_counter()
    traj = simulate(cfg, progress=True)
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    frames = traj.x.nbytes + traj.y.nbytes + traj.aggregate_id.nbytes + traj.deposited.nbytes
    print(json.dumps({"wall": wall, "peak_kib": peak, "baseline_kib": base, "frames_bytes": frames,
                      "steps": traj.counters["steps"]}))


def large(duration: float) -> None:
    print(f"\n== N = 100,000 particles, {duration:g} s physical (production method, 0.1 M, 50 mV) ==", flush=True)
    out = subprocess.run([sys.executable, __file__, "--large-child", "--large-duration", str(duration)],
                         capture_output=True, text=True, check=True)
    r = json.loads(out.stdout.strip().splitlines()[-1])
    extra = (r["peak_kib"] - r["baseline_kib"]) * 1024 - r["frames_bytes"]
    print(f"wall {r['wall']:.1f} s, {r['steps']} steps; peak RSS {r['peak_kib'] / 1024:.0f} MiB "
          f"(interpreter + Numba {r['baseline_kib'] / 1024:.0f} MiB, stored frames {r['frames_bytes'] / 2**20:.0f} MiB); "
          f"{extra / 100_000:.0f} bytes per particle besides frames and interpreter")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--large", action="store_true", help="also run N = 100,000 for 7 s")
    parser.add_argument("--large-duration", type=float, default=7.0,
                        help="physical time of the N = 100,000 run [s] (default 7)")
    parser.add_argument("--large-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.large_child:
        _large_child(args.large_duration)
        return
    print(f"claysed engine benchmark on {os.cpu_count()} cores, Python {sys.version.split()[0]}, "
          f"Numba {numba.__version__}")
    paper_runs()
    fixed_step()
    if args.large:
        large(args.large_duration)


if __name__ == "__main__":
    main()
