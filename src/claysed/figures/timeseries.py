"""Time series of one condition: clustered fraction, aggregates, contacts and height.

Input: the rows of :func:`claysed.analysis.contacts.contact_series` for every replicate
run of one condition.  Four panels against time, each quantity as the mean over the runs
(line) with a band of ± one standard deviation (ddof = 1; no band for a single run) and
the range over the runs as thin lines:

1. the share of particles in aggregates under each definition (gap rule, well rule,
   engine clusters);
2. the number of aggregates under each definition;
3. primary contacts (gap below the gap threshold) and secondary contacts (gap at or beyond
   it, pair energy below −n kT);
4. the mean centre height of all particles.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed import quantities
from claysed.analysis.clusters import AGGREGATE_SOURCES, describe_source
from claysed.figures import style
from claysed.figures.fig6 import condition_text


#: line style per definition: curves that coincide (every pair in primary contact) stay visible
LINESTYLES = {"gap": "-", "engine": "--", "energy": ":"}


def replicate_band(ax, table: pd.DataFrame, column: str, colour, label: str, scale=1.0,
                   ls="-"):
    """Mean over runs against time, ± 1 s.d. band, min/max as thin lines."""
    wide = table.pivot_table(index="time", columns="run", values=column, aggfunc="first")
    t = wide.index.to_numpy(float)
    values = wide.to_numpy(float) * scale
    mean = np.nanmean(values, axis=1)
    ax.plot(t, mean, color=colour, lw=1.5, ls=ls, label=f"{label} (mean of {wide.shape[1]})")
    if wide.shape[1] > 1:
        sd = np.nanstd(values, axis=1, ddof=1)
        ax.fill_between(t, mean - sd, mean + sd, color=colour, alpha=0.25, lw=0)
        ax.plot(t, np.nanmin(values, axis=1), color=colour, lw=0.5, alpha=0.7)
        ax.plot(t, np.nanmax(values, axis=1), color=colour, lw=0.5, alpha=0.7)


def timeseries_figure(contacts: pd.DataFrame, title: str | None = None):
    """Four panels (module docstring) of one condition's runs."""
    import matplotlib.pyplot as plt

    style.apply()
    if contacts.empty:
        raise ValueError("timeseries_figure needs the contact rows of at least one run")
    fig, axes = plt.subplots(2, 2, figsize=(9.5, 6.4), sharex=True, layout="constrained")
    gap = float(contacts["gap_threshold"].iloc[0])
    depth = float(contacts["well_depth_kT"].iloc[0])
    sources = [s for s in AGGREGATE_SOURCES if f"fraction_aggregated_{s}" in contacts]
    colours = dict(zip(AGGREGATE_SOURCES, style.QUALITATIVE))
    for source in sources:
        label = describe_source(source, gap, depth)
        replicate_band(axes[0, 0], contacts, f"fraction_aggregated_{source}", colours[source],
                       label, ls=LINESTYLES[source])
        replicate_band(axes[0, 1], contacts, f"num_aggregates_{source}", colours[source], label,
                       ls=LINESTYLES[source])
    axes[0, 0].set_ylabel("share of particles in aggregates")
    axes[0, 1].set_ylabel("number of aggregates")
    replicate_band(axes[1, 0], contacts, "primary_contacts", style.QUALITATIVE[3],
                   f"primary: gap < {gap * 1e10:.3g} Å")
    replicate_band(axes[1, 0], contacts, "secondary_contacts", style.QUALITATIVE[4],
                   f"secondary: gap ≥ {gap * 1e10:.3g} Å, U < −{depth:g} kT")
    axes[1, 0].set_ylabel("pair contacts")
    replicate_band(axes[1, 1], contacts, "mean_height", "0.2", "all particles",
                   quantities.display_factor("y"))
    axes[1, 1].set_ylabel(style.wrap("mean " + quantities.label("y"), 2.2))
    for ax in axes.ravel():
        ax.legend(fontsize="x-small", frameon=False, loc="best")
    for ax in axes[1]:
        ax.set_xlabel(quantities.label("time"))
    if title is None:
        row = contacts.iloc[0]
        title = ", ".join(condition_text(c, float(row[c]))
                          for c in ("ionic_strength", "surface_potential"))
    fig.suptitle(title, fontsize="medium")
    style.footnote(fig, "lines: mean over seeds; band: ± 1 s.d.; thin lines: min and max")
    return fig
