"""One table from the per-run tables (rows of every run, in input order), and its HTML page
for the report."""

import logging
import sys

import pandas as pd

from claysed.analysis.io import write_table_page, write_text_atomic

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
table = pd.concat([pd.read_csv(path) for path in snakemake.input], ignore_index=True)
out = snakemake.output
write_text_atomic(out.table, table.to_csv(index=False))
write_table_page(table, out.page, snakemake.params.title, out.table.rsplit("/", 1)[-1])
logging.info("%d rows from %d tables -> %s, %s", len(table), len(snakemake.input), out.table, out.page)
