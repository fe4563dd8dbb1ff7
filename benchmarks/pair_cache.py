"""Cost of bounding Brownian mode's per-pair cache (capture probabilities, wells).

    .venv/bin/python benchmarks/pair_cache.py 10000 3.5 40000     # N, duration (s), slots
    .venv/bin/python benchmarks/pair_cache.py 10000 3.5 0         # 0: 2^22 slots, never full here

The large preset's system (config/presets/large.yaml: 1 mM, 50 mV, dt 1e-4 s, inner gap
100 nm) at N particles for the given time, one thread, with ``Params.pair_cache`` slots
(engine.paircache; 0: 2^22 slots, 235 MB, so that nothing is evicted).  An eviction
changes no bit (the values are pure functions of the pair: tests/test_brownian.py), only
the time to compute them again.  Prints the CPU time of the run after a 1 ms compile run,
ns per particle-step, the values computed and the evictions; with no eviction the wells
computed are the distinct pairs that reached the inner gap.  Run two sizes at once on two
cores for a paired comparison.  Never asserts.
"""

from __future__ import annotations

import sys
import time
import numpy as np

from large_run import ROOT, preset_run


def main() -> None:
    from claysed.engine import brownian, load_config, paircache, state
    from claysed.engine.initial import make_initial_state
    from claysed.engine.run import _setup, force_chunks

    n, duration, cap = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
    raw = preset_run(ROOT / "config" / "presets" / "large.yaml")
    raw["particles"]["num_particles"] = n
    raw["numerics"].update(duration=duration, frame_interval=duration)
    config = load_config(raw)
    initial = make_initial_state(config)
    x, y = initial.x.astype(float).copy(), initial.y.astype(float).copy()
    p, b, w, _ = _setup(config, initial, x, y, np.arange(n, dtype=np.int64), np.ones(n, bool), np.full(n, np.nan))
    p = p._replace(pair_cache=cap if cap > 0 else 1 << 22)
    w = state.new_work(b.label, p)
    counters, fault = np.zeros(state.NUM_COUNTERS, np.int64), np.zeros(5)
    brownian.advance(b, p, w, 0.0, 1e-3, 10**9, counters, fault, force_chunks(n, 1))  # compile
    start = time.process_time()
    brownian.advance(b, p, w, 1e-3, duration, 10**9, counters, fault, force_chunks(n, 1))
    cpu = time.process_time() - start
    steps = counters[0]
    st = w.pairs.stats
    print(f"N = {n}, {duration:g} s, {w.pairs.key.size} slots: CPU {cpu:.1f} s, "
          f"{cpu / steps / n * 1e9:.0f} ns per particle-step, {steps} steps; computed: probabilities "
          f"{st[paircache.S_PROBABILITIES]}, wells {st[paircache.S_WELLS]}; evictions {st[paircache.S_EVICTIONS]}; "
          f"escapes {counters[state.COUNTER_NAMES.index('barrier_escapes')]}", flush=True)


if __name__ == "__main__":
    main()
