"""Sensitivity figure: clustered fraction and maximum density against each swept parameter.

Input: :func:`claysed.analysis.sensitivity.run_summary` rows of every run, with columns
``parameter`` (``<section>.<key>``), ``value`` and ``seed``.  One row of two panels per
parameter; in each, one colour per aggregate definition: the mean over seeds (line and
markers) with a band of ± one standard deviation (ddof = 1) and each seed as a small dot.
The value of the study's own runs (the parameter as set in ``simulation``) is marked with
a dotted vertical line.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed import quantities
from claysed.analysis.clusters import AGGREGATE_SOURCES
from claysed.figures import style
from claysed.figures.fig6 import condition_text
from claysed.figures.timeseries import LINESTYLES

_PANELS = (("fraction_aggregated", "share of particles in aggregates", 1.0),
           ("max_aggregate_density", "maximum " + quantities.label("aggregate_density"),
            quantities.display_factor("aggregate_density")))


def parameter_label(name: str) -> str:
    """Axis label of a swept ``<section>.<key>``: the quantity's label if it has one."""
    key = name.split(".", 1)[-1]
    return quantities.label(key) if key in quantities.QUANTITIES else f"{name} (SI)"


def sensitivity_figure(summary: pd.DataFrame, baseline: dict | None = None):
    """Two panels per swept parameter (module docstring); ``baseline``: name -> value."""
    import matplotlib.pyplot as plt

    style.apply()
    if summary.empty:
        raise ValueError("sensitivity_figure needs at least one run")
    names = list(dict.fromkeys(summary["parameter"]))
    fig, axes = plt.subplots(len(names), 2, figsize=(9.5, 3.4 * len(names)), squeeze=False,
                             layout="constrained")
    colours = dict(zip(AGGREGATE_SOURCES, style.QUALITATIVE))
    for row, name in zip(axes, names):
        sub = summary[summary["parameter"] == name]
        for ax, (column, label, scale) in zip(row, _PANELS):
            empty = []
            for source in [s for s in AGGREGATE_SOURCES if s in set(sub["aggregate_source"])]:
                g = sub[sub["aggregate_source"] == source]
                stats = g.groupby("value")[column].agg(["mean", "std", "count"]).reset_index()
                have = stats[stats["count"] > 0].dropna(subset=["mean"])
                definition = g["aggregate_definition"].iloc[0]
                if have.empty:
                    empty.append(definition)
                    continue
                v, m = have["value"].to_numpy(float), have["mean"].to_numpy(float) * scale
                sd = have["std"].fillna(0.0).to_numpy(float) * scale
                ax.plot(v, m, color=colours[source], marker="o", ms=4, ls=LINESTYLES[source],
                        label=f"{definition} (mean of {int(have['count'].max())} seeds)")
                ax.fill_between(v, m - sd, m + sd, color=colours[source], alpha=0.2, lw=0)
                ax.scatter(g["value"], g[column] * scale, color=colours[source], s=8, zorder=3)
            if baseline and name in baseline:
                ax.axvline(baseline[name], color="0.5", ls=":", lw=1, label="study's value")
            ax.set_xlabel(parameter_label(name))
            ax.set_ylabel(style.label_lines(label))
            if empty:
                ax.set_title(style.wrap("no aggregates at any value: " + "; ".join(empty), 4.0),
                             fontsize="small")
            ax.legend(fontsize="x-small", frameon=False, loc="best")
    first = summary.iloc[0]
    fig.suptitle("sensitivity at " + ", ".join(
        condition_text(c, float(first[c])) for c in ("ionic_strength", "surface_potential")),
        fontsize="medium")
    style.footnote(fig, "line: mean over seeds; band: ± 1 s.d.; dots: single seeds; "
                        "last frame of each run")
    return fig
