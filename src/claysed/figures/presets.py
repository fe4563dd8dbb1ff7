"""Presets side by side: Figures 6 and 7 and the maximum density, one row per preset run.

Input: for each preset (and aggregate definition) that has been run, its pooled
``aggregates`` and ``timeseries`` tables.  Each row has four panels:

1. Figure 6: density against size at the last frame, one colour per ionic strength, at
   the surface potential with the most ionic strengths (the ionic-strength sweep);
2. Figure 7: the same, one colour per surface potential, at the ionic strength with the
   most potentials (the potential sweep);
3. the maximum density against ionic strength along that sweep,
4. and against surface potential along the other: one dot per seed, a ring joined by a
   line for the maximum over seeds.

Binned means (8 per decade) ± 1 s.d. are drawn over the points.  Conditions without
aggregates are named in the panel's title; a row whose tables hold no aggregate at all
says so.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import seaborn as sns

from claysed import quantities
from claysed.analysis.aggregates import final_frame
from claysed.analysis.statistics import binned_density, valid_aggregates
from claysed.figures import style
from claysed.figures.fig6 import condition_text, definition_text, no_aggregates_text
from claysed.figures.max_density import DOT, RING, max_density_table


def sweep_of(timeseries: pd.DataFrame, by: str) -> tuple[float, list[float]]:
    """(fixed value of the other condition, values of ``by``) of the sweep along ``by``:
    the other condition's value with the most distinct values of ``by``."""
    other = "surface_potential" if by == "ionic_strength" else "ionic_strength"
    runs = timeseries[["ionic_strength", "surface_potential"]].drop_duplicates()
    counts = runs.groupby(other)[by].nunique()
    fixed = float(counts.idxmax())
    return fixed, sorted(runs.loc[np.isclose(runs[other], fixed), by].astype(float))


def _density_panel(ax, final, by, fixed, values, width):
    other = "surface_potential" if by == "ionic_strength" else "ionic_strength"
    fs = quantities.display_factor("aggregate_size")
    fd = quantities.display_factor("aggregate_density")
    palette = dict(zip(values, sns.color_palette("viridis", max(len(values), 1))))
    missing = []
    for value in values:
        group = final[np.isclose(final[by], value) & np.isclose(final[other], fixed)]
        if group.empty:
            missing.append(value)
            continue
        ax.scatter(group["aggregate_size"] * fs, group["aggregate_density"] * fd, s=6,
                   alpha=0.3, color=palette[value], linewidths=0)
        b = binned_density(group)
        ax.errorbar(b["aggregate_size"] * fs, b["aggregate_density"] * fd,
                    yerr=b["density_std"].fillna(0) * fd, color=palette[value], marker="o",
                    ms=3, capsize=2, lw=1,
                    label=f"{condition_text(by, value)} (n = {len(group)})")
    ax.set_xlabel(quantities.label("aggregate_size"))
    head = f"Fig. 6 style, {condition_text(other, fixed)}" if by == "ionic_strength" \
        else f"Fig. 7 style, {condition_text(other, fixed)}"
    note = no_aggregates_text(by, missing) if missing else None
    ax.set_title(head + ("\n" + style.wrap(note, width) if note else ""), fontsize="small")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="xx-small", frameon=False, loc="upper right")


def _max_panel(ax, per_run, by, fixed, values, width):
    other = "surface_potential" if by == "ionic_strength" else "ionic_strength"
    fx = quantities.display_factor(by)
    fd = quantities.display_factor("aggregate_density")
    sub = per_run[np.isclose(per_run[other], fixed)
                  & per_run[by].apply(lambda v: bool(np.any(np.isclose(v, values))))]
    have = sub.dropna(subset=["max_aggregate_density"])
    if len(have):
        pooled = have.groupby(by)["max_aggregate_density"].max().reset_index()
        ax.plot(pooled[by] * fx, pooled["max_aggregate_density"] * fd, color="C0",
                label="maximum over seeds", **RING)
        ax.scatter(have[by] * fx, have["max_aggregate_density"] * fd, color="C0", zorder=4,
                   label="one seed", **DOT)
        ax.legend(fontsize="xx-small", frameon=False, loc="best")
    empty = [v for v in values if sub.loc[np.isclose(sub[by], v), "max_aggregate_density"].isna().all()]
    # the whole sweep on the axis, also where only some of it has aggregates
    lo, hi = min(values) * fx, max(values) * fx
    if by == "ionic_strength":
        ax.set_xscale("log")
        ax.set_xlim(lo / 2, hi * 2)
    else:
        pad = 0.1 * (hi - lo) or 0.1 * abs(hi) or 1.0
        ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel(quantities.label(by))
    head = f"maximum density, {condition_text(other, fixed)}"
    note = no_aggregates_text(by, empty) if empty else None
    ax.set_title(head + ("\n" + style.wrap(note, width) if note else ""), fontsize="small")


def presets_figure(entries: list[dict]):
    """One row per entry: ``{"name", "aggregates", "timeseries"}`` (module docstring)."""
    import matplotlib.pyplot as plt

    style.apply()
    if not entries:
        raise ValueError("presets_figure needs at least one preset's tables")
    width = 3.6
    fig, axes = plt.subplots(len(entries), 4, figsize=(4 * width, 3.4 * len(entries)),
                             squeeze=False, layout="constrained")
    for row, entry in zip(axes, entries):
        aggregates, timeseries = entry["aggregates"], entry["timeseries"]
        final = valid_aggregates(final_frame(aggregates, timeseries))
        per_run = max_density_table(aggregates, timeseries)
        for k, by in enumerate(("ionic_strength", "surface_potential")):
            fixed, values = sweep_of(timeseries, by)
            _density_panel(row[k], final, by, fixed, values, width * 0.9)
            _max_panel(row[k + 2], per_run, by, fixed, values, width * 0.9)
        row[0].set_ylabel(f"{entry['name']}\n{style.wrap(definition_text(aggregates, timeseries), width)}"
                          f"\n{quantities.label('aggregate_density')}", fontsize="small")
        row[2].set_ylabel(style.label_lines("maximum " + quantities.label("aggregate_density")),
                          fontsize="small")
        if final.empty:
            for ax in row:
                ax.text(0.5, 0.5, "no aggregates", transform=ax.transAxes, ha="center",
                        va="center")
        # one density scale per row: the panels compare like with like
        limits = [ax.get_ylim() for ax in (row[0], row[1], row[2], row[3]) if ax.has_data()]
        if limits:
            lo, hi = min(lim[0] for lim in limits), max(lim[1] for lim in limits)
            for ax in row:
                ax.set_ylim(lo, hi)
    style.footnote(fig, "last frame of every run; points: single aggregates; bars: binned mean "
                        "± 1 s.d. (8 per decade)")
    return fig
