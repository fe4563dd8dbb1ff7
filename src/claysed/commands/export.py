"""``claysed export TRAJ -o FILE [--format gsd|xyz|amber]``: a trajectory for other tools."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers) -> None:
    from claysed.export import FORMATS, SUFFIXES

    parser = subparsers.add_parser(
        "export",
        help="write a trajectory as GSD (HOOMD), extended XYZ or AMBER NetCDF (OVITO, MDAnalysis, freud...)",
        description="Convert a claysed trajectory (netCDF) to a format that particle tools open: GSD in "
        "the HOOMD schema (with bonds), extended XYZ, or an AMBER-convention NetCDF trajectory. Lengths "
        "are in angstrom in every format; the box is padded where claysed's is open or walled "
        "(docs/export.md).",
    )
    parser.add_argument("trajectory", type=Path, help="claysed trajectory (.nc)")
    parser.add_argument("-o", "--output", type=Path, required=True, help="file to write (replaced atomically)")
    parser.add_argument("--format", choices=FORMATS, default=None,
                        help=f"output format (default: from the suffix, {', '.join(f'{s} = {f}' for s, f in SUFFIXES.items())})")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from claysed.export import export, format_of

    path = export(args.trajectory, args.output, args.format)
    print(f"claysed export: wrote {path} ({format_of(path, args.format)})")
    return 0
