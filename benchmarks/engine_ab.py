"""A/B engine benchmark: two source trees side by side, interleaved, in one run.

    .venv/bin/python benchmarks/engine_ab.py --old /path/to/other/checkout/src [--rounds 5] [--clock cpu]

Two long-lived child processes, one per tree (the old one and this checkout's ``src``),
each with its tree first on PYTHONPATH, measure through the public API only
(``claysed.engine.simulate``), so any two versions compare.  The parent asks them in turn
for one measurement at a time, old and new back to back (the order alternates between
rounds), so that whatever else the machine does falls on both alike:
* the paper runs (700 particles, 7 s, 50 mV, production method) at 0.001 / 0.01 / 0.1 /
  1 M, after compilation, with their step counts;
* the fixed-step throughput of benchmarks/engine_benchmark.py (stepping alone) at N = 700,
  7,000 (1 and 2 threads) and 70,000 (1 thread).
It prints every value, then per measurement the medians, the best (smallest) of the rounds
and the ratios new/old (> 1: new is slower).  Other work on the machine only ever adds
time, so on a shared machine the best and the paired ratio are the steadier figures; the
median of the per-round paired ratios is printed too.  ``--clock cpu`` times the child's
CPU seconds (summed over its threads: for 2 threads that is cost, not speed) instead of
wall seconds.  Numba compiles each tree once into that tree's own __pycache__ (a warm-up
per child is excluded).  Prints; never asserts.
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
simulate(load_config({{"particles": {{"num_particles": 50}}, "numerics": {{"duration": 0.2}}}}), progress=False)
eb.throughput(700, 10)
eb.throughput(3000, 2, 2)
print("ready", flush=True)
for line in sys.stdin:
    kind, *args = line.split()
    if kind == "paper":
        start = time.perf_counter()
        traj = simulate(load_config({{"physics": {{"ionic_strength": float(args[0])}}}}), progress=False)
        out = [time.perf_counter() - start, traj.counters["steps"]]
    else:
        n, steps, threads = map(int, args)
        out = [min(eb.throughput(n, steps, threads)[0] for _ in range(2)), 0]
    print(json.dumps(out), flush=True)
"""

MEASUREMENTS = ([(f"paper {i:g} M [s]", f"paper {i:g}") for i in (0.001, 0.01, 0.1, 1.0)]
                + [(f"fixed N={n} {t} thr [s/step]", f"fixed {n} {s} {t}")
                   for n, s, t in ((700, 20000, 1), (7000, 2000, 1), (7000, 2000, 2), (70000, 200, 1))])


class Child:
    def __init__(self, src: Path, cpu: bool):
        env = dict(os.environ, PYTHONPATH=str(src))
        self.proc = subprocess.Popen([sys.executable, "-c", CHILD.format(bench=str(HERE), cpu=cpu)], env=env,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        assert self.proc.stdout.readline().strip() == "ready"

    def ask(self, command: str) -> list[float]:
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--old", type=Path, required=True, help="src directory of the reference checkout")
    parser.add_argument("--new", type=Path, default=HERE.parent / "src", help="src directory to test (default: this)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="wall: elapsed time; cpu: the child's CPU time summed over its threads")
    parser.add_argument("--only", default="", help="measure only the names containing this text (e.g. 'paper')")
    args = parser.parse_args()
    print(f"engine A/B on {os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f} at start")
    print(f"old: {args.old}\nnew: {args.new}\nclock: {args.clock}", flush=True)
    children = {tag: Child(getattr(args, tag), args.clock == "cpu") for tag in ("old", "new")}
    chosen = [(name, cmd) for name, cmd in MEASUREMENTS if args.only in name]
    values: dict[str, dict[str, list[float]]] = {name: {"old": [], "new": []} for name, _ in chosen}
    steps: dict[str, dict[str, int]] = {name: {} for name, _ in chosen}
    for k in range(args.rounds):
        for name, command in chosen:
            for tag in (("old", "new") if k % 2 == 0 else ("new", "old")):
                value, count = children[tag].ask(command)
                values[name][tag].append(value)
                steps[name][tag] = int(count)
            print(f"round {k + 1} {name}: old {values[name]['old'][-1]:.4g}, new {values[name]['new'][-1]:.4g}",
                  flush=True)
    for child in children.values():
        child.close()
    print(f"load average {os.getloadavg()[0]:.1f} at end\n")
    print(f"{'measurement':<30} {'old median':>10} {'new median':>10} {'old best':>10} {'new best':>10} "
          f"{'best ratio':>10} {'paired ratio':>12} {'steps new/old':>13}")
    for name, _ in chosen:
        old, new = values[name]["old"], values[name]["new"]
        paired = statistics.median(n / o for n, o in zip(new, old))
        step_ratio = steps[name]["new"] / steps[name]["old"] if steps[name].get("old") else float("nan")
        print(f"{name:<30} {statistics.median(old):>10.4g} {statistics.median(new):>10.4g} {min(old):>10.4g} "
              f"{min(new):>10.4g} {min(new) / min(old):>10.3f} {paired:>12.3f} {step_ratio:>13.4f}")


if __name__ == "__main__":
    main()
