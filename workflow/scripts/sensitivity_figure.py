"""The sensitivity figure from the sensitivity table."""

import logging
import sys

import pandas as pd

from claysed.figures import style
from claysed.figures.sensitivity import sensitivity_figure

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
table = pd.read_csv(snakemake.input[0])
style.save(sensitivity_figure(table, snakemake.params.baseline), snakemake.output[0],
           dpi=snakemake.params.dpi)
logging.info("wrote %s from %d rows", snakemake.output[0], len(table))
