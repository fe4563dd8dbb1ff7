"""Aggregate tables of one trajectory (docs/analysis.md)."""

import logging
import sys
from pathlib import Path

from claysed.analysis import analyse_dataset, read_trajectory, write_tables

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p = snakemake.params
parameters = dict(gap_threshold=p.gap_threshold, min_particles=p.min_particles,
                  density_definition=p.density_definition, aggregate_source=p.aggregate_source,
                  well_depth_kT=p.well_depth_kT)
aggregates, timeseries = analyse_dataset(read_trajectory(snakemake.input[0]), p.run, **parameters)
paths = write_tables(Path(snakemake.output.aggregates).parent, aggregates, timeseries, parameters)
logging.info("%s: %d aggregate rows over %d frames; wrote %s", p.run, len(aggregates),
             len(timeseries), ", ".join(map(str, paths.values())))
