"""``claysed aggregates``: aggregate tables of one trajectory file."""

from __future__ import annotations

import argparse


def add_parser(subparsers) -> None:
    from claysed.analysis.aggregates import (
        DEFAULT_DENSITY_DEFINITION,
        DEFAULT_MIN_PARTICLES,
        DENSITY_DEFINITIONS,
    )
    from claysed.analysis.clusters import AGGREGATE_SOURCES, DEFAULT_AGGREGATE_SOURCE, DEFAULT_GAP_THRESHOLD
    from claysed.analysis.energy import DEFAULT_WELL_DEPTH_KT

    parser = subparsers.add_parser(
        "aggregates",
        help="find aggregates in a trajectory and write their size/density tables",
        description=(
            "Find aggregates (surface gap below --gap-threshold, transitively) in every frame "
            "of a trajectory netCDF file and write OUTDIR/aggregates.csv (one row per aggregate "
            "and frame), OUTDIR/timeseries.csv (one row per frame) and OUTDIR/aggregates.json "
            "(units of every column and the parameters). Definitions: docs/analysis.md."
        ),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument("trajectory", help="trajectory netCDF file")
    parser.add_argument("-o", "--outdir", required=True, help="directory for the tables")
    parser.add_argument("--gap-threshold", type=float, default=DEFAULT_GAP_THRESHOLD,
                        help="surface gap [m] below which two particles are bonded")
    parser.add_argument("--min-particles", type=int, default=DEFAULT_MIN_PARTICLES,
                        help="smallest number of particles counted as an aggregate")
    parser.add_argument("--density-definition", choices=DENSITY_DEFINITIONS,
                        default=DEFAULT_DENSITY_DEFINITION,
                        help="solid fraction used for the aggregate_density column")
    parser.add_argument("--aggregate-source", choices=AGGREGATE_SOURCES, default=DEFAULT_AGGREGATE_SOURCE,
                        help="'gap': the paper's gap rule; 'engine': the engine's rigid clusters "
                             "(aggregate_id), which include secondary-minimum bonds beyond 10 Angstrom; "
                             "'energy': the well rule, pair energy below -WELL_DEPTH_KT kT from the "
                             "run's own force laws")
    parser.add_argument("--well-depth-kT", dest="well_depth_kT", type=float,
                        default=DEFAULT_WELL_DEPTH_KT,
                        help="depth [kT] of the well rule (--aggregate-source energy)")
    parser.set_defaults(func=run)


def run(args) -> int:
    from claysed.analysis.io import analyse_trajectory, write_tables
    from claysed.errors import ConfigError

    if args.gap_threshold < 0:
        raise ConfigError(f"--gap-threshold must be >= 0; got {args.gap_threshold}")
    if args.min_particles < 1:
        raise ConfigError(f"--min-particles must be >= 1; got {args.min_particles}")
    aggregates, timeseries = analyse_trajectory(
        args.trajectory, args.gap_threshold, args.min_particles, args.density_definition, args.aggregate_source,
        args.well_depth_kT,
    )
    paths = write_tables(args.outdir, aggregates, timeseries, {
        "trajectory": str(args.trajectory),
        "gap_threshold": args.gap_threshold,
        "gap_threshold_units": "m",
        "min_particles": args.min_particles,
        "density_definition": args.density_definition,
        "aggregate_source": args.aggregate_source,
        "well_depth_kT": args.well_depth_kT,
    })
    n = int(timeseries["num_aggregates"].iloc[-1]) if len(timeseries) else 0
    print(f"{args.trajectory}: {len(timeseries)} frames, {n} aggregates in the last frame; "
          f"wrote {', '.join(str(p) for p in paths.values())}")
    return 0
