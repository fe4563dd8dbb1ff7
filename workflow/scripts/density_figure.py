"""Figure 6 (by ionic strength), Figure 7 (by surface potential) or the maximum densities."""

import logging
import sys

import numpy as np
import pandas as pd

from claysed.analysis.contacts import empty_notes
from claysed.analysis.experimental import load_experimental
from claysed.figures import fig6, fig7, max_density, style

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # tracebacks go to the log too
logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="%(message)s")
p = snakemake.params


def runs_at(table, conditions):
    """Rows of ``table`` at the (ionic_strength, surface_potential) pairs of the figure."""
    if table.empty:
        return table
    keep = np.zeros(len(table), bool)
    for ionic, potential in conditions:
        keep |= np.isclose(table["ionic_strength"], ionic) & np.isclose(
            table["surface_potential"], potential)
    return table[keep]


aggregates = runs_at(pd.read_csv(snakemake.input.aggregates), p.conditions)
timeseries = runs_at(pd.read_csv(snakemake.input.timeseries), p.conditions)
experimental = load_experimental(p.experimental_directory) if p.experimental_overlay else None
# what a condition without aggregates holds, in numbers (contacts and wells at the last frame)
notes = empty_notes(pd.read_csv(snakemake.input.contacts)) if "contacts" in snakemake.input.keys() else None
if p.figure == "max_density":
    fig = max_density.max_density_figure(aggregates, timeseries, experimental, notes=notes)
else:
    draw = {"figure6": fig6.figure6, "figure7": fig7.figure7}[p.figure]
    fig = draw(aggregates, timeseries, experimental, frame=p.frame, notes=notes)
style.save(fig, snakemake.output[0], dpi=p.dpi)
logging.info("wrote %s from %d aggregate rows", snakemake.output[0], len(aggregates))
