"""Figure 4 panels: components and net force against gap."""

import logging

import pandas as pd

from claysed.figures import fig4, style

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
table = pd.read_csv(snakemake.input.table)
shape = pd.read_csv(snakemake.input.shape)
style.save(fig4.paper_figure(table, shape), snakemake.output[0], dpi=snakemake.params.dpi)
logging.info("wrote %s", snakemake.output[0])
