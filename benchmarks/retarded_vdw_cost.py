"""Cost and effect of the retarded van der Waals law in the engine; prints, never asserts.

    .venv/bin/python benchmarks/retarded_vdw_cost.py

The paper run (700 particles, 7 s physical, 50 mV, deterministic production method, seed 1)
at 1 mM and 1 M with van_der_waals_model hamaker and retarded: wall time after compilation,
steps, and the share of particles in engine clusters of two or more at the end.
"""

from __future__ import annotations

import time

import numpy as np

from claysed.engine import load_config, simulate


def main():
    simulate(load_config({"particles": {"num_particles": 50}, "numerics": {"duration": 0.2},
                          "physics": {"van_der_waals_model": "retarded"}}), progress=False)
    simulate(load_config({"particles": {"num_particles": 50}, "numerics": {"duration": 0.2}}), progress=False)
    print(f"{'I [mol/L]':>10} {'vdW':>9} {'wall [s]':>9} {'steps':>8} {'clustered':>10}")
    for ionic_strength in (0.001, 1.0):
        for model in ("hamaker", "retarded"):
            cfg = load_config({"physics": {"ionic_strength": ionic_strength, "van_der_waals_model": model}})
            start = time.perf_counter()
            traj = simulate(cfg, progress=False)
            wall = time.perf_counter() - start
            ids = np.asarray(traj.aggregate_id[-1])
            _, inverse, counts = np.unique(ids, return_inverse=True, return_counts=True)
            clustered = float(np.mean(counts[inverse] >= 2))
            print(f"{ionic_strength:>10g} {model:>9} {wall:>9.2f} {traj.counters['steps']:>8d} {clustered:>10.3f}")


if __name__ == "__main__":
    main()
