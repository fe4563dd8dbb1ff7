"""The time-series figure of one condition, from the pooled contacts table."""

import logging
import sys

import numpy as np
import pandas as pd

from claysed.figures import style
from claysed.figures.timeseries import timeseries_figure

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p = snakemake.params
contacts = pd.read_csv(snakemake.input[0])
ionic, potential = p.condition
rows = contacts[np.isclose(contacts["ionic_strength"], ionic)
                & np.isclose(contacts["surface_potential"], potential)]
style.save(timeseries_figure(rows), snakemake.output[0], dpi=p.dpi)
logging.info("wrote %s from %d runs", snakemake.output[0], rows["run"].nunique())
