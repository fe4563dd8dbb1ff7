"""What a first encounter costs in Brownian mode: the per-pair barrier quadratures.

    .venv/bin/python benchmarks/first_encounter.py               # 1 mM, dt = 1e-4 s, N = 10^5
    .venv/bin/python benchmarks/first_encounter.py --dt 1e-5 --steps 40
    .venv/bin/python benchmarks/first_encounter.py --ionic-strength 0.01 --n 10000   # with wells

A pair that reaches the inner gap for the first time costs the zone's quadratures
(``traps.well_of`` with bonding on, then ``barrier.capture_probability`` when the zone
holds no well); both are cached per particle pair (``w.pairs``, engine.paircache).

* **per call**: CPU time of each kernel over 4,000 pairs drawn from the run's particles
  (the paper's sizes, 1 mM (``--ionic-strength``) / 50 mV, the inner gap the step implies), each kernel timed on
  its own after compiling, in a Numba loop (as the engine calls them).
* **per step**: the N-particle run (the paper system, one thread) for ``--steps`` steps;
  the number of distinct pairs decided (wells computed, with no eviction) per step, and their
  cost at the per-call time, against the run's CPU time per step (the first steps include
  the setup: the run's CPU time is that of the whole ``simulate`` call).

Prints the machine load (1-minute average).  Never asserts.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


STRENGTH = [0.001]  # M, set by --ionic-strength


def _config(n: int, steps: int, dt: float):
    from claysed.engine import load_config

    return load_config({"physics": {"brownian": True, "ionic_strength": STRENGTH[0]},
                        "particles": {"num_particles": n},
                        "numerics": {"duration": steps * dt, "frame_interval": steps * dt, "brownian_time_step": dt}})


def _kernel_loops():
    """Numba loops that call each kernel over arrays of pairs (timed inside Numba: a call
    from Python would add the unboxing of Params)."""
    import numba

    from claysed.engine import barrier, traps

    @numba.njit
    def wells(r, psi, i, j, p):
        t = 0.0
        for k in range(i.size):
            t += traps.well_of(r[i[k]], r[j[k]], psi[i[k]], psi[j[k]], p)[0]
        return t

    @numba.njit
    def capture(r, psi, i, j, p):
        t = 0.0
        for k in range(i.size):
            t += barrier.capture_probability(r[i[k]], r[j[k]], psi[i[k]], psi[j[k]], p.capture_gap, p.inner_gap,
                                             p.release_gap, p)
        return t

    return {"traps.well_of": wells, "barrier.capture_probability": capture}


def per_call(dt: float, pairs: int = 4000) -> dict[str, float]:
    """CPU seconds per call of each first-encounter kernel, over ``pairs`` random pairs."""
    from claysed.engine import barrier, initial
    from claysed.engine import state as engine_state

    cfg = _config(pairs, 1, dt)
    st = initial.make_initial_state(cfg)
    p = engine_state.make_params(cfg, st.box_width, st.box_height)
    h_q = barrier.inner_gap(cfg, st.radius, st.surface_potential, p)
    p = engine_state.make_params(cfg, st.box_width, st.box_height, inner_gap=h_q)
    rng = np.random.default_rng(1)
    i, j = rng.integers(0, st.radius.size, pairs), rng.integers(0, st.radius.size, pairs)
    out = {"inner_gap": h_q}
    for name, loop in _kernel_loops().items():
        loop(st.radius, st.surface_potential, i[:2], j[:2], p)  # compile
        cpu = time.process_time()
        loop(st.radius, st.surface_potential, i, j, p)
        out[name] = (time.process_time() - cpu) / pairs
    return out


def per_step(n: int, steps: int, dt: float) -> dict[str, float]:
    """Distinct pairs decided per step in an n-particle run (the Work record is captured
    from the run's setup)."""
    from claysed.engine import paircache, simulate
    from claysed.engine import state as engine_state

    captured = []
    original = engine_state.new_work

    def keep(label, params=None):
        w = original(label, params)
        captured.append(w)
        return w

    simulate(_config(50, 5, dt), progress=False)  # compile
    engine_state.new_work = keep
    try:
        cpu = time.process_time()
        traj = simulate(_config(n, steps, dt), progress=False, threads=1)
        cpu = time.process_time() - cpu
    finally:
        engine_state.new_work = original
    w = captured[-1]
    stats = w.pairs.stats
    if stats[paircache.S_EVICTIONS]:  # then a pair may have been computed twice
        raise SystemExit(f"the pair cache evicted {stats[paircache.S_EVICTIONS]} pairs: run fewer --steps")
    c = traj.counters
    return {"cpu_per_step": cpu / c["steps"], "pairs": int(stats[paircache.S_WELLS]),
            "wells": int(stats[paircache.S_WELLS]), "splitting": int(stats[paircache.S_PROBABILITIES]),
            "steps": c["steps"],
            "decisions": c["barrier_captures"] + c["barrier_escapes"] + c["trap_bonds"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dt", type=float, default=1e-4, help="numerics.brownian_time_step [s]")
    parser.add_argument("--n", type=int, default=100_000, help="particles of the per-step run")
    parser.add_argument("--steps", type=int, default=20, help="steps of the per-step run")
    parser.add_argument("--ionic-strength", type=float, default=0.001, help="physics.ionic_strength [M]")
    args = parser.parse_args()
    STRENGTH[0] = args.ionic_strength
    load = os.getloadavg()[0]
    calls = per_call(args.dt)
    h_q = calls.pop("inner_gap")
    print(f"{args.ionic_strength:g} M / 50 mV, dt = {args.dt:g} s, inner gap {h_q * 1e9:.1f} nm; load {load:.2f}")
    for name, seconds in calls.items():
        print(f"  {name:<30} {seconds * 1e6:8.2f} us CPU per call")
    s = per_step(args.n, args.steps, args.dt)
    cost = s["wells"] * calls["traps.well_of"] + s["splitting"] * calls["barrier.capture_probability"]
    print(f"N = {args.n}, {s['steps']} steps, 1 thread: {s['cpu_per_step'] * 1e3:.1f} ms CPU per step "
          f"({s['cpu_per_step'] / args.n * 1e9:.0f} ns per particle-step, setup included); "
          f"{s['decisions']} decisions, {s['pairs']} distinct pairs ({s['pairs'] / s['steps']:.0f} per step), "
          f"their quadratures {cost / s['steps'] * 1e3:.1f} ms per step "
          f"({cost / s['steps'] / args.n * 1e9:.0f} ns per particle-step); load {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
