"""One table from the per-run tables (rows of every run, in input order)."""

import logging
import sys

import pandas as pd

from claysed.analysis.io import write_text_atomic

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
table = pd.concat([pd.read_csv(path) for path in snakemake.input], ignore_index=True)
write_text_atomic(snakemake.output[0], table.to_csv(index=False))
logging.info("%d rows from %d tables -> %s", len(table), len(snakemake.input), snakemake.output[0])
