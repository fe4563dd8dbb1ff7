"""``claysed movie TRAJ -o run.mp4|run.gif``: watch a run."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers) -> None:
    from claysed.movie import DEFAULT_FPS, DEFAULT_HEIGHT_PX

    parser = subparsers.add_parser(
        "movie",
        help="render a trajectory as a movie (.mp4 or .gif): particles to scale, coloured by aggregate",
        description="Render every frame of a claysed trajectory: particles drawn to scale, coloured by the "
        "engine's cluster (grey: free), with the simulated time and a scale bar. MP4 uses the ffmpeg of "
        "the imageio-ffmpeg wheel; GIF uses Pillow. The file is replaced atomically.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument("trajectory", type=Path, help="claysed trajectory (.nc)")
    parser.add_argument("-o", "--output", type=Path, required=True, help="movie to write (.mp4 or .gif)")
    parser.add_argument("--fps", type=float, default=DEFAULT_FPS, help="frames per second of the movie")
    parser.add_argument("--height", type=int, default=DEFAULT_HEIGHT_PX, help="height of the movie [pixels]")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from claysed.movie import render_movie

    path = render_movie(args.trajectory, args.output, args.fps, args.height)
    print(f"claysed movie: wrote {path}")
    return 0
