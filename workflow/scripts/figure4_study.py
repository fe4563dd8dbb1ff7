"""Study-grid figures: net force / buoyant weight curves and barrier heat maps."""

import logging

import pandas as pd

from claysed.figures import fig4, style

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(message)s")
curves = pd.read_csv(snakemake.input.curves)
summary = pd.read_csv(snakemake.input.summary)
dpi = snakemake.params.dpi
style.save(fig4.study_figure(curves), snakemake.output.curves, dpi=dpi)
style.save(fig4.barrier_figure(summary), snakemake.output.barriers, dpi=dpi)
logging.info("wrote %s and %s", snakemake.output.curves, snakemake.output.barriers)
