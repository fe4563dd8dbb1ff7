"""Pooled tables over every run, the per-condition summary and the comparison with sources."""

import logging
import sys

import pandas as pd

from claysed.analysis import final_frame
from claysed.analysis.experimental import compare, load_experimental
from claysed.analysis.io import write_table_page, write_text_atomic
from claysed.analysis.statistics import condition_summary
from claysed.figures.max_density import max_density_table

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")


def pooled_table(paths):
    """Concatenate per-run tables; header-only ones (runs without aggregates) add no rows
    and must not turn numeric columns into text."""
    tables = [pd.read_csv(path) for path in paths]
    rows = [t for t in tables if len(t)]
    return pd.concat(rows, ignore_index=True) if rows else tables[0]


aggregates = pooled_table(snakemake.input.aggregates)
timeseries = pooled_table(snakemake.input.timeseries)
final = final_frame(aggregates, timeseries)
pooled = final if snakemake.params.frame == "last" else aggregates
experimental = load_experimental(snakemake.params.experimental_directory)
tables = {
    "aggregates": aggregates,
    "timeseries": timeseries,
    "final": final,
    "summary": condition_summary(pooled),
    "comparison": compare(pooled, experimental),
    "max_density": max_density_table(aggregates, timeseries),
}
# the tables the report shows, as HTML pages (a CSV would only be offered for download);
# rule combine_source (the other aggregate definitions, definitions.smk) declares no pages
titles = {
    "timeseries": "Aggregates per run and stored frame",
    "final": "Aggregates of the last frame of every run",
    "summary": "Summary per condition, pooled over seeds",
    "comparison": "Our statistics beside the sourced values",
    "max_density": "Maximum aggregate density per run",
}
for name, table in tables.items():
    write_text_atomic(snakemake.output[name], table.to_csv(index=False))
    logging.info("%s: %d rows -> %s", name, len(table), snakemake.output[name])
    if name in titles and f"{name}_page" in snakemake.output.keys():
        csv_name = snakemake.output[name].rsplit("/", 1)[-1]
        write_table_page(table, snakemake.output[f"{name}_page"], titles[name], csv_name)
