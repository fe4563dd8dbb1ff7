"""Movie rendering benchmark: prints wall times; never asserts.

    .venv/bin/python benchmarks/movie_benchmark.py [TRAJECTORY.nc]

Renders a 700-particle, 71-frame run (the paper's run: default config, 7 s at 0.1 s per
frame, ionic strength 1 mol/L so that clusters form; simulated first unless a trajectory
is given) to MP4 and to GIF with ``claysed.movie.render_movie`` at the default size, and
prints the wall time of each, the frames per second of rendering and the file size.  The
target (issue 18) is under a minute for the MP4.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from claysed.engine import load_config, simulate
from claysed.engine.output import to_dataset, write_netcdf
from claysed.export import read_frames
from claysed.movie import render_movie


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if len(sys.argv) > 1:
            trajectory = Path(sys.argv[1])
        else:
            start = time.perf_counter()
            traj = simulate(load_config({"physics": {"ionic_strength": 1.0}, "seed": 1}), progress=False)
            trajectory = write_netcdf(to_dataset(traj), tmp / "run.nc")
            print(f"simulated the run in {time.perf_counter() - start:.1f} s (not part of the benchmark)")
        frames = read_frames(trajectory)
        print(f"trajectory: {frames.num_particles} particles, {frames.num_frames} frames")
        for suffix in (".mp4", ".gif"):
            start = time.perf_counter()
            path = render_movie(trajectory, tmp / f"run{suffix}")
            wall = time.perf_counter() - start
            print(f"{suffix[1:]:>4}: {wall:6.1f} s wall, {frames.num_frames / wall:5.1f} frames/s, "
                  f"{path.stat().st_size / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
