"""Figures 6 and 7 and the maximum density of every preset run so far, side by side."""

import logging
import sys

import pandas as pd

from claysed.figures import style
from claysed.figures.presets import presets_figure

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
entries = [{"name": name, "aggregates": pd.read_csv(a), "timeseries": pd.read_csv(t)}
           for name, a, t in zip(snakemake.params.names, snakemake.input.aggregates,
                                 snakemake.input.timeseries)]
style.save(presets_figure(entries), snakemake.output[0], dpi=snakemake.params.dpi)
logging.info("wrote %s: %s", snakemake.output[0], ", ".join(snakemake.params.names))
