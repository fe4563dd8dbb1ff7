"""Figure 6 style: aggregate density against size by ionic strength, pooled over seeds.

Shown per condition: every aggregate (points), the binned mean with ± one standard
deviation (bins of :data:`claysed.analysis.statistics.BIN_EDGES`, 8 per decade), and a
fitted fractal power law ``ρ − ρ_w = a L^(D_f − 3)`` (least squares in log–log,
:func:`claysed.analysis.statistics.fit_fractal`) with ``D_f`` in the legend.  Digitised
sourced curves for the same condition, if any, are drawn as black-edged markers.
Conditions without aggregates are named in the panel's title ("no aggregates: ..."), so the
note never covers a point; nothing is drawn for them.  The default is the last frame of each run (the paper's 7 s state).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import seaborn as sns

from claysed import quantities
from claysed.analysis.aggregates import final_frame
from claysed.analysis.statistics import binned_density, fit_fractal, valid_aggregates
from claysed.figures import style

CONDITIONS = ("ionic_strength", "surface_potential")


def condition_text(name: str, value: float) -> str:
    """"I = 0.1 mol/L" style text of a condition value in its display unit."""
    symbol = {"ionic_strength": "I", "surface_potential": "ψ"}.get(name, name)
    unit = quantities.QUANTITIES[name][2]
    return f"{symbol} = {value * quantities.display_factor(name):g} {unit}"


def no_aggregates_text(name: str, values, notes=None, other=None) -> str:
    """"no aggregates: I = 0.001, 0.01 mol/L" for the condition values (SI) of ``name``.

    ``notes`` (``{(ionic_strength, surface_potential): text}``, from
    :func:`claysed.analysis.contacts.empty_notes`) and ``other`` (``{name of the other
    condition: its value}`` of this panel or line) add why, in numbers, condition by
    condition: "no aggregates: I = 0.001 mol/L (0 pairs within 10 Å; 190 pairs bound ...)".
    """
    symbol = {"ionic_strength": "I", "surface_potential": "ψ"}.get(name, name)
    factor = quantities.display_factor(name)
    unit = quantities.QUANTITIES[name][2]
    if not notes or not other:
        return "no aggregates: " + style.values_text(symbol, [v * factor for v in values], unit)
    parts = []
    (other_value,) = other.values()
    for v in values:
        key = ((v, other_value) if name == "ionic_strength" else (other_value, v))
        note = condition_note(notes, key)
        text = style.values_text(symbol, [v * factor], unit)
        parts.append(f"{text} ({note})" if note else text)
    return "no aggregates: " + "; ".join(parts)


def condition_note(notes, condition) -> str | None:
    """The note of ``condition`` = (ionic_strength, surface_potential), if ``notes`` has one."""
    return next((t for k, t in (notes or {}).items() if np.allclose(k, condition)), None)


def definition_text(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None) -> str:
    """"aggregates: gap rule: gap < 10 Å" from the tables' ``aggregate_definition``."""
    for table in (timeseries, aggregates):
        if table is not None and "aggregate_definition" in table and len(table):
            return "aggregates: " + "; ".join(pd.unique(table["aggregate_definition"].dropna()))
    return "aggregates: definition not recorded in the tables"


def panel_title(head: str | None, note: str | None, width_inches: float) -> str:
    """A panel title: ``head`` (the facet), then ``note`` wrapped to the panel width."""
    lines = [] if head is None else [head]
    if note:
        lines.append(style.wrap(note, width_inches))
    return "\n".join(lines)


def _conditions(aggregates, timeseries, column):
    source = timeseries if timeseries is not None and len(timeseries) else aggregates
    if column not in source or source.empty:
        return []
    return sorted(pd.unique(source[column].dropna()))


def density_size_figure(aggregates: pd.DataFrame, by: str, timeseries: pd.DataFrame | None = None,
                        experimental=None, frame: str = "last", panel_width: float = 4.2,
                        notes=None):
    """Density against size, one colour per value of ``by``; facets for the other condition.

    Parameters
    ----------
    aggregates : DataFrame
        Table of :func:`claysed.analysis.aggregate_table` (several runs concatenated).
    by : {"ionic_strength", "surface_potential"}
    timeseries : DataFrame, optional
        The matching time series; it lists every run, including runs without aggregates,
        and fixes the last frame of each run.
    experimental : ExperimentalData, optional
        Digitised curves to draw beside ours.
    frame : "last" or "all"
    notes : dict, optional
        ``{(ionic_strength, surface_potential): text}`` printed beside each condition
        without aggregates (:func:`claysed.analysis.contacts.empty_notes`).
    """
    import matplotlib.pyplot as plt

    style.apply()
    other = [c for c in CONDITIONS if c != by][0]
    data = final_frame(aggregates, timeseries) if frame == "last" else aggregates
    data = valid_aggregates(data)
    facets = _conditions(aggregates, timeseries, other) or [np.nan]
    values = _conditions(aggregates, timeseries, by)
    palette = dict(zip(values, sns.color_palette("viridis", max(len(values), 1))))
    fig, axes = plt.subplots(1, len(facets), squeeze=False, sharey=True, layout="constrained",
                             figsize=(panel_width * len(facets), 3.9))
    fs, fd = quantities.display_factor("aggregate_size"), quantities.display_factor("aggregate_density")
    for ax, facet in zip(axes[0], facets):
        sub = data if pd.isna(facet) or other not in data else data[np.isclose(data[other], facet)]
        missing = []
        for value in values:
            group = sub[np.isclose(sub[by], value)] if len(sub) else sub
            colour = palette[value]
            name = condition_text(by, value)
            if group.empty:
                missing.append(value)
                continue
            ax.scatter(group["aggregate_size"] * fs, group["aggregate_density"] * fd, s=10,
                       alpha=0.35, color=colour, linewidths=0)
            b = binned_density(group)
            ax.errorbar(b["aggregate_size"] * fs, b["aggregate_density"] * fd,
                        yerr=b["density_std"].fillna(0) * fd, color=colour, marker="o",
                        ms=4, capsize=2, lw=1)
            rho_w = float(group["water_density"].iloc[0])
            fit = fit_fractal(group["aggregate_size"], group["aggregate_density"], rho_w)
            label = f"{name} (n = {len(group)})"
            if np.isfinite(fit["fractal_dimension"]):
                L = np.geomspace(group["aggregate_size"].min(), group["aggregate_size"].max(), 50)
                ax.plot(L * fs, (rho_w + fit["prefactor"] * L ** (fit["fractal_dimension"] - 3)) * fd,
                        color=colour, ls="--", lw=1)
                label += f", $D_f$ = {fit['fractal_dimension']:.2f}"
            ax.plot([], [], color=colour, marker="o", ls="-", label=label)
        if experimental is not None and len(experimental.curves):
            cur = experimental.curves
            for value in values:
                pts = cur[np.isclose(cur[by], value)]
                if not pd.isna(facet) and other in pts:
                    pts = pts[pts[other].isna() | np.isclose(pts[other], facet)]
                for kind, p in pts.groupby("kind"):
                    ax.scatter(p["aggregate_size"] * fs, p["aggregate_density"] * fd,
                               marker="D" if kind != "projection" else "d", s=22,
                               facecolor=palette[value] if kind != "projection" else "none",
                               edgecolor="k", zorder=5,
                               label=f"{condition_text(by, value)}: {p['file'].iloc[0]} ({kind})")
        if sub.empty:
            ax.text(0.5, 0.5, "no aggregates", transform=ax.transAxes, ha="center", va="center")
        # above the axes, not in them: the note never covers a point, for any number of panels
        ax.set_title(panel_title(None if pd.isna(facet) else condition_text(other, facet),
                                 no_aggregates_text(by, missing, notes, None if pd.isna(facet)
                                                    else {other: facet}) if missing else None,
                                 panel_width * 0.85), fontsize="small")
        ax.set_xlabel(quantities.label("aggregate_size"))
        if ax.get_legend_handles_labels()[0]:
            # density falls with size, so the upper right is where points are fewest
            ax.legend(fontsize="x-small", frameon=False, loc="upper right")
    axes[0, 0].set_ylabel(style.label_lines(quantities.label("aggregate_density")))
    style.footnote(fig, f"{definition_text(aggregates, timeseries)}\n"
                        "dashed: fitted ρ − ρ_w ∝ L^(D_f − 3); bars: binned mean ± 1 s.d.")
    return fig


def figure6(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None,
            experimental=None, frame: str = "last", notes=None):
    """Figure 6 style: density against size by ionic strength (see module docstring)."""
    return density_size_figure(aggregates, "ionic_strength", timeseries, experimental, frame,
                               notes=notes)
