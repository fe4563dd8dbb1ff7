"""Per run, in one job: the per-frame contacts and the aggregate tables of every extra
aggregate definition (analysis.extra_sources; docs/analysis.md)."""

import logging
import sys
from pathlib import Path

from claysed.analysis import analyse_dataset, read_trajectory, write_tables
from claysed.analysis.contacts import dataset_contacts
from claysed.analysis.io import write_text_atomic

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p, out = snakemake.params, snakemake.output
ds = read_trajectory(snakemake.input[0])
contacts = dataset_contacts(ds, p.run, gap_threshold=p.gap_threshold, well_depth_kT=p.well_depth_kT,
                            min_particles=p.min_particles)
write_text_atomic(out.contacts, contacts.to_csv(index=False))
logging.info("%s: contacts of %d frames -> %s", p.run, len(contacts), out.contacts)
for source in p.sources:
    parameters = dict(gap_threshold=p.gap_threshold, min_particles=p.min_particles,
                      density_definition=p.density_definition, aggregate_source=source,
                      well_depth_kT=p.well_depth_kT)
    aggregates, timeseries = analyse_dataset(ds, p.run, **parameters)
    folder = Path(out.contacts).parent / source
    paths = write_tables(folder, aggregates, timeseries, parameters)
    logging.info("%s (%s): %d aggregate rows; wrote %s", p.run, source, len(aggregates),
                 ", ".join(map(str, paths.values())))
