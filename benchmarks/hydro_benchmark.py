"""Cost of the hydrodynamics options on the paper run (issue 16).

    .venv/bin/python benchmarks/hydro_benchmark.py [--ionic-strength 1.0] [--duration 7]
    .venv/bin/python benchmarks/hydro_benchmark.py --interleave        # the two runs side by side in time
    .venv/bin/python benchmarks/hydro_benchmark.py --interleave --mode brownian   # one integrator only
    .venv/bin/python benchmarks/hydro_benchmark.py --same-states --mode brownian  # the options' cost on equal states

Runs the paper run (700 particles, 7 s, the default config) deterministic and Brownian,
each with free draining and with ``physics.lubrication: honig`` plus
``physics.cluster_hydrodynamics: kirkwood_riseman``, and prints the process CPU time of
each (time.process_time: the machine is shared, so wall time would measure the other
jobs), the ratio on/off, the run's counters, and the machine's load average before and
after (process time still rises a little on a loaded machine: shared caches and cores).  A short warm-up run of each combination
compiles the kernels first.  Prints; never asserts.

With ``--interleave`` the runs with and without the options advance together, one frame
(0.1 s) at a time, alternating which goes first; each one's CPU time is the sum over its
frames.  This machine's speed drifts by 10-25 % over minutes, and whole runs made one after
the other took that drift into their ratio; interleaved, both runs see the same machine.
The runs are those of the engine's integrators called frame by frame as ``simulate`` does
(same records, same frame times), without writing frames.

With ``--same-states`` the options' cost is also taken apart from what they do to the run.
With hydrodynamics on, clusters grow more slowly, so more pairs of separate clusters
remain and every pass over the pairs does more work.  So the run is made twice, with the
options and without; at the start of every frame each run's state is copied twice, and
both copies advance ``--branch`` seconds, one with the options and one without (taken in
turns), timed alone.  The ratio of the summed branch times, at the states of the run
with the options and at those of the run without, is the options' own cost on one and
the same configuration.  The whole runs' ratio is the number the issue's target names.
Each branch keeps its run's pair cache, so neither branch pays for a splitting-probability
quadrature that the run had already made.
"""

from __future__ import annotations

import argparse
import os
import time

from claysed.engine import load_config, simulate

OPTIONS = {"off": {}, "on": {"lubrication": "honig", "cluster_hydrodynamics": "kirkwood_riseman"}}


def _config(ionic_strength: float, duration: float, brownian: bool, options: dict, particles: int = 700):
    return load_config({"physics": {"ionic_strength": ionic_strength, "brownian": brownian, **options},
                        "particles": {"num_particles": particles},
                        "numerics": {"duration": duration, "frame_interval": min(0.1, duration)}})


def _records(cfg):
    """The kernels' records (Params, Bodies, Work) of ``cfg``'s initial state, as ``simulate`` makes them."""
    import numpy as np

    from claysed.engine.initial import make_initial_state
    from claysed.engine.run import _setup

    initial = make_initial_state(cfg)
    n = initial.radius.size
    x, y = initial.x.astype(np.float64).copy(), initial.y.astype(np.float64).copy()
    p, b, w, _ = _setup(cfg, initial, x, y, np.arange(n, dtype=np.int64), np.ones(n, np.bool_), np.full(n, np.nan))
    return p, b, w


def interleaved(args, brownian: bool) -> None:
    """The runs with and without the options, frame by frame in turns (see the docstring)."""
    import numpy as np

    from claysed.engine import brownian as bd
    from claysed.engine import heun, state
    from claysed.engine.run import force_chunks, frame_times

    runs, cpu = {}, {name: 0.0 for name in OPTIONS}
    for name, options in OPTIONS.items():
        cfg = _config(args.ionic_strength, args.duration, brownian, options)
        p, b, w = _records(cfg)
        runs[name] = (b, p, w, np.zeros(state.NUM_COUNTERS, np.int64), np.zeros(5), force_chunks(b.x.size, 1))
    integrator = bd.advance if brownian else heun.advance
    times = frame_times(args.duration, cfg.numerics.frame_interval)
    for k in range(1, times.size):
        for name in (OPTIONS if k % 2 else reversed(list(OPTIONS))):
            b, p, w, counters, fault, bounds = runs[name]
            start = time.process_time()
            status, _ = integrator(b, p, w, float(times[k - 1]), float(times[k]), 2_000_000_000, counters, fault,
                                   bounds)
            cpu[name] += time.process_time() - start
            if status != 0:
                raise RuntimeError(f"{name} run stopped with status {status} at frame {k}: {fault}")
    kind = "Brownian" if brownian else "deterministic"
    for name in OPTIONS:
        b, counters = runs[name][0], runs[name][3]
        used = {k: int(v) for k, v in zip(state.COUNTER_NAMES, counters) if v}
        print(f"  {kind:13s} hydrodynamics {name:3s}: {cpu[name]:7.1f} s CPU, {np.unique(b.label).size} clusters "
              f"at the end, {used}", flush=True)
    print(f"  {kind:13s} ratio on/off, interleaved: {cpu['on'] / cpu['off']:.2f} "
          f"(load average {os.getloadavg()[0]:.1f})", flush=True)


def _clone(record):
    """A deep copy of an engine record: NamedTuples of arrays (and of such records)."""
    import numpy as np

    if isinstance(record, np.ndarray):
        return record.copy()
    return type(record)(*(_clone(field) for field in record))


def same_states(args, brownian: bool) -> None:
    """The options' cost on the same configurations (see the docstring)."""
    import numpy as np

    from claysed.engine import brownian as bd
    from claysed.engine import heun, state
    from claysed.engine.run import force_chunks, frame_times

    integrator = bd.advance if brownian else heun.advance
    cfg = _config(args.ionic_strength, args.duration, brownian, OPTIONS["on"])
    p_on, b0, w0 = _records(cfg)
    n = b0.x.size
    # one Params per option set; every run and branch uses a Work made with the hydrodynamics
    # arrays (unused with the options off), so a branch can take either
    params = {"on": p_on, "off": p_on._replace(lubrication=False, cluster_hydro=False)}
    bounds = force_chunks(n, 1)
    times = frame_times(args.duration, cfg.numerics.frame_interval)
    kind = "Brownian" if brownian else "deterministic"
    for run in OPTIONS:
        b, w = _clone(b0), _clone(w0)
        counters, fault = np.zeros(state.NUM_COUNTERS, np.int64), np.zeros(5)
        branch_cpu, branch_steps = {name: 0.0 for name in OPTIONS}, {name: 0 for name in OPTIONS}
        run_cpu = 0.0
        for k in range(1, times.size):
            t0 = float(times[k - 1])
            for name in (OPTIONS if k % 2 else reversed(list(OPTIONS))):
                bb, ww, cc = _clone(b), _clone(w), counters.copy()
                steps0 = cc[state.C_STEPS]
                start = time.process_time()
                status, _ = integrator(bb, params[name], ww, t0, t0 + args.branch, 2_000_000_000, cc, np.zeros(5),
                                       bounds)
                branch_cpu[name] += time.process_time() - start
                branch_steps[name] += int(cc[state.C_STEPS] - steps0)
                if status != 0:
                    raise RuntimeError(f"branch {name} of the run {run} stopped with status {status} at {t0:g} s")
            start = time.process_time()
            status, _ = integrator(b, params[run], w, t0, float(times[k]), 2_000_000_000, counters, fault, bounds)
            run_cpu += time.process_time() - start
            if status != 0:
                raise RuntimeError(f"run {run} stopped with status {status} at frame {k}: {fault}")
        print(f"  {kind:13s} run hydrodynamics {run:3s}: {run_cpu:7.1f} s CPU, {np.unique(b.label).size} clusters at the "
              f"end; branches of {args.branch:g} s from its {times.size - 1} frames' states: on {branch_cpu['on']:.2f} s "
              f"CPU ({branch_steps['on']} steps), off {branch_cpu['off']:.2f} s ({branch_steps['off']} steps), "
              f"ratio on/off {branch_cpu['on'] / branch_cpu['off']:.2f}", flush=True)
    print(f"  {kind:13s} (load average {os.getloadavg()[0]:.1f})", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ionic-strength", type=float, default=1.0)  # Brownian mode refuses 0.1 M (a trap inside the inner zone)
    parser.add_argument("--duration", type=float, default=7.0)
    parser.add_argument("--interleave", action="store_true", help="advance both runs frame by frame in turns")
    parser.add_argument("--mode", choices=("both", "deterministic", "brownian"), default="both",
                        help="which integrator's runs to make (default both)")
    parser.add_argument("--same-states", action="store_true",
                        help="also time both option sets from copies of each run's frame states")
    parser.add_argument("--branch", type=float, default=0.01, help="s, the length of each --same-states branch")
    args = parser.parse_args()
    modes = {"both": (False, True), "deterministic": (False,), "brownian": (True,)}[args.mode]
    for brownian in modes:
        for options in OPTIONS.values():
            simulate(_config(args.ionic_strength, 0.05, brownian, options, particles=60), progress=False)
    print(f"paper run: 700 particles, {args.duration:g} s, {args.ionic_strength:g} M, 50 mV (process CPU time), "
          f"load average {os.getloadavg()[0]:.1f}")
    for brownian in modes:
        if args.same_states:
            same_states(args, brownian)
            continue
        if args.interleave:
            interleaved(args, brownian)
            continue
        cpu = {}
        for name, options in OPTIONS.items():
            start = time.process_time()
            traj = simulate(_config(args.ionic_strength, args.duration, brownian, options), progress=False)
            cpu[name] = time.process_time() - start
            counters = {k: v for k, v in traj.counters.items() if v}
            clusters = len(set(traj.aggregate_id[-1].tolist()))
            print(f"  {'Brownian' if brownian else 'deterministic':13s} hydrodynamics {name:3s}: {cpu[name]:7.1f} s CPU, "
                  f"{clusters} clusters at the end, {counters}", flush=True)
        print(f"  {'Brownian' if brownian else 'deterministic':13s} ratio on/off: {cpu['on'] / cpu['off']:.2f} "
              f"(load average {os.getloadavg()[0]:.1f})", flush=True)


if __name__ == "__main__":
    main()
