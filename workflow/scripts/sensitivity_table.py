"""The sensitivity table: last frame of every sensitivity run under every definition (CSV,
and its HTML page for the report)."""

import logging
import sys

import pandas as pd

from claysed.analysis import read_trajectory
from claysed.analysis.io import write_table_page, write_text_atomic
from claysed.analysis.sensitivity import run_summary

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p = snakemake.params
tables = []
for (name, value, seed), path in zip(p.rows, snakemake.input):
    ds = read_trajectory(path)
    info = {"parameter": name, "value": value, "seed": seed, "run": path,
            "ionic_strength": float(ds.attrs["ionic_strength"]),
            "surface_potential": float(ds.attrs["surface_potential"])}
    tables.append(run_summary(ds, p.gap_threshold, p.well_depth_kT, p.min_particles,
                              p.density_definition, info))
table = pd.concat(tables, ignore_index=True).sort_values(["parameter", "value", "seed"], kind="stable")
out = snakemake.output
write_text_atomic(out.table, table.to_csv(index=False))
write_table_page(table, out.page, "Sensitivity: last frame of every run, under every definition",
                 out.table.rsplit("/", 1)[-1])
logging.info("%d rows from %d runs -> %s, %s", len(table), len(p.rows), out.table, out.page)
