"""Per-frame contacts and clustered fractions of one trajectory (docs/analysis.md)."""

import logging
import sys

from claysed.analysis import read_trajectory
from claysed.analysis.contacts import dataset_contacts
from claysed.analysis.io import write_text_atomic

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p = snakemake.params
table = dataset_contacts(read_trajectory(snakemake.input[0]), p.run, gap_threshold=p.gap_threshold,
                         well_depth_kT=p.well_depth_kT, min_particles=p.min_particles)
write_text_atomic(snakemake.output[0], table.to_csv(index=False))
logging.info("%s: %d frames -> %s", p.run, len(table), snakemake.output[0])
