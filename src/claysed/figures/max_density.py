"""Maximum aggregate density against ionic strength and against surface potential.

Ours: the densest aggregate of each run's last frame (small filled dots, one per seed) and
the maximum over seeds of each condition (open rings joined by a line; the dot of the seed
that gives it shows through the ring), coloured by the other condition.  Sourced: the
paper's text claims (``max_aggregate_density``; the paper's own DEM values, not
measurements) as black stars and the largest density of each digitised curve as grey
plus signs.  Conditions whose runs have no aggregate are named in the panel's title, above
the axes, so the note never covers a point.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import seaborn as sns

from claysed import quantities
from claysed.analysis.aggregates import final_frame
from claysed.analysis.statistics import valid_aggregates
from claysed.figures import style
from claysed.figures.fig6 import (CONDITIONS, _conditions, condition_note, condition_text,
                                  definition_text, panel_title)


# the maximum over seeds: an open ring (the seed dot inside it stays visible), joined by a line
RING = dict(marker="o", ms=8, markerfacecolor="none", markeredgewidth=1.3)
DOT = dict(s=12, linewidths=0)  # one seed


def max_density_table(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None):
    """Per run: the maximum aggregate density of its last frame (NaN without aggregates)."""
    data = valid_aggregates(final_frame(aggregates, timeseries))
    keys = ["run", *CONDITIONS]
    runs = (timeseries if timeseries is not None and len(timeseries) else aggregates)
    # the definition travels with the table (gap rule, well rule or engine clusters)
    runs = runs[[k for k in (*keys, "aggregate_definition") if k in runs]].drop_duplicates()
    if data.empty:
        return runs.assign(max_aggregate_density=np.nan)
    mx = data.groupby(keys, dropna=False)["aggregate_density"].max().rename("max_aggregate_density")
    return runs.merge(mx.reset_index(), on=keys, how="left")


def max_density_figure(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None,
                       experimental=None, notes=None):
    """Two panels: maximum density vs ionic strength (log axis) and vs surface potential.

    ``notes``: ``{(ionic_strength, surface_potential): text}`` printed beside each
    condition without aggregates (:func:`claysed.analysis.contacts.empty_notes`)."""
    import matplotlib.pyplot as plt

    style.apply()
    per_run = max_density_table(aggregates, timeseries)
    panel_width = 4.5
    fig, axes = plt.subplots(1, 2, figsize=(2 * panel_width, 3.9), sharey=True,
                             layout="constrained")
    fd = quantities.display_factor("aggregate_density")
    for ax, by in zip(axes, CONDITIONS):
        other = [c for c in CONDITIONS if c != by][0]
        fx = quantities.display_factor(by)
        others = _conditions(aggregates, timeseries, other) or [np.nan]
        palette = dict(zip(others, sns.color_palette("viridis", max(len(others), 1))))
        for o in others:
            sub = per_run if pd.isna(o) else per_run[np.isclose(per_run[other], o)]
            have = sub.dropna(subset=["max_aggregate_density"])
            if have.empty:
                continue
            colour = palette[o]
            pooled = have.groupby(by)["max_aggregate_density"].max().reset_index()
            ax.plot(pooled[by] * fx, pooled["max_aggregate_density"] * fd, color=colour,
                    zorder=3, label=f"ours, {condition_text(other, o)}" if not pd.isna(o) else "ours",
                    **RING)
            ax.scatter(have[by] * fx, have["max_aggregate_density"] * fd, color=colour, zorder=4,
                       **DOT)
        if not per_run.dropna(subset=["max_aggregate_density"]).empty:  # what the marks mean
            ax.plot([], [], color="0.35", label="ring: maximum over seeds", **RING)
            ax.scatter([], [], color="0.35", label="dot: one seed", **DOT)
        empty = per_run.groupby([by, other])["max_aggregate_density"].apply(
            lambda s: s.isna().all())
        empty_pairs = [k for k, e in empty.items() if e]
        # above the axes, not in them: the note never covers a point or a star
        texts = []
        for v, o in empty_pairs:
            cond = (v, o) if by == "ionic_strength" else (o, v)
            text = f"{condition_text(by, v)}, {condition_text(other, o)}"
            extra = condition_note(notes, cond)
            texts.append(f"{text} ({extra})" if extra else text)
        note = "no aggregates: " + "; ".join(texts) if texts else None
        ax.set_title(panel_title(None, note, panel_width * 0.85), fontsize="small")
        if per_run["max_aggregate_density"].isna().all():
            ax.text(0.5, 0.5, "no aggregates", transform=ax.transAxes, ha="center", va="center")
        if experimental is not None:
            c = experimental.claims
            c = c[(c["statistic"] == "max_aggregate_density") & c[by].notna() & c[other].isna()]
            if len(c):
                ax.scatter(c[by] * fx, c["value_low"] * fd, marker="*", s=80, color="k", zorder=5,
                           label="Lu et al. 2008, text (their DEM)")
            cur = experimental.curves
            if len(cur):
                cur = cur[(cur["kind"] != "projection") & cur[by].notna()]
                if len(cur):
                    mx = cur.groupby(["file", by])["aggregate_density"].max().reset_index()
                    ax.scatter(mx[by] * fx, mx["aggregate_density"] * fd, marker="P", s=50,
                               color="0.3", zorder=5, label="digitised curves (max)")
        if by == "ionic_strength":
            ax.set_xscale("log")
        ax.set_xlabel(quantities.label(by))
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="x-small", frameon=False, loc="best")  # few points: cheap
    axes[0].set_ylabel(style.label_lines("maximum " + quantities.label("aggregate_density")))
    style.footnote(fig, definition_text(aggregates, timeseries))
    return fig
