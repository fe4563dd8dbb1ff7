"""Analysis of one large frame: the gap rule's aggregates and their densities, timed.

    .venv/bin/python benchmarks/frame_analysis.py [--particles 100000]

The frame is the paper system's initial state at N particles (jittered lattice, area
fraction 0.1, sizes 0.05-1 um).  Its gaps are >= 50 nm, so the paper's 10 Angstrom rule
finds no aggregate; the same frame with a 300 nm rule links most particles into
aggregates of every size, which exercises the enclosing circles and densities.  Prints
CPU and wall time of claysed.analysis.aggregates.frame_aggregates for both, and the load.
Never asserts.
"""

from __future__ import annotations

import argparse
import os
import time

from claysed import constants
from claysed.analysis.aggregates import frame_aggregates
from claysed.engine import load_config
from claysed.engine.initial import make_initial_state


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=100_000)
    args = parser.parse_args()
    state = make_initial_state(load_config({"particles": {"num_particles": args.particles}}))
    for gap in (1e-9, 3e-7):
        load = os.getloadavg()[0]
        cpu, wall = time.process_time(), time.perf_counter()
        table, labels = frame_aggregates(state.x, state.y, state.radius, state.box_width, True,
                                         constants.KAOLINITE_DENSITY, constants.WATER_DENSITY, gap_threshold=gap)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        members = table["num_particles"] if len(table) else []
        print(f"N = {args.particles}, gap rule {gap * 1e9:g} nm: {len(table)} aggregates of >= 2 "
              f"(largest {max(members, default=0)}), CPU {cpu:.2f} s, wall {wall:.2f} s, load {load:.2f}")


if __name__ == "__main__":
    main()
