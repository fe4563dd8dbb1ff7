"""A/B engine benchmark: two source trees side by side, alternating, in one run.

    .venv/bin/python benchmarks/engine_ab.py --old /path/to/other/checkout/src [--rounds 3]

Each round runs, for the old tree then the new one (this checkout's ``src``), a child
process with that tree first on PYTHONPATH, which measures through the public API only
(``claysed.engine.simulate``), so any two versions compare:
* the paper runs (700 particles, 7 s, 50 mV, production method) at 0.001 / 0.01 / 0.1 /
  1 M, wall time after compilation;
* the fixed-step throughput of benchmarks/engine_benchmark.py (stepping alone) at N = 700,
  7,000 (1 and 2 threads) and 70,000 (1 thread).
It prints per-round values, medians and the ratio new/old of each (> 1: new is slower).
Numba compiles each tree once into that tree's own __pycache__ (a warm-up run per child
is excluded from the timings).  ``--clock cpu`` times the child's CPU seconds instead of
wall seconds: steadier when other work shares the machine.  Prints; never asserts.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = r"""
import json, sys, time
if {cpu!r}:
    time.perf_counter = time.process_time  # CPU seconds of the process (all its threads)
sys.path.insert(0, {bench!r})
from claysed.engine import load_config, simulate
import engine_benchmark as eb
out = {{}}
simulate(load_config({{"particles": {{"num_particles": 50}}, "numerics": {{"duration": 0.2}}}}), progress=False)
for I in (0.001, 0.01, 0.1, 1.0):
    start = time.perf_counter()
    traj = simulate(load_config({{"physics": {{"ionic_strength": I}}}}), progress=False)
    out[f"paper {{I:g}} M [s]"] = time.perf_counter() - start
    out[f"paper {{I:g}} M steps"] = traj.counters["steps"]
eb.throughput(700, 10)
eb.throughput(3000, 2, 2)
for n, steps, threads in ((700, 20000, 1), (7000, 2000, 1), (7000, 2000, 2), (70000, 200, 1)):
    out[f"fixed N={{n}} {{threads}} thr [s/step]"] = min(eb.throughput(n, steps, threads)[0] for _ in range(2))
print(json.dumps(out))
"""


def measure(src: Path, cpu: bool) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(src))
    code = CHILD.format(bench=str(HERE), cpu=cpu)
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--old", type=Path, required=True, help="src directory of the reference checkout")
    parser.add_argument("--new", type=Path, default=HERE.parent / "src", help="src directory to test (default: this)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="wall: elapsed time; cpu: the child's CPU time summed over its threads "
                             "(steadier on a shared machine; for 2 threads it is cost, not speed)")
    args = parser.parse_args()
    print(f"engine A/B on {os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f} at start")
    print(f"old: {args.old}\nnew: {args.new}\nclock: {args.clock}")
    results: dict[str, list[dict[str, float]]] = {"old": [], "new": []}
    for k in range(args.rounds):
        for tag in ("old", "new"):
            results[tag].append(measure(getattr(args, tag), args.clock == "cpu"))
            print(f"round {k + 1} {tag}: " + ", ".join(f"{key} {v:.4g}" for key, v in results[tag][-1].items()),
                  flush=True)
    print(f"load average {os.getloadavg()[0]:.1f} at end\n")
    print("medians, and the best (smallest) of the rounds: other work on the machine only adds time, so on a "
          "shared machine the best is the steadier figure")
    print(f"{'measurement':<32} {'old median':>11} {'new median':>11} {'new/old':>8} "
          f"{'old best':>11} {'new best':>11} {'new/old':>8}")
    for key in results["old"][0]:
        old = statistics.median(r[key] for r in results["old"])
        new = statistics.median(r[key] for r in results["new"])
        old_best = min(r[key] for r in results["old"])
        new_best = min(r[key] for r in results["new"])
        print(f"{key:<32} {old:>11.4g} {new:>11.4g} {new / old:>8.3f} "
              f"{old_best:>11.4g} {new_best:>11.4g} {new_best / old_best:>8.3f}")


if __name__ == "__main__":
    main()
